/* test_ptsim.c - pickup = sumo: SUMO's own persons, busStops and onDemand
 * stops on the co-simulation's ring (busca_ptsim.h). One case per run:
 * test_ptsim <case>; each case writes its SUMO files under its own
 * directory in the build tree. Cases that add persons by hand call
 * busca_ptsim_arrive at the start of a CA step, as the passenger stream
 * does. */
#define _POSIX_C_SOURCE 200809L

#include "busca_cosim.h"
#include "busca_ptsim.h"
#include "busca_statefile.h"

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

/* pickup = sumo on a ring of `cells` with stops every d cells; no arrivals
 * unless asked; sigma 0 (deterministic motion). */
static busca_cosim_def pt_def(int cells, int d, double step_length) {
  busca_cosim_def def = busca_cosim_def_default();
  def.params.road.cells = cells;
  def.params.road.stop_spacing = d;
  def.params.road.alpha = 0;
  def.params.transient = 0;
  def.params.steps = 1000;
  def.step_length = step_length;
  def.sigma = 0;
  def.work_dir = case_dir;
  def.pickup = BUSCA_PICKUP_SUMO;
  return def;
}

static void resolve(busca_cosim_def *d) {
  busca_diag diag;
  if (busca_params_resolve(&d->params, &diag) != BUSCA_OK) {
    fprintf(stderr, "resolve: %s\n", diag.message);
    failures++;
  }
}

static busca_state one_bus(int cell) {
  char text[128];
  snprintf(text, sizeof text, "kind,lane,cell,speed\nbus,1,%d,5\n", cell);
  busca_state s;
  busca_diag diag;
  memset(&s, 0, sizeof s);
  CHECK_OK(busca_statefile_parse(text, strlen(text), "test-state", &s, &diag), &diag);
  return s;
}

static busca_cosim *create(busca_cosim_def *d, const busca_state *s) {
  busca_diag diag;
  resolve(d);
  busca_cosim *c = busca_cosim_create(d, 0, s, &diag);
  if (!c) {
    fprintf(stderr, "create: %s\n", diag.message);
    failures++;
  }
  return c;
}

static int32_t first_bus(const busca_cosim *c) {
  for (int32_t i = 0; i < busca_cosim_vehicle_count(c); ++i) {
    busca_cosim_vehicle v;
    busca_cosim_vehicle_get(c, i, &v);
    if (v.kind == BUSCA_BUS) return i;
  }
  return -1;
}

/* What one bus did over a run of CA steps. */
typedef struct trace {
  int stands;       /* CA steps ended standing (speed < 0.1 m/s) */
  int board_step;   /* the CA step its load first grew, -1 */
  double board_pos; /* m, where it was then */
  int stands_there; /* CA steps ended standing within 1 m of board_pos */
  int stands_there_full; /* ... of them once full (capacity) */
  int load;
  double slowest;   /* m/s */
} trace;

/* Runs CA steps until `until` (the persons of `arrivals` added at the start
 * of their steps: stop, step pairs, ending with -1); `capacity` is the
 * bus's c (0 = unlimited). */
static trace run_bus(busca_cosim *c, int until, const int *arrivals, int capacity) {
  trace tr = {0, -1, NAN, 0, 0, 0, 1e9};
  busca_diag diag;
  for (int t = 1; t <= until; ++t) {
    for (const int *a = arrivals; a && a[0] >= 0; a += 2)
      if (a[1] == t) CHECK_OK(busca_ptsim_arrive(busca_cosim_ptsim(c), a[0], t, &diag), &diag);
    CHECK_OK(busca_cosim_step(c, &diag), &diag);
    busca_cosim_vehicle v;
    busca_cosim_vehicle_get(c, first_bus(c), &v);
    if (v.speed < tr.slowest) tr.slowest = v.speed;
    if (v.load > tr.load && tr.board_step < 0) {
      tr.board_step = t;
      tr.board_pos = v.pos;
    }
    if (v.speed < 0.1) {
      tr.stands++;
      if (tr.board_step >= 0 && fabs(v.pos - tr.board_pos) < 1) {
        tr.stands_there++;
        if (capacity > 0 && v.load >= capacity) tr.stands_there_full++;
      }
    }
    tr.load = v.load;
  }
  return tr;
}

/* A known wait: one bus at cell 0, a person at stop 5 (cell 50, 275 m)
 * from CA step 3. The bus stands there from the step it arrives, boards the
 * person in that step, and the row's wait is that step minus 3. */
