/* busca_observe.c - records, the accumulator and the table of observables
 * (busca_observe.h).
 *
 * Invariant: the sums hold exactly the window records added since the last
 * reset (plus t_cap and the last state, which count every record); in list
 * mode `list[0..listed)` is sorted. Sums of the CA's integer cell moves are
 * exact in doubles (below 2^53), so its results are those of integer sums. */
#include "busca_observe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct busca_obs_acc {
  int lanes;
  double lane_cells[BUSCA_MAX_LANES], cells_total; /* cells by lane index, all lanes */
  int64_t first, last;
  int64_t hist_size;
  int64_t *hist;          /* histogram mode: waits 0 .. hist_size-1 */
  int32_t *list;          /* list mode: sorted waits */
  int64_t listed, list_cap;
  double last_vehicles, last_buses; /* of the last record, window or not */
  busca_obs_sums s;
};

void busca_step_record_clear(busca_step_record *r) { memset(r, 0, sizeof *r); }

static void sums_clear(busca_obs_sums *s) {
  memset(s, 0, sizeof *s);
  s->last_crossing = -1;
  s->t_cap = -1;
}

busca_obs_acc *busca_obs_acc_create(int cells, int lanes, int64_t first, int64_t last,
                                    int64_t wait_bins, int64_t wait_list, busca_diag *diag) {
  if (cells < 1 || lanes < 1 || lanes > BUSCA_MAX_LANES || wait_bins < 0 || wait_list < 0)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad measurement: %d cells, %d lanes, %lld wait bins", cells, lanes,
                          (long long)wait_bins),
           NULL;
  busca_obs_acc *a = calloc(1, sizeof *a);
  int ok = a != NULL;
  if (ok && wait_bins > 0) ok = (a->hist = calloc((size_t)wait_bins, sizeof *a->hist)) != NULL;
  if (ok && wait_list > 0) ok = (a->list = calloc((size_t)wait_list, sizeof *a->list)) != NULL;
  if (!ok) {
    busca_obs_acc_destroy(a);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for a measurement");
    return NULL;
  }
  for (int l = 0; l < lanes; ++l) a->lane_cells[l] = cells;
  a->cells_total = (double)cells * lanes;
  a->lanes = lanes;
  a->hist_size = wait_bins;
  a->list_cap = wait_list;
  busca_obs_acc_reset(a, first, last);
  return a;
}

void busca_obs_acc_set_lanes(busca_obs_acc *a, int lanes, const double *lane_cells,
                             double cells_total) {
  a->lanes = lanes < BUSCA_MAX_LANES ? lanes : BUSCA_MAX_LANES;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) a->lane_cells[l] = l < a->lanes ? lane_cells[l] : 0;
  a->cells_total = cells_total;
}

void busca_obs_acc_destroy(busca_obs_acc *a) {
  if (!a) return;
  free(a->hist);
  free(a->list);
  free(a);
}

void busca_obs_acc_reset(busca_obs_acc *a, int64_t first, int64_t last) {
  a->first = first;
  a->last = last;
  if (a->hist) memset(a->hist, 0, (size_t)a->hist_size * sizeof *a->hist);
  a->listed = 0;
  a->last_vehicles = a->last_buses = 0;
  sums_clear(&a->s);
}

busca_status busca_obs_acc_reserve(busca_obs_acc *a, int64_t n, busca_diag *diag) {
  if (a->hist || n <= a->list_cap) return BUSCA_OK;
  int64_t cap = a->list_cap ? a->list_cap : 16;
  while (cap < n) cap *= 2;
  int32_t *l = realloc(a->list, (size_t)cap * sizeof *l);
  if (!l) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %lld waits",
                                (long long)n);
  a->list = l;
  a->list_cap = cap;
  return BUSCA_OK;
}

static void add_wait(busca_obs_acc *a, int64_t w) {
  if (a->hist) {
    if (w >= a->hist_size) w = a->hist_size - 1; /* only with explicit old stamps */
    if (w < 0) w = 0;
    a->hist[w]++;
    return;
  }
  if (a->listed >= a->list_cap) return; /* busca_obs_acc_reserve was not called */
  int64_t k = a->listed++;
  while (k > 0 && a->list[k - 1] > w) {
    a->list[k] = a->list[k - 1];
    --k;
  }
  a->list[k] = (int32_t)w;
}

static void add_crossing(busca_obs_sums *s, double t) {
  if (s->last_crossing >= 0) {
    double h = t - s->last_crossing;
    s->headways++;
    s->headway_sum += h;
    s->headway_sumsq += h * h;
  }
  s->last_crossing = t;
}

