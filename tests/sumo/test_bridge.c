/* test_bridge.c - the C interface to SUMO on small generated rings.
 * One case per run: test_bridge <case>. Built against libsumo, and with
 * BUSCA_TEST_TRACI against libtraci (a sumo child over a socket). */
#define _POSIX_C_SOURCE 200809L

#include "busca_net.h"
#include "busca_sumo.h"
#include "../check.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef BUSCA_TEST_TMP
#define BUSCA_TEST_TMP "."
#endif

#define RING_CELLS 200 /* 1100 m */
#define MAX_EDGES 64
#define LAPS 3

static char case_dir[2048];
static busca_net_def ring;
static char net_path[4096];

/* expr must fail with status want and a message containing word. */
#define CHECK_FAILS(expr, want, word, diag)                                                        \
  do {                                                                                             \
    busca_status st_;                                                                              \
    busca_diag_clear(diag);                                                                        \
    st_ = (expr);                                                                                  \
    if (st_ != (want) || strstr((diag)->message, (word)) == NULL ||                                \
        strcmp(busca_sumo_last_error(), (diag)->message) != 0) {                                   \
      fprintf(stderr, "%s:%d: %s: got %s '%s', wanted %s with '%s'\n", __FILE__, __LINE__, #expr,  \
              busca_status_str(st_), (diag)->message, busca_status_str(want), (word));             \
      failures++;                                                                                  \
    }                                                                                              \
  } while (0)

static int is_traci(void) { return strcmp(busca_sumo_backend(), "libtraci") == 0; }

/* ---- fixtures ------------------------------------------------------------- */

static int make_ring(int lanes) {
  busca_diag diag;
  busca_status st;
  ring = busca_net_def_default();
  ring.cells = RING_CELLS;
  ring.lanes = lanes;
  snprintf(net_path, sizeof net_path, "%s/ring%d_%d.net.xml", case_dir, RING_CELLS, lanes);
  st = busca_net_write(&ring, net_path, &diag);
  CHECK_OK(st, &diag);
  return st == BUSCA_OK;
}

/* Additional file for the next start_ring ("" for none). */
static char additional[4096];

static busca_status start_net(const char *path, busca_diag *diag) {
  const char *opts[] = {"-n",     path,      "--step-length",      "1.0", "--no-step-log", "true",
                        "--seed", "1",       "--time-to-teleport", "-1",  "--no-warnings", "true",
                        "-a",     additional};
  int n = (int)(sizeof opts / sizeof opts[0]);
  return busca_sumo_start(NULL, additional[0] ? n : n - 2, opts, diag);
}

static char edge_names[MAX_EDGES][16];
static const char *edge_list[MAX_EDGES * (LAPS + 1)];

/* Edge ids e<i>..e<i+n-1> (wrapping) into edge_list; returns n. */
static int ring_edges(int first, int n) {
  int e = busca_net_edge_count(&ring), k;
  for (k = 0; k < n; k++) edge_list[k] = edge_names[(first + k) % e];
  return n;
}

/* Starts on the ring, registers its edges, adds routes r<i> and types. */
static int start_ring(busca_diag *diag) {
  busca_sumo_vtype car = busca_sumo_vtype_default(), bus = busca_sumo_vtype_default();
  int e = busca_net_edge_count(&ring), i;
  busca_status st = start_net(net_path, diag);
  CHECK_OK(st, diag);
  if (st != BUSCA_OK) return 0;
  for (i = 0; i < e; i++) {
    busca_net_edge_id(i, edge_names[i], sizeof edge_names[i]);
  }
  CHECK_OK(busca_sumo_edges_register(ring_edges(0, e), edge_list, diag), diag);
  CHECK(busca_sumo_edge_count() == e);
  for (i = 0; i < e; i++) {
    char id[16];
    snprintf(id, sizeof id, "r%d", i);
    CHECK_OK(busca_sumo_route_add(id, ring_edges(i, e * LAPS), edge_list, diag), diag);
  }
  car.id = "car", car.length = 5.0, car.min_gap = 0.5, car.max_speed = 16.67;
  car.tau = 1.0, car.sigma = 0.0, car.speed_factor = 1.0, car.speed_dev = 0.0;
  CHECK_OK(busca_sumo_vtype_add(&car, diag), diag);
  bus = car;
  bus.id = "bus", bus.length = 10.5, bus.vclass = "bus", bus.color_rgb = 0xffcc00;
  CHECK_OK(busca_sumo_vtype_add(&bus, diag), diag);
  return failures == 0;
}

