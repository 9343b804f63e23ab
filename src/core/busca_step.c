/* busca_step.c - busca_road_step: picks a kernel, runs one step of MODEL.md
 * (spawn, (shuffle), acceleration, bus loading, lane change, deceleration,
 * random slowdown, movement) and finishes the step's counts; and the
 * pieces the fast kernels share (spawning, the shuffle, boarding).
 *
 * Kernels (busca_road.h's busca_kernel): the reference (busca_step_ref.c,
 * plain occupancy scans), the ring kernel for one lane (busca_step_ring.c)
 * and the bitmap kernel for several (busca_step_lanes.c). They give
 * identical trajectories for the same stream, since they all draw in the
 * order busca_step_internal.h states. Never allocates. */
#include "busca_batch_internal.h"
#include "busca_step_internal.h"

void busca_step_board(busca_road *r, int32_t i, int32_t x) {
  r->waits[r->stats.boarded++] = (int32_t)(r->t - r->side[x]);
  r->side[x] = -1;
  busca_side8_set(r, x, 0);
  r->waiting--;
  r->total_boarded++;
  r->load[i]++;
  if (busca_is_full(r->load[i], r->def.capacity)) r->full_buses++;
  r->dwell[i] = r->def.dwell - 1;
}

/* A passenger appears at stop cell x unless one waits there or a vehicle
 * stands beside it (lane-1 occupancy from occ8, a byte map, when given,
 * else from occ); without branches on the outcome (it is hard to predict
 * at high densities). The road's fields come in as locals: the byte-map
 * stores could alias them otherwise, and they were reloaded per cell. */
typedef struct spawn_ctx {
  int64_t *restrict side;
  uint8_t *restrict side8;
  const uint8_t *occ8;
  const int32_t *occ;
  int64_t t;
  int32_t L, look, added;
} spawn_ctx;

static inline __attribute__((always_inline)) void try_spawn(spawn_ctx *c, int use_map,
                                                            int32_t x) {
  int32_t empty = use_map ? c->occ8[x] == 0 : c->occ[x] < 0;
  int64_t s = c->side[x];
  int32_t ok = (s < 0) & empty;
  c->side[x] = ok ? c->t : s;
  c->side8[x] = (uint8_t)(c->side8[x] | ok);
  int32_t mirror = x < c->look ? c->L + x : x;
  c->side8[mirror] = (uint8_t)(c->side8[mirror] | ok);
  c->added += ok;
}

static inline __attribute__((always_inline)) void spawn_with(busca_road *r, const uint8_t *occ8,
                                                             int use_map) {
  double alpha = r->def.alpha;
  const int32_t d = r->def.stop_spacing, n_stops = r->n_stops;
  if (!(alpha > 0.0)) return;
  spawn_ctx c = {r->side, r->side8, occ8, r->occ, r->t, r->L, r->look, 0};
  if (alpha >= 1.0) {
    for (int32_t j = 0; j < n_stops; ++j) try_spawn(&c, use_map, j * d);
  } else {
    busca_rng rng = r->rng;
    const busca_geometric *g = &r->spawn_gaps;
    int64_t j = busca_geometric_draw(g, &rng, n_stops);
    while (j < n_stops) {
      try_spawn(&c, use_map, (int32_t)j * d);
      j += 1 + busca_geometric_draw(g, &rng, n_stops - j - 1);
    }
    r->rng = rng;
  }
  r->waiting += c.added;
  r->stats.spawned += c.added;
}

static inline __attribute__((always_inline)) void spawn(busca_road *r, const uint8_t *occ8) {
  if (occ8) spawn_with(r, occ8, 1);
  else spawn_with(r, NULL, 0);
}

void busca_step_spawn(busca_road *r) { spawn(r, NULL); }

void busca_step_spawn_map(busca_road *r, const uint8_t *occ8) { spawn(r, occ8); }

