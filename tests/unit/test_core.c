/* test_core.c - the CA rules of MODEL.md on hand-built states, exact limits,
 * invariants, kernel agreement and determinism. Run as `test_core CASE`;
 * one ctest entry per case (tests/unit/core_cases.cmake). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_batch.h"
#include "busca_measure.h"
#include "busca_params.h"
#include "busca_rng.h"
#include "busca_road.h"
#include "busca_run.h"
#include "../check.h"

/* A deterministic def: no slowdown, no passengers appearing. */
static busca_road_def quiet_def(int cells, int lanes) {
  busca_road_def d = busca_road_def_default();
  d.cells = cells;
  d.lanes = lanes;
  d.p_slow = 0.0;
  d.alpha = 0.0;
  d.bus_fraction = lanes > 1 ? 0.5 : 1.0;
  return d;
}

static busca_road *make(busca_road_def d) {
  busca_diag diag;
  busca_road *r = busca_road_create(&d, &diag);
  if (!r) {
    fprintf(stderr, "create failed: %s\n", diag.message);
    exit(2);
  }
  busca_road_seed(r, 42, 0);
  return r;
}

static void add(busca_road *r, busca_kind k, int lane, int cell, int speed) {
  busca_diag diag;
  if (busca_road_add_vehicle(r, k, lane, cell, speed, &diag) != BUSCA_OK) {
    fprintf(stderr, "add failed: %s\n", diag.message);
    exit(2);
  }
}

static void add_passenger(busca_road *r, int cell) {
  busca_diag diag;
  if (busca_road_add_passenger(r, cell, 0, &diag) != BUSCA_OK) {
    fprintf(stderr, "add passenger failed: %s\n", diag.message);
    exit(2);
  }
}

/* Index of the vehicle with stable id `id`. */
static int32_t by_id(const busca_road *r, int32_t id) {
  busca_vehicles v = busca_road_vehicles(r);
  for (int32_t i = 0; i < v.n; ++i)
    if (v.id[i] == id) return i;
  return -1;
}

static int speed_of(const busca_road *r, int32_t id) {
  return busca_road_vehicles(r).speed[by_id(r, id)];
}
static int cell_of(const busca_road *r, int32_t id) {
  return busca_road_vehicles(r).cell[by_id(r, id)];
}
static int lane_of(const busca_road *r, int32_t id) {
  return busca_road_vehicles(r).lane[by_id(r, id)];
}

/* ---- rules on hand-built states ---------------------------------------- */

static void test_acceleration(void) {
  busca_road *r = make(quiet_def(50, 1));
  add(r, BUSCA_CAR, 0, 0, 0);
  int expected[] = {1, 2, 3, 4, 5, 5, 5};
  int cell = 0;
  for (int k = 0; k < 7; ++k) {
    busca_road_step(r);
    cell += expected[k];
    CHECK_EQ(speed_of(r, 0), expected[k]);
    CHECK_EQ(cell_of(r, 0), cell % 50);
  }
  busca_road_destroy(r);
}

static void test_car_deceleration(void) {
  busca_road *r = make(quiet_def(50, 1));
  add(r, BUSCA_CAR, 0, 0, 5);
  add(r, BUSCA_CAR, 0, 3, 0);
  busca_road_step(r);
  /* car 0: min(5, dx=2) = 2; car 1 accelerates to 1 on an open road. */
  CHECK_EQ(speed_of(r, 0), 2);
  CHECK_EQ(cell_of(r, 0), 2);
  CHECK_EQ(speed_of(r, 1), 1);
  CHECK_EQ(cell_of(r, 1), 4);
  busca_road_step(r);
  /* car 0: v_prev 2 -> 3, dx = 1 -> 1; car 1: 2 */
  CHECK_EQ(speed_of(r, 0), 1);
  CHECK_EQ(speed_of(r, 1), 2);
  busca_road_destroy(r);
}

static void test_bus_loading(void) {
  busca_road *r = make(quiet_def(50, 1));
  add(r, BUSCA_BUS, 0, 10, 3);
  add_passenger(r, 10);
  busca_road_step(r);
  const busca_step_stats *s = busca_road_last_step(r);
  CHECK_EQ(speed_of(r, 0), 0);
  CHECK_EQ(cell_of(r, 0), 10);
  CHECK_EQ(busca_road_vehicles(r).load[0], 1);
  CHECK_EQ(busca_road_sidewalk(r)[10], -1);
  CHECK_EQ(s->boarded, 1);
  CHECK_EQ(s->waits[0], 1); /* appeared "at step 0", boarded in step 1 */
  CHECK_EQ(s->waiting, 0);
  /* a car ignores passengers */
  busca_road *c = make(quiet_def(50, 1));
  add(c, BUSCA_CAR, 0, 10, 3);
  add_passenger(c, 10);
  busca_road_step(c);
  CHECK_EQ(speed_of(c, 0), 4);
  CHECK_EQ(busca_road_sidewalk(c)[10], 0);
  busca_road_destroy(c);
  busca_road_destroy(r);
}

/* Runs a single bus from (cell, speed) towards a passenger at pcell and
 * compares the speed sequence. */
static void bus_sequence(int cell, int speed, int pcell, const int *expected, int steps,
                         int passenger_boards) {
  busca_road *r = make(quiet_def(60, 1));
  add(r, BUSCA_BUS, 0, cell, speed);
  add_passenger(r, pcell);
  for (int k = 0; k < steps; ++k) {
    busca_road_step(r);
    if (speed_of(r, 0) != expected[k])
      fprintf(stderr, "  step %d: speed %d, expected %d\n", k + 1, speed_of(r, 0), expected[k]);
    CHECK_EQ(speed_of(r, 0), expected[k]);
  }
  CHECK_EQ(busca_road_total_boarded(r), passenger_boards);
  busca_road_destroy(r);
}

static void test_bus_case_too_fast(void) {
  /* v_prev = 5: S = 2*5 - 6 = 4 > p = 3: the passenger is passed by. */
  int expected[] = {5, 5};
  bus_sequence(10, 5, 13, expected, 2, 0);
  /* v_prev = 4, p = 1: S = 2 > 1: passed by as well. */
  int expected2[] = {5};
  bus_sequence(10, 4, 11, expected2, 1, 0);
}

static void test_bus_case_brake_early(void) {
  /* v_prev 4, p 5: S = 2 <= 5 and 4+2 >= 5 >= 2: min(5, max(4-2, 2)) = 2.
   * then v_prev 2, p 3: S = -2, 2+2 >= 3 >= 2: min(3, max(0, 2)) = 2.
   * then v_prev 2, p 1: 1 < a_dec: third case, min(3, 1) = 1 (beside).
   * then boarding: 0. */
  int expected[] = {2, 2, 1, 0, 1};
  bus_sequence(10, 4, 15, expected, 5, 1);
}

static void test_bus_case_otherwise(void) {
  /* v_prev 3, p 1: S = 0 <= 1; 1 < a_dec: v = min(4, dx, 1) = 1; boards. */
  int expected[] = {1, 0, 1, 2};
  bus_sequence(10, 3, 11, expected, 4, 1);
  /* v_prev 0, p 4: S = -6; 0+2 < 4: v = min(1, 4) = 1; then v_prev 1, p 3:
   * 1+2 >= 3 >= 2: min(2, max(-1, 2)) = 2; then p 1: min(3, 1) = 1, beside;
   * boards. */
  int expected2[] = {1, 2, 1, 0};
  bus_sequence(10, 0, 14, expected2, 4, 1);
}

