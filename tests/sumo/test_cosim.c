/* test_cosim.c - the co-simulation controller on hand-built states and short
 * runs. One case per run: test_cosim <case>; each case writes its SUMO files
 * under its own directory in the build tree. */
#define _POSIX_C_SOURCE 200809L

#include "busca_cosim.h"
#include "busca_fcd_read.h"
#include "busca_statefile.h"
#include "busca_sumo.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../check.h"

#ifndef BUSCA_TEST_TMP
#define BUSCA_TEST_TMP "."
#endif

static char case_dir[2048];

/* A def on a small ring, no spawning unless asked. */
static busca_cosim_def small_def(int cells, int lanes, double step_length) {
  busca_cosim_def d = busca_cosim_def_default();
  d.params.road.cells = cells;
  d.params.road.lanes = lanes;
  d.params.road.alpha = 0;
  d.params.transient = 0;
  d.params.steps = 1000;
  d.step_length = step_length;
  d.sigma = 0;
  d.work_dir = case_dir;
  if (lanes > 1) d.params.road.bus_fraction = 1.0 / lanes;
  return d;
}

/* Resolves the parameters once the case has set them. */
static void resolve(busca_cosim_def *d) {
  busca_diag diag;
  if (busca_params_resolve(&d->params, &diag) != BUSCA_OK) {
    fprintf(stderr, "resolve: %s\n", diag.message);
    failures++;
  }
}

/* resolve(d) and busca_cosim_create with one trial from s; on failure a CHECK
 * fails, the message is printed, s is freed and NULL comes back. */
static busca_cosim *create_checked(busca_cosim_def *d, busca_state *s, busca_diag *diag) {
  resolve(d);
  busca_cosim *c = busca_cosim_create(d, 0, s, diag);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag->message);
    busca_state_free(s);
  }
  return c;
}

static busca_state parse_state(const char *text) {
  busca_state s;
  busca_diag diag;
  memset(&s, 0, sizeof s);
  CHECK_OK(busca_statefile_parse(text, strlen(text), "test-state", &s, &diag), &diag);
  return s;
}

/* Index of the first bus. */
static int32_t first_bus(const busca_cosim *c) {
  for (int32_t i = 0; i < busca_cosim_vehicle_count(c); ++i) {
    busca_cosim_vehicle v;
    busca_cosim_vehicle_get(c, i, &v);
    if (v.kind == BUSCA_BUS) return i;
  }
  return -1;
}

/* Ring distance |a - b| (m). */
static double ring_dist(double a, double b, double ring) {
  double d = fabs(a - b);
  return d > ring / 2 ? ring - d : d;
}

/* One bus at full speed, one passenger 30 cells ahead (165 m: far beyond
 * the 34 m braking distance): the bus stops beside the passenger's cell,
 * boards it, stands T_wait CA steps and drives on. */
static void board_case(double step_length) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, step_length);
  d.params.road.dwell = 3;
  busca_state s = parse_state("kind,lane,cell,speed\nbus,1,0,5\npassenger,,30,\n");
  busca_cosim *c = create_checked(&d, &s, &diag);
  if (!c) return;
  CHECK(busca_cosim_sidewalk(c)[30] == 0);
  busca_cosim_vehicle v;
  int steps = 0;
  for (; steps < 60; ++steps) {
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle_get(c, first_bus(c), &v);
    if (v.boarded == 1 && !isnan(v.leave_time) && v.speed > 1.0) break;
  }
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  printf("boarded %lld after %d CA steps: stood at %.2f m (cell 30 at 165 m) from t=%.3f s to "
         "%.3f s (%.3f s), passed %lld\n",
         (long long)v.boarded, steps, v.stop_pos, v.stop_time, v.leave_time,
         v.leave_time - v.stop_time, (long long)t.passed);
  CHECK(v.boarded == 1 && v.load == 1);
  CHECK(ring_dist(v.stop_pos, 165.0, 1100.0) <= 5.5);
  CHECK(v.leave_time - v.stop_time >= 3 * 1.65 - 1e-6);
  CHECK(v.leave_time - v.stop_time <= 3 * 1.65 + step_length + 1e-6);
  CHECK(v.phase == BUSCA_COSIM_FREE);
  CHECK(busca_cosim_sidewalk(c)[30] == -1);
  CHECK(t.passed == 0 && t.stops == 1 && t.stops_refused == 0 && t.boarded == 1);
  busca_observables o;
  busca_cosim_result(c, &o);
  CHECK(o.boarded == 1 && o.wait_max >= 1 && o.wait_max <= 10);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  busca_state_free(&s);
}