static void test_wait(void) {
  busca_cosim_def d = pt_def(200, 10, 1.65);
  d.params.steps = 30;
  busca_state s = one_bus(0);
  busca_cosim *c = create(&d, &s);
  if (!c) return;
  int arrivals[] = {5, 3, -1};
  trace tr = run_bus(c, 30, arrivals, 0);
  busca_observables o;
  busca_cosim_result(c, &o);
  printf("bus boarded in CA step %d at %.2f m (stop 5 at 275 m), stood there %d steps, load %d; "
         "wait max %lld mean %g, boarded %lld, still waiting %lld\n",
         tr.board_step, tr.board_pos, tr.stands_there, tr.load, (long long)o.wait_max,
         o.wait_mean, (long long)o.boarded, (long long)o.still_waiting);
  CHECK(tr.load == 1 && o.boarded == 1 && o.still_waiting == 0);
  CHECK(fabs(tr.board_pos - 275.0) < 0.2);
  CHECK(tr.board_step > 3 && o.wait_max == tr.board_step - 3);
  CHECK(o.wait_mean == (double)o.wait_max);
  CHECK(tr.stands_there >= 1 && tr.stands_there <= 2);
  {
    busca_diag dd;
    CHECK_OK(busca_cosim_destroy(c, &dd), &dd);
  }
  busca_state_free(&s);
}

/* Several persons at one stop (SUMO's queue; the CA's stop cell holds one):
 * one bus takes them all, one boardingDuration (T_wait x 1.65 s) each, so
 * it stands about n x T_wait CA steps, and their waits grow by T_wait. */
static void test_queue(void) {
  busca_cosim_def d = pt_def(200, 10, 1.65);
  d.params.road.dwell = 2;
  d.params.steps = 40;
  busca_state s = one_bus(0);
  busca_cosim *c = create(&d, &s);
  if (!c) return;
  int arrivals[] = {5, 1, 5, 1, 5, 1, -1};
  trace tr = run_bus(c, 40, arrivals, 0);
  busca_observables o;
  busca_cosim_result(c, &o);
  printf("3 persons at stop 5, T_wait 2: load %d, first boarding in CA step %d, stood there %d "
         "CA steps; waits q1 %g median %g max %lld\n",
         tr.load, tr.board_step, tr.stands_there, o.wait_q1, o.wait_median,
         (long long)o.wait_max);
  CHECK(tr.load == 3 && o.boarded == 3);
  /* SUMO boards the first on arrival and each next one boardingDuration
   * later, up to one SUMO step early (measured: steps b, b + 1, b + 3) */
  CHECK(tr.stands_there >= 3 * 2 - 1 && tr.stands_there <= 3 * 2 + 1);
  CHECK(o.wait_max - (tr.board_step - 1) >= 2 * 2 - 1 && o.wait_max - (tr.board_step - 1) <= 2 * 2);
  {
    busca_diag dd;
    CHECK_OK(busca_cosim_destroy(c, &dd), &dd);
  }
  busca_state_free(&s);
}

/* Capacity 2, three persons: two board, the third is left waiting, and the
 * full bus skips the stop on its later laps (SUMO's onDemand stop with
 * nobody its vehicle may take: the CA's "a full bus ignores the sidewalk");
 * T_cap is the step it filled. */
static void test_capacity(void) {
  busca_cosim_def d = pt_def(200, 10, 1.65);
  d.params.road.capacity = 2;
  d.params.steps = 120;
  busca_state s = one_bus(0);
  busca_cosim *c = create(&d, &s);
  if (!c) return;
  int arrivals[] = {5, 1, 5, 1, 5, 1, -1};
  trace tr = run_bus(c, 120, arrivals, 2);
  busca_observables o;
  busca_cosim_result(c, &o);
  printf("capacity 2, 3 persons: load %d, still waiting %lld, full %lld, t_cap %lld (first "
         "boarding in step %d), stood at stop 5 %d steps, %d of them full\n",
         tr.load, (long long)o.still_waiting, (long long)o.full_buses, (long long)o.t_cap,
         tr.board_step, tr.stands_there, tr.stands_there_full);
  CHECK(tr.load == 2 && o.boarded == 2 && o.still_waiting == 1);
  CHECK(o.full_buses == 1 && o.t_cap >= tr.board_step && o.t_cap <= tr.board_step + 2);
  CHECK(busca_ptsim_stop_waiting(busca_cosim_ptsim(c), 5) == 1);
  /* full, it stands out its last boarding there, never again on later laps
   * (120 steps are > 5 laps of 1100 m) */
  CHECK(tr.stands_there_full <= 2);
  {
    busca_diag dd;
    CHECK_OK(busca_cosim_destroy(c, &dd), &dd);
  }
  busca_state_free(&s);
}