static void test_capacity(void) {
  busca_road_def d = quiet_def(60, 1);
  d.capacity = 1;
  busca_road *r = make(d);
  add(r, BUSCA_BUS, 0, 10, 0);
  add_passenger(r, 11);
  add_passenger(r, 13);
  int expected[] = {1, 0, 1, 2, 3};
  for (int k = 0; k < 5; ++k) {
    busca_road_step(r);
    CHECK_EQ(speed_of(r, 0), expected[k]);
  }
  /* full after the first boarding: passes the passenger at 13 */
  CHECK_EQ(busca_road_total_boarded(r), 1);
  CHECK_EQ(busca_road_sidewalk(r)[13], 0);
  CHECK_EQ(busca_road_last_step(r)->full_buses, 1);
  CHECK_EQ(cell_of(r, 0), 17);
  busca_road_destroy(r);
}

static void expect_param_error(const char *key, const char *value, const char *needle);

/* Every kernel that applies to a def (the reference first). */
enum { KERNEL_LAST = BUSCA_KERNEL_LANES };
static int kernels_for(busca_road_def d, busca_kernel *out) {
  busca_road *r = make(d);
  int n = 0;
  for (int k = BUSCA_KERNEL_REFERENCE; k <= KERNEL_LAST; ++k)
    if (busca_road_force_kernel(r, (busca_kernel)k, NULL) == BUSCA_OK) out[n++] = (busca_kernel)k;
  busca_road_destroy(r);
  return n;
}

/* full_bus: a bus of capacity 1 boards at 11, then meets a passenger at
 * 13. ignore (MODEL.md): it treats the sidewalk as empty and accelerates
 * past; brake (the authors' code): from 12 (v_prev 1, p = 1 < a_dec) it
 * stops beside the passenger, at 13, but never boards. Both updates, one
 * and two lanes, every kernel. */
static void full_bus_case(busca_full_bus full_bus, busca_update update, int lanes,
                          const int *speeds, const int *cells, int steps) {
  busca_road_def d = quiet_def(60, lanes);
  d.capacity = 1;
  d.full_bus = full_bus;
  d.update = update;
  busca_kernel kernels[8];
  int nk = kernels_for(d, kernels);
  for (int k = 0; k < nk; ++k) {
    busca_road *r = make(d);
    CHECK(busca_road_force_kernel(r, kernels[k], NULL) == BUSCA_OK);
    add(r, BUSCA_BUS, 0, 10, 0);
    add_passenger(r, 11);
    add_passenger(r, 13);
    for (int t = 0; t < steps; ++t) {
      busca_road_step(r);
      if (speed_of(r, 0) != speeds[t] || cell_of(r, 0) != cells[t])
        fprintf(stderr, "  full_bus %d update %d lanes %d kernel %d step %d: v %d x %d\n",
                (int)full_bus, (int)update, lanes, (int)kernels[k], t + 1, speed_of(r, 0),
                cell_of(r, 0));
      CHECK_EQ(speed_of(r, 0), speeds[t]);
      CHECK_EQ(cell_of(r, 0), cells[t]);
    }
    CHECK_EQ(busca_road_total_boarded(r), 1);
    CHECK_EQ(busca_road_sidewalk(r)[13], 0); /* still waiting */
    CHECK_EQ(busca_road_last_step(r)->full_buses, 1);
    busca_road_destroy(r);
  }
}

static void test_full_bus(void) {
  const int ignore_v[] = {1, 0, 1, 2, 3, 4}, ignore_x[] = {11, 11, 12, 14, 17, 21};
  const int brake_v[] = {1, 0, 1, 1, 2, 3}, brake_x[] = {11, 11, 12, 13, 15, 18};
  for (int lanes = 1; lanes <= 2; ++lanes)
    for (int u = 0; u < 2; ++u) {
      full_bus_case(BUSCA_FULL_BUS_IGNORE, (busca_update)u, lanes, ignore_v, ignore_x, 6);
      full_bus_case(BUSCA_FULL_BUS_BRAKE, (busca_update)u, lanes, brake_v, brake_x, 6);
    }
  /* the default is MODEL.md's; the parameter table reads and writes it */
  CHECK_EQ(busca_road_def_default().full_bus, BUSCA_FULL_BUS_IGNORE);
  busca_params p = busca_params_default();
  busca_diag diag;
  char buf[32];
  busca_params_format(&p, busca_params_find("full_bus"), buf, sizeof buf);
  CHECK_STR(buf, "ignore");
  CHECK_OK(busca_params_set(&p, "--full-bus", "brake", &diag), &diag);
  CHECK_EQ(p.road.full_bus, BUSCA_FULL_BUS_BRAKE);
  busca_params_format(&p, busca_params_find("full_bus"), buf, sizeof buf);
  CHECK_STR(buf, "brake");
  expect_param_error("full_bus", "stop", "ignore or brake");
}

static void test_dwell(void) {
  int dwells[] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    busca_road_def d = quiet_def(60, 1);
    d.dwell = dwells[k];
    busca_road *r = make(d);
    add(r, BUSCA_BUS, 0, 10, 2);
    add_passenger(r, 10);
    for (int s = 0; s < dwells[k]; ++s) {
      busca_road_step(r);
      CHECK_EQ(speed_of(r, 0), 0);
      CHECK_EQ(cell_of(r, 0), 10);
    }
    busca_road_step(r);
    CHECK_EQ(speed_of(r, 0), 1);
    CHECK_EQ(cell_of(r, 0), 11);
    busca_road_destroy(r);
  }
}

static void test_lane_change_and_no_slowdown(void) {
  /* p_slow = 1: every vehicle slows, except the car that changes lanes. */
  busca_road_def d = quiet_def(60, 2);
  d.p_slow = 1.0;
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 0, 10, 5); /* id 0 */
  add(r, BUSCA_CAR, 0, 12, 0); /* id 1, blocks: dx = 1 < 5 */
  busca_road_step(r);
  CHECK_EQ(lane_of(r, 0), 1);
  CHECK_EQ(speed_of(r, 0), 5);
  CHECK_EQ(cell_of(r, 0), 15);
  CHECK_EQ(lane_of(r, 1), 0);
  CHECK_EQ(speed_of(r, 1), 0); /* 0 -> 1 -> slowed to 0 */
  CHECK_EQ(busca_road_last_step(r)->lane_changes, 1);
  busca_road_destroy(r);
}

static void lane_change_case(int trail_cell, int trail_speed, int beside, int target_block,
                             int expect_change) {
  busca_road_def d = quiet_def(60, 2);
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 0, 10, 0); /* id 0: v -> 1 */
  add(r, BUSCA_CAR, 0, 11, 0); /* id 1: dx of car 0 is 0 */
  if (trail_cell >= 0) add(r, BUSCA_CAR, 1, trail_cell, trail_speed);
  if (beside) add(r, BUSCA_CAR, 1, 10, 0);
  if (target_block >= 0) add(r, BUSCA_CAR, 1, target_block, 0);
  busca_road_step(r);
  CHECK_EQ(lane_of(r, 0), expect_change ? 1 : 0);
  busca_road_destroy(r);
}

