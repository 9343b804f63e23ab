/* busca_step.c - one step of MODEL.md: spawn, (shuffle), acceleration,
 * bus loading, lane change, deceleration, random slowdown, movement.
 *
 * Two kernels compute the same rules. The ring kernel (single lane) takes
 * each vehicle's headway from its leader's cell; the general kernel scans
 * the occupancy grid. With the same random stream they give identical
 * trajectories on single-lane roads (tested), since both draw in the same
 * order: spawn draws, then (when the order matters) one shuffle, then per
 * vehicle the lane-change and slowdown draws.
 *
 * Choices where MODEL.md leaves room, documented in the README:
 * - On a single lane with parallel update the processing order cannot
 *   change the outcome (no lane changes; every rule reads the state at the
 *   start of its phase), so the shuffle is skipped there.
 * - A slowdown draw is skipped when v = 0 (it could not change v).
 * - Lane change: the adjacent lane with the largest headway is chosen first
 *   (ties at random); the change happens only if that lane's headway is
 *   strictly larger than dx, the cell beside is empty and the move is safe.
 * Never allocates. */
#include <string.h>

#include "busca_road_internal.h"

static inline int32_t min32(int32_t a, int32_t b) { return a < b ? a : b; }
static inline int32_t max32(int32_t a, int32_t b) { return a > b ? a : b; }

/* Bits k = 0..len-1 of the sidewalk bitmap at cells start, start+1, ...
 * (no wrap: start + len <= L), len <= 57. */
static inline uint64_t bits_nowrap(const uint64_t *w, int32_t start, int32_t len) {
  int32_t wi = start >> 6, sh = start & 63;
  uint64_t v = w[wi] >> sh;
  if (sh + len > 64) v |= w[wi + 1] << (64 - sh);
  return v & (((uint64_t)1 << len) - 1);
}

/* Distance p to the nearest waiting passenger ahead of cell x (cells x+1 ..
 * x+look), or 2 vmax + 1 when there is none. */
static inline int32_t passenger_ahead(const busca_road *r, int32_t x) {
  int32_t start = x + 1 == r->L ? 0 : x + 1;
  int32_t len = r->look;
  uint64_t bits;
  if (start + len <= r->L) {
    bits = bits_nowrap(r->side_bits, start, len);
  } else {
    int32_t first = r->L - start;
    bits = bits_nowrap(r->side_bits, start, first) |
           (bits_nowrap(r->side_bits, 0, len - first) << first);
  }
  if (!bits) return 2 * r->def.vmax + 1;
  return __builtin_ctzll(bits) + 1;
}

static inline int bus_full(const busca_road *r, int32_t i) {
  return r->def.capacity > 0 && r->load[i] >= r->def.capacity;
}

/* MODEL.md step 1: a passenger may appear at each empty stop cell with an
 * empty lane-1 cell beside it. Bernoulli(alpha) per stop cell, drawn as
 * geometric gaps between candidate cells when alpha is small. */
static inline void try_spawn(busca_road *r, int32_t x) {
  if (r->side[x] >= 0 || r->occ[x] >= 0) return;
  r->side[x] = r->t;
  r->side_bits[x >> 6] |= (uint64_t)1 << (x & 63);
  r->waiting++;
  r->stats.spawned++;
}

static void spawn(busca_road *r) {
  double alpha = r->def.alpha;
  int32_t d = r->def.stop_spacing;
  if (!(alpha > 0.0)) return;
  if (alpha > 0.25) {
    for (int32_t j = 0; j < r->n_stops; ++j)
      if (busca_rng_bernoulli(&r->rng, r->thr_alpha)) try_spawn(r, j * d);
    return;
  }
  int64_t j = busca_rng_geometric(&r->rng, r->log1m_alpha, r->n_stops);
  while (j < r->n_stops) {
    try_spawn(r, (int32_t)j * d);
    j += 1 + busca_rng_geometric(&r->rng, r->log1m_alpha, r->n_stops);
  }
}

static void shuffle_order(busca_road *r) {
  for (int32_t k = r->n - 1; k > 0; --k) {
    int32_t j = (int32_t)busca_rng_below(&r->rng, (uint32_t)(k + 1));
    int32_t tmp = r->order[k];
    r->order[k] = r->order[j];
    r->order[j] = tmp;
  }
}

/* MODEL.md step 3, first two rules: acceleration (or dwelling), then bus
 * loading. Returns the new speed; records v_prev. */