static void test_board(void) { board_case(0.165); }
static void test_board_coarse(void) { board_case(1.65); }

/* A passenger 3 cells (16.5 m) ahead of a bus at 16.67 m/s, which needs
 * 34 m to stop at a_dec: passed by at speed; one lap later the bus comes
 * back and stops for it. */
static void test_too_close(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.165);
  busca_state s = parse_state("kind,lane,cell,speed\nbus,1,0,5\npassenger,,3,\n");
  busca_cosim *c = create_checked(&d, &s, &diag);
  if (!c) return;
  busca_cosim_vehicle v;
  double slowest = 1e9;
  for (int k = 0; k < 5; ++k) {
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle_get(c, first_bus(c), &v);
    if (v.speed < slowest) slowest = v.speed;
  }
  printf("after 5 CA steps: bus at %.1f m, slowest %.2f m/s, passed %lld, boarded %lld\n",
         v.pos, slowest, (long long)v.passed, (long long)v.boarded);
  CHECK(v.passed == 1 && v.boarded == 0);
  CHECK(slowest > 15.0);
  CHECK(v.pos > 16.5 + 5.5);
  CHECK(busca_cosim_sidewalk(c)[3] == 0);
  int k = 0;
  for (; k < 80 && v.boarded == 0; ++k) {
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle_get(c, first_bus(c), &v);
  }
  printf("boarded on the next lap, %d CA steps later, at %.2f m\n", k, v.stop_pos);
  CHECK(v.boarded == 1 && ring_dist(v.stop_pos, 16.5, 1100.0) <= 5.5);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  busca_state_free(&s);
}

/* Capacity 1: the bus boards the first passenger and then, full, passes
 * the second without stopping. */
static void test_full(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.55);
  d.params.road.capacity = 1;
  busca_state s = parse_state("kind,lane,cell,speed\nbus,1,0,5\npassenger,,30,\npassenger,,70,\n");
  busca_cosim *c = create_checked(&d, &s, &diag);
  if (!c) return;
  busca_cosim_vehicle v;
  int stood_after_first = 0;
  for (int k = 0; k < 60; ++k) { /* > 1.5 laps */
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle_get(c, first_bus(c), &v);
    if (v.boarded == 1 && v.phase == BUSCA_COSIM_FREE && v.speed < 0.1) stood_after_first++;
  }
  busca_observables o;
  busca_cosim_result(c, &o);
  printf("full bus: boarded %lld, load %d, still waiting %lld, t_cap %lld, stood %d\n",
         (long long)v.boarded, v.load, (long long)o.still_waiting, (long long)o.t_cap,
         stood_after_first);
  CHECK(v.boarded == 1 && v.load == 1 && v.passed == 0);
  CHECK(busca_cosim_sidewalk(c)[70] == 0 && busca_cosim_sidewalk(c)[30] == -1);
  CHECK(o.full_buses == 1 && o.still_waiting == 1 && o.t_cap >= 1 && o.t_cap < 20);
  CHECK(stood_after_first == 0);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  busca_state_free(&s);
}

/* Designated stops every 5 cells: passengers appear only there, buses stand
 * only beside them (SUMO <busStop>s), and board. */
static void test_spacing(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.55);
  d.params.road.density = 0.1;
  d.params.road.stop_spacing = 5;
  d.params.road.alpha = 0.05;
  resolve(&d);
  busca_cosim *c = busca_cosim_create(&d, 0, NULL, &diag);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag.message);
    return;
  }
  int bad_passenger = 0, bad_stop = 0, dwell_seen = 0;
  for (int k = 0; k < 150; ++k) {
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    const int64_t *side = busca_cosim_sidewalk(c);
    for (int x = 0; x < 200; ++x)
      if (side[x] >= 0 && x % 5 != 0) bad_passenger++;
    for (int32_t i = 0; i < busca_cosim_vehicle_count(c); ++i) {
      busca_cosim_vehicle v;
      busca_cosim_vehicle_get(c, i, &v);
      if (v.phase != BUSCA_COSIM_DWELL) continue;
      dwell_seen++;
      double stop = 27.5 * floor(v.stop_pos / 27.5 + 0.5);
      if (fabs(v.stop_pos - stop) > 5.5) bad_stop++;
    }
  }
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  printf("stop spacing 5: spawned %lld, boarded %lld, stops %lld (refused %lld), dwelling seen "
         "%d, off-stop passengers %d, off-stop dwells %d\n",
         (long long)t.spawned, (long long)t.boarded, (long long)t.stops,
         (long long)t.stops_refused, dwell_seen, bad_passenger, bad_stop);
  CHECK(t.spawned > 20 && t.boarded > 10 && dwell_seen > 0);
  CHECK(bad_passenger == 0 && bad_stop == 0 && t.stops_refused == 0);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
}

