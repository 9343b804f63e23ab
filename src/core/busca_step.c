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

/* The rule constants, copied by each kernel into locals (registers): stores
 * through the int32 vehicle arrays could otherwise alias the road's fields. */
typedef struct rules {
  int32_t L, vmax, a_dec, K, S_const, look, capacity, p_none;
  uint64_t thr_slow;
  uint64_t mask0, mask1; /* look-ahead bytes of the first two words */
} rules;

static inline uint64_t byte_mask(int32_t bytes) {
  if (bytes <= 0) return 0;
  return bytes >= 8 ? ~(uint64_t)0 : ((uint64_t)1 << (8 * bytes)) - 1;
}

static inline rules rules_of(const busca_road *r) {
  rules k = {r->L, r->def.vmax, r->def.a_dec, r->K, r->S_const, r->look,
             r->def.capacity, 2 * r->def.vmax + 1, r->thr_slow,
             byte_mask(r->look), byte_mask(r->look - 8)};
  return k;
}

static inline int32_t accelerate(int32_t v, int32_t vmax) { return v < vmax ? v + 1 : vmax; }

static inline int is_full(int32_t load, int32_t capacity) {
  return capacity > 0 && load >= capacity;
}

static inline uint64_t load_word(const uint8_t *p) {
  uint64_t w;
  memcpy(&w, p, sizeof w);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  w = __builtin_bswap64(w);
#endif
  return w;
}

/* Distance p to the nearest waiting passenger ahead of cell x (cells x+1 ..
 * x+look), or 2 vmax + 1 when there is none (MODEL.md). Reads the byte map
 * a word at a time: bytes are 0 or 1, so the lowest set bit marks the
 * first passenger; the mirrored cells past L make the window contiguous. */
static inline int32_t passenger_ahead(const uint8_t *side8, const rules *k, int32_t x) {
  const uint8_t *ahead = side8 + x + 1;
  if (k->look <= 16) { /* vmax <= 8: two words, no loop */
    uint64_t w0 = load_word(ahead) & k->mask0, w1 = load_word(ahead + 8) & k->mask1;
    if (w0) return (__builtin_ctzll(w0) >> 3) + 1;
    return w1 ? (__builtin_ctzll(w1) >> 3) + 9 : k->p_none;
  }
  for (int32_t off = 0; off < k->look; off += 8) {
    uint64_t w = load_word(ahead + off);
    int32_t rem = k->look - off;
    if (rem < 8) w &= ((uint64_t)1 << (8 * rem)) - 1;
    if (w) return off + (__builtin_ctzll(w) >> 3) + 1;
  }
  return k->p_none;
}

/* MODEL.md step 4 for a non-full bus: lim = min(v, dx), p <= look the
 * distance to the nearest passenger ahead, vp = v_prev. Case 1 (too fast to
 * stop: S > p) leaves lim; case 2 brakes early but never harder than a_dec;
 * otherwise the bus stops no further than the passenger. With no passenger
 * within 2 vmax (p = 2 vmax + 1) every case gives lim. */
static inline int32_t bus_brake(const rules *k, int32_t vp, int32_t lim, int32_t p) {
  /* all three cases computed, then selected: the case is data-dependent and
   * a branch on it would mispredict */
  int32_t S = k->K * vp - k->S_const;
  if (S > p) return lim;
  if (vp + k->a_dec >= p && p >= k->a_dec) return min32(lim, max32(vp - k->a_dec, k->a_dec));
  return min32(lim, p);
}

/* Bus loading: the passenger beside bus i boards. Rare; kept out of line. */
static __attribute__((noinline)) void board(busca_road *r, int32_t i, int32_t x) {
  r->waits[r->stats.boarded++] = (int32_t)(r->t - r->side[x]);
  r->side[x] = -1;
  busca_side8_set(r, x, 0);
  r->waiting--;
  r->total_boarded++;
  r->load[i]++;
  if (is_full(r->load[i], r->def.capacity)) r->full_buses++;
  r->dwell[i] = r->def.dwell - 1;
}

/* MODEL.md step 1: a passenger may appear at each empty stop cell with an
 * empty lane-1 cell beside it. Bernoulli(alpha) per stop cell, drawn as
 * geometric gaps between the successes (MODEL.md's notes). */
static inline void try_spawn(busca_road *r, int32_t x) {
  if (r->side[x] >= 0 || r->occ[x] >= 0) return;
  r->side[x] = r->t;
  busca_side8_set(r, x, 1);
  r->waiting++;
  r->stats.spawned++;
}

