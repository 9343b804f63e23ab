/* busca_measure.c - the CA's observables through the one observation path
 * (busca_observe.h), and space-time buffers.
 *
 * Every step becomes a busca_step_record: one sample, rates = cells moved
 * (integers, so the sums are exact), waits from the step statistics, bus
 * crossings of the boundary between cells L-1 and 0 of lane 1 at the step
 * itself (buses crossing in the same step have headway 0). Loads are the
 * boardings since step 1 (buses start empty, nobody alights). */
#include "busca_measure.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct busca_measure {
  busca_obs_acc *acc;
  int32_t vehicles;
  int64_t boarded; /* since step 1: passengers on board */
};

busca_measure *busca_measure_create(const busca_road *road, int64_t transient,
                                    int64_t steps, busca_diag *diag) {
  if (transient < 0 || steps < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad measurement window: transient %lld, steps %lld",
                          (long long)transient, (long long)steps),
           NULL;
  const busca_road_def *def = busca_road_def_of(road);
  busca_measure *m = calloc(1, sizeof *m);
  if (!m) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for a measurement");
    return NULL;
  }
  m->acc = busca_obs_acc_create(def->cells, def->lanes, transient + 1, transient + steps,
                                transient + steps + 1, 0, diag);
  if (!m->acc) {
    free(m);
    return NULL;
  }
  m->vehicles = busca_road_vehicles(road).n;
  return m;
}

void busca_measure_destroy(busca_measure *m) {
  if (!m) return;
  busca_obs_acc_destroy(m->acc);
  free(m);
}

void busca_measure_record(const busca_road *road, int32_t vehicles, int64_t boarded_before,
                          busca_step_record *r) {
  const busca_step_stats *s = busca_road_last_step(road);
  const busca_road_def *def = busca_road_def_of(road);
  int32_t n_bus = busca_road_bus_count(road); /* no view: batch members stay in vectors */
  memset(r, 0, sizeof *r);
  r->step = s->step;
  r->vehicles = vehicles;
  r->buses = n_bus;
  r->cars = vehicles - n_bus;
  for (int l = 0; l < def->lanes && l < BUSCA_MAX_LANES; ++l) r->rate_lane[l] = (double)s->moved[l];
  r->rate_bus = (double)s->moved_bus;
  r->rate_car = (double)s->moved_car;
  r->spawned = s->spawned;
  r->boarded = s->boarded;
  r->waits = s->waits;
  r->crossings = s->bus_crossings;
  r->lane_changes = s->lane_changes;
  r->waiting = s->waiting;
  r->full_buses = s->full_buses;
  r->load_sum = boarded_before + s->boarded;
  r->load_count = n_bus;
}

void busca_measure_observe(busca_measure *m, const busca_road *road) {
  busca_step_record r;
  if (busca_road_last_step(road)->step <= 0) return;
  busca_measure_record(road, m->vehicles, m->boarded, &r);
  m->boarded = r.load_sum;
  busca_obs_acc_add(m->acc, &r);
}

void busca_measure_result(const busca_measure *m, const busca_road *road,
                          busca_observables *o) {
  (void)road;
  busca_obs_acc_result(m->acc, o);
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
