/* busca_measure.c - accumulating MODEL.md observables over the window
 * steps transient+1 .. transient+steps, and space-time buffers.
 *
 * Waiting times go into a histogram indexed by wait in steps (a wait never
 * exceeds the run length), so quantiles are exact and observing never
 * allocates. Bus time headways are taken at the boundary between cells
 * L-1 and 0 of lane 1: successive bus crossings inside the window; buses
 * crossing in the same step have headway 0. */
#include "busca_measure.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct busca_measure {
  int64_t transient, steps;
  int64_t hist_size;
  int64_t *hist; /* waits of boardings in the window */
  int64_t moved[BUSCA_MAX_LANES], moved_bus, moved_car;
  int64_t boarded, spawned, lane_changes;
  int64_t t_cap;
  int64_t last_crossing;
  int64_t headways;
  double headway_sum, headway_sumsq;
  int32_t lanes, cells;
};

busca_measure *busca_measure_create(const busca_road *road, int64_t transient,
                                    int64_t steps, busca_diag *diag) {
  if (transient < 0 || steps < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad measurement window: transient %lld, steps %lld",
                          (long long)transient, (long long)steps),
           NULL;
  busca_measure *m = calloc(1, sizeof *m);
  if (m) {
    m->hist_size = transient + steps + 1;
    m->hist = calloc((size_t)m->hist_size, sizeof(int64_t));
  }
  if (!m || !m->hist) {
    free(m);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for a measurement");
    return NULL;
  }
  const busca_road_def *def = busca_road_def_of(road);
  m->transient = transient;
  m->steps = steps;
  m->lanes = def->lanes;
  m->cells = def->cells;
  m->t_cap = -1;
  m->last_crossing = -1;
  return m;
}

void busca_measure_destroy(busca_measure *m) {
  if (!m) return;
  free(m->hist);
  free(m);
}

static void observe_crossings(busca_measure *m, int64_t t, int32_t crossings) {
  for (int32_t c = 0; c < crossings; ++c) {
    if (m->last_crossing >= 0) {
      double h = (double)(t - m->last_crossing);
      m->headways++;
      m->headway_sum += h;
      m->headway_sumsq += h * h;
    }
    m->last_crossing = t;
  }
}

void busca_measure_observe(busca_measure *m, const busca_road *road) {
  const busca_step_stats *s = busca_road_last_step(road);
  const busca_road_def *def = busca_road_def_of(road);
  int64_t t = s->step;
  if (t <= 0) return;
  int32_t n_bus = busca_road_bus_count(road); /* no view: batch members stay in vectors */
  if (m->t_cap < 0 && def->capacity > 0 && n_bus > 0 && s->full_buses == n_bus) m->t_cap = t;
  if (t <= m->transient || t > m->transient + m->steps) return;
  for (int l = 0; l < m->lanes; ++l) m->moved[l] += s->moved[l];
  m->moved_bus += s->moved_bus;
  m->moved_car += s->moved_car;
  m->spawned += s->spawned;
  m->lane_changes += s->lane_changes;
  m->boarded += s->boarded;
  for (int32_t k = 0; k < s->boarded; ++k) {
    int64_t w = s->waits[k];
    if (w >= m->hist_size) w = m->hist_size - 1; /* only with explicit old stamps */
    m->hist[w]++;
  }
  observe_crossings(m, t, s->bus_crossings);
}