static void test_lane_change_safety(void) {
  /* trailing car at 9 (g = 0) with v_j = 5: 0 + 1 >= 5 - 2 fails: no change */
  lane_change_case(9, 5, 0, -1, 0);
  /* trailing car at 7 (g = 2): 2 + 1 >= 3 holds: change */
  lane_change_case(7, 5, 0, -1, 1);
  /* trailing car at 9 with v_j = 4 (5 if it accelerated first in the
   * order): 0 + 1 >= v_j - 2 fails either way */
  lane_change_case(9, 4, 0, -1, 0);
  /* trailing car beyond vmax cells back (cell 4): safe */
  lane_change_case(4, 5, 0, -1, 1);
  /* the cell beside is occupied: no change */
  lane_change_case(-1, 0, 1, -1, 0);
  /* target headway 0 (car at 11 in lane 2) is not larger than dx = 0 */
  lane_change_case(-1, 0, 0, 11, 0);
  /* p_lane = 0: never */
  busca_road_def d = quiet_def(60, 2);
  d.p_lane = 0.0;
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 0, 10, 0);
  add(r, BUSCA_CAR, 0, 11, 0);
  busca_road_step(r);
  CHECK_EQ(lane_of(r, 0), 0);
  busca_road_destroy(r);
}

static void test_lane_change_largest_headway(void) {
  /* three lanes, car in the middle, lane 1 headway 3, lane 3 headway 8 */
  busca_road_def d = quiet_def(60, 3);
  d.bus_fraction = 0.0;
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 1, 10, 4); /* id 0 */
  add(r, BUSCA_CAR, 1, 11, 0); /* dx = 0 */
  add(r, BUSCA_CAR, 0, 14, 0); /* lane 1 headway 3 */
  add(r, BUSCA_CAR, 2, 19, 0); /* lane 3 headway 8 */
  busca_road_step(r);
  CHECK_EQ(lane_of(r, 0), 2);
  CHECK_EQ(cell_of(r, 0), 15);
  busca_road_destroy(r);
}

static void test_buses_never_change_lane(void) {
  busca_road_def d = quiet_def(60, 2);
  busca_road *r = make(d);
  add(r, BUSCA_BUS, 0, 10, 5);
  add(r, BUSCA_CAR, 0, 11, 0);
  busca_road_step(r);
  CHECK_EQ(lane_of(r, 0), 0);
  CHECK_EQ(speed_of(r, 0), 0);
  busca_diag diag;
  CHECK(busca_road_add_vehicle(r, BUSCA_BUS, 1, 30, 0, &diag) == BUSCA_ERR_STATE);
  CHECK(strstr(diag.message, "lane 2") != NULL);
  busca_road_destroy(r);
}

static void test_stop_spacing(void) {
  busca_road_def d = quiet_def(20, 1);
  d.alpha = 1.0;
  d.stop_spacing = 5;
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 0, 10, 0);
  busca_road_step(r); /* spawn happens before the car moves off cell 10 */
  const int64_t *side = busca_road_sidewalk(r);
  for (int x = 0; x < 20; ++x) {
    int expect = (x % 5 == 0) && x != 10;
    CHECK_EQ(side[x] >= 0, expect);
  }
  busca_diag diag;
  CHECK(busca_road_add_passenger(r, 7, 0, &diag) == BUSCA_ERR_STATE);
  /* a bus only stops at stops: bus beside cell 3 passes to the stop at 5 */
  busca_road *b = make(d);
  add(b, BUSCA_BUS, 0, 2, 0);
  busca_road_step(b); /* passengers at 0, 5, 10, 15; p = 3 */
  CHECK_EQ(speed_of(b, 0), 1);
  busca_road_destroy(b);
  busca_road_destroy(r);
}

static void test_spawn_beside_vehicle(void) {
  busca_road_def d = quiet_def(20, 2);
  d.alpha = 1.0;
  busca_road *r = make(d);
  add(r, BUSCA_CAR, 0, 3, 0);
  add(r, BUSCA_CAR, 1, 7, 0);
  busca_road_step(r);
  const int64_t *side = busca_road_sidewalk(r);
  for (int x = 0; x < 20; ++x) CHECK_EQ(side[x] >= 0, x != 3);
  CHECK_EQ(busca_road_last_step(r)->spawned, 19);
  busca_road_destroy(r);
}

/* ---- exact limits -------------------------------------------------------- */

static busca_params quiet_params(double rho, double f_bus, double alpha) {
  busca_params p = busca_params_default();
  p.road.density = rho;
  p.road.bus_fraction = f_bus;
  p.road.alpha = alpha;
  p.road.p_slow = 0.0;
  p.transient = 3000;
  p.steps = 1000;
  busca_diag diag;
  if (busca_params_resolve(&p, &diag) != BUSCA_OK) {
    fprintf(stderr, "resolve: %s\n", diag.message);
    exit(2);
  }
  return p;
}

static void test_nasch_exact(void) {
  double rhos[] = {0.04, 0.1, 0.16, 0.2, 0.3, 0.5, 0.7, 0.9, 0.98};
  for (size_t k = 0; k < sizeof rhos / sizeof rhos[0]; ++k) {
    for (int buses = 0; buses < 2; ++buses) {
      /* f_B = 0, or buses with no passengers (alpha = 0): plain NaSch */
      busca_params p = quiet_params(rhos[k], buses ? 1.0 : 0.0, 0.0);
      p.road.cells = 200;
      busca_observables o;
      busca_diag diag;
      CHECK(busca_run_realisation(&p, 0, NULL, NULL, 0, &o, &diag) == BUSCA_OK);
      double rho = o.density;
      double q = fmin(rho * 5.0, 1.0 - rho);
      if (fabs(o.flow - q) > 1e-12)
        fprintf(stderr, "  rho %g buses %d: flow %.12g expected %.12g\n", rho, buses, o.flow, q);
      CHECK_NEAR(o.flow, q, 1e-12);
    }
  }
}

static void test_bus_stop_go_limit(void) {
  int dwells[] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    busca_params p = quiet_params(0.1, 1.0, 1.0);
    p.road.dwell = dwells[k];
    busca_observables o;
    CHECK(busca_run_realisation(&p, 0, NULL, NULL, 0, &o, NULL) == BUSCA_OK);
    CHECK_NEAR(o.speed, 1.0 / (dwells[k] + 1), 2e-3);
    /* from a standing start at the lowest density too */
    busca_params q = quiet_params(0.02, 1.0, 1.0);
    q.road.dwell = dwells[k];
    busca_state_item items[10];
    for (int b = 0; b < 10; ++b)
      items[b] = (busca_state_item){BUSCA_ITEM_BUS, 0, 50 * b, 0, b + 2};
    busca_state st = {10, items, "inline"};
    CHECK(busca_run_realisation(&q, 0, &st, NULL, 0, &o, NULL) == BUSCA_OK);
    CHECK_NEAR(o.speed, 1.0 / (dwells[k] + 1), 2e-3);
  }
}

/* ---- invariants, agreement, determinism ------------------------------------ */

typedef struct spawn_guard {
  int32_t cells;
  int64_t last_time;
  uint8_t before[4096]; /* lane-1 occupancy before the step */
  int violations;
} spawn_guard;

static busca_status guard_hook(void *user, const busca_road *road, busca_diag *diag) {
  (void)diag;
  spawn_guard *g = user;
  int64_t t = busca_road_time(road);
  const int64_t *side = busca_road_sidewalk(road);
  if (t > 0)
    for (int32_t x = 0; x < g->cells; ++x)
      if (side[x] == t && g->before[x]) g->violations++;
  for (int32_t x = 0; x < g->cells; ++x) g->before[x] = busca_road_vehicle_at(road, 0, x) >= 0;
  g->last_time = t;
  return BUSCA_OK;
}