/* rho = 0.5 on two lanes, mixed: every step all vehicles are there (the
 * controller checks SUMO's counters: no teleport, no collision, none lost),
 * buses stay in lane 0, cars change lanes, buses board. */
static void test_long_run(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(500, 2, 1.65);
  d.params.road.density = 0.5;
  d.params.road.bus_fraction = 0.2;
  d.params.road.alpha = 0.02;
  d.params.transient = 200;
  d.params.steps = 1300;
  d.sigma = 0.5;
  resolve(&d);
  busca_cosim *c = busca_cosim_create(&d, 0, NULL, &diag);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag.message);
    return;
  }
  int bus_off_lane = 0;
  int32_t n = busca_cosim_vehicle_count(c);
  busca_status st = BUSCA_OK;
  for (int k = 0; k < 1500 && st == BUSCA_OK; ++k) {
    st = busca_cosim_step(c, &diag);
    for (int32_t i = 0; i < n; ++i) {
      busca_cosim_vehicle v;
      busca_cosim_vehicle_get(c, i, &v);
      if (v.kind == BUSCA_BUS && v.lane != 0) bus_off_lane++;
    }
  }
  CHECK_OK(st, &diag);
  busca_observables o;
  busca_cosim_result(c, &o);
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  printf("rho 0.5, 2 lanes: %d vehicles (%lld buses), %lld SUMO steps, flow %.4f (lanes %.4f "
         "%.4f), lane changes %lld, boarded %lld, route refreshes %lld\n",
         n, (long long)o.buses, (long long)t.sumo_steps, o.flow, o.flow_lane[0], o.flow_lane[1],
         (long long)o.lane_changes, (long long)o.boarded, (long long)t.route_refreshes);
  CHECK(n == 500 && o.vehicles == 500 && o.buses == 100);
  CHECK(busca_cosim_time(c) == 1500 && t.sumo_steps == 1501);
  CHECK(bus_off_lane == 0);
  CHECK(o.lane_changes > 0 && o.boarded > 0 && o.flow > 0);
  CHECK(fabs(o.flow - 0.5 * (o.flow_lane[0] + o.flow_lane[1])) < 1e-12);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
}

/* Loop routes last the whole run: 25 laps of a 550 m ring by free-flowing
 * vehicles with no refresh, none arrives (the controller would report it),
 * and the work directory holds ring.sumocfg for plain SUMO. */
static void test_routes(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(100, 1, 1.65);
  d.params.road.density = 0.05;
  d.params.steps = 500;
  resolve(&d);
  busca_observables o;
  busca_cosim *c = busca_cosim_create(&d, 0, NULL, &diag);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag.message);
    return;
  }
  for (int k = 0; k < 500; ++k) CHECK_OK(busca_cosim_step(c, &diag), &diag);
  busca_cosim_result(c, &o);
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  printf("5 buses, %lld route refreshes, speed %.3f cells/step\n", (long long)t.route_refreshes,
         o.speed);
  CHECK(o.vehicles == 5 && t.route_refreshes == 0);
  CHECK(o.speed * 500 > 3 * 8 * 100); /* each vehicle drove more than 3 x 8 laps */
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  char cfg[4200];
  struct stat sb;
  snprintf(cfg, sizeof cfg, "%s/ring.sumocfg", case_dir);
  CHECK(stat(cfg, &sb) == 0 && sb.st_size > 0);
}

/* SUMO's own FCD of a run, analysed, gives the controller's flow and speeds
 * (FCD speeds are rounded to 0.01 m/s). */
