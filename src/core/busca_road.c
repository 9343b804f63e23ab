/* busca_road.c - road life cycle, initial conditions, views and the
 * invariant check. The step itself is in busca_step.c. */
#include "busca_road.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "busca_batch.h"
#include "busca_limits.h"
#include "busca_road_internal.h"

busca_road_def busca_road_def_default(void) {
  busca_road_def d;
  memset(&d, 0, sizeof d);
  d.cells = 500;
  d.lanes = 1;
  d.vmax = 5;
  d.p_slow = 0.1;
  d.a_dec = 2;
  d.density = 0.2;
  d.bus_fraction = 1.0;
  d.alpha = 0.01;
  d.stop_spacing = 1;
  d.capacity = 0;
  d.dwell = 1;
  d.p_lane = 1.0;
  d.update = BUSCA_UPDATE_PARALLEL;
  d.full_bus = BUSCA_FULL_BUS_IGNORE;
  return d;
}

int64_t busca_floor_guarded(double x) {
  /* A product such as 0.57 * 100 = 56.99999999999999 must floor to 57: allow
   * a relative error of a few ulps before flooring. */
  double guarded = x + fabs(x) * 1e-12 + 1e-12;
  return (int64_t)floor(guarded);
}

int64_t busca_road_def_vehicles(const busca_road_def *def) {
  return busca_floor_guarded(def->density * (double)def->cells * (double)def->lanes);
}

int64_t busca_road_def_buses(const busca_road_def *def) {
  return busca_floor_guarded((double)busca_road_def_vehicles(def) * def->bus_fraction);
}

/* Ranges and messages come from busca_limits.c (one table). */
static busca_status check(busca_limit_id id, double x, busca_diag *diag) {
  return busca_limit_check(busca_limit_get(id), x, diag);
}

busca_status busca_road_def_validate(const busca_road_def *d, busca_diag *diag) {
  busca_status st;
  if ((st = check(BUSCA_LIMIT_CELLS, d->cells, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_LANES, d->lanes, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_VMAX, d->vmax, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_P_SLOW, d->p_slow, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_A_DEC, d->a_dec, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_DENSITY, d->density, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_BUS_FRACTION, d->bus_fraction, diag)) != BUSCA_OK)
    return st;
  if (d->bus_fraction * d->lanes > 1.0 + 1e-12)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad value %g for bus_fraction: with %d lanes all buses must fit "
                          "in lane 1, so allowed is at most 1/%d",
                          d->bus_fraction, d->lanes, d->lanes);
  if ((st = check(BUSCA_LIMIT_ALPHA, d->alpha, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_STOP_SPACING, d->stop_spacing, diag)) != BUSCA_OK)
    return st;
  if (d->stop_spacing > d->cells)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad value %d for stop_spacing: allowed is an integer in [1, cells=%d]",
                          d->stop_spacing, d->cells);
  if (d->capacity != 0 && (st = check(BUSCA_LIMIT_CAPACITY, d->capacity, diag)) != BUSCA_OK)
    return st;
  if ((st = check(BUSCA_LIMIT_DWELL, d->dwell, diag)) != BUSCA_OK ||
      (st = check(BUSCA_LIMIT_P_LANE, d->p_lane, diag)) != BUSCA_OK)
    return st;
  if (d->update != BUSCA_UPDATE_PARALLEL && d->update != BUSCA_UPDATE_SEQUENTIAL)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad update scheme %d: allowed is parallel or sequential",
                          (int)d->update);
  if (d->full_bus != BUSCA_FULL_BUS_IGNORE && d->full_bus != BUSCA_FULL_BUS_BRAKE)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad full_bus behaviour %d: allowed is ignore or brake",
                          (int)d->full_bus);
  return BUSCA_OK;
}

static void *xcalloc(size_t n, size_t size, int *failed) {
  void *p = calloc(n ? n : 1, size);
  if (!p) *failed = 1;
  return p;
}

/* The lanes kernel's structures: at create with several lanes, when forced
 * on one lane (never in a step). 0 on no memory. */