void busca_step_shuffle(busca_road *r) {
  int32_t *order = r->order;
  busca_rng rng = r->rng;
  for (int32_t k = r->n - 1; k > 0; --k) {
    int32_t j = (int32_t)busca_rng_below(&rng, (uint32_t)(k + 1));
    int32_t tmp = order[k];
    order[k] = order[j];
    order[j] = tmp;
  }
  r->rng = rng;
}

void busca_step_shuffle_ranked(busca_road *r, int32_t *restrict rank) {
  int32_t *restrict order = r->order;
  busca_rng rng = r->rng;
  const int32_t n = r->n;
  for (int32_t k = n - 1; k > 0; --k) {
    int32_t j = (int32_t)busca_rng_below(&rng, (uint32_t)(k + 1));
    int32_t tmp = order[k], put = order[j];
    order[k] = put; /* final: later swaps stay below k */
    order[j] = tmp;
    rank[put] = k;
  }
  if (n > 0) rank[order[0]] = 0;
  r->rng = rng;
}

/* Single-lane roads need vehicles in ring order; explicit states may add
 * them in any order. Re-numbers indices by cell (ids are kept). Runs once,
 * before the first step after additions; uses only preallocated scratch. */
static void sort_ring_order(busca_road *r) {
  busca_road_sync_occ(r);
  r->lv_valid = 0;
  int32_t n = r->n;
  int32_t *perm = r->scratch; /* perm[new] = old */
  int32_t m = 0;
  for (int32_t x = 0; x < r->L; ++x)
    for (int32_t l = 0; l < r->N; ++l)
      if (r->occ[l * r->L + x] >= 0) perm[m++] = r->occ[l * r->L + x];
  int32_t *arrays32[] = {r->id, r->cell, r->lane, r->speed, r->vprev, r->load, r->dwell};
  for (size_t a = 0; a < sizeof arrays32 / sizeof arrays32[0]; ++a) {
    int32_t *arr = arrays32[a];
    for (int32_t k = 0; k < n; ++k) r->ncell[k] = arr[perm[k]];
    memcpy(arr, r->ncell, (size_t)n * sizeof(int32_t));
  }
  for (int32_t k = 0; k < n; ++k) r->ncell[k] = r->kind[perm[k]];
  for (int32_t k = 0; k < n; ++k) r->kind[k] = (uint8_t)r->ncell[k];
  for (int32_t k = 0; k < n; ++k) {
    r->order[k] = k;
    r->changed[k] = 0;
    r->occ[r->lane[k] * r->L + r->cell[k]] = k;
  }
  r->order_dirty = 0;
  r->kinds_stale = 1;
}

void busca_road_step(busca_road *r) {
  busca_kernel kernel = busca_road_kernel(r);
  /* the lanes kernel keeps its own records; the others need the arrays */
  if (kernel != BUSCA_KERNEL_LANES || !r->lv_valid) busca_road_sync_vehicles(r);
  if (r->order_dirty) sort_ring_order(r);
  busca_road_begin_step(r);

  int sequential = r->def.update == BUSCA_UPDATE_SEQUENTIAL;
  if (kernel != BUSCA_KERNEL_LANES) {
    busca_road_sync_occ(r);
    r->lv_valid = 0;
  }
  switch (kernel) {
    case BUSCA_KERNEL_RING:
      if (sequential) busca_ring_sequential(r);
      else busca_ring_parallel(r);
      break;
    case BUSCA_KERNEL_LANES:
      if (sequential) busca_lanes_sequential(r);
      else busca_lanes_parallel(r);
      break;
    case BUSCA_KERNEL_AUTO:
    case BUSCA_KERNEL_REFERENCE:
      if (sequential) busca_ref_sequential(r);
      else busca_ref_parallel(r);
      break;
  }
  if (kernel != BUSCA_KERNEL_LANES) r->o8_stale = 1; /* the lanes kernel says what it left stale */
  busca_road_end_step(r);
}