static inline int32_t accelerate_and_load(busca_road *r, int32_t i) {
  int32_t v = r->speed[i];
  r->vprev[i] = v;
  r->changed[i] = 0;
  if (r->kind[i] != BUSCA_BUS) return v + 1 < r->def.vmax ? v + 1 : r->def.vmax;
  if (r->dwell[i] > 0) {
    r->dwell[i]--;
    v = 0;
  } else {
    v = v + 1 < r->def.vmax ? v + 1 : r->def.vmax;
  }
  int32_t x = r->cell[i];
  if (r->side[x] >= 0 && !bus_full(r, i)) {
    r->waits[r->stats.boarded++] = (int32_t)(r->t - r->side[x]);
    r->side[x] = -1;
    r->side_bits[x >> 6] &= ~((uint64_t)1 << (x & 63));
    r->waiting--;
    r->total_boarded++;
    r->load[i]++;
    if (bus_full(r, i)) r->full_buses++;
    r->dwell[i] = r->def.dwell - 1;
    v = 0;
  }
  return v;
}

/* MODEL.md step 4 for a bus with accelerated speed v and headway dx. */
static inline int32_t bus_decelerate(const busca_road *r, int32_t i, int32_t v, int32_t dx) {
  int32_t lim = min32(v, dx);
  if (bus_full(r, i)) return lim;
  int32_t p = passenger_ahead(r, r->cell[i]);
  if (p > r->look) return lim; /* none: every case reduces to min(v, dx) */
  int32_t vp = r->vprev[i], a = r->def.a_dec;
  int32_t S = r->K * vp - r->S_const;
  if (S > p) return lim;
  if (vp + a >= p && p >= a) return min32(lim, max32(vp - a, a));
  return min32(lim, p);
}

/* Deceleration and random slowdown (MODEL.md step 4). */
static inline int32_t decelerate(busca_road *r, int32_t i, int32_t v, int32_t dx) {
  v = r->kind[i] == BUSCA_BUS ? bus_decelerate(r, i, v, dx) : min32(v, dx);
  if (v > 0 && !r->changed[i] && busca_rng_bernoulli(&r->rng, r->thr_slow)) v--;
  return v;
}

static inline void count_move(busca_road *r, int32_t i, int32_t from, int32_t v) {
  busca_step_stats *s = &r->stats;
  s->moved[r->lane[i]] += v;
  s->in_lane[r->lane[i]]++;
  if (r->kind[i] == BUSCA_BUS) {
    s->moved_bus += v;
    if (from + v >= r->L) s->bus_crossings++;
  } else {
    s->moved_car += v;
  }
}

static inline int32_t advance(const busca_road *r, int32_t x, int32_t v) {
  x += v;
  return x >= r->L ? x - r->L : x;
}

/* ---- ring kernel (single lane) ----------------------------------------- */

static inline int32_t ring_gap(const busca_road *r, int32_t i, int32_t leader_cell) {
  int32_t dx = leader_cell - r->cell[i] - 1;
  return dx < 0 ? dx + r->L : dx;
}

static void ring_parallel(busca_road *r) {
  int32_t n = r->n;
  for (int32_t i = 0; i < n; ++i) r->speed[i] = accelerate_and_load(r, i);
  int32_t first_cell = n > 0 ? r->cell[0] : 0;
  for (int32_t i = 0; i < n; ++i) {
    int32_t leader_cell = i + 1 < n ? r->cell[i + 1] : first_cell;
    int32_t x = r->cell[i];
    int32_t v = decelerate(r, i, r->speed[i], ring_gap(r, i, leader_cell));
    r->speed[i] = v;
    count_move(r, i, x, v);
    r->occ[x] = -1;
    r->cell[i] = advance(r, x, v);
  }
  for (int32_t i = 0; i < n; ++i) r->occ[r->cell[i]] = i;
}

static void ring_sequential(busca_road *r) {
  int32_t n = r->n;
  shuffle_order(r);
  for (int32_t k = 0; k < n; ++k) {
    int32_t i = r->order[k];
    int32_t x = r->cell[i];
    int32_t v = accelerate_and_load(r, i);
    v = decelerate(r, i, v, ring_gap(r, i, r->cell[i + 1 < n ? i + 1 : 0]));
    r->speed[i] = v;
    count_move(r, i, x, v);
    r->occ[x] = -1;
    r->cell[i] = advance(r, x, v);
    r->occ[r->cell[i]] = i;
  }
}

/* ---- general kernel (occupancy grid) ------------------------------------ */

/* Empty cells ahead of x in lane l, at most limit (<= L - 1). */
static inline int32_t gap_ahead(const busca_road *r, int32_t l, int32_t x, int32_t limit) {
  const int32_t *occ = r->occ + (size_t)l * (size_t)r->L;
  int32_t c = x;
  for (int32_t k = 0; k < limit; ++k) {
    if (++c == r->L) c = 0;
    if (occ[c] >= 0) return k;
  }
  return limit;
}

/* Safety rule: the nearest vehicle j within vmax cells behind x in lane l,
 * with g empty cells between, must satisfy g + v >= v_j - a_dec. */