static void test_fcd(void) {
  busca_diag diag;
  char fcd[4096];
  busca_cosim_def d = small_def(200, 2, 0.55);
  d.params.road.density = 0.3;
  d.params.road.bus_fraction = 0.3;
  d.params.road.alpha = 0.05;
  d.params.transient = 40;
  d.params.steps = 100;
  d.sigma = 0.5;
  snprintf(fcd, sizeof fcd, "%s/run.fcd.xml", case_dir);
  d.fcd_output = fcd;
  resolve(&d);
  busca_observables o;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &o, &diag), &diag);
  busca_net_def net = busca_net_def_default();
  net.cells = 200;
  net.lanes = 2;
  busca_fcd_opts opts = busca_fcd_opts_default();
  opts.from_step = 41; /* the controller's window: CA steps 41 .. 140 */
  busca_fcd_result r;
  CHECK_OK(busca_fcd_analyse(fcd, &net, &opts, &r, &diag), &diag);
  const busca_observables *f = &r.obs;
  printf("controller flow %.6f (lanes %.6f %.6f), FCD flow %.6f (lanes %.6f %.6f); %lld "
         "timesteps of %.3f s in %lld CA steps, vehicles %lld..%lld\n",
         o.flow, o.flow_lane[0], o.flow_lane[1], f->flow, f->flow_lane[0], f->flow_lane[1],
         (long long)r.timesteps, r.dt, (long long)r.steps, (long long)r.vehicles_min,
         (long long)f->vehicles);
  CHECK(r.timesteps == 300 && r.steps == 100 && fabs(r.dt - 0.55) < 1e-9);
  CHECK(r.vehicles_constant && f->vehicles == o.vehicles && f->density == o.density);
  /* 0.005 m/s rounding per record is 0.0015 cells/step; flows average it away */
  CHECK(fabs(f->flow - o.flow) < 2e-4);
  CHECK(fabs(f->flow_lane[0] - o.flow_lane[0]) < 2e-4);
  CHECK(fabs(f->flow_lane[1] - o.flow_lane[1]) < 2e-4);
  CHECK(fabs(f->speed_bus - o.speed_bus) < 2e-3);
}

/* Same seed and trial: the same numbers (SUMO seeded from them too). */
static void test_reproducible(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 1.65);
  d.params.road.alpha = 0.05;
  d.params.transient = 50;
  d.params.steps = 150;
  d.sigma = 0.5;
  resolve(&d);
  busca_observables a, b, other;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &a, &diag), &diag);
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &b, &diag), &diag);
  CHECK_OK(busca_cosim_run(&d, 1, NULL, NULL, NULL, &other, &diag), &diag);
  printf("trial 0 twice: flow %.6f %.6f, boarded %lld %lld; trial 1: flow %.6f\n", a.flow,
         b.flow, (long long)a.boarded, (long long)b.boarded, other.flow);
  CHECK(a.flow == b.flow && a.boarded == b.boarded && a.spawned == b.spawned);
  CHECK(a.wait_mean == b.wait_mean || (isnan(a.wait_mean) && isnan(b.wait_mean)));
  CHECK(other.flow != a.flow);
  CHECK(a.vehicles == 40 && a.spawned > 0 && a.boarded > 0);
}

#define CHECK_FAILS(expr, word)                                                                    \
  do {                                                                                             \
    busca_diag_clear(&diag);                                                                       \
    busca_status st_ = (expr);                                                                     \
    if (st_ == BUSCA_OK || !strstr(diag.message, (word))) {                                        \
      fprintf(stderr, "%s:%d: %s: got %s '%s', wanted an error with '%s'\n", __FILE__, __LINE__,   \
              #expr, busca_status_str(st_), diag.message, (word));                                 \
      failures++;                                                                                  \
    }                                                                                              \
  } while (0)

static busca_status create_status(const busca_cosim_def *d, const busca_state *s,
                                  busca_diag *diag) {
  busca_cosim *c = busca_cosim_create(d, 0, s, diag);
  if (!c) return diag->status == BUSCA_OK ? BUSCA_ERR_STATE : diag->status;
  busca_cosim_destroy(c, NULL);
  return BUSCA_OK;
}

/* Bad definitions and states give a status and a message, no abort. */
static void test_errors(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 1.65);
  resolve(&d);
  busca_cosim_def bad = d;
  bad.car_following = "Foo";
  CHECK_FAILS(create_status(&bad, NULL, &diag), "unknown car-following model 'Foo'");
  CHECK(strstr(diag.message, "IDM") != NULL);
  bad = d;
  bad.step_length = 1.0;
  CHECK_FAILS(create_status(&bad, NULL, &diag), "bad value 1 for step_length");
  bad.step_length = 0;
  CHECK_FAILS(create_status(&bad, NULL, &diag), "bad value 0 for step_length");
  CHECK(busca_cosim_check_step_length(0.165, &diag) == BUSCA_OK);
  CHECK(busca_cosim_check_step_length(0.001, &diag) == BUSCA_OK);
  CHECK(busca_cosim_check_step_length(0.1, &diag) != BUSCA_OK);
  bad = d;
  bad.sigma = 2;
  CHECK_FAILS(create_status(&bad, NULL, &diag), "bad value 2 for sigma");
  bad = d;
  bad.edges = 1; /* a ring needs at least three edges */
  CHECK_FAILS(create_status(&bad, NULL, &diag), "edges");
  bad = d;
  char missing[4096];
  snprintf(missing, sizeof missing, "%s/no/such/dir", case_dir);
  bad.work_dir = missing;
  CHECK_FAILS(create_status(&bad, NULL, &diag), "no/such/dir");
  busca_state s = parse_state("kind,lane,cell,speed\nbus,1,0,5\ncar,1,0,5\n");
  CHECK_FAILS(create_status(&d, &s, &diag), "test-state");
  busca_state_free(&s);
  bad = d;
  bad.params.road.alpha = NAN;
  CHECK_FAILS(create_status(&bad, NULL, &diag), "resolve");
  /* after the failures a run still works */
  busca_observables o;
  d.params.steps = 20;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &o, &diag), &diag);
  CHECK(o.vehicles == 40);
}