static int lanes_alloc(busca_road *r) {
  if (r->o8) return 1;
  int failed = 0;
  size_t cap = (size_t)r->cap;
  r->o8_stride = r->L + 2 * BUSCA_O8_MIRROR;
  /* + 8: a window read past the last row stays inside */
  r->o8 = xcalloc((size_t)r->N * (size_t)r->o8_stride + 8, 1, &failed);
  r->o8_next = xcalloc((size_t)r->N * (size_t)r->o8_stride + 8, 1, &failed);
  r->by_kind = xcalloc(cap, sizeof(int32_t), &failed);
  r->lv = xcalloc(cap, sizeof *r->lv, &failed);
  r->slow_rev = xcalloc(cap + 8, 1, &failed);
  r->slow_stream = xcalloc(cap / 64 + 3, sizeof(uint64_t), &failed);
  r->cand = xcalloc(cap / 64 + 2, sizeof(uint64_t), &failed);
  r->brake_cap = xcalloc((size_t)(r->def.vmax + 1) * (size_t)(r->look + 2), 1, &failed);
  if (r->brake_cap) busca_brake_caps(r);
  /* + 2 words each: bit windows read past the last one stay inside */
  r->vb_row = (r->L + 2 * BUSCA_O8_MIRROR + 64) / 64 * 64 + 64;
  r->vb_occ = xcalloc((size_t)r->N * (size_t)(r->vb_row / 64) + 2, sizeof(uint64_t), &failed);
  r->vb_side = xcalloc((size_t)(r->L + BUSCA_SIDE_PAD) / 64 + 3, sizeof(uint64_t), &failed);
  r->vb_crev = xcalloc(cap / 64 + 3, sizeof(uint64_t), &failed);
  r->vb_rev = xcalloc(cap / 64 + 3, sizeof(uint64_t), &failed);
  r->vb_fwd = xcalloc(cap / 64 + 3, sizeof(uint64_t), &failed);
  r->o8_stale = r->kinds_stale = 1;
  r->lv_valid = 0;
  if (failed) {
    free(r->o8);
    free(r->o8_next);
    free(r->by_kind);
    free(r->lv);
    free(r->slow_rev);
    free(r->slow_stream);
    free(r->cand);
    free(r->brake_cap);
    free(r->vb_occ);
    free(r->vb_side);
    free(r->vb_crev);
    free(r->vb_rev);
    free(r->vb_fwd);
    r->vb_occ = r->vb_side = r->vb_crev = r->vb_rev = r->vb_fwd = NULL;
    r->o8 = r->o8_next = r->slow_rev = r->brake_cap = NULL;
    r->cand = NULL;
    r->by_kind = NULL;
    r->lv = NULL;
    r->slow_stream = NULL;
  }
  return !failed;
}