static inline int lane_change_safe(const busca_road *r, int32_t l, int32_t x, int32_t v) {
  const int32_t *occ = r->occ + (size_t)l * (size_t)r->L;
  int32_t c = x;
  for (int32_t g = 0; g < r->def.vmax; ++g) {
    if (--c < 0) c = r->L - 1;
    int32_t j = occ[c];
    if (j >= 0) return g + v >= r->speed[j] - r->def.a_dec;
  }
  return 1;
}

/* MODEL.md step 3, lane change of car i with accelerated speed v. */
static void try_lane_change(busca_road *r, int32_t i, int32_t v) {
  int32_t l = r->lane[i], x = r->cell[i], L = r->L;
  int32_t limit_own = min32(r->def.vmax, L - 1);
  int32_t dx = gap_ahead(r, l, x, limit_own);
  if (v <= dx) return;
  if (!busca_rng_bernoulli(&r->rng, r->thr_lane)) return;
  int has_left = l > 0, has_right = l + 1 < r->N;
  int32_t target, headway;
  if (has_left && has_right) {
    /* Two candidates: compare true headways (up to L - 1). */
    int32_t h_lo = gap_ahead(r, l - 1, x, L - 1), h_hi = gap_ahead(r, l + 1, x, L - 1);
    if (h_lo == h_hi) {
      int up = (int)(busca_rng_next(&r->rng) >> 63);
      target = up ? l + 1 : l - 1;
      headway = h_lo;
    } else if (h_lo > h_hi) {
      target = l - 1;
      headway = h_lo;
    } else {
      target = l + 1;
      headway = h_hi;
    }
  } else {
    /* One candidate: only "headway > dx" matters and dx < vmax. */
    target = has_left ? l - 1 : l + 1;
    headway = gap_ahead(r, target, x, limit_own);
  }
  if (headway <= dx) return;
  if (r->occ[target * L + x] >= 0) return;
  if (!lane_change_safe(r, target, x, v)) return;
  r->occ[l * L + x] = -1;
  r->occ[target * L + x] = i;
  r->lane[i] = target;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

static inline int32_t phase_three(busca_road *r, int32_t i) {
  int32_t v = accelerate_and_load(r, i);
  r->speed[i] = v;
  if (r->N > 1 && r->kind[i] == BUSCA_CAR) try_lane_change(r, i, v);
  return v;
}

static inline int32_t own_gap(const busca_road *r, int32_t i) {
  return gap_ahead(r, r->lane[i], r->cell[i], min32(r->def.vmax, r->L - 1));
}

static void general_parallel(busca_road *r) {
  int32_t n = r->n;
  int shuffle = r->N > 1;
  if (shuffle) shuffle_order(r);
  for (int32_t k = 0; k < n; ++k) phase_three(r, shuffle ? r->order[k] : k);
  for (int32_t i = 0; i < n; ++i) {
    int32_t v = decelerate(r, i, r->speed[i], own_gap(r, i));
    r->speed[i] = v;
    count_move(r, i, r->cell[i], v);
    r->ncell[i] = advance(r, r->cell[i], v);
  }
  for (int32_t i = 0; i < n; ++i) r->occ[r->lane[i] * r->L + r->cell[i]] = -1;
  for (int32_t i = 0; i < n; ++i) {
    r->cell[i] = r->ncell[i];
    r->occ[r->lane[i] * r->L + r->cell[i]] = i;
  }
}

static void general_sequential(busca_road *r) {
  shuffle_order(r);
  for (int32_t k = 0; k < r->n; ++k) {
    int32_t i = r->order[k];
    phase_three(r, i);
    int32_t x = r->cell[i];
    int32_t v = decelerate(r, i, r->speed[i], own_gap(r, i));
    r->speed[i] = v;
    count_move(r, i, x, v);
    r->occ[r->lane[i] * r->L + x] = -1;
    r->cell[i] = advance(r, x, v);
    r->occ[r->lane[i] * r->L + r->cell[i]] = i;
  }
}

/* Single-lane roads need vehicles in ring order; explicit states may add
 * them in any order. Re-numbers indices by cell (ids are kept). Runs once,
 * before the first step after additions; uses only preallocated scratch. */
static void sort_ring_order(busca_road *r) {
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
}

void busca_road_step(busca_road *r) {
  if (r->order_dirty) sort_ring_order(r);
  r->t++;
  busca_step_stats *s = &r->stats;
  const int32_t *waits = s->waits;
  memset(s, 0, sizeof *s);
  s->waits = waits;
  s->step = r->t;

  spawn(r);
  int ring = r->N == 1 && !r->force_general;
  if (r->def.update == BUSCA_UPDATE_SEQUENTIAL) {
    if (ring) ring_sequential(r);
    else general_sequential(r);
  } else {
    if (ring) ring_parallel(r);
    else general_parallel(r);
  }
  r->total_spawned += s->spawned;
  s->full_buses = r->full_buses;
  s->waiting = r->waiting;
}