static void test_invariants(void) {
  busca_rng pick;
  busca_rng_seed(&pick, 7, 0);
  for (int k = 0; k < 120; ++k) {
    busca_params p = busca_params_default();
    p.road.cells = 40 + (int)busca_rng_below(&pick, 300);
    p.road.lanes = 1 + (int)busca_rng_below(&pick, 4);
    p.road.density = 0.02 + 0.96 * busca_rng_uniform(&pick);
    p.road.bus_fraction = busca_rng_uniform(&pick) / p.road.lanes;
    p.road.alpha = pow(10.0, -3.0 * busca_rng_uniform(&pick));
    p.road.stop_spacing = 1 + (int)busca_rng_below(&pick, 6);
    p.road.capacity = (int)busca_rng_below(&pick, 4) * 5;
    p.road.dwell = 1 + (int)busca_rng_below(&pick, 3);
    p.road.p_lane = busca_rng_uniform(&pick) < 0.5 ? 1.0 : 0.5;
    p.road.update = (busca_update)(k % 2);
    p.transient = 100;
    p.steps = 200;
    p.seed = (uint64_t)k;
    busca_diag diag;
    CHECK(busca_params_resolve(&p, &diag) == BUSCA_OK);
    spawn_guard g;
    memset(&g, 0, sizeof g);
    g.cells = p.road.cells;
    busca_run_hooks hooks = {&g, guard_hook};
    busca_observables o;
    busca_status st = busca_run_realisation(&p, 0, NULL, &hooks, 1, &o, &diag);
    if (st != BUSCA_OK) fprintf(stderr, "  realisation %d: %s\n", k, diag.message);
    CHECK(st == BUSCA_OK);
    CHECK_EQ(g.violations, 0);
    CHECK_EQ(o.vehicles, busca_road_def_vehicles(&p.road));
  }
}

/* Same vehicles (index by index), sidewalk and step counts; waits of a
 * step compared as multisets (their order within a step is unspecified).
 * Prints the first difference. */
static int cmp_int32(const void *a, const void *b) {
  int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
  return (x > y) - (x < y);
}

static int same_stats(const busca_step_stats *a, const busca_step_stats *b) {
  if (a->step != b->step || a->moved_bus != b->moved_bus || a->moved_car != b->moved_car ||
      a->spawned != b->spawned || a->boarded != b->boarded ||
      a->bus_crossings != b->bus_crossings || a->full_buses != b->full_buses ||
      a->waiting != b->waiting || a->lane_changes != b->lane_changes)
    return 0;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l)
    if (a->moved[l] != b->moved[l] || a->in_lane[l] != b->in_lane[l]) return 0;
  static int32_t wa[1 << 16], wb[1 << 16];
  if (a->boarded > (1 << 16)) return 0;
  memcpy(wa, a->waits, (size_t)a->boarded * sizeof *wa);
  memcpy(wb, b->waits, (size_t)b->boarded * sizeof *wb);
  qsort(wa, (size_t)a->boarded, sizeof *wa, cmp_int32);
  qsort(wb, (size_t)b->boarded, sizeof *wb, cmp_int32);
  return memcmp(wa, wb, (size_t)a->boarded * sizeof *wa) == 0;
}

static int same_roads(const busca_road *a, const busca_road *b) {
  busca_vehicles va = busca_road_vehicles(a), vb = busca_road_vehicles(b);
  if (va.n != vb.n || va.n_bus != vb.n_bus) return 0;
  for (int32_t i = 0; i < va.n; ++i)
    if (va.id[i] != vb.id[i] || va.kind[i] != vb.kind[i] || va.lane[i] != vb.lane[i] ||
        va.cell[i] != vb.cell[i] || va.speed[i] != vb.speed[i] || va.load[i] != vb.load[i] ||
        va.dwell[i] != vb.dwell[i]) {
      fprintf(stderr, "  vehicle %d: lane %d/%d cell %d/%d speed %d/%d load %d/%d\n", i,
              va.lane[i], vb.lane[i], va.cell[i], vb.cell[i], va.speed[i], vb.speed[i],
              va.load[i], vb.load[i]);
      return 0;
    }
  const int64_t *sa = busca_road_sidewalk(a), *sb = busca_road_sidewalk(b);
  for (int32_t x = 0; x < busca_road_def_of(a)->cells; ++x)
    if (sa[x] != sb[x]) {
      fprintf(stderr, "  sidewalk cell %d: %lld/%lld\n", x, (long long)sa[x], (long long)sb[x]);
      return 0;
    }
  if (!same_stats(busca_road_last_step(a), busca_road_last_step(b))) {
    fprintf(stderr, "  step counts differ\n");
    return 0;
  }
  return 1;
}

/* A random def over every rule parameter (lanes, f_B, alpha, d, c, T_wait,
 * p_l, a_dec, vmax, full_bus, update, p_slow, density, L). */
static busca_road_def random_def(busca_rng *g) {
  busca_road_def d = busca_road_def_default();
  d.lanes = 1 + (int)busca_rng_below(g, 4);
  d.cells = 32 + (int)busca_rng_below(g, busca_rng_below(g, 2) ? 120 : 600);
  d.vmax = (int[]){5, 5, 5, 1, 2, 3, 7, 9, 12}[busca_rng_below(g, 9)];
  d.a_dec = 1 + (int)busca_rng_below(g, 3);
  d.p_slow = (double[]){0.1, 0.0, 0.5, 1.0}[busca_rng_below(g, 4)];
  d.density = 0.02 + 0.9 * busca_rng_uniform(g);
  double fb = (double[]){1.0, 0.0, 0.5, -1.0}[busca_rng_below(g, 4)];
  d.bus_fraction = (fb < 0 ? busca_rng_uniform(g) : fb) / d.lanes;
  d.alpha = (double[]){0.0, 1.0, 0.01, 0.1, 0.3, 0.001}[busca_rng_below(g, 6)];
  d.stop_spacing = busca_rng_below(g, 2) ? 1 : 1 + (int)busca_rng_below(g, 5);
  d.capacity = busca_rng_below(g, 2) ? 0 : 1 + (int)busca_rng_below(g, 10);
  d.dwell = 1 + (int)busca_rng_below(g, 3);
  d.p_lane = (double[]){1.0, 0.5, 0.0}[busca_rng_below(g, 3)];
  d.update = (busca_update)busca_rng_below(g, 2);
  d.full_bus = (busca_full_bus)busca_rng_below(g, 2);
  return d;
}

static void describe(const busca_road_def *d) {
  fprintf(stderr,
          "  L=%d N=%d vmax=%d a_dec=%d p_slow=%g rho=%g f_B=%g alpha=%g d=%d c=%d "
          "T_wait=%d p_l=%g update=%d full_bus=%d\n",
          d->cells, d->lanes, d->vmax, d->a_dec, d->p_slow, d->density, d->bus_fraction,
          d->alpha, d->stop_spacing, d->capacity, d->dwell, d->p_lane, (int)d->update,
          (int)d->full_bus);
}

/* Every kernel against the reference: the same trajectories, sidewalk and
 * step counts, step by step, for many random defs (and the invariants). */