void busca_obs_acc_add(busca_obs_acc *a, const busca_step_record *r) {
  busca_obs_sums *s = &a->s;
  int64_t t = r->step;
  a->last_vehicles = r->vehicles;
  a->last_buses = r->buses;
  if (t > 0 && s->t_cap < 0 && !(r->unknown & BUSCA_REC_NO_FULL) && r->full_buses > 0 &&
      (double)r->full_buses == r->buses)
    s->t_cap = t;
  if (t < a->first || t > a->last) return;
  s->steps++;
  s->unknown |= r->unknown;
  s->vehicles += r->vehicles;
  s->buses += r->buses;
  s->cars += r->cars;
  int64_t n = (int64_t)llround(r->vehicles), nb = (int64_t)llround(r->buses);
  if (s->steps == 1 || n > s->vehicles_max) s->vehicles_max = n;
  if (s->steps == 1 || nb > s->buses_max) s->buses_max = nb;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) s->rate_lane[l] += r->rate_lane[l];
  s->rate_more += r->rate_more;
  s->rate_bus += r->rate_bus;
  s->rate_car += r->rate_car;
  s->spawned += r->spawned;
  s->lane_changes += r->lane_changes;
  s->boarded += r->boarded;
  for (int32_t k = 0; r->waits && k < r->boarded; ++k) add_wait(a, r->waits[k]);
  for (int32_t k = 0; k < r->crossings; ++k)
    add_crossing(s, r->crossing_times ? r->crossing_times[k] : (double)t);
  s->load_sum += r->load_sum;
  s->load_count += r->load_count;
  s->waiting = r->waiting;
  s->full_buses = r->full_buses;
}

const busca_obs_sums *busca_obs_acc_sums(const busca_obs_acc *a) { return &a->s; }

/* Waits ------------------------------------------------------------------------ */

/* The k-th smallest value (0-based) of a histogram holding more than k. */
static double order_statistic(const int64_t *counts, int64_t n, int64_t k) {
  int64_t seen = 0;
  for (int64_t v = 0; v < n; ++v) {
    seen += counts[v];
    if (seen > k) return (double)v;
  }
  return (double)(n - 1);
}

double busca_histogram_quantile(const int64_t *counts, int64_t n, double q) {
  int64_t total = 0;
  for (int64_t k = 0; k < n; ++k) total += counts[k];
  if (total == 0) return NAN;
  double h = (double)(total - 1) * q;
  int64_t lo = (int64_t)floor(h);
  int64_t hi = lo + 1 < total ? lo + 1 : total - 1;
  double x_lo = order_statistic(counts, n, lo);
  double x_hi = order_statistic(counts, n, hi);
  return x_lo + (h - (double)lo) * (x_hi - x_lo);
}

void busca_wait_stats(const int64_t *counts, int64_t n, busca_observables *o) {
  int64_t total = 0, max = -1;
  double sum = 0;
  for (int64_t w = 0; w < n; ++w) {
    total += counts[w];
    sum += (double)w * (double)counts[w];
    if (counts[w]) max = w;
  }
  o->wait_mean = total ? sum / (double)total : NAN;
  o->wait_median = busca_histogram_quantile(counts, n, 0.5);
  o->wait_q1 = busca_histogram_quantile(counts, n, 0.25);
  o->wait_q3 = busca_histogram_quantile(counts, n, 0.75);
  o->wait_max = max;
}

/* Type-7 quantile of sorted values. */
static double list_quantile(const int32_t *v, int64_t n, double q) {
  if (n == 0) return NAN;
  double h = (double)(n - 1) * q;
  int64_t lo = (int64_t)floor(h);
  int64_t hi = lo + 1 < n ? lo + 1 : n - 1;
  return (double)v[lo] + (h - (double)lo) * (double)(v[hi] - v[lo]);
}

static void list_wait_stats(const int32_t *v, int64_t n, busca_observables *o) {
  double sum = 0;
  for (int64_t k = 0; k < n; ++k) sum += (double)v[k];
  o->wait_mean = n ? sum / (double)n : NAN;
  o->wait_median = list_quantile(v, n, 0.5);
  o->wait_q1 = list_quantile(v, n, 0.25);
  o->wait_q3 = list_quantile(v, n, 0.75);
  o->wait_max = n ? v[n - 1] : -1;
}

void busca_headway_stats(int64_t count, double sum, double sumsq, double *mean, double *cv) {
  *mean = *cv = NAN;
  if (count <= 0) return;
  double m = sum / (double)count;
  double var = sumsq / (double)count - m * m;
  *mean = m;
  *cv = count > 1 && m > 0 ? sqrt(var > 0 ? var : 0) / m : NAN;
}

/* Result ------------------------------------------------------------------------ */