/* Controller off (benchmark baseline): same set-up, nothing measured. */
static void test_no_control(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 1.65);
  d.control = 0;
  d.params.steps = 50;
  resolve(&d);
  busca_observables o;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &o, &diag), &diag);
  busca_cosim_def on = d;
  on.control = 1;
  busca_observables o2;
  CHECK_OK(busca_cosim_run(&on, 0, NULL, NULL, NULL, &o2, &diag), &diag);
  CHECK(o.vehicles == 40 && isnan(o.flow) && o2.flow > 0);
}


/* Two buses and a passenger ahead of both: the rear bus (cell 21, at
 * speed, 49.5 m from the passenger: within its 10-cell look-ahead, and
 * first in the controller's order) leaves it to the front bus (cell 26,
 * standing), which reaches it first: in one lane the first bus to come
 * boards, as in the CA. The rear bus never gets a stop for it. */
static void test_first_bus_boards(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.165);
  busca_state s =
      parse_state("kind,lane,cell,speed\nbus,1,21,5\nbus,1,26,0\npassenger,,30,\n");
  busca_cosim *c = create_checked(&d, &s, &diag);
  if (!c) return;
  for (int k = 0; k < 30; ++k) CHECK_OK(busca_cosim_step(c, &diag), &diag);
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  int64_t boarded[2] = {-1, -1};
  for (int32_t i = 0; i < busca_cosim_vehicle_count(c); ++i) {
    busca_cosim_vehicle v;
    busca_cosim_vehicle_get(c, i, &v);
    if (v.id >= 0 && v.id < 2) boarded[v.id] = v.boarded;
  }
  printf("rear bus boarded %lld, front bus %lld; stops %lld\n", (long long)boarded[0],
         (long long)boarded[1], (long long)t.stops);
  CHECK(boarded[0] == 0 && boarded[1] == 1);
  CHECK(t.stops == 1 && t.boarded == 1);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  busca_state_free(&s);
}

/* Stops every 7 cells on 200 (d does not divide L): the stop cells are
 * 0, 7, ..., 196, and after 196 a bus looks at cell 0, four cells on (it used
 * to look at cell 3, no stop, and never served cell 0 from behind it). */
static void test_stop_wrap(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.165);
  d.params.road.stop_spacing = 7;
  busca_state s = parse_state("kind,lane,cell,speed\nbus,1,180,5\npassenger,,0,\n");
  busca_cosim *c = create_checked(&d, &s, &diag);
  if (!c) return;
  double stop_pos = -1;
  for (int k = 0; k < 40; ++k) {
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle v;
    busca_cosim_vehicle_get(c, 0, &v);
    if (v.phase == BUSCA_COSIM_DWELL && stop_pos < 0) stop_pos = fmod(v.stop_pos, 1100.0);
  }
  busca_cosim_totals t;
  busca_cosim_totals_get(c, &t);
  printf("d = 7 on L = 200: boarded %lld, stops %lld, passed %lld, stood at %.2f m\n",
         (long long)t.boarded, (long long)t.stops, (long long)t.passed, stop_pos);
  CHECK(t.boarded == 1 && t.stops == 1);
  CHECK(stop_pos >= 0 && (stop_pos < 5.5 || stop_pos > 1100.0 - 5.5));
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  busca_state_free(&s);
}

/* The benchmark's reference: plain SUMO replaying the coupled run's
 * commands drives every vehicle exactly as the coupled run did. */
static void test_replay(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(200, 1, 0.55);
  d.params.road.density = 0.2;
  d.params.road.alpha = 0.05;
  d.sigma = 0.5;
  resolve(&d);
  busca_cosim_log log = {0};
  double odo[2][200];
  for (int run = 0; run < 2; ++run) {
    busca_cosim_def r = d;
    r.control = run == 0;
    r.record = run == 0 ? &log : NULL;
    r.replay = run == 1 ? &log : NULL;
    busca_cosim *c = busca_cosim_create(&r, 0, NULL, &diag);
    CHECK(c != NULL);
    if (!c) {
      fprintf(stderr, "create: %s\n", diag.message);
      break;
    }
    for (int k = 0; k < 60; ++k) CHECK_OK(busca_cosim_step(c, &diag), &diag);
    CHECK_EQ(busca_cosim_vehicle_count(c), 40);
    CHECK_OK(busca_cosim_odometers(c, odo[run], &diag), &diag);
    CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
  }
  printf("replayed %zu commands\n", log.count);
  CHECK(log.count > 10);
  double worst = 0;
  for (int i = 0; i < 40; ++i) worst = fmax(worst, fabs(odo[0][i] - odo[1][i]));
  CHECK_NEAR(worst, 0.0, 0.0);
  busca_cosim_log_free(&log);
}