/* Adds vehicle <prefix><i> of type at ring position s on lane; returns the handle. */
static int add_at(const char *prefix, int i, const char *type, double s, int lane,
                  busca_diag *diag) {
  busca_sumo_vehicle v = busca_sumo_vehicle_default();
  char id[32], route[16];
  double pos;
  int edge = busca_net_locate(&ring, s, &pos), h = -1;
  snprintf(id, sizeof id, "%s%d", prefix, i);
  snprintf(route, sizeof route, "r%d", edge);
  v.id = id, v.route = route, v.type = type, v.depart_lane = lane, v.depart_pos = pos;
  v.depart_speed = 0.0;
  CHECK_OK(busca_sumo_vehicle_add(&v, &h, diag), diag);
  return h;
}

static void add_cars(int n, double spacing, busca_diag *diag) {
  int i;
  for (i = 0; i < n; i++) CHECK(add_at("car", i, "car", spacing * i, 0, diag) == i);
}

/* ---- cases ---------------------------------------------------------------- */

static void test_lifecycle(void) {
  busca_diag diag;
  int edge[20], lane[20], step, i, pending = -1, missing = -1;
  double pos[20], speed[20], dist[20], last_dist[20] = {0}, t = -1.0;
  busca_sumo_state out = {edge, lane, pos, speed, dist};
  busca_sumo_counters c;
  if (!make_ring(1) || !start_ring(&diag)) return;
  CHECK(busca_sumo_running());
  add_cars(20, 55.0, &diag);
  CHECK(busca_sumo_vehicle_count() == 20);
  CHECK(strcmp(busca_sumo_vehicle_id(3), "car3") == 0);
  for (step = 1; step <= 10; step++) {
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_time(&t, &diag), &diag);
    CHECK(fabs(t - step) < 1e-9);
    CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
    CHECK(missing == 0);
    for (i = 0; i < 20; i++) {
      CHECK(edge[i] >= 0 && edge[i] < busca_net_edge_count(&ring));
      CHECK(lane[i] == 0);
      CHECK(pos[i] >= 0.0 && pos[i] <= busca_net_edge_length(&ring, edge[i]) + 1e-9);
      CHECK(speed[i] >= 0.0 && speed[i] <= 16.67 + 1e-9);
      CHECK(dist[i] >= last_dist[i]);
      last_dist[i] = dist[i];
    }
  }
  CHECK(dist[0] > 50.0); /* they drove */
  CHECK_OK(busca_sumo_pending_count(&pending, &diag), &diag);
  CHECK(pending == 0);
  CHECK_OK(busca_sumo_counters_read(&c, &diag), &diag);
  CHECK(c.in_network == 20 && c.colliding == 0 && c.teleports_starting == 0 && c.arrived == 0);
  CHECK_OK(busca_sumo_close(&diag), &diag);
  CHECK(!busca_sumo_running());
  CHECK(busca_sumo_vehicle_count() == 0);
  CHECK_FAILS(busca_sumo_step(&diag), BUSCA_ERR_STATE, "closed", &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag); /* closing twice is a no-op */
}