void busca_obs_acc_result(const busca_obs_acc *a, busca_observables *o) {
  const busca_obs_sums *s = &a->s;
  double T = (double)s->steps, LN = a->cells_total;
  memset(o, 0, sizeof *o);
  o->vehicles = s->steps ? s->vehicles_max : (int64_t)llround(a->last_vehicles);
  o->buses = s->steps ? s->buses_max : (int64_t)llround(a->last_buses);
  o->density = T > 0 ? s->vehicles / (T * LN) : a->last_vehicles / LN;
  double moved = 0;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) {
    moved += s->rate_lane[l];
    o->flow_lane[l] = l < a->lanes && T > 0 && a->lane_cells[l] > 0
                          ? s->rate_lane[l] / (T * a->lane_cells[l])
                          : NAN;
  }
  moved += s->rate_more;
  o->flow = T > 0 ? moved / (T * LN) : NAN;
  o->speed = s->vehicles > 0 ? moved / s->vehicles : NAN;
  o->speed_bus = s->buses > 0 ? s->rate_bus / s->buses : NAN;
  o->speed_car = s->cars > 0 ? s->rate_car / s->cars : NAN;
  o->boarded = s->boarded;
  if (a->hist) {
    busca_wait_stats(a->hist, a->hist_size, o);
  } else {
    list_wait_stats(a->list, a->listed, o);
  }
  o->spawned = s->spawned;
  o->still_waiting = s->waiting;
  o->full_buses = s->full_buses;
  o->t_cap = s->t_cap;
  o->bus_headways = s->headways;
  busca_headway_stats(s->headways, s->headway_sum, s->headway_sumsq, &o->headway_mean,
                      &o->headway_cv);
  o->lane_changes = s->lane_changes;
  o->load_bus = s->load_count > 0 ? (double)s->load_sum / (double)s->load_count : NAN;
  if (s->unknown & BUSCA_REC_NO_PASSENGERS) {
    o->boarded = o->spawned = o->still_waiting = o->wait_max = -1;
    o->wait_mean = o->wait_median = o->wait_q1 = o->wait_q3 = NAN;
  }
  if (s->unknown & BUSCA_REC_NO_FULL) o->full_buses = o->t_cap = -1;
  if (s->unknown & BUSCA_REC_NO_HEADWAYS) {
    o->bus_headways = -1;
    o->headway_mean = o->headway_cv = NAN;
  }
  if (s->unknown & BUSCA_REC_NO_LANE_CHANGES) o->lane_changes = -1;
  if (s->unknown & BUSCA_REC_NO_LOADS) o->load_bus = NAN;
}

/* The table ------------------------------------------------------------------------ */

#define F(field) offsetof(busca_observables, field)
/* unit columns: value x mul / div */
#define MIN_PER_STEP BUSCA_STEP_SECONDS, 60.0
#define MS_PER_CELL_STEP BUSCA_CELL_METRES, BUSCA_STEP_SECONDS
#define VEH_H_PER_FLOW 3600.0, BUSCA_STEP_SECONDS
#define NO_UNIT 1, 1