/* The controller's records (busca_cosim_last_record, as a time series
 * reads them) into an accumulator of one's own give busca_cosim_result bit
 * for bit: one observation path. 0.55 s steps (3 substeps per record), two
 * lanes, capacity, passengers, a window after a transient. */
typedef struct record_feed {
  busca_obs_acc *acc;
  int64_t records;
} record_feed;

static busca_status feed_record(void *user, const busca_cosim *c, busca_diag *diag) {
  (void)diag;
  record_feed *f = user;
  const busca_step_record *r = busca_cosim_last_record(c);
  if (r) {
    busca_obs_acc_add(f->acc, r);
    f->records++;
  }
  return BUSCA_OK;
}

static void test_records(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(150, 2, 0.55);
  d.params.road.density = 0.2;
  d.params.road.alpha = 0.05;
  d.params.road.capacity = 3;
  d.params.transient = 30;
  d.params.steps = 60;
  d.sigma = 0.5;
  resolve(&d);
  record_feed f = {busca_obs_acc_create(150, 2, 31, 90, 92, 0, &diag), 0};
  CHECK(f.acc != NULL);
  if (!f.acc) return;
  busca_cosim_hooks hooks = {&f, feed_record};
  busca_observables o, mine;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, &hooks, &o, &diag), &diag);
  busca_obs_acc_result(f.acc, &mine);
  CHECK(f.records == 90);
  size_t n = 0;
  const busca_obs_info *t = busca_obs_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (t[i].type == BUSCA_OBS_INT) {
      CHECK(busca_obs_int(&t[i], &o) == busca_obs_int(&t[i], &mine));
    } else {
      double x = busca_obs_double(&t[i], &o, 2), y = busca_obs_double(&t[i], &mine, 2);
      if (!(x == y || (isnan(x) && isnan(y)))) {
        fprintf(stderr, "%s: %.17g vs %.17g\n", t[i].column, x, y);
        failures++;
      }
    }
  }
  CHECK(o.flow > 0 && o.spawned > 0 && o.load_bus >= 0);
  busca_obs_acc_destroy(f.acc);
}

/* Lanes from the lanes' vehicle lists (busca_sumo_read_lanes, and
 * busca_sumo_read_lanes_fleet, what the controller reads) are SUMO's
 * getLaneIndex of every vehicle, at every step of a run with lane changes on
 * three lanes. */
static void test_lanes_bulk(void) {
  busca_diag diag;
  busca_cosim_def d = small_def(300, 3, 0.55);
  d.params.road.density = 0.35;
  d.params.road.bus_fraction = 0.2;
  d.params.road.alpha = 0.1;
  d.sigma = 0.5;
  resolve(&d);
  busca_cosim *c = busca_cosim_create(&d, 0, NULL, &diag);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag.message);
    return;
  }
  int n = busca_cosim_vehicle_count(c), changed = 0, bad = 0;
  int *h = calloc((size_t)n, sizeof *h), *a = calloc((size_t)n, sizeof *a),
      *b = calloc((size_t)n, sizeof *b), *prev = calloc((size_t)n, sizeof *prev);
  CHECK(h && a && b && prev);
  for (int i = 0; h && i < n; ++i) h[i] = i;
  for (int k = 0; h && a && b && prev && k < 80; ++k) {
    int m1 = -1, m2 = -1;
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    CHECK_OK(busca_sumo_read_subset(n, h, NULL, a, &m1, &diag), &diag);
    CHECK_OK(busca_sumo_read_lanes(n, h, b, &m2, &diag), &diag);
    CHECK(m1 == 0 && m2 == 0);
    for (int i = 0; i < n; ++i) bad += a[i] != b[i];
    CHECK_OK(busca_sumo_read_lanes_fleet(b, &m2, &diag), &diag);
    CHECK(m2 == 0);
    for (int i = 0; i < n; ++i) {
      bad += a[i] != b[i];
      changed += k > 0 && a[i] != prev[i];
      prev[i] = a[i];
    }
  }
  printf("%d vehicles, %d lane changes seen\n", n, changed);
  CHECK_EQ(bad, 0);
  CHECK(changed > 0);
  free(h);
  free(a);
  free(b);
  free(prev);
  CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
}