static void test_kernels_agree(void) {
  busca_rng g;
  busca_rng_seed(&g, 2024, 8);
  int compared = 0;
  for (int c = 0; c < 520; ++c) {
    busca_road_def d = random_def(&g);
    if (c >= 400) { /* the specialised loops: unlimited buses, p_l = 1, several lanes */
      d.lanes = 2 + (int)busca_rng_below(&g, 3);
      d.p_lane = 1.0;
      d.capacity = 0;
      d.dwell = 1;
      d.vmax = (int[]){5, 5, 3, 7}[c % 4];
      d.bus_fraction = (double[]){0.0, 1.0, 0.5}[c % 3] / d.lanes;
    }
    busca_kernel kernels[8];
    int nk = kernels_for(d, kernels);
    busca_road *ref = make(d);
    CHECK(busca_road_force_kernel(ref, BUSCA_KERNEL_REFERENCE, NULL) == BUSCA_OK);
    busca_road_seed(ref, 99, (uint64_t)c);
    CHECK(busca_road_place_random(ref, NULL) == BUSCA_OK);
    for (int k = 1; k < nk; ++k) {
      busca_road *a = make(d);
      CHECK(busca_road_force_kernel(a, kernels[k], NULL) == BUSCA_OK);
      busca_road_seed(a, 99, (uint64_t)c);
      CHECK(busca_road_place_random(a, NULL) == BUSCA_OK);
      busca_road_seed(ref, 99, (uint64_t)c);
      CHECK(busca_road_place_random(ref, NULL) == BUSCA_OK);
      int agree = 1, t;
      busca_diag diag;
      for (t = 0; t < 300 && agree; ++t) {
        busca_road_step(ref);
        busca_road_step(a);
        agree = same_roads(ref, a) && busca_road_check(a, &diag) == BUSCA_OK;
      }
      if (!agree) {
        fprintf(stderr, "  case %d, kernel %d differs from the reference at step %d\n", c,
                (int)kernels[k], t);
        describe(&d);
      }
      CHECK(agree);
      compared++;
      busca_road_destroy(a);
    }
    busca_road_destroy(ref);
  }
  CHECK(compared >= 400);
}

/* The lanes kernel against the reference on multi-lane roads only (2-4
 * lanes), every rule parameter drawn (f_B, alpha, d, c, T_wait, p_l, a_dec,
 * vmax, full_bus, p_slow, density up to jammed, both updates), L down to the
 * kernel's minimum (the byte maps' mirrors overlap there); the kernel's
 * phase 3 (candidates in rank order, the trailing vehicle's speed by rank)
 * must give the reference's rows step by step. Every fourth road switches
 * between the two kernels every few steps (the lanes kernel keeps its own
 * records and uses occ as scratch). */
/* The def's road takes the lanes kernel's vector path when the CPU has it
 * (busca_step_lanes.c's condition). */
static int lanes_vector_covers(const busca_road_def *d) {
  return d->lanes == 2 && d->update == BUSCA_UPDATE_PARALLEL && d->p_lane >= 1.0 &&
         d->vmax <= 7 && d->capacity == 0 && d->dwell <= 1;
}

/* The lanes kernel against the reference on both of its paths (scalar and,
 * when the CPU has it, AVX-512: forced through busca_road_force_isa), on
 * 360 random roads of 2-4 lanes, every rule parameter drawn; a third of
 * them made what the vector path covers. Some cases switch kernels (and
 * paths) every few steps. */
static void test_lanes_agree(void) {
  busca_rng g;
  busca_rng_seed(&g, 31337, 3);
  int compared = 0, vector_runs = 0, vector_best = 0;
  for (int c = 0; c < 360; ++c) {
    busca_road_def d = random_def(&g);
    d.lanes = 2 + (int)busca_rng_below(&g, 3);
    if (c % 3 == 0) d.lanes = 2; /* the two-lane loops */
    if (c % 5 == 0) d.density = 0.5 + 0.45 * busca_rng_uniform(&g);
    if (c % 7 == 0) d.cells = 32 + (int)busca_rng_below(&g, 40);
    if (c % 2 == 0) d.p_lane = 1.0;
    d.bus_fraction = (double[]){0.0, 1.0, 0.5, 0.25, -1.0}[busca_rng_below(&g, 5)];
    if (d.bus_fraction < 0) d.bus_fraction = busca_rng_uniform(&g);
    d.bus_fraction /= d.lanes;
    if (c % 3 == 1) { /* what the vector path covers */
      d.lanes = 2;
      d.update = BUSCA_UPDATE_PARALLEL;
      d.p_lane = 1.0;
      if (d.vmax > 7) d.vmax = 1 + (int)busca_rng_below(&g, 7);
      d.capacity = 0;
      d.dwell = 1;
      if (d.bus_fraction > 0.5) d.bus_fraction = 0.5;
    }
    for (int isa = BUSCA_ISA_SCALAR; isa <= BUSCA_ISA_AVX512; isa += BUSCA_ISA_AVX512) {
      busca_road *ref = make(d), *a = make(d);
      CHECK(busca_road_force_kernel(ref, BUSCA_KERNEL_REFERENCE, NULL) == BUSCA_OK);
      CHECK(busca_road_force_kernel(a, BUSCA_KERNEL_LANES, NULL) == BUSCA_OK);
      if (busca_road_force_isa(a, (busca_isa)isa, NULL) != BUSCA_OK) {
        CHECK(isa != BUSCA_ISA_SCALAR);
        busca_road_destroy(a);
        busca_road_destroy(ref);
        continue;
      }
      int vector = isa != BUSCA_ISA_SCALAR && lanes_vector_covers(&d);
      vector_runs += vector;
      if (vector) vector_best = 1;
      busca_road_seed(ref, 5, (uint64_t)c);
      busca_road_seed(a, 5, (uint64_t)c);
      CHECK(busca_road_place_random(ref, NULL) == BUSCA_OK);
      CHECK(busca_road_place_random(a, NULL) == BUSCA_OK);
      int switching = c % 4 == 3, agree = 1, t;
      busca_diag diag;
      for (t = 0; t < 250 && agree; ++t) {
        if (switching && t % 7 == 0)
          CHECK(busca_road_force_kernel(a, (t / 7) % 2 ? BUSCA_KERNEL_REFERENCE : BUSCA_KERNEL_LANES,
                                        NULL) == BUSCA_OK);
        if (switching && isa != BUSCA_ISA_SCALAR && t % 5 == 0)
          CHECK(busca_road_force_isa(a, (t / 5) % 2 ? BUSCA_ISA_SCALAR : (busca_isa)isa, NULL) ==
                BUSCA_OK);
        busca_road_step(ref);
        busca_road_step(a);
        agree = same_roads(ref, a) && busca_road_check(a, &diag) == BUSCA_OK;
      }
      if (!agree) {
        fprintf(stderr, "  case %d (%s path): the lanes kernel differs from the reference at step %d\n",
                c, busca_isa_name((busca_isa)isa), t);
        describe(&d);
      }
      CHECK(agree);
      compared++;
      busca_road_destroy(a);
      busca_road_destroy(ref);
    }
  }
  CHECK(compared >= 360);
  /* a third of the cases, when the CPU has the path */
  if (vector_best) CHECK(vector_runs >= 120);
  fprintf(stderr, "  lanes_agree: %d runs, %d on the vector path\n", compared, vector_runs);
}

/* A random def that the batch's vector kernel covers (one lane, parallel
 * update, vmax <= 12), with every other rule parameter drawn. */
