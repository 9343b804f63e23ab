/* test_observe.c - the one observation path (busca_observe.h): the table of
 * observables, the accumulator on hand-made records, and the CA's
 * measurement as records (the same numbers, bit for bit, as
 * busca_run_realisation). Run as `test_observe CASE`; one ctest entry per
 * case (tests/unit/observe_cases.cmake). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_csv.h"
#include "busca_measure.h"
#include "busca_observe.h"
#include "busca_params.h"
#include "busca_run.h"
#include "../check.h"

/* Two observables structs are the same: integers equal, doubles bit for
 * bit (NaN = NaN). */
static int same_obs(const busca_observables *a, const busca_observables *b) {
  size_t n = 0;
  const busca_obs_info *t = busca_obs_table(&n);
  int ok = 1;
  for (size_t i = 0; i < n; ++i) {
    if (t[i].type == BUSCA_OBS_INT) {
      if (busca_obs_int(&t[i], a) != busca_obs_int(&t[i], b)) {
        fprintf(stderr, "%s: %lld vs %lld\n", t[i].column, (long long)busca_obs_int(&t[i], a),
                (long long)busca_obs_int(&t[i], b));
        ok = 0;
      }
    } else {
      double x = busca_obs_double(&t[i], a, 4), y = busca_obs_double(&t[i], b, 4);
      if (!(x == y || (isnan(x) && isnan(y)))) {
        fprintf(stderr, "%s: %.17g vs %.17g\n", t[i].column, x, y);
        ok = 0;
      }
    }
  }
  return ok;
}

static void test_table(void) {
  size_t n = 0;
  const busca_obs_info *t = busca_obs_table(&n);
  CHECK(n > 20);
  for (size_t i = 0; i < n; ++i) {
    CHECK(t[i].column && t[i].unit && t[i].help && t[i].help[0]);
    CHECK(busca_obs_find(t[i].column) == &t[i]); /* unique names */
    CHECK(t[i].type == BUSCA_OBS_INT || t[i].type == BUSCA_OBS_DOUBLE);
    CHECK(t[i].offset + 8 <= sizeof(busca_observables));
    CHECK(t[i].div != 0);
  }
  CHECK(busca_obs_find("no_such_column") == NULL);
  /* the CSV's observable header is the table, in order */
  char h[2048];
  busca_csv_obs_header_format(h, sizeof h);
  const char *p = h;
  for (size_t i = 0; i < n; ++i) {
    size_t len = strlen(t[i].column);
    CHECK(!strncmp(p, t[i].column, len) && (p[len] == ',' || p[len] == '\0'));
    p += len + (p[len] == ',');
  }
  CHECK(*p == '\0');
  /* a unit column is its base column converted */
  busca_observables o;
  memset(&o, 0, sizeof o);
  o.wait_mean = 12;
  o.speed = 3;
  CHECK(busca_obs_double(busca_obs_find("wait_mean_min"), &o, 1) == 12 * 1.65 / 60);
  CHECK(busca_obs_double(busca_obs_find("speed_ms"), &o, 1) == 3 * 5.5 / 1.65);
  o.flow_lane[1] = 0.25;
  CHECK(isnan(busca_obs_double(busca_obs_find("flow_lane2"), &o, 1)));
  CHECK(busca_obs_double(busca_obs_find("flow_lane2"), &o, 2) == 0.25);
  o.t_cap = -7;
  CHECK(busca_obs_int(busca_obs_find("t_cap"), &o) == -1);
}

/* A record of n vehicles (nb buses) on one lane, each moving v. */
static busca_step_record rec(int64_t step, int n, int nb, double v) {
  busca_step_record r;
  busca_step_record_clear(&r);
  r.step = step;
  r.vehicles = n;
  r.buses = nb;
  r.cars = n - nb;
  r.rate_lane[0] = n * v;
  r.rate_bus = nb * v;
  r.rate_car = (n - nb) * v;
  r.load_count = nb;
  return r;
}