busca_road *busca_road_create(const busca_road_def *def, busca_diag *diag) {
  busca_status st = busca_road_def_validate(def, diag);
  if (st != BUSCA_OK) return NULL;
  busca_road *r = calloc(1, sizeof *r);
  if (!r) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory creating a road");
    return NULL;
  }
  r->def = *def;
  r->L = def->cells;
  r->N = def->lanes;
  r->cap = r->L * r->N;
  size_t cap = (size_t)r->cap;
  int failed = 0;
  r->id = xcalloc(cap, sizeof(int32_t), &failed);
  r->cell = xcalloc(cap, sizeof(int32_t), &failed);
  r->lane = xcalloc(cap, sizeof(int32_t), &failed);
  r->speed = xcalloc(cap, sizeof(int32_t), &failed);
  r->vprev = xcalloc(cap, sizeof(int32_t), &failed);
  r->load = xcalloc(cap, sizeof(int32_t), &failed);
  r->dwell = xcalloc(cap, sizeof(int32_t), &failed);
  r->ncell = xcalloc(cap, sizeof(int32_t), &failed);
  r->kind = xcalloc(cap + 4, sizeof(uint8_t), &failed); /* + 4: 32-bit gathers */
  r->changed = xcalloc(cap, sizeof(uint8_t), &failed);
  r->order = xcalloc((size_t)cap + BUSCA_ORDER_PAD, sizeof(int32_t), &failed); /* zeros past n */
  r->scratch = xcalloc(cap, sizeof(int32_t), &failed);
  r->occ = xcalloc(cap, sizeof(int32_t), &failed);
  r->side = xcalloc((size_t)r->L, sizeof(int64_t), &failed);
  r->side8 = xcalloc((size_t)r->L + BUSCA_SIDE_PAD, 1, &failed);
  r->waits = xcalloc((size_t)r->L, sizeof(int32_t), &failed);
  r->K = def->vmax / def->a_dec;
  r->S_const = def->a_dec * r->K * (r->K + 1) / 2;
  r->look = 2 * def->vmax < r->L - 1 ? 2 * def->vmax : r->L - 1;
  r->lanes_isa = r->lanes_isa_best = busca_lanes_isa_detect();
  if (r->N > 1 && r->L >= BUSCA_LANES_MIN_CELLS && !lanes_alloc(r)) failed = 1;
  if (failed) {
    busca_road_destroy(r);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory creating a road of %d x %d cells",
                   def->lanes, def->cells);
    return NULL;
  }
  r->thr_slow = busca_rng_threshold(def->p_slow);
  r->thr_lane = busca_rng_threshold(def->p_lane);
  r->thr_alpha = busca_rng_threshold(def->alpha);
  if (def->alpha > 0.0 && def->alpha < 1.0) busca_geometric_init(&r->spawn_gaps, def->alpha);
  r->n_stops = (r->L + def->stop_spacing - 1) / def->stop_spacing;
  r->stats.waits = r->waits;
  busca_road_seed(r, 0, 0);
  busca_road_clear(r);
  return r;
}

void busca_road_destroy(busca_road *r) {
  if (!r) return;
  free(r->id);
  free(r->cell);
  free(r->lane);
  free(r->speed);
  free(r->vprev);
  free(r->load);
  free(r->dwell);
  free(r->ncell);
  free(r->kind);
  free(r->changed);
  free(r->order);
  free(r->scratch);
  free(r->occ);
  free(r->side);
  free(r->side8);
  free(r->waits);
  free(r->o8);
  free(r->o8_next);
  free(r->by_kind);
  free(r->lv);
  free(r->slow_rev);
  free(r->slow_stream);
  free(r->cand);
  free(r->brake_cap);
  free(r->vb_occ);
  free(r->vb_side);
  free(r->vb_crev);
  free(r->vb_rev);
  free(r->vb_fwd);
  free(r);
}

void busca_road_seed(busca_road *r, uint64_t seed, uint64_t stream) {
  busca_rng_seed(&r->rng, seed, stream);
  busca_bits_init(&r->slow_bits, r->thr_slow);
}

void busca_road_clear(busca_road *r) {
  busca_road_sync_vehicles(r); /* a batch group or the lanes records let go */
  r->n = r->n_bus = 0;
  r->lv_valid = 0;
  r->next_id = 0;
  r->t = 0;
  for (int32_t i = 0; i < r->cap; ++i) r->occ[i] = -1;
  r->occ_stale = 0;
  for (int32_t x = 0; x < r->L; ++x) r->side[x] = -1;
  memset(r->side8, 0, (size_t)r->L + BUSCA_SIDE_PAD);
  r->full_buses = r->waiting = 0;
  r->total_spawned = r->total_boarded = r->initial_passengers = 0;
  r->order_dirty = 0;
  r->o8_stale = r->kinds_stale = 1;
  const int32_t *waits = r->stats.waits;
  memset(&r->stats, 0, sizeof r->stats);
  r->stats.waits = waits;
}

void busca_road_sync_occ(busca_road *r) {
  busca_road_sync_vehicles(r);
  if (!r->occ_stale) return;
  for (int32_t c = 0; c < r->cap; ++c) r->occ[c] = -1;
  for (int32_t i = 0; i < r->n; ++i) r->occ[r->lane[i] * r->L + r->cell[i]] = i;
  r->occ_stale = 0;
}

static int bus_full(const busca_road *r, int32_t i) {
  return r->def.capacity > 0 && r->load[i] >= r->def.capacity;
}