static busca_road_def random_lockstep_def(busca_rng *g) {
  busca_road_def d = random_def(g);
  d.lanes = 1;
  d.update = BUSCA_UPDATE_PARALLEL;
  d.bus_fraction = (double[]){1.0, 1.0, 0.0, 0.5, -1.0}[busca_rng_below(g, 5)];
  if (d.bus_fraction < 0) d.bus_fraction = busca_rng_uniform(g);
  if (d.vmax > 12) d.vmax = 12;
  if (d.cells <= 2 * d.vmax) d.cells = 2 * d.vmax + 1 + (int)busca_rng_below(g, 50);
  return d;
}

/* Members of a batch of def d with K members against roads stepped alone
 * with the same streams, on every path the CPU offers (scalar, AVX2,
 * AVX-512: forced through the testing hook, so a CPU without AVX-512 is
 * covered too). Counts the runs that took a vector path. */
static void batch_agrees(const busca_road_def *dp, int32_t K, int c, int *vector_cases) {
  const busca_road_def d = *dp;
  busca_isa best = busca_isa_detect();
  for (int isa = BUSCA_ISA_SCALAR; isa <= (int)best; ++isa) {
    busca_diag diag;
    busca_batch *b = busca_batch_create(&d, K, &diag);
    CHECK(b != NULL);
    if (!b) continue;
    CHECK_OK(busca_batch_force_isa(b, (busca_isa)isa, &diag), &diag);
    *vector_cases += busca_batch_isa(b) != BUSCA_ISA_SCALAR;
    busca_batch_seed(b, 5, 100);
    CHECK_OK(busca_batch_place_random(b, &diag), &diag);
    busca_road **alone = calloc((size_t)K, sizeof *alone);
    for (int32_t k = 0; k < K; ++k) {
      alone[k] = make(d);
      busca_road_seed(alone[k], 5, 100 + (uint64_t)k);
      CHECK(busca_road_place_random(alone[k], NULL) == BUSCA_OK);
    }
    int agree = 1, t;
    for (t = 0; t < 160 && agree; ++t) {
      busca_batch_step(b);
      for (int32_t k = 0; k < K; ++k) {
        busca_road_step(alone[k]);
        /* every 7th step through the views (sync), else the counts only */
        int same = t % 7 == 3 ? same_roads(busca_batch_member(b, k), alone[k])
                              : same_stats(busca_batch_last_step(b, k),
                                           busca_road_last_step(alone[k]));
        if (!same) {
          fprintf(stderr, "  case %d (%s, K=%d): member %d differs at step %d\n", c,
                  busca_isa_name((busca_isa)isa), K, k, t + 1);
          describe(&d);
          agree = 0;
          break;
        }
      }
    }
    for (int32_t k = 0; agree && k < K; ++k) agree = same_roads(busca_batch_member(b, k), alone[k]);
    CHECK(agree);
    for (int32_t k = 0; k < K; ++k) busca_road_destroy(alone[k]);
    free(alone);
    busca_batch_destroy(b);
  }
}

/* batch_agrees for random defs, batch sizes with full groups and members
 * left over, and defs outside the vector kernel (several lanes,
 * sequential) that take the scalar path. */
static void test_batch_agree(void) {
  busca_rng g;
  busca_rng_seed(&g, 77, 1);
  const int32_t sizes[] = {16, 17, 35, 3};
  int vector_cases = 0;
  int cases = getenv("BUSCA_TEST_CASES") ? atoi(getenv("BUSCA_TEST_CASES")) : 90;
  for (int c = 0; c < cases; ++c) {
    busca_road_def d = c % 10 == 9 ? random_def(&g) : random_lockstep_def(&g);
    batch_agrees(&d, sizes[c % 4], c, &vector_cases);
  }
  if (busca_isa_detect() != BUSCA_ISA_SCALAR) CHECK(vector_cases >= 60);
}

/* The vector kernel's loop for buses only without capacity or dwell
 * (passengers beside a vehicle listed, not cleared before the rows; the
 * look-ahead masked by the vehicles' cells): many alpha, d, vmax, a_dec,
 * p_slow, densities up to jams, and rings down to 2 vmax + 1 cells. */
static void test_batch_agree_buses(void) {
  busca_rng g;
  busca_rng_seed(&g, 78, 2);
  int vector_cases = 0;
  int cases = getenv("BUSCA_TEST_CASES") ? atoi(getenv("BUSCA_TEST_CASES")) : 40;
  for (int c = 0; c < cases; ++c) {
    busca_road_def d = random_lockstep_def(&g);
    d.bus_fraction = 1.0;
    d.capacity = 0;
    d.dwell = 1;
    d.alpha = (double[]){0.01, 0.1, 0.3, 0.001, 0.6}[busca_rng_below(&g, 5)];
    if (c % 3 == 0) d.cells = 2 * d.vmax + 1 + (int)busca_rng_below(&g, 40);
    if (c % 4 == 1) d.density = 0.6 + 0.35 * busca_rng_uniform(&g);
    batch_agrees(&d, c % 2 ? 16 : 32, c, &vector_cases);
  }
  if (busca_isa_detect() != BUSCA_ISA_SCALAR) CHECK(vector_cases >= cases);
}

/* The same for the other loops with passengers (mixed traffic, cars only,
 * capacity, T_wait > 1, the authors' full-bus rule), where a passenger may
 * stay beside a vehicle: withdrawn candidates told apart by pb. */
static void test_batch_agree_passengers(void) {
  busca_rng g;
  busca_rng_seed(&g, 79, 3);
  int vector_cases = 0;
  int cases = getenv("BUSCA_TEST_CASES") ? atoi(getenv("BUSCA_TEST_CASES")) : 40;
  for (int c = 0; c < cases; ++c) {
    busca_road_def d = random_lockstep_def(&g);
    d.bus_fraction = (double[]){0.5, 0.0, 1.0, 0.2}[c % 4];
    d.alpha = (double[]){0.01, 0.1, 0.3, 1.0, 0.001}[busca_rng_below(&g, 5)];
    if (c % 4 == 2 && d.capacity == 0 && d.dwell == 1) d.capacity = 1 + (int)busca_rng_below(&g, 4);
    if (c % 3 == 0) d.cells = 2 * d.vmax + 1 + (int)busca_rng_below(&g, 40);
    if (c % 5 == 1) d.density = 0.6 + 0.35 * busca_rng_uniform(&g);
    batch_agrees(&d, 16, c, &vector_cases);
  }
  if (busca_isa_detect() != BUSCA_ISA_SCALAR) CHECK(vector_cases >= cases);
}

/* busca_run_trials: rows identical, bit for bit, to busca_run_realisation
 * of each trial (the batch with members left over, or trial by trial). */
static busca_status count_hook(void *user, const busca_road *road, busca_diag *diag) {
  (void)road;
  (void)diag;
  ++*(int64_t *)user;
  return BUSCA_OK;
}