static void test_window(void) {
  busca_diag d;
  busca_obs_acc *a = busca_obs_acc_create(100, 1, 3, 4, 10, 0, &d);
  CHECK(a);
  if (!a) return;
  int32_t waits[3] = {2, 5, 9};
  for (int64_t t = 1; t <= 6; ++t) {
    busca_step_record r = rec(t, 10, 4, (double)t);
    r.spawned = 1;
    r.boarded = t == 3 ? 3 : 0;
    r.waits = waits;
    r.crossings = 1;
    r.waiting = (int32_t)t;
    r.full_buses = t >= 2 ? 4 : 0; /* all full from step 2: t_cap counts outside the window */
    r.load_sum = 4 * t;
    busca_obs_acc_add(a, &r);
    if (t == 4) {
      busca_observables o;
      busca_obs_acc_result(a, &o);
      CHECK_EQ(o.vehicles, 10);
      CHECK_EQ(o.buses, 4);
      CHECK(o.density == 0.1);
      CHECK(o.flow == (30.0 + 40.0) / (2 * 100)); /* steps 3 and 4 */
      CHECK(o.speed == 3.5 && o.speed_bus == 3.5 && o.speed_car == 3.5);
      CHECK_EQ(o.spawned, 2);
      CHECK_EQ(o.boarded, 3);
      CHECK(o.wait_mean == 16.0 / 3 && o.wait_median == 5 && o.wait_max == 9);
      CHECK_EQ(o.still_waiting, 4);
      CHECK_EQ(o.full_buses, 4);
      CHECK_EQ(o.t_cap, 2);
      CHECK_EQ(o.bus_headways, 1); /* crossings at 3 and 4 */
      CHECK(o.headway_mean == 1);
      CHECK(o.load_bus == 3.5);
    }
  }
  busca_observables o;
  busca_obs_acc_result(a, &o);
  CHECK_EQ(o.still_waiting, 4); /* steps past the window do not count */
  CHECK(o.flow == 0.35);
  /* what a source cannot know is missing */
  busca_obs_acc_reset(a, 1, 10);
  busca_step_record r = rec(1, 10, 4, 1);
  r.unknown = BUSCA_REC_NO_PASSENGERS | BUSCA_REC_NO_FULL | BUSCA_REC_NO_HEADWAYS |
              BUSCA_REC_NO_LANE_CHANGES | BUSCA_REC_NO_LOADS;
  busca_obs_acc_add(a, &r);
  busca_obs_acc_result(a, &o);
  CHECK(o.boarded == -1 && o.spawned == -1 && o.still_waiting == -1 && o.wait_max == -1);
  CHECK(isnan(o.wait_mean) && o.full_buses == -1 && o.t_cap == -1);
  CHECK(o.bus_headways == -1 && isnan(o.headway_mean) && o.lane_changes == -1);
  CHECK(isnan(o.load_bus));
  CHECK(o.flow == 0.1);
  busca_obs_acc_destroy(a);
}

/* List mode (one-step windows) gives the histogram's wait statistics. */
static void test_wait_list(void) {
  busca_diag d;
  busca_obs_acc *h = busca_obs_acc_create(50, 1, 1, 1, 40, 0, &d);
  busca_obs_acc *l = busca_obs_acc_create(50, 1, 1, 1, 0, 2, &d);
  CHECK(h && l);
  if (!h || !l) return;
  int32_t waits[7] = {9, 1, 30, 4, 4, 17, 0};
  busca_step_record r = rec(1, 5, 5, 2);
  r.boarded = 7;
  r.waits = waits;
  CHECK(busca_obs_acc_reserve(l, 7, &d) == BUSCA_OK);
  busca_obs_acc_add(h, &r);
  busca_obs_acc_add(l, &r);
  busca_observables a, b;
  busca_obs_acc_result(h, &a);
  busca_obs_acc_result(l, &b);
  CHECK(same_obs(&a, &b));
  CHECK(a.wait_q1 == 2.5 && a.wait_q3 == 13);
  busca_obs_acc_reset(l, 2, 2);
  busca_obs_acc_result(l, &b);
  CHECK(isnan(b.wait_mean) && b.wait_max == -1 && b.boarded == 0);
  busca_obs_acc_destroy(h);
  busca_obs_acc_destroy(l);
}