static void spawn(busca_road *r) {
  double alpha = r->def.alpha;
  int32_t d = r->def.stop_spacing;
  if (!(alpha > 0.0)) return;
  if (alpha >= 1.0) {
    for (int32_t j = 0; j < r->n_stops; ++j) try_spawn(r, j * d);
    return;
  }
  int64_t j = busca_geometric_draw(&r->spawn_gaps, &r->rng, r->n_stops);
  while (j < r->n_stops) {
    try_spawn(r, (int32_t)j * d);
    j += 1 + busca_geometric_draw(&r->spawn_gaps, &r->rng, r->n_stops - j - 1);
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

/* MODEL.md step 3, first two rules: acceleration (a dwelling bus counts
 * down and stays at 0), then bus loading. Returns the new speed; records
 * v_prev. */
static inline int32_t accelerate_and_load(busca_road *r, const rules *k, int32_t i) {
  int32_t v = r->speed[i];
  r->vprev[i] = v;
  if (r->kind[i] != BUSCA_BUS) return accelerate(v, k->vmax);
  if (r->dwell[i] > 0) {
    r->dwell[i]--;
    v = 0;
  } else {
    v = accelerate(v, k->vmax);
  }
  int32_t x = r->cell[i];
  if (r->side8[x] && !is_full(r->load[i], k->capacity)) {
    board(r, i, x);
    v = 0;
  }
  return v;
}

/* MODEL.md step 4, deceleration, for vehicle i with speed v and headway dx. */
static inline int32_t decelerate(const busca_road *r, const rules *k, int32_t i, int32_t v,
                                 int32_t dx) {
  int32_t lim = min32(v, dx);
  if (r->kind[i] != BUSCA_BUS || lim == 0 || is_full(r->load[i], k->capacity)) return lim;
  return bus_brake(k, r->vprev[i], lim, passenger_ahead(r->side8, k, r->cell[i]));
}

/* MODEL.md step 4, random slowdown. One Bernoulli(p_slow) bit per vehicle
 * (also at v = 0, where it cannot change anything: drawing keeps the loop
 * free of data-dependent branches); callers skip it after a lane change. */
static inline int32_t slow_down(busca_bits *bits, busca_rng *rng, int32_t v) {
  return v - ((v > 0) & busca_bits_next(bits, rng));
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

static inline int32_t advance(int32_t L, int32_t x, int32_t v) {
  x += v;
  return x >= L ? x - L : x;
}

/* ---- ring kernel (single lane) ----------------------------------------- */

static inline int32_t ring_gap(int32_t L, int32_t x, int32_t leader_cell) {
  int32_t dx = leader_cell - x - 1;
  return dx + ((dx >> 31) & L);
}

/* Running totals of the ring kernel, kept in registers. */
typedef struct ring_sums {
  int64_t moved_bus, moved_car;
  int32_t crossings;
} ring_sums;

/* What the ring kernel may assume of the road, so that the compiler can drop
 * the tests that cannot succeed: which kinds exist, whether buses have a
 * capacity, whether a dwell can outlast the boarding step (T_wait > 1). */
enum { KINDS_MIXED = 0, KINDS_BUSES = 1, KINDS_CARS = 2 };

/* The arrays the ring kernel walks, as locals (restrict: no two alias). */
typedef struct ring_arrays {
  int32_t *restrict cell, *restrict speed, *restrict occ;
} ring_arrays;

/* Phases 3 (unless done early), 4 and 5 for vehicle i of a single-lane
 * road whose leader stood at leader_old when the step began. The rules come
 * by value and the running state by pointer to locals of the caller, so
 * that after inlining they all live in registers. */
static inline __attribute__((always_inline)) void ring_vehicle(
    busca_road *r, const rules k, ring_arrays a, busca_rng *rng, busca_bits *bits,
    ring_sums *sums, int32_t i, int32_t leader_old, int phase3_done, int kinds, int limited,
    int long_dwell) {
  const int32_t x = a.cell[i];
  const int bus = kinds == KINDS_BUSES ? 1 : kinds == KINDS_CARS ? 0 : r->kind[i] == BUSCA_BUS;
  int32_t vp, v;
  if (phase3_done) {
    vp = r->vprev[i];
    v = a.speed[i];
  } else {
    vp = a.speed[i];
    v = accelerate(vp, k.vmax);
    if (bus) {
      if (long_dwell && r->dwell[i] > 0) {
        r->dwell[i]--;
        v = 0;
      }
      if (r->side8[x] && !(limited && is_full(r->load[i], k.capacity))) {
        board(r, i, x);
        v = 0;
      }
    }
  }
  v = min32(v, ring_gap(k.L, x, leader_old));
  if (bus && !(limited && is_full(r->load[i], k.capacity)))
    v = bus_brake(&k, vp, v, passenger_ahead(r->side8, &k, x));
  v = slow_down(bits, rng, v);
  a.speed[i] = v;
  int32_t to = x + v;
  if (bus) {
    sums->moved_bus += v;
    sums->crossings += to >= k.L;
  } else {
    sums->moved_car += v;
  }
  to = to >= k.L ? to - k.L : to;
  a.cell[i] = to;
  /* the last vehicle may already have moved into vehicle 0's old cell */
  if (a.occ[x] == i) a.occ[x] = -1;
  a.occ[to] = i;
}

/* Vehicles n-1 down to `early`, for one combination of assumptions. */
static inline __attribute__((always_inline)) int32_t ring_main(
    busca_road *r, const rules *rules_in, busca_rng *rng, busca_bits *bits_io,
    ring_sums *sums_io, int32_t early, int kinds, int limited, int long_dwell, int paper) {
  rules k = *rules_in;
  if (paper) { /* MODEL.md's vmax = 5, a_dec = 2 as constants: fewer live registers */
    k.vmax = 5;
    k.a_dec = 2;
    k.K = 2;
    k.S_const = 6;
    k.look = 10;
    k.p_none = 11;
    k.mask0 = ~(uint64_t)0;
    k.mask1 = 0xffff;
  }
  const ring_arrays a = {r->cell, r->speed, r->occ};
  busca_bits bits = *bits_io;
  ring_sums sums = *sums_io;
  int32_t leader_old = a.cell[0];
  for (int32_t i = r->n - 1; i >= early; --i) {
    int32_t x = a.cell[i];
    ring_vehicle(r, k, a, rng, &bits, &sums, i, leader_old, 0, kinds, limited, long_dwell);
    leader_old = x;
  }
  *bits_io = bits;
  *sums_io = sums;
  return leader_old;
}

#define RING_MAIN_VARIANT(name, kinds, limited, long_dwell, paper)                    \
  static __attribute__((noinline)) int32_t name(busca_road *r, const rules *k,         \
                                                busca_rng *rng, busca_bits *bits,      \
                                                ring_sums *sums, int32_t early) {      \
    return ring_main(r, k, rng, bits, sums, early, kinds, limited, long_dwell, paper); \
  }
RING_MAIN_VARIANT(ring_main_buses, KINDS_BUSES, 0, 0, 0)
RING_MAIN_VARIANT(ring_main_cars, KINDS_CARS, 0, 0, 0)
RING_MAIN_VARIANT(ring_main_mixed, KINDS_MIXED, 0, 0, 0)
RING_MAIN_VARIANT(ring_main_general, KINDS_MIXED, 1, 1, 0)
RING_MAIN_VARIANT(ring_main_buses_paper, KINDS_BUSES, 0, 0, 1)
RING_MAIN_VARIANT(ring_main_mixed_paper, KINDS_MIXED, 0, 0, 1)
#undef RING_MAIN_VARIANT

/* The hot loop of the benchmarks. Phases 3-5 fused in one pass over the
 * vehicles in reverse ring order: when vehicle i is decelerated, every
 * vehicle ahead of it has already done its phase 3 (loading), as the
 * parallel update requires, and i's leader has moved, so its old cell is
 * carried along. Vehicles at the start of the array within the look-ahead
 * of the last one get their phase 3 first (the ring wraps). Slowdown draws
 * come in reverse index order, as in general_parallel. Specialised loops
 * serve the common cases (unlimited capacity, T_wait = 1). */
static void ring_parallel(busca_road *r) {
  const rules k = rules_of(r);
  const int32_t n = r->n;
  if (n == 0) return;
  int32_t early = 0;
  const int32_t x_last = r->cell[n - 1];
  while (early < n - 1) {
    int32_t ahead = r->cell[early] - x_last;
    if (ahead <= 0) ahead += k.L;
    if (ahead > k.look) break;
    r->speed[early] = accelerate_and_load(r, &k, early);
    early++;
  }
  busca_rng rng = r->rng;
  busca_bits bits = r->slow_bits;
  ring_sums sums = {0, 0, 0};
  int32_t leader_old;
  if (k.capacity > 0 || r->def.dwell > 1)
    leader_old = ring_main_general(r, &k, &rng, &bits, &sums, early);
  else if (r->n_bus == 0)
    leader_old = ring_main_cars(r, &k, &rng, &bits, &sums, early);
  else if (k.vmax == 5 && k.a_dec == 2 && k.look == 10)
    leader_old = r->n_bus == n ? ring_main_buses_paper(r, &k, &rng, &bits, &sums, early)
                               : ring_main_mixed_paper(r, &k, &rng, &bits, &sums, early);
  else if (r->n_bus == n)
    leader_old = ring_main_buses(r, &k, &rng, &bits, &sums, early);
  else
    leader_old = ring_main_mixed(r, &k, &rng, &bits, &sums, early);
  const ring_arrays a = {r->cell, r->speed, r->occ};
  for (int32_t i = early - 1; i >= 0; --i) {
    int32_t x = r->cell[i];
    ring_vehicle(r, k, a, &rng, &bits, &sums, i, leader_old, 1, KINDS_MIXED, 1, 1);
    leader_old = x;
  }
  r->rng = rng;
  r->slow_bits = bits;
  busca_step_stats *s = &r->stats;
  s->moved[0] = sums.moved_bus + sums.moved_car;
  s->in_lane[0] = n;
  s->moved_bus = sums.moved_bus;
  s->moved_car = sums.moved_car;
  s->bus_crossings = sums.crossings;
}

static void ring_sequential(busca_road *r) {
  const rules k = rules_of(r);
  int32_t n = r->n;
  shuffle_order(r);
  for (int32_t j = 0; j < n; ++j) {
    int32_t i = r->order[j];
    int32_t x = r->cell[i];
    int32_t v = accelerate_and_load(r, &k, i);
    v = decelerate(r, &k, i, v, ring_gap(k.L, x, r->cell[i + 1 < n ? i + 1 : 0]));
    v = slow_down(&r->slow_bits, &r->rng, v);
    r->speed[i] = v;
    count_move(r, i, x, v);
    r->occ[x] = -1;
    r->cell[i] = advance(k.L, x, v);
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

static inline int32_t phase_three(busca_road *r, const rules *k, int32_t i) {
  r->changed[i] = 0;
  int32_t v = accelerate_and_load(r, k, i);
  r->speed[i] = v;
  if (r->N > 1 && r->kind[i] == BUSCA_CAR) try_lane_change(r, i, v);
  return v;
}

static inline int32_t own_gap(const busca_road *r, int32_t i) {
  return gap_ahead(r, r->lane[i], r->cell[i], min32(r->def.vmax, r->L - 1));
}

/* Phase 4 for vehicle i: deceleration, then slowdown unless it changed lanes. */
static inline int32_t phase_four(busca_road *r, const rules *k, int32_t i) {
  int32_t v = decelerate(r, k, i, r->speed[i], own_gap(r, i));
  return r->changed[i] ? v : slow_down(&r->slow_bits, &r->rng, v);
}

static void general_parallel(busca_road *r) {
  const rules k = rules_of(r);
  int32_t n = r->n;
  int shuffle = r->N > 1;
  if (shuffle) shuffle_order(r);
  for (int32_t j = 0; j < n; ++j) phase_three(r, &k, shuffle ? r->order[j] : j);
  for (int32_t i = n - 1; i >= 0; --i) { /* reverse, as ring_parallel */
    int32_t v = phase_four(r, &k, i);
    r->speed[i] = v;
    count_move(r, i, r->cell[i], v);
    r->ncell[i] = advance(k.L, r->cell[i], v);
  }
  for (int32_t i = 0; i < n; ++i) r->occ[r->lane[i] * k.L + r->cell[i]] = -1;
  for (int32_t i = 0; i < n; ++i) {
    r->cell[i] = r->ncell[i];
    r->occ[r->lane[i] * k.L + r->cell[i]] = i;
  }
}

static void general_sequential(busca_road *r) {
  const rules k = rules_of(r);
  shuffle_order(r);
  for (int32_t j = 0; j < r->n; ++j) {
    int32_t i = r->order[j];
    phase_three(r, &k, i);
    int32_t x = r->cell[i];
    int32_t v = phase_four(r, &k, i);
    r->speed[i] = v;
    count_move(r, i, x, v);
    r->occ[r->lane[i] * k.L + x] = -1;
    r->cell[i] = advance(k.L, x, v);
    r->occ[r->lane[i] * k.L + r->cell[i]] = i;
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