static void test_trials_rows(void) {
  busca_rng g;
  busca_rng_seed(&g, 3, 3);
  for (int c = 0; c < 12; ++c) {
    busca_params p = busca_params_default();
    p.road = c % 4 == 3 ? random_def(&g) : random_lockstep_def(&g);
    p.road.cells = 60 + (int)busca_rng_below(&g, 400);
    if (p.road.cells <= 2 * p.road.vmax) p.road.cells = 2 * p.road.vmax + 1;
    if (p.road.bus_fraction * p.road.lanes > 1) p.road.bus_fraction = 1.0 / p.road.lanes;
    p.transient = 50;
    p.steps = 150;
    p.seed = 11 + (uint64_t)c;
    busca_diag diag;
    CHECK_OK(busca_params_resolve(&p, &diag), &diag);
    enum { K = 19, T0 = 4 };
    busca_observables rows[K], alone;
    int32_t done = -1;
    CHECK_OK(busca_run_trials(&p, T0, K, NULL, NULL, 0, rows, &done, &diag), &diag);
    CHECK_EQ(done, K);
    for (int j = 0; j < K; ++j) {
      CHECK_OK(busca_run_realisation(&p, T0 + j, NULL, NULL, 0, &alone, &diag), &diag);
      if (memcmp(&rows[j], &alone, sizeof alone) != 0) {
        fprintf(stderr, "  case %d trial %d: row differs (flow %.17g / %.17g)\n", c, T0 + j,
                rows[j].flow, alone.flow);
        describe(&p.road);
      }
      CHECK(memcmp(&rows[j], &alone, sizeof alone) == 0);
    }
    /* hooks observe trial t0 (run alone), the others still in a batch */
    int64_t calls = 0;
    busca_run_hooks hooks = {&calls, count_hook};
    busca_observables again[K];
    CHECK_OK(busca_run_trials(&p, T0, K, NULL, &hooks, 0, again, &done, &diag), &diag);
    CHECK_EQ(calls, p.transient + p.steps + 1);
    CHECK(memcmp(again, rows, sizeof rows) == 0);
  }
  busca_params p = busca_params_default();
  busca_diag diag;
  CHECK(busca_params_resolve(&p, &diag) == BUSCA_OK);
  busca_observables one[1];
  int32_t done = -1;
  CHECK(busca_run_trials(&p, 0, BUSCA_RUN_BATCH_MAX + 1, NULL, NULL, 0, one, &done, &diag) ==
        BUSCA_ERR_RANGE);
  CHECK_EQ(done, 0);
}

static void test_determinism(void) {
  busca_params p = busca_params_default();
  p.road.lanes = 2;
  p.road.bus_fraction = 0.5;
  p.road.density = 0.3;
  p.road.alpha = 0.1;
  p.transient = 200;
  p.steps = 300;
  CHECK(busca_params_resolve(&p, NULL) == BUSCA_OK);
  busca_observables a, b, c;
  CHECK(busca_run_realisation(&p, 3, NULL, NULL, 0, &a, NULL) == BUSCA_OK);
  CHECK(busca_run_realisation(&p, 3, NULL, NULL, 0, &b, NULL) == BUSCA_OK);
  CHECK(busca_run_realisation(&p, 4, NULL, NULL, 0, &c, NULL) == BUSCA_OK);
  CHECK(memcmp(&a, &b, sizeof a) == 0);
  CHECK(a.flow != c.flow || a.boarded != c.boarded);
}

/* ---- parameters, measurement ---------------------------------------------- */

static void test_floor_guard(void) {
  CHECK_EQ(busca_floor_guarded(0.57 * 100), 57);
  CHECK_EQ(busca_floor_guarded(0.29 * 100), 29);
  CHECK_EQ(busca_floor_guarded(56.5), 56);
  busca_road_def d = busca_road_def_default();
  d.cells = 100;
  d.density = 0.57;
  CHECK_EQ(busca_road_def_vehicles(&d), 57);
  d.bus_fraction = 0.7;
  CHECK_EQ(busca_road_def_buses(&d), 39); /* floor(57 * 0.7 = 39.9) */
}

static void expect_param_error(const char *key, const char *value, const char *needle) {
  busca_params p = busca_params_default();
  busca_diag diag;
  busca_diag_clear(&diag);
  CHECK(busca_params_set(&p, key, value, &diag) != BUSCA_OK);
  if (!strstr(diag.message, needle))
    fprintf(stderr, "  message '%s' lacks '%s'\n", diag.message, needle);
  CHECK(strstr(diag.message, needle) != NULL);
}

static void test_bad_parameters(void) {
  expect_param_error("density", "0", "(0, 1]");
  expect_param_error("density", "1.5", "'1.5'");
  expect_param_error("alpha", "-0.1", "[0, 1]");
  expect_param_error("stop_spacing", "0", "stop_spacing");
  expect_param_error("dwell", "0", "dwell");
  expect_param_error("lanes", "5", "[1, 4]");
  expect_param_error("cells", "12x", "cells");
  expect_param_error("update", "random", "parallel or sequential");
  expect_param_error("nonsense", "1", "unknown parameter 'nonsense'");
  busca_params p = busca_params_default();
  busca_diag diag;
  CHECK(busca_params_set(&p, "--lanes", "2", &diag) == BUSCA_OK);
  CHECK(busca_params_set(&p, "bus_fraction", "0.6", &diag) == BUSCA_OK);
  CHECK(busca_params_resolve(&p, &diag) != BUSCA_OK);
  CHECK(strstr(diag.message, "1/2") != NULL);
  p = busca_params_default();
  CHECK(busca_params_set(&p, "alpha", "0.1", &diag) == BUSCA_OK);
  CHECK(busca_params_set(&p, "arrivals", "2", &diag) == BUSCA_OK);
  CHECK(busca_params_resolve(&p, &diag) != BUSCA_OK);
  CHECK(strstr(diag.message, "both") != NULL);
}

static void test_arrivals(void) {
  busca_params p = busca_params_default();
  busca_diag diag;
  CHECK(busca_params_set(&p, "cells", "5120", &diag) == BUSCA_OK);
  CHECK(busca_params_set(&p, "arrivals", "2", &diag) == BUSCA_OK);
  CHECK(busca_params_set(&p, "stop_spacing", "256", &diag) == BUSCA_OK);
  CHECK(busca_params_resolve(&p, &diag) == BUSCA_OK);
  CHECK(p.road.alpha == 0.1);
  busca_params q = busca_params_default();
  CHECK(busca_params_resolve(&q, &diag) == BUSCA_OK);
  CHECK(q.road.alpha == 0.01);
  CHECK_NEAR(q.arrivals, 5.0, 1e-12);
  char buf[64];
  CHECK(busca_params_set(&q, "capacity", "inf", &diag) == BUSCA_OK);
  busca_params_format(&q, busca_params_find("capacity"), buf, sizeof buf);
  CHECK(!strcmp(buf, "inf"));
  busca_params_format(&q, busca_params_find("p_slow"), buf, sizeof buf);
  CHECK(!strcmp(buf, "0.1"));
}

static void test_quantiles(void) {
  int64_t h[5] = {0, 1, 1, 1, 1}; /* values 1, 2, 3, 4 */
  CHECK_NEAR(busca_histogram_quantile(h, 5, 0.5), 2.5, 1e-12);
  CHECK_NEAR(busca_histogram_quantile(h, 5, 0.25), 1.75, 1e-12);
  CHECK_NEAR(busca_histogram_quantile(h, 5, 0.75), 3.25, 1e-12);
  int64_t one[3] = {0, 0, 7};
  CHECK_NEAR(busca_histogram_quantile(one, 3, 0.25), 2.0, 1e-12);
  int64_t none[2] = {0, 0};
  CHECK(isnan(busca_histogram_quantile(none, 2, 0.5)));
}