/* The k-th smallest value (0-based) of a histogram holding more than k. */
static double order_statistic(const int64_t *counts, int64_t n, int64_t k) {
  int64_t seen = 0;
  for (int64_t v = 0; v < n; ++v) {
    seen += counts[v];
    if (seen > k) return (double)v;
  }
  return (double)(n - 1);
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

void busca_headway_stats(int64_t count, double sum, double sumsq, double *mean, double *cv) {
  *mean = *cv = NAN;
  if (count <= 0) return;
  double m = sum / (double)count;
  double var = sumsq / (double)count - m * m;
  *mean = m;
  *cv = count > 1 && m > 0 ? sqrt(var > 0 ? var : 0) / m : NAN;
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

void busca_measure_result(const busca_measure *m, const busca_road *road,
                          busca_observables *o) {
  const busca_road_def *def = busca_road_def_of(road);
  const busca_step_stats *s = busca_road_last_step(road);
  busca_vehicles veh = busca_road_vehicles(road);
  int64_t done = s->step - m->transient;
  double T = (double)(done < m->steps ? (done > 0 ? done : 0) : m->steps);
  double L = (double)def->cells, N = (double)def->lanes;
  memset(o, 0, sizeof *o);
  o->vehicles = veh.n;
  o->buses = veh.n_bus;
  o->density = (double)veh.n / (L * N);
  int64_t moved = 0;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) {
    moved += m->moved[l];
    o->flow_lane[l] = (l < def->lanes && T > 0) ? (double)m->moved[l] / (T * L) : NAN;
  }
  o->flow = T > 0 ? (double)moved / (T * L * N) : NAN;
  o->speed = (T > 0 && veh.n > 0) ? (double)moved / (T * (double)veh.n) : NAN;
  o->speed_bus = (T > 0 && veh.n_bus > 0) ? (double)m->moved_bus / (T * veh.n_bus) : NAN;
  int64_t cars = veh.n - veh.n_bus;
  o->speed_car = (T > 0 && cars > 0) ? (double)m->moved_car / (T * (double)cars) : NAN;
  o->boarded = m->boarded;
  double sum = 0.0;
  o->wait_max = -1;
  for (int64_t k = 0; k < m->hist_size; ++k) {
    sum += (double)k * (double)m->hist[k];
    if (m->hist[k]) o->wait_max = k;
  }
  o->wait_mean = m->boarded ? sum / (double)m->boarded : NAN;
  o->wait_median = busca_histogram_quantile(m->hist, m->hist_size, 0.5);
  o->wait_q1 = busca_histogram_quantile(m->hist, m->hist_size, 0.25);
  o->wait_q3 = busca_histogram_quantile(m->hist, m->hist_size, 0.75);
  o->spawned = m->spawned;
  o->still_waiting = s->waiting;
  o->full_buses = s->full_buses;
  o->t_cap = m->t_cap;
  o->bus_headways = m->headways;
  if (m->headways > 0) {
    double mean = m->headway_sum / (double)m->headways;
    double var = m->headway_sumsq / (double)m->headways - mean * mean;
    o->headway_mean = mean;
    o->headway_cv = (m->headways > 1 && mean > 0) ? sqrt(var > 0 ? var : 0) / mean : NAN;
  } else {
    o->headway_mean = o->headway_cv = NAN;
  }
  o->lane_changes = m->lane_changes;
}

busca_spacetime *busca_spacetime_create(int cells, int lanes, int64_t first_step,
                                        int64_t steps, busca_diag *diag) {
  busca_spacetime *st = calloc(1, sizeof *st);
  size_t rows = (size_t)(steps > 0 ? steps : 0);
  if (st) {
    st->road = calloc(rows * (size_t)lanes * (size_t)cells + 1, 1);
    st->sidewalk = calloc(rows * (size_t)cells + 1, 1);
  }
  if (!st || !st->road || !st->sidewalk) {
    busca_spacetime_destroy(st);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for a %lld-step space-time diagram",
                   (long long)steps);
    return NULL;
  }
  st->cells = cells;
  st->lanes = lanes;
  st->first_step = first_step;
  st->steps = steps;
  return st;
}

void busca_spacetime_destroy(busca_spacetime *st) {
  if (!st) return;
  free(st->road);
  free(st->sidewalk);
  free(st);
}

void busca_spacetime_record(busca_spacetime *st, const busca_road *road) {
  int64_t t = busca_road_time(road);
  if (t < st->first_step || t >= st->first_step + st->steps) return;
  size_t row = (size_t)(t - st->first_step);
  size_t L = (size_t)st->cells;
  uint8_t *cells = st->road + row * (size_t)st->lanes * L;
  memset(cells, BUSCA_ST_EMPTY, (size_t)st->lanes * L);
  busca_vehicles v = busca_road_vehicles(road);
  int capacity = busca_road_def_of(road)->capacity; /* 0 = unlimited */
  for (int32_t i = 0; i < v.n; ++i) {
    uint8_t code = BUSCA_ST_CAR;
    if (v.kind[i] == BUSCA_BUS)
      code = capacity > 0 && v.load[i] >= capacity ? BUSCA_ST_FULL_BUS : BUSCA_ST_BUS;
    cells[(size_t)v.lane[i] * L + (size_t)v.cell[i]] = code;
  }
  const int64_t *side = busca_road_sidewalk(road);
  uint8_t *walk = st->sidewalk + row * L;
  for (size_t x = 0; x < L; ++x) walk[x] = side[x] >= 0 ? BUSCA_ST_PASSENGER : BUSCA_ST_EMPTY;
  if ((int64_t)row + 1 > st->recorded) st->recorded = (int64_t)row + 1;
}