/* A person appearing at a stop 3 cells ahead of a bus at vmax (16.5 m; it
 * needs 34 m to stop at a_dec): SUMO's bus passes at speed and takes the
 * person one lap later. */
static void test_too_close(void) {
  busca_cosim_def d = pt_def(200, 10, 1.65);
  d.params.steps = 80;
  busca_state s = one_bus(47);
  busca_cosim *c = create(&d, &s);
  if (!c) return;
  int arrivals[] = {5, 1, -1};
  trace tr = run_bus(c, 80, arrivals, 0);
  printf("person 3 cells ahead: boarded in CA step %d at %.2f m, load %d\n", tr.board_step,
         tr.board_pos, tr.load);
  CHECK(tr.load == 1);
  CHECK(tr.board_step > 20); /* a lap of 1100 m at vmax is 40 CA steps */
  CHECK(fabs(tr.board_pos - 275.0) < 0.2);
  {
    busca_diag dd;
    CHECK_OK(busca_cosim_destroy(c, &dd), &dd);
  }
  busca_state_free(&s);
}

/* alpha = 0: nobody appears, boards or waits. */
static void test_no_passengers(void) {
  busca_cosim_def d = pt_def(200, 5, 1.65);
  d.params.road.density = 0.1;
  d.params.transient = 20;
  d.params.steps = 100;
  d.sigma = 0.5;
  resolve(&d);
  busca_observables o;
  busca_diag diag;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &o, &diag), &diag);
  printf("alpha 0: spawned %lld boarded %lld still waiting %lld, speed_bus %.4f\n",
         (long long)o.spawned, (long long)o.boarded, (long long)o.still_waiting, o.speed_bus);
  CHECK(o.spawned == 0 && o.boarded == 0 && o.still_waiting == 0 && o.wait_max == -1);
  CHECK(isnan(o.wait_mean) && o.buses == 20 && o.speed_bus > 0);
}

/* Nobody waits (alpha = 0), one bus alone, sigma 0: with pickup = busca it
 * runs at vmax; SUMO's bus brakes on the way to every onDemand stop before
 * it finds nobody there, and at 1.65 s steps often comes to a stand. */
static double lone_bus_speed(int pickup, double step_length) {
  busca_cosim_def d = pt_def(200, 5, step_length);
  d.pickup = pickup;
  d.params.steps = 100;
  busca_state s = one_bus(0);
  busca_cosim *c = create(&d, &s);
  busca_state_free(&s);
  if (!c) return NAN;
  trace tr = run_bus(c, 100, NULL, 0);
  busca_observables o;
  busca_cosim_result(c, &o);
  printf("pickup %s, step %.3f s: bus speed %.3f cells/step, stood %d of 100 CA steps, slowest "
         "%.2f m/s\n",
         busca_pickup_name(pickup), step_length, o.speed_bus, tr.stands, tr.slowest);
  busca_diag dd;
  CHECK_OK(busca_cosim_destroy(c, &dd), &dd);
  return o.speed_bus;
}

static void test_on_demand(void) {
  double ours = lone_bus_speed(BUSCA_PICKUP_BUSCA, 1.65);
  double coarse = lone_bus_speed(BUSCA_PICKUP_SUMO, 1.65);
  double fine = lone_bus_speed(BUSCA_PICKUP_SUMO, 0.55);
  double finer = lone_bus_speed(BUSCA_PICKUP_SUMO, 0.165);
  CHECK(ours > 4.99);
  CHECK(coarse < 0.8 * ours);                 /* 2.52 measured */
  CHECK(fine > 4.9 && fine < ours && finer > 4.9); /* 4.988, 4.997 */
}

/* The same seed and trial give the same row; another trial another. */
static void test_reproducible(void) {
  busca_cosim_def d = pt_def(200, 5, 1.65);
  d.params.road.density = 0.1;
  d.params.road.alpha = 0.05;
  d.params.road.capacity = 20;
  d.params.transient = 50;
  d.params.steps = 150;
  d.sigma = 0.5;
  resolve(&d);
  busca_observables a, b, other;
  busca_diag diag;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &a, &diag), &diag);
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &b, &diag), &diag);
  CHECK_OK(busca_cosim_run(&d, 1, NULL, NULL, NULL, &other, &diag), &diag);
  printf("trial 0 twice: flow %.9f %.9f, boarded %lld %lld, wait %g %g; trial 1: flow %.9f\n",
         a.flow, b.flow, (long long)a.boarded, (long long)b.boarded, a.wait_mean, b.wait_mean,
         other.flow);
  CHECK(memcmp(&a, &b, sizeof a) == 0);
  CHECK(other.flow != a.flow);
  CHECK(a.spawned > 0 && a.boarded > 0);
}