static void test_measure_flow_and_headways(void) {
  /* 10 buses evenly spaced on 100 cells at speed 5, no passengers, no
   * slowdown: flow 0.5, a bus crosses cell 0 every 2 steps: CV 0. */
  busca_params p = quiet_params(0.1, 1.0, 0.0);
  p.road.cells = 100;
  p.transient = 10;
  p.steps = 100;
  busca_state_item items[10];
  for (int b = 0; b < 10; ++b) items[b] = (busca_state_item){BUSCA_ITEM_BUS, 0, 10 * b, 5, 0};
  busca_state st = {10, items, NULL};
  busca_observables o;
  CHECK(busca_run_realisation(&p, 0, &st, NULL, 1, &o, NULL) == BUSCA_OK);
  CHECK_NEAR(o.flow, 0.5, 1e-12);
  CHECK_NEAR(o.speed_bus, 5.0, 1e-12);
  CHECK(isnan(o.speed_car));
  CHECK_NEAR(o.headway_mean, 2.0, 1e-12);
  CHECK_NEAR(o.headway_cv, 0.0, 1e-12);
  CHECK_EQ(o.bus_headways, 49);
}

typedef struct cap_watch {
  int32_t buses;
  int64_t first_full;
} cap_watch;

static busca_status cap_hook(void *user, const busca_road *road, busca_diag *diag) {
  (void)diag;
  cap_watch *w = user;
  if (w->first_full < 0 && busca_road_time(road) > 0 &&
      busca_road_last_step(road)->full_buses == w->buses)
    w->first_full = busca_road_time(road);
  return BUSCA_OK;
}

static void test_t_cap(void) {
  busca_params p = busca_params_default();
  p.road.density = 0.1;
  p.road.alpha = 0.1;
  p.road.capacity = 10;
  p.transient = 100;
  p.steps = 2000;
  CHECK(busca_params_resolve(&p, NULL) == BUSCA_OK);
  cap_watch w = {(int32_t)busca_road_def_buses(&p.road), -1};
  busca_run_hooks hooks = {&w, cap_hook};
  busca_observables o;
  CHECK(busca_run_realisation(&p, 0, NULL, &hooks, 0, &o, NULL) == BUSCA_OK);
  CHECK(o.t_cap > 0);
  CHECK_EQ(o.t_cap, w.first_full);
  CHECK_EQ(o.full_buses, o.buses);
  p.road.capacity = 0;
  CHECK(busca_run_realisation(&p, 0, NULL, NULL, 0, &o, NULL) == BUSCA_OK);
  CHECK_EQ(o.t_cap, -1);
}

static void test_state_errors(void) {
  busca_road *r = make(quiet_def(20, 2));
  busca_state_item items[2] = {{BUSCA_ITEM_CAR, 0, 5, 0, 2}, {BUSCA_ITEM_BUS, 0, 5, 0, 3}};
  busca_state st = {2, items, "s.csv"};
  busca_diag diag;
  CHECK(busca_state_apply(&st, r, &diag) == BUSCA_ERR_STATE);
  CHECK(strstr(diag.message, "s.csv:3: two vehicles in lane 1 cell 5") != NULL);
  CHECK_EQ(diag.line, 3);
  items[1] = (busca_state_item){BUSCA_ITEM_BUS, 1, 6, 0, 3};
  CHECK(busca_state_apply(&st, r, &diag) == BUSCA_ERR_STATE);
  CHECK(strstr(diag.message, "bus in lane 2") != NULL);
  items[1] = (busca_state_item){BUSCA_ITEM_CAR, 0, 25, 0, 4};
  CHECK(busca_state_apply(&st, r, &diag) == BUSCA_ERR_RANGE);
  CHECK(strstr(diag.message, "s.csv:4") != NULL);
  busca_road_destroy(r);
}

/* Geometric spawning gaps: the guided table search gives exactly the count
 * of table entries above u (checked against a linear count for the same u),
 * and the draws have the geometric mean (1-p)/p; the 64-lane slowdown
 * masks are Bernoulli(p). */
static void test_geometric_draws(void) {
  const double ps[] = {1e-4, 1e-3, 0.01, 0.1, 0.3, 0.5, 0.9, 0.999};
  for (size_t c = 0; c < sizeof ps / sizeof ps[0]; ++c) {
    static busca_geometric g;
    busca_geometric_init(&g, ps[c]);
    busca_rng rng, copy;
    busca_rng_seed(&rng, 11, c);
    for (int t = 0; t < 100000; ++t) {
      copy = rng;
      int64_t got = busca_geometric_draw(&g, &rng, 256);
      /* reference: the first uniform decides the first block */
      double u = busca_rng_uniform(&copy);
      int64_t want = 0;
      if (u < g.pow_q[BUSCA_GEOMETRIC_BLOCK - 1]) {
        want = -1; /* no success in the block: capped at 256 */
      } else {
        while (want < BUSCA_GEOMETRIC_BLOCK && g.pow_q[want] > u) ++want;
      }
      if (want < 0) want = 256;
      if (got != want) {
        CHECK_EQ(got, want);
        break;
      }
    }
    /* uncapped mean over many draws */
    double sum = 0.0, sum2 = 0.0;
    const int draws = 200000;
    for (int t = 0; t < draws; ++t) {
      double k = (double)busca_geometric_draw(&g, &rng, INT64_MAX / 2);
      sum += k;
      sum2 += k * k;
    }
    double mean = sum / draws, var = sum2 / draws - mean * mean;
    double want_mean = (1.0 - ps[c]) / ps[c];
    CHECK_NEAR(mean, want_mean, 5.0 * sqrt(var / draws) + 1e-9);
    /* slowdown masks: 64 Bernoulli(p) bits per word */
    uint64_t thr = (uint64_t)(ps[c] * 18446744073709551616.0);
    int64_t ones = 0;
    const int words = 20000;
    for (int t = 0; t < words; ++t) ones += __builtin_popcountll(busca_rng_bernoulli_mask(&rng, thr));
    double n_bits = 64.0 * words, frac = (double)ones / n_bits;
    CHECK_NEAR(frac, ps[c], 5.0 * sqrt(ps[c] * (1.0 - ps[c]) / n_bits));
  }
}

static const check_case cases[] = {
    {"acceleration", test_acceleration},
    {"car_deceleration", test_car_deceleration},
    {"bus_loading", test_bus_loading},
    {"bus_case_too_fast", test_bus_case_too_fast},
    {"bus_case_brake_early", test_bus_case_brake_early},
    {"bus_case_otherwise", test_bus_case_otherwise},
    {"capacity", test_capacity},
    {"full_bus", test_full_bus},
    {"dwell", test_dwell},
    {"lane_change_no_slowdown", test_lane_change_and_no_slowdown},
    {"lane_change_safety", test_lane_change_safety},
    {"lane_change_largest_headway", test_lane_change_largest_headway},
    {"buses_stay_in_lane_1", test_buses_never_change_lane},
    {"stop_spacing", test_stop_spacing},
    {"spawn_beside_vehicle", test_spawn_beside_vehicle},
    {"nasch_exact", test_nasch_exact},
    {"bus_stop_go_limit", test_bus_stop_go_limit},
    {"invariants", test_invariants},
    {"kernels_agree", test_kernels_agree},
    {"lanes_agree", test_lanes_agree},
    {"batch_agree", test_batch_agree},
    {"batch_agree_buses", test_batch_agree_buses},
    {"batch_agree_passengers", test_batch_agree_passengers},
    {"trials_rows", test_trials_rows},
    {"determinism", test_determinism},
    {"floor_guard", test_floor_guard},
    {"bad_parameters", test_bad_parameters},
    {"arrivals", test_arrivals},
    {"quantiles", test_quantiles},
    {"flow_and_headways", test_measure_flow_and_headways},
    {"t_cap", test_t_cap},
    {"state_errors", test_state_errors},
    {"geometric_draws", test_geometric_draws},
};

int main(int argc, char **argv) {
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