static const busca_obs_info table[] = {
    {"vehicles", "1", "vehicles n on the ring (most in one step of the window)",
     BUSCA_OBS_INT, F(vehicles), NO_UNIT, 0},
    {"buses", "1", "buses n_bus (most in one step of the window)", BUSCA_OBS_INT, F(buses),
     NO_UNIT, 0},
    {"density", "1/cell", "realised density: mean over the window's steps of n / (L N)",
     BUSCA_OBS_DOUBLE, F(density), NO_UNIT, 0},
    {"flow", "1/step",
     "flow q: sum over the window of every vehicle's speed (cells/step) / (T L N)",
     BUSCA_OBS_DOUBLE, F(flow), NO_UNIT, 0},
    {"flow_lane1", "1/step", "flow of lane 1 (beside the sidewalk): its speeds / (T L)",
     BUSCA_OBS_DOUBLE, F(flow_lane[0]), NO_UNIT, 1},
    {"flow_lane2", "1/step", "flow of lane 2 (empty past N)", BUSCA_OBS_DOUBLE,
     F(flow_lane[1]), NO_UNIT, 2},
    {"flow_lane3", "1/step", "flow of lane 3 (empty past N)", BUSCA_OBS_DOUBLE,
     F(flow_lane[2]), NO_UNIT, 3},
    {"flow_lane4", "1/step", "flow of lane 4 (empty past N)", BUSCA_OBS_DOUBLE,
     F(flow_lane[3]), NO_UNIT, 4},
    {"speed", "cells/step", "mean speed: sum of speeds / sum over steps of n",
     BUSCA_OBS_DOUBLE, F(speed), NO_UNIT, 0},
    {"speed_bus", "cells/step", "mean bus speed (empty without buses)", BUSCA_OBS_DOUBLE,
     F(speed_bus), NO_UNIT, 0},
    {"speed_car", "cells/step", "mean car speed (empty without cars)", BUSCA_OBS_DOUBLE,
     F(speed_car), NO_UNIT, 0},
    {"boarded", "1", "boardings in the window", BUSCA_OBS_INT, F(boarded), NO_UNIT, 0},
    {"wait_mean", "steps", "mean wait (boarding step - appearance step) of the boardings",
     BUSCA_OBS_DOUBLE, F(wait_mean), NO_UNIT, 0},
    {"wait_median", "steps", "median wait (type-7 quantile)", BUSCA_OBS_DOUBLE,
     F(wait_median), NO_UNIT, 0},
    {"wait_q1", "steps", "first quartile of the waits", BUSCA_OBS_DOUBLE, F(wait_q1), NO_UNIT, 0},
    {"wait_q3", "steps", "third quartile of the waits", BUSCA_OBS_DOUBLE, F(wait_q3), NO_UNIT, 0},
    {"wait_max", "steps", "longest wait", BUSCA_OBS_INT, F(wait_max), NO_UNIT, 0},
    {"wait_mean_min", "min", "wait_mean x 1.65 / 60", BUSCA_OBS_DOUBLE, F(wait_mean),
     MIN_PER_STEP, 0},
    {"wait_median_min", "min", "wait_median x 1.65 / 60", BUSCA_OBS_DOUBLE, F(wait_median),
     MIN_PER_STEP, 0},
    {"spawned", "1", "passengers that appeared in the window", BUSCA_OBS_INT, F(spawned), NO_UNIT, 0},
    {"still_waiting", "1", "passengers on the sidewalk at the window's end (censored)",
     BUSCA_OBS_INT, F(still_waiting), NO_UNIT, 0},
    {"full_buses", "1", "buses at capacity at the window's end", BUSCA_OBS_INT,
     F(full_buses), NO_UNIT, 0},
    {"t_cap", "steps", "first step at whose end every bus was full (from step 1)",
     BUSCA_OBS_INT, F(t_cap), NO_UNIT, 0},
    {"bus_headways", "1", "bus time headways at the cell boundary L-1 -> 0 in the window",
     BUSCA_OBS_INT, F(bus_headways), NO_UNIT, 0},
    {"headway_mean", "steps", "mean bus time headway", BUSCA_OBS_DOUBLE, F(headway_mean),
     NO_UNIT, 0},
    {"headway_cv", "1", "coefficient of variation (sd / mean) of the bus headways",
     BUSCA_OBS_DOUBLE, F(headway_cv), NO_UNIT, 0},
    {"lane_changes", "1", "lane changes in the window", BUSCA_OBS_INT, F(lane_changes), NO_UNIT, 0},
    {"load_bus", "1",
     "passengers on board per bus: mean over the window's steps and buses of the load at "
     "the step's end",
     BUSCA_OBS_DOUBLE, F(load_bus), NO_UNIT, 0},
    {"flow_veh_h_lane", "1/h", "flow x 3600 / 1.65: vehicles per hour per lane",
     BUSCA_OBS_DOUBLE, F(flow), VEH_H_PER_FLOW, 0},
    {"speed_ms", "m/s", "speed x 5.5 / 1.65", BUSCA_OBS_DOUBLE, F(speed), MS_PER_CELL_STEP, 0},
    {"speed_bus_ms", "m/s", "speed_bus x 5.5 / 1.65", BUSCA_OBS_DOUBLE, F(speed_bus),
     MS_PER_CELL_STEP, 0},
    {"speed_car_ms", "m/s", "speed_car x 5.5 / 1.65", BUSCA_OBS_DOUBLE, F(speed_car),
     MS_PER_CELL_STEP, 0},
};

const busca_obs_info *busca_obs_table(size_t *count) {
  *count = sizeof table / sizeof table[0];
  return table;
}

const busca_obs_info *busca_obs_find(const char *column) {
  for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i)
    if (!strcmp(table[i].column, column)) return &table[i];
  return NULL;
}

int64_t busca_obs_int(const busca_obs_info *e, const busca_observables *o) {
  int64_t v;
  memcpy(&v, (const char *)o + e->offset, sizeof v);
  return v < 0 ? -1 : v;
}

double busca_obs_double(const busca_obs_info *e, const busca_observables *o, int lanes) {
  if (e->lane > 0 && e->lane > lanes) return NAN;
  double v;
  memcpy(&v, (const char *)o + e->offset, sizeof v);
  return e->mul == 1 && e->div == 1 ? v : v * e->mul / e->div;
}