/* Lazy reads (busca_cosim_def.lazy) against the per-step reads on one
 * lane: the same SUMO commands at the same SUMO steps (hence the same
 * run: the odometers at the end are equal), the same totals, and the same
 * rows: integer columns equal, speeds and flows (other summation order)
 * equal or within 1e-12 relative; how many printed digits (10 significant)
 * moved is counted and printed. Configurations: d = 1, 2, 3, 7 (7 and 3 do
 * not divide L = 200), capacity filling, dwell 2, steps of 1.65 and 0.55 s,
 * f_B < 1, alpha from 0.002 to 0.3, with and without a transient, Krauss
 * and IDM, two trials each; and one run stepped past its window (planned 50
 * steps, 1000 run) on a short ring, so that routes are refreshed. */
static void test_lazy(void) {
  static const struct {
    int cells, d, capacity, dwell, transient;
    double step, rho, f_b, alpha;
    const char *model;
    int steps, run; /* the window's steps; CA steps run (0: transient + steps) */
  } cfg[] = {{200, 1, 0, 1, 40, 1.65, 0.2, 1.0, 0.05, "Krauss", 120, 0},
             {200, 3, 3, 1, 20, 1.65, 0.25, 1.0, 0.1, "Krauss", 120, 0},
             {240, 2, 0, 1, 30, 0.55, 0.2, 0.5, 0.02, "Krauss", 120, 0},
             {300, 1, 0, 1, 0, 1.65, 0.1, 1.0, 0.002, "Krauss", 120, 0},
             {200, 1, 5, 2, 30, 1.65, 0.3, 1.0, 0.3, "Krauss", 120, 0},
             {200, 7, 0, 1, 30, 0.55, 0.5, 0.3, 0.05, "Krauss", 120, 0},
             {250, 1, 4, 1, 25, 1.65, 0.15, 0.6, 0.08, "IDM", 120, 0},
             {200, 2, 0, 3, 10, 0.55, 0.35, 1.0, 0.15, "IDM", 120, 0},
             {100, 1, 0, 1, 10, 1.65, 0.1, 0.5, 0.002, "Krauss", 40, 1000}};
  busca_diag diag;
  size_t ncol = 0;
  const busca_obs_info *t = busca_obs_table(&ncol);
  int moved_digits = 0, compared = 0, bit_equal = 0;
  for (size_t k = 0; k < sizeof cfg / sizeof cfg[0]; ++k)
    for (int trial = 0; trial < 2; ++trial) {
      busca_cosim_def d = small_def(cfg[k].cells, 1, cfg[k].step);
      d.params.road.stop_spacing = cfg[k].d;
      d.params.road.capacity = cfg[k].capacity;
      d.params.road.dwell = cfg[k].dwell;
      d.params.road.density = cfg[k].rho;
      d.params.road.bus_fraction = cfg[k].f_b;
      d.params.road.alpha = cfg[k].alpha;
      d.params.transient = cfg[k].transient;
      d.params.steps = cfg[k].steps;
      d.sigma = 0.5;
      d.car_following = cfg[k].model;
      resolve(&d);
      busca_cosim_log log[2] = {{0}, {0}};
      busca_cosim_totals tot[2];
      busca_observables o[2];
      double *odo[2] = {NULL, NULL};
      int32_t n = 0;
      for (int lazy = 0; lazy < 2; ++lazy) {
        busca_cosim_def r = d;
        r.lazy = lazy;
        r.record = &log[lazy];
        busca_cosim *c = busca_cosim_create(&r, trial, NULL, &diag);
        CHECK(c != NULL);
        if (!c) {
          fprintf(stderr, "create: %s\n", diag.message);
          return;
        }
        n = busca_cosim_vehicle_count(c);
        odo[lazy] = calloc((size_t)n, sizeof(double));
        busca_status st = BUSCA_OK;
        int64_t run = cfg[k].run ? cfg[k].run : d.params.transient + d.params.steps;
        for (int64_t s = 0; s < run && st == BUSCA_OK; ++s)
          st = busca_cosim_step(c, &diag);
        CHECK_OK(st, &diag);
        busca_cosim_result(c, &o[lazy]);
        busca_cosim_totals_get(c, &tot[lazy]);
        if (odo[lazy]) CHECK_OK(busca_cosim_odometers(c, odo[lazy], &diag), &diag);
        CHECK_OK(busca_cosim_destroy(c, &diag), &diag);
      }
      int same_log = log[0].count == log[1].count;
      for (size_t j = 0; same_log && j < log[0].count; ++j) {
        const busca_cosim_command *a = &log[0].items[j], *b = &log[1].items[j];
        same_log = a->substep == b->substep && a->kind == b->kind && a->handle == b->handle &&
                   a->index == b->index && a->pos == b->pos && a->duration == b->duration;
      }
      if (!same_log) fprintf(stderr, "config %zu trial %d: other SUMO commands\n", k, trial);
      CHECK(same_log);
      for (int32_t i = 0; odo[0] && odo[1] && i < n; ++i) CHECK(odo[0][i] == odo[1][i]);
      CHECK(tot[0].spawned == tot[1].spawned && tot[0].boarded == tot[1].boarded &&
            tot[0].passed == tot[1].passed && tot[0].stops == tot[1].stops &&
            tot[0].sumo_steps == tot[1].sumo_steps &&
            tot[0].route_refreshes == tot[1].route_refreshes);
      CHECK(tot[0].route_refreshes > 0 || !cfg[k].run);
      CHECK(tot[0].boarded > 0 || cfg[k].alpha < 0.01);
      for (size_t j = 0; j < ncol; ++j) {
        if (t[j].type == BUSCA_OBS_INT) {
          int64_t a = busca_obs_int(&t[j], &o[0]), b = busca_obs_int(&t[j], &o[1]);
          if (a != b) fprintf(stderr, "config %zu trial %d %s: %lld vs %lld\n", k, trial,
                              t[j].column, (long long)a, (long long)b);
          CHECK(a == b);
          continue;
        }
        double a = busca_obs_double(&t[j], &o[0], 1), b = busca_obs_double(&t[j], &o[1], 1);
        if (isnan(a) && isnan(b)) continue;
        char pa[32], pb[32];
        snprintf(pa, sizeof pa, "%.10g", a);
        snprintf(pb, sizeof pb, "%.10g", b);
        compared++;
        bit_equal += a == b;
        if (strcmp(pa, pb)) {
          moved_digits++;
          printf("config %zu trial %d %s: %s vs %s (%.17g vs %.17g)\n", k, trial, t[j].column, pa,
                 pb, a, b);
        }
        if (!(fabs(a - b) <= 1e-12 * fabs(a))) {
          fprintf(stderr, "config %zu trial %d %s: %.17g vs %.17g\n", k, trial, t[j].column, a, b);
          failures++;
        }
      }
      printf("config %zu trial %d: %d vehicles, %lld spawned, %lld boarded, %zu commands (%lld "
             "route refreshes), lazy reads %.3f per vehicle and SUMO step\n",
             k, trial, (int)n, (long long)tot[0].spawned, (long long)tot[0].boarded, log[0].count,
             (long long)tot[0].route_refreshes,
             (double)tot[1].reads / ((double)n * (double)tot[1].sumo_steps));
      busca_cosim_log_free(&log[0]);
      busca_cosim_log_free(&log[1]);
      free(odo[0]);
      free(odo[1]);
    }
  printf("double columns compared: %d, bit for bit %d, a printed digit moved in %d\n", compared,
         bit_equal, moved_digits);
}