/* Appends a vehicle without checks; the caller has validated the cell. */
static void push_vehicle(busca_road *r, busca_kind kind, int32_t lane, int32_t cell,
                         int32_t speed) {
  int32_t i = r->n++;
  r->id[i] = r->next_id++;
  r->kind[i] = (uint8_t)kind;
  r->lane[i] = lane;
  r->cell[i] = cell;
  r->speed[i] = speed;
  r->vprev[i] = speed;
  r->load[i] = 0;
  r->dwell[i] = 0;
  r->changed[i] = 0;
  r->order[i] = i;
  r->occ[lane * r->L + cell] = i;
  if (kind == BUSCA_BUS) r->n_bus++;
  r->order_dirty = 1;
  r->o8_stale = r->kinds_stale = 1;
  r->lv_valid = 0;
}

/* Draws k distinct entries of a[0..m-1] into a[0..k-1] (partial Fisher-Yates). */
static void choose_distinct(busca_rng *rng, int32_t *a, int32_t m, int32_t k) {
  for (int32_t j = 0; j < k; ++j) {
    int32_t pick = j + (int32_t)busca_rng_below(rng, (uint32_t)(m - j));
    int32_t tmp = a[j];
    a[j] = a[pick];
    a[pick] = tmp;
  }
}

busca_status busca_road_place_random(busca_road *r, busca_diag *diag) {
  busca_road_clear(r);
  int64_t n = busca_road_def_vehicles(&r->def);
  int64_t n_bus = busca_road_def_buses(&r->def);
  if (n > r->cap || n_bus > r->L)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "%lld vehicles do not fit on %d cells",
                          (long long)n, r->cap);
  /* Buses: distinct cells of lane 0. Marks in occ: -2 bus, -3 car. */
  for (int32_t x = 0; x < r->L; ++x) r->scratch[x] = x;
  choose_distinct(&r->rng, r->scratch, r->L, (int32_t)n_bus);
  for (int32_t j = 0; j < n_bus; ++j) r->occ[r->scratch[j]] = -2;
  /* Cars: distinct cells among the remaining ones of every lane. */
  int32_t m = 0;
  for (int32_t c = 0; c < r->cap; ++c)
    if (r->occ[c] == -1) r->scratch[m++] = c;
  choose_distinct(&r->rng, r->scratch, m, (int32_t)(n - n_bus));
  for (int32_t j = 0; j < n - n_bus; ++j) r->occ[r->scratch[j]] = -3;
  /* Number vehicles in ring order (cell, then lane). */
  for (int32_t x = 0; x < r->L; ++x) {
    for (int32_t l = 0; l < r->N; ++l) {
      int32_t mark = r->occ[l * r->L + x];
      if (mark == -1) continue;
      r->occ[l * r->L + x] = -1;
      push_vehicle(r, mark == -2 ? BUSCA_BUS : BUSCA_CAR, l, x, r->def.vmax);
    }
  }
  r->order_dirty = 0;
  return BUSCA_OK;
}

busca_status busca_road_add_vehicle(busca_road *r, busca_kind kind, int lane, int cell,
                                    int speed, busca_diag *diag) {
  const char *name = kind == BUSCA_BUS ? "bus" : "car";
  if (kind != BUSCA_CAR && kind != BUSCA_BUS)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "bad vehicle kind %d: allowed is car or bus",
                          (int)kind);
  if (lane < 0 || lane >= r->N)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "%s in lane %d: allowed is a lane in [1, %d]", name, lane + 1, r->N);
  if (cell < 0 || cell >= r->L)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "%s at cell %d: allowed is a cell in [0, %d]", name, cell, r->L - 1);
  if (speed < 0 || speed > r->def.vmax)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "%s with speed %d: allowed is a speed in [0, vmax=%d]", name, speed,
                          r->def.vmax);
  if (kind == BUSCA_BUS && lane != 0)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "bus in lane %d: buses must stay in lane 1, beside the sidewalk",
                          lane + 1);
  busca_road_sync_occ(r);
  if (r->occ[lane * r->L + cell] >= 0)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "two vehicles in lane %d cell %d: a cell holds at most one",
                          lane + 1, cell);
  push_vehicle(r, kind, lane, cell, speed);
  return BUSCA_OK;
}

static void side_set(busca_road *r, int32_t x, int64_t step) {
  r->side[x] = step;
  busca_side8_set(r, x, 1);
  r->waiting++;
}