static void test_bad_network(void) {
  busca_diag diag;
  char path[4096];
  FILE *f;
  snprintf(path, sizeof path, "%s/missing.net.xml", case_dir);
  remove(path);
  CHECK_FAILS(start_net(path, &diag), BUSCA_ERR_SUMO, "busca_sumo_start", &diag);
  if (!is_traci()) CHECK(strstr(diag.message, "missing.net.xml") != NULL);
  printf("missing network: %s\n", diag.message);
  CHECK(!busca_sumo_running());
  snprintf(path, sizeof path, "%s/junk.net.xml", case_dir);
  f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) fputs("<additional><vType id=\"x\"/></additional>\n", f), fclose(f);
  CHECK_FAILS(start_net(path, &diag), BUSCA_ERR_SUMO, "busca_sumo_start", &diag);
  printf("not a network: %s\n", diag.message);
  CHECK(!busca_sumo_running());
  /* a good start still works afterwards */
  if (!make_ring(1)) return;
  CHECK_OK(start_net(net_path, &diag), &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_bad_option(void) {
  busca_diag diag;
  const char *opts[] = {"-n", net_path, "--no-such-option", "1"};
  const char *dangling[] = {"-n"};
  const char *null_opt[] = {"-n", NULL};
  if (!make_ring(1)) return;
  CHECK_FAILS(busca_sumo_start(NULL, 4, opts, &diag), BUSCA_ERR_SUMO, "busca_sumo_start", &diag);
  if (!is_traci()) CHECK(strstr(diag.message, "no-such-option") != NULL);
  printf("bad option: %s\n", diag.message);
  CHECK(!busca_sumo_running());
  CHECK_FAILS(busca_sumo_start(NULL, 1, dangling, &diag), BUSCA_ERR_SUMO, "busca_sumo_start",
              &diag);
  CHECK_FAILS(busca_sumo_start(NULL, 2, null_opt, &diag), BUSCA_ERR_INVALID, "option", &diag);
  CHECK_FAILS(busca_sumo_start(NULL, 2, NULL, &diag), BUSCA_ERR_INVALID, "option", &diag);
  CHECK(!busca_sumo_running());
}

static void test_second_start(void) {
  busca_diag diag;
  double t = -1.0;
  if (!make_ring(1)) return;
  CHECK_OK(start_net(net_path, &diag), &diag);
  CHECK_FAILS(start_net(net_path, &diag), BUSCA_ERR_STATE,
              "a SUMO session is already running in this process; libsumo supports one", &diag);
  CHECK(busca_sumo_running());
  CHECK_OK(busca_sumo_step(&diag), &diag); /* the first session is untouched */
  CHECK_OK(busca_sumo_time(&t, &diag), &diag);
  CHECK(fabs(t - 1.0) < 1e-9);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_before_start(void) {
  busca_diag diag;
  double t;
  int n, h;
  int edge[1];
  busca_sumo_state out = {edge, NULL, NULL, NULL, NULL};
  busca_sumo_counters c;
  busca_sumo_vehicle v = busca_sumo_vehicle_default();
  const char *edges[] = {"e0"};
  v.id = "x", v.route = "r0";
  CHECK(strcmp(busca_sumo_last_error(), "") == 0);
  CHECK_FAILS(busca_sumo_step(&diag), BUSCA_ERR_STATE, "busca_sumo_start first", &diag);
  CHECK(strstr(busca_sumo_last_error(), "busca_sumo_step") != NULL);
  CHECK_FAILS(busca_sumo_time(&t, &diag), BUSCA_ERR_STATE, "no SUMO session", &diag);
  CHECK_FAILS(busca_sumo_read(&out, NULL, &diag), BUSCA_ERR_STATE, "no SUMO session", &diag);
  CHECK_FAILS(busca_sumo_pending_count(&n, &diag), BUSCA_ERR_STATE, "no SUMO session", &diag);
  CHECK_FAILS(busca_sumo_counters_read(&c, &diag), BUSCA_ERR_STATE, "no SUMO session", &diag);
  CHECK_FAILS(busca_sumo_vehicle_add(&v, &h, &diag), BUSCA_ERR_STATE, "no SUMO session", &diag);
  CHECK_FAILS(busca_sumo_route_add("r", 1, edges, &diag), BUSCA_ERR_STATE, "no SUMO", &diag);
  CHECK_FAILS(busca_sumo_edges_register(1, edges, &diag), BUSCA_ERR_STATE, "no SUMO", &diag);
  CHECK_FAILS(busca_sumo_vehicle_register("x", &h, &diag), BUSCA_ERR_STATE, "no SUMO", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_speed(0, 1.0, &diag), BUSCA_ERR_STATE, "no SUMO", &diag);
  CHECK_FAILS(busca_sumo_lane_info("e0_0", NULL, NULL, &diag), BUSCA_ERR_STATE, "no SUMO", &diag);
  CHECK_FAILS(busca_sumo_set_read_mode(BUSCA_SUMO_READ_GETTERS, &diag), BUSCA_ERR_STATE, "no SUMO",
              &diag);
  CHECK_FAILS(busca_sumo_time(NULL, &diag), BUSCA_ERR_INVALID, "time is NULL", &diag);
  CHECK(busca_sumo_step(NULL) == BUSCA_ERR_STATE); /* diag is optional */
  CHECK_OK(busca_sumo_close(&diag), &diag);
  CHECK(!busca_sumo_running());
}

static void test_pending(void) {
  busca_diag diag;
  int pending = -1, missing = -1, edge[20];
  busca_sumo_state out = {edge, NULL, NULL, NULL, NULL};
  if (!make_ring(1) || !start_ring(&diag)) return;
  add_cars(20, 3.0, &diag); /* closer than length + minGap = 5.5 m */
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_pending_count(&pending, &diag), &diag);
  printf("pending after the first step: %d of 20\n", pending);
  CHECK(pending > 0 && pending < 20);
  CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
  CHECK(missing == pending);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_restart(void) {
  busca_diag diag;
  double t = -1.0;
  int edge[1], missing = -1, i;
  busca_sumo_state out = {edge, NULL, NULL, NULL, NULL};
  if (!make_ring(1)) return;
  for (i = 0; i < 2; i++) {
    if (!start_ring(&diag)) return;
    CHECK_OK(busca_sumo_time(&t, &diag), &diag);
    CHECK(t == 0.0);
    CHECK(busca_sumo_vehicle_count() == 0);
    CHECK(add_at("car", 0, "car", 100.0, 0, &diag) == 0); /* same id in both sessions */
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
    CHECK(missing == 0 && edge[0] >= 0);
    CHECK_OK(busca_sumo_time(&t, &diag), &diag);
    CHECK(t == 2.0);
    CHECK_OK(busca_sumo_close(&diag), &diag);
  }
}

/* Steps until the bus's stopped state equals want; returns steps taken or -1. */
static int step_until_stopped(int h, int want, int max_steps, busca_diag *diag) {
  int k, stopped = -1;
  for (k = 1; k <= max_steps; k++) {
    CHECK_OK(busca_sumo_step(diag), diag);
    CHECK_OK(busca_sumo_vehicle_is_stopped(h, &stopped, diag), diag);
    if (stopped == want) return k;
  }
  return -1;
}

static void test_stops(void) {
  busca_diag diag;
  int h, state = -1, edge[1], steps;
  double pos[1], speed[1];
  busca_sumo_state out = {edge, NULL, pos, speed, NULL};
  if (!make_ring(1) || !start_ring(&diag)) return;
  h = add_at("bus", 0, "bus", 20.0, 0, &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  /* stop on edge 5 at 20 m for 30 s */
  CHECK_OK(busca_sumo_vehicle_set_stop(h, 5, 20.0, 0, 30.0, BUSCA_SUMO_STOP_DEFAULT, &diag), &diag);
  steps = step_until_stopped(h, 1, 200, &diag);
  CHECK(steps > 0);
  CHECK_OK(busca_sumo_vehicle_stop_state(h, &state, &diag), &diag);
  CHECK(state & BUSCA_SUMO_STOPSTATE_STOPPED);
  CHECK_OK(busca_sumo_read(&out, NULL, &diag), &diag);
  printf("stopped after %d steps on edge %d at %.2f m, speed %.3f m/s\n", steps, edge[0], pos[0],
         speed[0]);
  CHECK(edge[0] == 5 && fabs(pos[0] - 20.0) < 0.5 && speed[0] < 0.1);
  /* cancel while stopped: it drives on before the 30 s are over */
  CHECK_OK(busca_sumo_vehicle_cancel_stop(h, &diag), &diag);
  CHECK(step_until_stopped(h, 0, 3, &diag) > 0);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_read(&out, NULL, &diag), &diag);
  CHECK(speed[0] > 0.5);
  /* resume when not stopped is an error, not a crash */
  CHECK_FAILS(busca_sumo_vehicle_resume(h, &diag), BUSCA_ERR_SUMO, "resume", &diag);
  /* a stop cancelled before it is reached is never made */
  CHECK_OK(busca_sumo_vehicle_set_stop(h, 10, 15.0, 0, 30.0, BUSCA_SUMO_STOP_DEFAULT, &diag),
           &diag);
  CHECK_OK(busca_sumo_vehicle_cancel_stop(h, &diag), &diag);
  CHECK(step_until_stopped(h, 1, 80, &diag) == -1);          /* more than a lap */
  CHECK_OK(busca_sumo_vehicle_cancel_stop(h, &diag), &diag); /* no stop: no-op */
  /* stops with resume */
  CHECK_OK(busca_sumo_vehicle_road(h, &edge[0], &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_set_stop(h, (edge[0] + 3) % busca_net_edge_count(&ring), 10.0, 0,
                                       1000.0, BUSCA_SUMO_STOP_DEFAULT, &diag),
           &diag);
  CHECK(step_until_stopped(h, 1, 100, &diag) > 0);
  CHECK_OK(busca_sumo_vehicle_resume(h, &diag), &diag);
  CHECK(step_until_stopped(h, 0, 3, &diag) > 0);
  /* bad stops */
  CHECK_FAILS(busca_sumo_vehicle_set_stop(h, 99, 10.0, 0, 1.0, 0, &diag), BUSCA_ERR_RANGE,
              "edge index 99", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_stop(h, 1, 10.0, 0, -1.0, 0, &diag), BUSCA_ERR_RANGE,
              "duration", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_stop(h, 1, 1e6, 0, 1.0, 0, &diag), BUSCA_ERR_SUMO,
              "busca_sumo_vehicle_set_stop", &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_vtype(void) {
  busca_diag diag;
  busca_sumo_vtype t = busca_sumo_vtype_default();
  if (!make_ring(1) || !start_ring(&diag)) return;
  t.id = "idm";
  t.car_follow_model = "IDM";
  CHECK_FAILS(busca_sumo_vtype_add(&t, &diag), BUSCA_ERR_UNSUPPORTED, "additional file", &diag);
  t.car_follow_model = NULL;
  t.base = "no_such_type";
  CHECK_FAILS(busca_sumo_vtype_add(&t, &diag), BUSCA_ERR_SUMO, "no_such_type", &diag);
  t.base = "car";
  t.id = NULL;
  CHECK_FAILS(busca_sumo_vtype_add(&t, &diag), BUSCA_ERR_INVALID, "vehicle type id", &diag);
  CHECK_FAILS(busca_sumo_vtype_add(NULL, &diag), BUSCA_ERR_INVALID, "vehicle type", &diag);
  t.id = "car2";
  t.accel = 1.0, t.decel = 4.0, t.emergency_decel = 9.0, t.sigma = 0.3;
  CHECK_OK(busca_sumo_vtype_add(&t, &diag), &diag);
  CHECK(add_at("c", 0, "car2", 10.0, 0, &diag) == 0);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_read_modes(void) {
  busca_diag diag;
  int e1[10], l1[10], e2[10], l2[10], m1 = -1, m2 = -1, i, step;
  double p1[10], s1[10], d1[10], p2[10], s2[10], d2[10];
  busca_sumo_state a = {e1, l1, p1, s1, d1}, b = {e2, l2, p2, s2, d2};
  if (!make_ring(2) || !start_ring(&diag)) return;
  for (i = 0; i < 10; i++) CHECK(add_at("car", i, "car", 100.0 * i, i % 2, &diag) == i);
  for (step = 0; step < 3; step++) {
    CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_SUBSCRIPTIONS, &diag), &diag);
    CHECK_OK(busca_sumo_read(&b, &m2, &diag), &diag); /* subscribes */
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_read(&b, &m2, &diag), &diag);
    CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_GETTERS, &diag), &diag);
    CHECK_OK(busca_sumo_read(&a, &m1, &diag), &diag);
    CHECK(m1 == 0 && m2 == 0);
    for (i = 0; i < 10; i++) {
      CHECK(e1[i] == e2[i] && l1[i] == l2[i]);
      CHECK(p1[i] == p2[i] && s1[i] == s2[i] && d1[i] == d2[i]);
    }
  }
  CHECK(d1[0] > 10.0);
  CHECK_FAILS(busca_sumo_set_read_mode(7, &diag), BUSCA_ERR_INVALID, "read mode", &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_handles(void) {
  busca_diag diag;
  int h = -1, h2 = -1, edge[2], missing = -1;
  double speed[2];
  busca_sumo_state out = {edge, NULL, NULL, speed, NULL};
  busca_sumo_vehicle v = busca_sumo_vehicle_default();
  const char *bad_edges[] = {"e0", "nope"};
  const char *twice[] = {"e0", "e0"};
  if (!make_ring(1) || !start_ring(&diag)) return;
  CHECK(add_at("car", 0, "car", 0.0, 0, &diag) == 0);
  CHECK_OK(busca_sumo_vehicle_register("car0", &h, &diag), &diag);
  CHECK(h == 0);
  CHECK_OK(busca_sumo_vehicle_register("ghost", &h2, &diag), &diag);
  CHECK(h2 == 1 && busca_sumo_vehicle_count() == 2);
  CHECK(busca_sumo_vehicle_id(2) == NULL && busca_sumo_vehicle_id(-1) == NULL);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
  CHECK(missing == 1 && edge[0] == 0 && edge[1] == -1 && isnan(speed[1]));
  CHECK_FAILS(busca_sumo_vehicle_set_speed(2, 1.0, &diag), BUSCA_ERR_RANGE, "handle 2", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_speed(-1, 1.0, &diag), BUSCA_ERR_RANGE, "handle -1", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_speed(1, 1.0, &diag), BUSCA_ERR_SUMO, "ghost", &diag);
  CHECK_OK(busca_sumo_vehicle_set_speed(0, 2.0, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_set_speed_mode(0, 31, &diag), &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
  CHECK(fabs(speed[0] - 2.0) < 1e-6);
  v.id = "car1", v.route = "no_such_route";
  CHECK_FAILS(busca_sumo_vehicle_add(&v, &h, &diag), BUSCA_ERR_SUMO, "no_such_route", &diag);
  CHECK(busca_sumo_vehicle_count() == 2); /* a failed add registers nothing */
  v.route = NULL;
  CHECK_FAILS(busca_sumo_vehicle_add(&v, &h, &diag), BUSCA_ERR_INVALID, "route", &diag);
  CHECK_FAILS(busca_sumo_edges_register(2, bad_edges, &diag), BUSCA_ERR_SUMO, "nope", &diag);
  CHECK_FAILS(busca_sumo_edges_register(2, twice, &diag), BUSCA_ERR_INVALID, "twice", &diag);
  CHECK(busca_sumo_edge_count() == busca_net_edge_count(&ring)); /* unchanged */
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_counters(void) {
  busca_diag diag;
  busca_sumo_counters c;
  int i, k, e, total = 0, n = -1;
  double mean = -1.0;
  if (!make_ring(2) || !start_ring(&diag)) return;
  for (i = 0; i < 12; i++) CHECK(add_at("car", i, "car", 90.0 * i, i % 2, &diag) == i);
  for (i = 0; i < 5; i++) CHECK_OK(busca_sumo_step(&diag), &diag);
  e = busca_net_edge_count(&ring);
  for (i = 0; i < e; i++) {
    for (k = 0; k < 2; k++) {
      char id[32];
      busca_net_lane_id(i, k, id, sizeof id);
      CHECK_OK(busca_sumo_lane_stats(id, &n, &mean, &diag), &diag);
      CHECK(n >= 0 && mean >= 0.0);
      total += n;
    }
  }
  CHECK(total == 12);
  CHECK_OK(busca_sumo_counters_read(&c, &diag), &diag);
  CHECK(c.in_network == 12 && c.colliding == 0 && c.teleports_starting == 0);
  CHECK_FAILS(busca_sumo_lane_stats("e0_7", &n, &mean, &diag), BUSCA_ERR_SUMO, "e0_7", &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_routes(void) {
  busca_diag diag;
  int h, edge = -1, index = -1, e;
  const char *empty[] = {NULL};
  if (!make_ring(1) || !start_ring(&diag)) return;
  e = busca_net_edge_count(&ring);
  h = add_at("car", 0, "car", 0.0, 0, &diag);
  for (int i = 0; i < 40; i++) CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_vehicle_road(h, &edge, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_route_index(h, &index, &diag), &diag);
  CHECK(edge > 0 && index == edge); /* route r0 starts at e0 */
  /* set_route keeps the edges already passed: the index stays */
  CHECK_OK(busca_sumo_vehicle_set_route(h, ring_edges(edge, e * 2), edge_list, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_route_index(h, &index, &diag), &diag);
  CHECK(index == edge);
  CHECK_FAILS(busca_sumo_vehicle_set_route(h, ring_edges(edge + 5, e), edge_list, &diag),
              BUSCA_ERR_SUMO, "busca_sumo_vehicle_set_route", &diag);
  CHECK_FAILS(busca_sumo_vehicle_set_route(h, 0, empty, &diag), BUSCA_ERR_INVALID, "no edges",
              &diag);
  CHECK_OK(busca_sumo_route_add("fresh", ring_edges(edge, e * 2), edge_list, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_set_route_id(h, "fresh", &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_route_index(h, &index, &diag), &diag);
  CHECK(index == 0); /* set_route_id replaces the whole route */
  CHECK_FAILS(busca_sumo_vehicle_set_route_id(h, "r_missing", &diag), BUSCA_ERR_SUMO, "r_missing",
              &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

/* A type defined in an additional file keeps its car-following model when
 * copied: an IDM car accelerates more slowly near vmax than a Krauss one. */
static void test_vtype_additional(void) {
  busca_diag diag;
  busca_sumo_vtype t = busca_sumo_vtype_default();
  double speed[2] = {0, 0};
  busca_sumo_state out = {NULL, NULL, NULL, speed, NULL};
  FILE *f;
  int i;
  snprintf(additional, sizeof additional, "%s/types.add.xml", case_dir);
  f = fopen(additional, "w");
  CHECK(f != NULL);
  if (f == NULL) return;
  fputs("<additional>\n  <vType id=\"idm_base\" carFollowModel=\"IDM\" accel=\"2.6\" "
        "decel=\"4.5\" maxSpeed=\"16.67\" speedDev=\"0\"/>\n</additional>\n",
        f);
  fclose(f);
  if (!make_ring(1) || !start_ring(&diag)) return;
  t.id = "idm", t.base = "idm_base", t.length = 5.0, t.min_gap = 0.5, t.tau = 1.0;
  CHECK_OK(busca_sumo_vtype_add(&t, &diag), &diag);
  CHECK(add_at("krauss", 0, "car", 0.0, 0, &diag) == 0);
  CHECK(add_at("idm", 0, "idm", 550.0, 0, &diag) == 1);
  for (i = 0; i < 7; i++) CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_read(&out, NULL, &diag), &diag);
  printf("after 6 s from rest: Krauss %.2f m/s, IDM %.2f m/s\n", speed[0], speed[1]);
  CHECK(speed[0] > 15.0 && speed[1] < speed[0] - 1.0);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

/* Colliding vehicles are named: car1 (speed checks off) drives into car0. */
static void test_collisions(void) {
  busca_diag diag;
  char ids[64] = "x";
  int k, n = -1, found = 0;
  if (!make_ring(1) || !start_ring(&diag)) return;
  CHECK(add_at("car", 0, "car", 100.0, 0, &diag) == 0);
  CHECK(add_at("car", 1, "car", 40.0, 0, &diag) == 1);
  CHECK(add_at("car", 2, "car", 300.0, 0, &diag) == 2);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_colliding_ids(ids, sizeof ids, &n, &diag), &diag);
  CHECK(n == 0 && ids[0] == '\0');
  CHECK_OK(busca_sumo_vehicle_set_speed(0, 0.0, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_set_speed_mode(1, 0, &diag), &diag);
  CHECK_OK(busca_sumo_vehicle_set_speed(1, 16.0, &diag), &diag);
  for (k = 0; k < 30 && !found; k++) {
    busca_sumo_counters c;
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_counters_read_events(&c, &diag), &diag);
    if (c.colliding == 0) continue;
    found = 1;
    CHECK_OK(busca_sumo_colliding_ids(ids, sizeof ids, &n, &diag), &diag);
    CHECK(n == c.colliding && n == 2);
    CHECK(strstr(ids, "car0") && strstr(ids, "car1") && !strstr(ids, "car2"));
    CHECK(strstr(ids, ", ") != NULL);
    printf("collision: %s (%d vehicles)\n", ids, n);
    CHECK_OK(busca_sumo_colliding_ids(ids, 8, &n, &diag), &diag); /* cut with "..." */
    CHECK(strlen(ids) == 7 && strstr(ids, "...") != NULL);
  }
  CHECK(found);
  CHECK_FAILS(busca_sumo_colliding_ids(ids, 0, &n, &diag), BUSCA_ERR_RANGE, "size 0", &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
  CHECK_FAILS(busca_sumo_colliding_ids(ids, sizeof ids, &n, &diag), BUSCA_ERR_STATE, "session",
              &diag);
}

/* busca_sumo_read_subset gives the same numbers with getters and with
 * subscriptions, over several steps, lanes changing or not. */
static void test_subset_modes(void) {
  busca_diag diag;
  int handles[] = {1, 3, 4, 8}, lane_g[10], lane_s[10], mg = -1, ms = -1, i, step;
  double dist_g[10], dist_s[10];
  if (!make_ring(2) || !start_ring(&diag)) return;
  for (i = 0; i < 10; i++) CHECK(add_at("car", i, "car", 100.0 * i, i % 2, &diag) == i);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  for (step = 0; step < 4; step++) {
    for (i = 0; i < 10; i++) dist_g[i] = dist_s[i] = -7.0, lane_g[i] = lane_s[i] = -7;
    CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_SUBSCRIPTIONS, &diag), &diag);
    CHECK_OK(busca_sumo_read_subset(4, handles, dist_s, lane_s, &ms, &diag), &diag);
    CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_GETTERS, &diag), &diag);
    CHECK_OK(busca_sumo_read_subset(4, handles, dist_g, lane_g, &mg, &diag), &diag);
    CHECK(mg == 0 && ms == 0);
    for (i = 0; i < 10; i++) CHECK(dist_g[i] == dist_s[i] && lane_g[i] == lane_s[i]);
    CHECK(dist_g[0] == -7.0 && dist_g[1] >= 0.0 && lane_g[3] == 1 && lane_g[4] == 0);
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_step(&diag), &diag);
  }
  CHECK(dist_g[8] > 10.0);
  /* subscribed once, read from the subscriptions after each step */
  CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_SUBSCRIPTIONS, &diag), &diag);
  CHECK_OK(busca_sumo_read_subset(4, handles, dist_s, NULL, &ms, &diag), &diag);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_read_subset(4, handles, dist_s, NULL, &ms, &diag), &diag);
  CHECK_OK(busca_sumo_set_read_mode(BUSCA_SUMO_READ_GETTERS, &diag), &diag);
  CHECK_OK(busca_sumo_read_subset(4, handles, dist_g, NULL, &mg, &diag), &diag);
  for (i = 0; i < 4; i++) CHECK(dist_g[handles[i]] == dist_s[handles[i]]);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

/* sumo-gui: libsumo refuses it (its GUI would abort without a display);
 * libtraci runs it, and without a display it fails with a status. */
static void test_gui(void) {
  busca_diag diag;
  const char *opts[] = {"-n", net_path, "--start", "true", "--quit-on-end", "true"};
  if (!make_ring(1)) return;
  if (!is_traci()) {
    CHECK_FAILS(busca_sumo_start("sumo-gui", 6, opts, &diag), BUSCA_ERR_UNSUPPORTED, "libtraci",
                &diag);
    return;
  }
  unsetenv("DISPLAY");
  CHECK_FAILS(busca_sumo_start("sumo-gui", 6, opts, &diag), BUSCA_ERR_SUMO, "busca_sumo_start",
              &diag);
  printf("sumo-gui without a display: %s\n", diag.message);
  CHECK(!busca_sumo_running());
}

/* Pid of this process's first child (from /proc), or -1. */
static long first_child(void) {
  char path[64];
  long pid = -1;
  FILE *f;
  snprintf(path, sizeof path, "/proc/%ld/task/%ld/children", (long)getpid(), (long)getpid());
  f = fopen(path, "r");
  if (f == NULL) return -1;
  if (fscanf(f, "%ld", &pid) != 1) pid = -1;
  fclose(f);
  return pid;
}

/* libtraci: a SUMO child that dies gives errors, not a crash (SIGPIPE), and
 * a new session can be started afterwards. */
static void test_child_killed(void) {
  busca_diag diag;
  long pid;
  int k, st = BUSCA_OK;
  if (!make_ring(1) || !start_ring(&diag)) return;
  CHECK(add_at("car", 0, "car", 0.0, 0, &diag) == 0);
  CHECK_OK(busca_sumo_step(&diag), &diag);
  if (!is_traci()) { /* nothing to kill: SUMO is in this process */
    CHECK_OK(busca_sumo_close(&diag), &diag);
    return;
  }
  pid = first_child();
  CHECK(pid > 0);
  if (pid <= 0) return;
  kill((pid_t)pid, SIGKILL);
  for (k = 0; k < 20 && st == BUSCA_OK; k++) st = busca_sumo_step(&diag);
  CHECK(st == BUSCA_ERR_SUMO);
  printf("after the child was killed: %s\n", diag.message);
  busca_sumo_close(&diag); /* may report the broken connection */
  CHECK(!busca_sumo_running());
  if (!start_ring(&diag)) return;
  CHECK_OK(busca_sumo_step(&diag), &diag);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

/* ---- driver --------------------------------------------------------------- */

typedef struct test_case {
  const char *name;
  void (*run)(void);
} test_case;

static const test_case cases[] = {
    {"lifecycle", test_lifecycle},
    {"bad_network", test_bad_network},
    {"bad_option", test_bad_option},
    {"second_start", test_second_start},
    {"before_start", test_before_start},
    {"pending", test_pending},
    {"restart", test_restart},
    {"stops", test_stops},
    {"vtype", test_vtype},
    {"read_modes", test_read_modes},
    {"handles", test_handles},
    {"counters", test_counters},
    {"routes", test_routes},
    {"vtype_additional", test_vtype_additional},
    {"gui", test_gui},
    {"collisions", test_collisions},
    {"subset_modes", test_subset_modes},
    {"child_killed", test_child_killed},
};

int main(int argc, char **argv) {
  size_t i;
  for (i = 0; argc == 2 && i < sizeof cases / sizeof cases[0]; i++) {
    if (strcmp(argv[1], cases[i].name) != 0) continue;
    snprintf(case_dir, sizeof case_dir, "%s/test_bridge_%s_%s", BUSCA_TEST_TMP,
             busca_sumo_backend(), cases[i].name);
    if (mkdir(case_dir, 0755) != 0 && errno != EEXIST) {
      fprintf(stderr, "cannot create %s: %s\n", case_dir, strerror(errno));
      return 1;
    }
    cases[i].run();
    busca_sumo_close(NULL);
    printf("%s (%s): %s\n", cases[i].name, busca_sumo_backend(), failures ? "FAIL" : "ok");
    return failures ? 1 : 0;
  }
  fprintf(stderr, "usage: test_bridge CASE; cases:");
  for (i = 0; i < sizeof cases / sizeof cases[0]; i++) fprintf(stderr, " %s", cases[i].name);
  fprintf(stderr, "\n");
  return 2;
}