/* pickup = busca and pickup = sumo share the ring, the vehicles and the
 * passenger stream: same vehicles; SUMO's stops hold queues, so at least as
 * many arrivals count as under the CA's one-passenger cells. */
static void test_same_problem(void) {
  busca_cosim_def d = pt_def(200, 5, 1.65);
  d.params.road.density = 0.1;
  d.params.road.alpha = 0.02;
  d.params.transient = 0;
  d.params.steps = 200;
  d.sigma = 0.5;
  resolve(&d);
  busca_observables sumo, ours;
  busca_diag diag;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &sumo, &diag), &diag);
  d.pickup = BUSCA_PICKUP_BUSCA;
  CHECK_OK(busca_cosim_run(&d, 0, NULL, NULL, NULL, &ours, &diag), &diag);
  printf("pickup sumo: spawned %lld boarded %lld wait %.2f speed_bus %.3f; busca: spawned %lld "
         "boarded %lld wait %.2f speed_bus %.3f\n",
         (long long)sumo.spawned, (long long)sumo.boarded, sumo.wait_mean, sumo.speed_bus,
         (long long)ours.spawned, (long long)ours.boarded, ours.wait_mean, ours.speed_bus);
  CHECK(sumo.vehicles == ours.vehicles && sumo.buses == ours.buses);
  CHECK(sumo.spawned >= ours.spawned && sumo.spawned > 0);
  CHECK(sumo.spawned == sumo.boarded + sumo.still_waiting);
}

static void test_errors(void) {
  busca_diag diag;
  busca_cosim_def d = pt_def(200, 1, 1.65);
  resolve(&d);
  CHECK(busca_cosim_create(&d, 0, NULL, &diag) == NULL);
  CHECK_HAS(diag.message, "pickup=sumo needs a stop spacing d >= 2");
  d = pt_def(12, 2, 1.65);
  resolve(&d);
  CHECK(busca_cosim_create(&d, 0, NULL, &diag) == NULL);
  CHECK_HAS(diag.message, "at least 3 (vmax + 1) = 18 cells");
  d = pt_def(200, 10, 1.65);
  d.pickup = 7;
  resolve(&d);
  CHECK(busca_cosim_create(&d, 0, NULL, &diag) == NULL);
  CHECK_HAS(diag.message, "bad pickup 7");
  int p = -1;
  CHECK(busca_pickup_parse("sumo", &p, &diag) == BUSCA_OK && p == BUSCA_PICKUP_SUMO);
  CHECK(busca_pickup_parse("SUMO", &p, &diag) != BUSCA_OK);
  CHECK_HAS(diag.message, "unknown pickup 'SUMO': allowed are busca, sumo");
  d = pt_def(200, 10, 1.65);
  const char *text = "kind,lane,cell,speed\nbus,1,0,5\npassenger,,30,\n";
  busca_state s;
  memset(&s, 0, sizeof s);
  CHECK_OK(busca_statefile_parse(text, strlen(text), "test-state", &s, &diag), &diag);
  resolve(&d);
  CHECK(busca_cosim_create(&d, 0, &s, &diag) == NULL);
  CHECK_HAS(diag.message, "pickup=sumo starts with no waiting passengers");
  busca_state_free(&s);
}

int main(int argc, char **argv) {
  static const struct {
    const char *name;
    void (*fn)(void);
  } cases[] = {{"wait", test_wait},
               {"queue", test_queue},
               {"capacity", test_capacity},
               {"too_close", test_too_close},
               {"no_passengers", test_no_passengers},
               {"reproducible", test_reproducible},
               {"same_problem", test_same_problem},
               {"on_demand", test_on_demand},
               {"errors", test_errors}};
  if (argc != 2) {
    fprintf(stderr, "usage: test_ptsim CASE\n");
    return 2;
  }
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    if (strcmp(argv[1], cases[k].name) != 0) continue;
    snprintf(case_dir, sizeof case_dir, "%s/ptsim_%s", BUSCA_TEST_TMP, cases[k].name);
    if (mkdir(case_dir, 0777) != 0 && errno != EEXIST) {
      fprintf(stderr, "cannot create %s: %s\n", case_dir, strerror(errno));
      return 1;
    }
    cases[k].fn();
    if (failures) fprintf(stderr, "%s: %d check(s) failed\n", cases[k].name, failures);
    return failures ? 1 : 0;
  }
  fprintf(stderr, "test_ptsim: unknown case '%s'\n", argv[1]);
  return 2;
}