busca_status busca_road_add_passenger(busca_road *r, int cell, int64_t appeared,
                                      busca_diag *diag) {
  if (cell < 0 || cell >= r->L)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "passenger at cell %d: allowed is a cell in [0, %d]", cell, r->L - 1);
  if (cell % r->def.stop_spacing != 0)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "passenger at cell %d: with stop_spacing %d passengers wait only at "
                          "cells that are multiples of %d",
                          cell, r->def.stop_spacing, r->def.stop_spacing);
  if (r->side[cell] >= 0)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "two passengers at sidewalk cell %d: a cell holds at most one", cell);
  side_set(r, cell, appeared > 0 ? appeared : 0);
  r->initial_passengers++;
  return BUSCA_OK;
}

const busca_road_def *busca_road_def_of(const busca_road *r) { return &r->def; }

int64_t busca_road_time(const busca_road *r) { return r->t; }

busca_vehicles busca_road_vehicles(const busca_road *r) {
  busca_road_sync_vehicles((busca_road *)r);
  busca_vehicles v;
  v.n = r->n;
  v.n_bus = r->n_bus;
  v.id = r->id;
  v.kind = r->kind;
  v.lane = r->lane;
  v.cell = r->cell;
  v.speed = r->speed;
  v.load = r->load;
  v.dwell = r->dwell;
  return v;
}

int32_t busca_road_vehicle_at(const busca_road *r, int lane, int cell) {
  if (lane < 0 || lane >= r->N || cell < 0 || cell >= r->L) return -1;
  busca_road_sync_occ((busca_road *)r);
  return r->occ[lane * r->L + cell];
}

const int64_t *busca_road_sidewalk(const busca_road *r) { return r->side; }

const busca_step_stats *busca_road_last_step(const busca_road *r) { return &r->stats; }

int32_t busca_road_bus_count(const busca_road *r) { return r->n_bus; }

int64_t busca_road_total_spawned(const busca_road *r) { return r->total_spawned; }

int64_t busca_road_total_boarded(const busca_road *r) { return r->total_boarded; }

static int kernel_applies(const busca_road *r, busca_kernel k) {
  switch (k) {
    case BUSCA_KERNEL_AUTO:
    case BUSCA_KERNEL_REFERENCE:
      return 1;
    case BUSCA_KERNEL_RING:
      return r->N == 1;
    case BUSCA_KERNEL_LANES:
      return r->L >= BUSCA_LANES_MIN_CELLS;
  }
  return 0;
}

busca_status busca_road_force_kernel(busca_road *r, busca_kernel k, busca_diag *diag) {
  if (!kernel_applies(r, k))
    return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                          "kernel %d does not apply to a road of %d x %d cells", (int)k, r->N,
                          r->L);
  if (k == BUSCA_KERNEL_LANES && !lanes_alloc(r))
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for the lanes kernel");
  r->forced = k;
  return BUSCA_OK;
}

busca_status busca_road_force_isa(busca_road *r, busca_isa isa, busca_diag *diag) {
  if ((int)isa < 0 || (int)isa > r->lanes_isa_best || (isa != BUSCA_ISA_SCALAR && isa != BUSCA_ISA_AVX512))
    return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                          "the lanes kernel has no %s path on this CPU (best: %s)",
                          busca_isa_name(isa), busca_isa_name((busca_isa)r->lanes_isa_best));
  r->lanes_isa = (int)isa;
  return BUSCA_OK;
}

busca_isa busca_road_isa(const busca_road *r) {
  return busca_road_kernel(r) == BUSCA_KERNEL_LANES && busca_lanes_vector(r) ? BUSCA_ISA_AVX512
                                                                               : BUSCA_ISA_SCALAR;
}

busca_kernel busca_road_kernel(const busca_road *r) {
  if (r->forced != BUSCA_KERNEL_AUTO) return r->forced;
  if (r->N == 1) return BUSCA_KERNEL_RING;
  return r->L >= BUSCA_LANES_MIN_CELLS ? BUSCA_KERNEL_LANES : BUSCA_KERNEL_REFERENCE;
}