int main(int argc, char **argv) {
  static const struct {
    const char *name;
    void (*fn)(void);
  } cases[] = {{"board", test_board},       {"board_coarse", test_board_coarse},
               {"too_close", test_too_close}, {"full", test_full},
               {"spacing", test_spacing},   {"long_run", test_long_run},
               {"fcd", test_fcd},           {"reproducible", test_reproducible},
               {"errors", test_errors},     {"routes", test_routes},     {"no_control", test_no_control},
               {"first_bus_boards", test_first_bus_boards}, {"stop_wrap", test_stop_wrap}, {"replay", test_replay},
               {"records", test_records},
               {"lanes_bulk", test_lanes_bulk}, {"lazy", test_lazy}};
  if (argc != 2) {
    fprintf(stderr, "usage: test_cosim CASE\n");
    return 2;
  }
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    if (strcmp(argv[1], cases[k].name) != 0) continue;
    snprintf(case_dir, sizeof case_dir, "%s/cosim_%s", BUSCA_TEST_TMP, cases[k].name);
    if (mkdir(case_dir, 0777) != 0 && errno != EEXIST) {
      fprintf(stderr, "cannot create %s: %s\n", case_dir, strerror(errno));
      return 1;
    }
    cases[k].fn();
    if (failures) fprintf(stderr, "%s: %d check(s) failed\n", cases[k].name, failures);
    return failures ? 1 : 0;
  }
  fprintf(stderr, "test_cosim: unknown case '%s'\n", argv[1]);
  return 2;
}