/* The CA as records fed to an accumulator of its own = the realisation's
 * observables, for several scenarios (multi-lane, stops, capacity). */
typedef struct feed {
  busca_obs_acc *acc;
  int64_t boarded;
} feed;

static busca_status feed_hook(void *user, const busca_road *road, busca_diag *diag) {
  (void)diag;
  feed *f = user;
  if (busca_road_time(road) == 0) return BUSCA_OK;
  busca_step_record r;
  busca_measure_record(road, busca_road_vehicles(road).n, f->boarded, &r);
  f->boarded = r.load_sum;
  busca_obs_acc_add(f->acc, &r);
  return BUSCA_OK;
}

static void test_ca_records(void) {
  struct {
    int cells, lanes, stop_spacing, capacity;
    double density, bus_fraction, alpha;
  } cases[] = {{200, 1, 1, 0, 0.3, 1, 0.05},
               {300, 2, 1, 5, 0.25, 0.3, 0.1},
               {300, 3, 5, 0, 0.15, 0.2, 0.02},
               {100, 1, 1, 2, 0.1, 1, 0.2}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    busca_params p = busca_params_default();
    p.road.cells = cases[k].cells;
    p.road.lanes = cases[k].lanes;
    p.road.stop_spacing = cases[k].stop_spacing;
    p.road.capacity = cases[k].capacity;
    p.road.density = cases[k].density;
    p.road.bus_fraction = cases[k].bus_fraction;
    p.road.alpha = cases[k].alpha;
    p.transient = 50;
    p.steps = 300;
    busca_diag d;
    CHECK_OK(busca_params_resolve(&p, &d), &d);
    feed f = {busca_obs_acc_create(p.road.cells, p.road.lanes, p.transient + 1,
                                   p.transient + p.steps, p.transient + p.steps + 1, 0, &d),
              0};
    CHECK(f.acc);
    if (!f.acc) return;
    busca_run_hooks hooks = {&f, feed_hook};
    busca_observables o, mine;
    CHECK_OK(busca_run_realisation(&p, (int32_t)k, NULL, &hooks, 0, &o, &d), &d);
    busca_obs_acc_result(f.acc, &mine);
    CHECK(same_obs(&o, &mine));
    CHECK(o.load_bus >= 0);
    busca_obs_acc_destroy(f.acc);
  }
}

/* README.md's table of output columns names every observable. */
static void test_readme(void) {
  FILE *f = fopen(BUSCA_README, "rb");
  CHECK(f != NULL);
  if (!f) return;
  static char text[1 << 20];
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  const char *table = strstr(text, "### Output columns");
  CHECK(table != NULL);
  if (!table) return;
  size_t count = 0;
  const busca_obs_info *t = busca_obs_table(&count);
  for (size_t i = 0; i < count; ++i) {
    char quoted[80];
    snprintf(quoted, sizeof quoted, "`%s`", t[i].column);
    int found = strstr(table, quoted) != NULL;
    if (!found && t[i].lane > 0) found = strstr(table, "`flow_lane1`…`flow_lane4`") != NULL;
    if (!found) fprintf(stderr, "README.md's output columns lack %s\n", quoted);
    CHECK(found);
  }
}

static const check_case cases[] = {
    {"table", test_table},
    {"window", test_window},
    {"wait_list", test_wait_list},
    {"ca_records", test_ca_records},
    {"readme", test_readme},
};

int main(int argc, char **argv) {
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