static busca_status check_vehicles(const busca_road *r, busca_diag *diag) {
  int32_t buses = 0, full = 0;
  busca_road_sync_occ((busca_road *)r);
  for (int32_t i = 0; i < r->n; ++i) {
    int32_t l = r->lane[i], x = r->cell[i];
    if (l < 0 || l >= r->N || x < 0 || x >= r->L)
      return busca_diag_set(diag, BUSCA_ERR_STATE, "vehicle %d off the road at lane %d cell %d",
                            r->id[i], l + 1, x);
    if (r->occ[l * r->L + x] != i)
      return busca_diag_set(diag, BUSCA_ERR_STATE,
                            "vehicle %d at lane %d cell %d shares or lost its cell", r->id[i],
                            l + 1, x);
    if (r->speed[i] < 0 || r->speed[i] > r->def.vmax)
      return busca_diag_set(diag, BUSCA_ERR_STATE, "vehicle %d has speed %d", r->id[i],
                            r->speed[i]);
    if (r->kind[i] == BUSCA_BUS) {
      buses++;
      if (l != 0)
        return busca_diag_set(diag, BUSCA_ERR_STATE, "bus %d left lane 1 for lane %d",
                              r->id[i], l + 1);
      if (bus_full(r, i)) full++;
      if (r->def.capacity > 0 && r->load[i] > r->def.capacity)
        return busca_diag_set(diag, BUSCA_ERR_STATE, "bus %d carries %d > capacity %d",
                              r->id[i], r->load[i], r->def.capacity);
    }
  }
  int32_t occupied = 0;
  for (int32_t c = 0; c < r->cap; ++c)
    if (r->occ[c] >= 0) occupied++;
  if (occupied != r->n)
    return busca_diag_set(diag, BUSCA_ERR_STATE, "%d cells occupied by %d vehicles", occupied,
                          r->n);
  if (buses != r->n_bus || full != r->full_buses)
    return busca_diag_set(diag, BUSCA_ERR_STATE, "bus count %d/%d or full count %d/%d drifted",
                          buses, r->n_bus, full, r->full_buses);
  if (r->N == 1 && !r->order_dirty) {
    /* Ring order: walking leaders visits every vehicle once around the ring. */
    int64_t around = 0;
    for (int32_t i = 0; i < r->n; ++i) {
      int32_t gap = r->cell[(i + 1) % r->n] - r->cell[i];
      around += gap <= 0 ? gap + r->L : gap;
    }
    if (r->n > 0 && around != r->L)
      return busca_diag_set(diag, BUSCA_ERR_STATE, "single-lane ring order broken");
  }
  return BUSCA_OK;
}

static busca_status check_sidewalk(const busca_road *r, busca_diag *diag) {
  int32_t waiting = 0;
  for (int32_t x = 0; x < r->L; ++x) {
    int has = r->side[x] >= 0;
    if (has != r->side8[x] || (x < r->look && has != r->side8[r->L + x]))
      return busca_diag_set(diag, BUSCA_ERR_STATE, "sidewalk byte map disagrees at cell %d", x);
    if (has) {
      waiting++;
      if (x % r->def.stop_spacing != 0)
        return busca_diag_set(diag, BUSCA_ERR_STATE, "passenger off a stop at cell %d", x);
      if (r->side[x] > r->t)
        return busca_diag_set(diag, BUSCA_ERR_STATE, "passenger at cell %d from the future", x);
    }
  }
  if (waiting != r->waiting)
    return busca_diag_set(diag, BUSCA_ERR_STATE, "waiting count %d, sidewalk holds %d",
                          r->waiting, waiting);
  if (r->initial_passengers + r->total_spawned != r->total_boarded + r->waiting)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "passengers not conserved: %lld initial + %lld appeared != %lld "
                          "boarded + %d waiting",
                          (long long)r->initial_passengers, (long long)r->total_spawned,
                          (long long)r->total_boarded, r->waiting);
  return BUSCA_OK;
}

busca_status busca_road_check(const busca_road *r, busca_diag *diag) {
  busca_status st = check_vehicles(r, diag);
  if (st != BUSCA_OK) return st;
  return check_sidewalk(r, diag);
}
