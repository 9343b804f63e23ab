/* busca_step_lanes.c - the lanes kernel: any number of lanes (L >= 32).
 *
 * Every lane keeps a byte map (layout in busca_road_internal.h) holding the
 * speed + 1 of the vehicle in each cell: headways ahead and the trailing
 * vehicle of the lane-change safety rule (and its speed) are one unaligned
 * 64-bit read and a count of zeros, never a scan (only the true headways of
 * a middle lane with two candidates, MODEL.md's "largest headway", read on
 * word by word). The vehicles' hot state lives in one 16-byte record each
 * (r->lv); the road's arrays and the index grid `occ` are brought up to
 * date only when a view or another kernel needs them (busca_lanes_sync_out,
 * busca_road_sync_occ). Same rules, order and draws as the reference
 * kernel, so the same trajectories (tests/unit/test_core.c, kernels_agree).
 *
 * Parallel update, in passes that each do one thing with few branches:
 * phase 3 (two lanes: without a walk in the shuffled order, new speeds and
 * a test that finds the few cars that may change lanes in any order, in
 * index order, then only those in rank order, the safety rule's "already
 * updated if earlier in the order" decided by rank: see "Phase 3" below;
 * three or four lanes: every vehicle in the shuffled order, its new speed
 * published in the map at its turn, phase_three_walk); the slowdown
 * bits of every vehicle that did not change lanes, in reverse index order as
 * the reference draws them; then deceleration and movement, buses and cars
 * in separate loops (by_kind), into the next step's maps. Sequential
 * update: each vehicle in the shuffled order moves in the maps before the
 * next one starts. Never allocates.
 *
 * Two lanes with p_l = 1, vmax <= 7, no capacity and T_wait = 1 (the
 * bench's and the paper's two-lane case) take the vector path of
 * busca_step_lanes_avx512.c instead when the CPU has AVX-512 and BMI2
 * (r->lanes_isa; busca_road_force_isa for the tests). */
#include "busca_step_internal.h"

enum { M = BUSCA_O8_MIRROR };

typedef int32_t busca_v4i __attribute__((vector_size(16)));

static inline uint8_t *row_of(uint8_t *maps, int32_t stride, int32_t lane) {
  return maps + (size_t)lane * (size_t)stride + M;
}

/* Empty cells ahead of x, at most vmax (<= 31); `small` (a constant after
 * inlining) says vmax <= 7: one word. */
static inline __attribute__((always_inline)) int32_t gap_ahead_k(const uint8_t *row, int32_t x,
                                                                 int32_t vmax, int small) {
  if (small) {
    uint64_t w = busca_load_word(row + x + 1) | ((uint64_t)1 << (8 * vmax));
    return __builtin_ctzll(w) >> 3;
  }
  for (int32_t off = 0; off < vmax; off += 8) {
    uint64_t w = busca_load_word(row + x + 1 + off);
    if (w) return busca_min32(off + (__builtin_ctzll(w) >> 3), vmax);
  }
  return vmax;
}

static inline int32_t gap_ahead(const uint8_t *row, int32_t x, int32_t vmax) {
  return gap_ahead_k(row, x, vmax, vmax <= 7);
}

/* Empty cells between x and the nearest vehicle behind it, at most vmax:
 * vmax means none within vmax cells; `small` as in gap_ahead_k. */
static inline __attribute__((always_inline)) int32_t gap_behind_k(const uint8_t *row, int32_t x,
                                                                  int32_t vmax, int small) {
  if (small) { /* byte 7 is cell x - 1 */
    uint64_t w = busca_load_word(row + x - 8) | ((uint64_t)1 << (8 * (7 - vmax)));
    return __builtin_clzll(w) >> 3;
  }
  for (int32_t off = 0; off < vmax; off += 8) {
    uint64_t w = busca_load_word(row + x - 8 - off);
    if (w) return busca_min32(off + (__builtin_clzll(w) >> 3), vmax);
  }
  return vmax;
}

static inline int32_t gap_behind(const uint8_t *row, int32_t x, int32_t vmax) {
  return gap_behind_k(row, x, vmax, vmax <= 7);
}

/* True headway ahead of x (cells x+1 .. x+L-1), L - 1 when the lane holds
 * no other vehicle: the reference's empty_ahead(lane, x, L - 1). */
static int32_t headway_true(const uint8_t *row, int32_t L, int32_t x) {
  for (int32_t off = 0; off < L - 1; off += 8) {
    int32_t c = x + 1 + off;
    c -= c >= L ? L : 0;
    uint64_t w = busca_load_word(row + c);
    if (L - 1 - off < 8) w &= busca_byte_mask(L - 1 - off);
    if (w) return off + (__builtin_ctzll(w) >> 3);
  }
  return L - 1;
}

/* Cell c's byte and its mirrors (both when L < 2 M). */
static inline void cell_put(uint8_t *row, int32_t L, int32_t c, uint8_t on) {
  row[c] = on;
  row[c < M ? c + L : c] = on;
  row[c >= L - M ? c - L : c] = on;
}

static inline void copy_mirrors(uint8_t *row, int32_t L) {
  memcpy(row - M, row + L - M, M);
  memcpy(row + L, row, M);
}

void busca_lanes_sync_out(busca_road *r) {
  for (int32_t i = 0; i < r->n; ++i) {
    const busca_lane_vehicle *v = &r->lv[i];
    r->cell[i] = v->cell;
    r->load[i] = v->load;
    r->dwell[i] = v->dwell;
    r->speed[i] = v->speed;
    r->vprev[i] = v->vprev;
    r->lane[i] = v->lane;
  }
  r->vehicles_stale = 0;
}

/* Rebuilds what other kernels or additions left stale. */
static void prepare(busca_road *r) {
  if (!r->lv_valid) {
    for (int32_t i = 0; i < r->n; ++i) {
      busca_lane_vehicle *v = &r->lv[i];
      v->cell = r->cell[i];
      v->load = r->load[i];
      v->dwell = r->dwell[i];
      v->speed = (uint8_t)r->speed[i];
      v->vprev = (uint8_t)r->vprev[i];
      v->lane = (uint8_t)r->lane[i];
      v->kind = r->kind[i];
    }
    r->lv_valid = 1;
  }
  if (r->o8_stale) {
    memset(r->o8, 0, (size_t)r->N * (size_t)r->o8_stride);
    for (int32_t l = 0; l < BUSCA_MAX_LANES; ++l) r->lane_count[l] = 0;
    for (int32_t i = 0; i < r->n; ++i) {
      const busca_lane_vehicle *v = &r->lv[i];
      cell_put(row_of(r->o8, r->o8_stride, v->lane), r->L, v->cell, (uint8_t)(v->speed + 1));
      r->lane_count[v->lane]++;
    }
    r->o8_stale = 0;
  }
  if (r->kinds_stale) {
    int32_t b = 0, c = r->n_bus;
    for (int32_t i = 0; i < r->n; ++i) r->by_kind[r->lv[i].kind == BUSCA_BUS ? b++ : c++] = i;
    r->kinds_stale = 0;
  }
}

/* The lane-change safety rule for a car (speed v) moving beside x into
 * the lane of map row `row`: the trailing vehicle's speed is its byte - 1
 * (read in its own cell: only those are exact). */
static inline int safe(const busca_road *r, const uint8_t *row, int32_t x, int32_t v) {
  int32_t vmax = r->def.vmax, g = gap_behind(row, x, vmax);
  if (g >= vmax) return 1;
  int32_t c = x - 1 - g;
  c += (c >> 31) & r->L;
  return g + v >= row[c] - 1 - r->def.a_dec;
}

/* MODEL.md step 3, lane change of car i with speed v > dx (its headway). */
static void lane_change(busca_road *r, int32_t i, int32_t v, int32_t dx) {
  const int32_t L = r->L, S = r->o8_stride, vmax = r->def.vmax;
  const int32_t l = r->lv[i].lane, x = r->lv[i].cell;
  if (!busca_rng_bernoulli(&r->rng, r->thr_lane)) return;
  uint8_t *own = row_of(r->o8, S, l);
  int32_t target, h;
  if (l > 0 && l + 1 < r->N) {
    int32_t h_lo = headway_true(own - S, L, x), h_hi = headway_true(own + S, L, x);
    target = busca_pick_lane(&r->rng, l, h_lo, h_hi, &h);
  } else {
    target = l > 0 ? l - 1 : l + 1;
    h = gap_ahead(row_of(r->o8, S, target), x, vmax);
  }
  uint8_t *row = row_of(r->o8, S, target);
  if (h <= dx || row[x] || !safe(r, row, x, v)) return;
  cell_put(own, L, x, 0);
  cell_put(row, L, x, (uint8_t)(v + 1));
  r->lv[i].lane = (uint8_t)target;
  r->lane_count[l]--;
  r->lane_count[target]++;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

/* Bus loading on a record (busca_step_board's books). */
static __attribute__((noinline)) void board(busca_road *r, busca_lane_vehicle *v, int32_t x) {
  r->waits[r->stats.boarded++] = (int32_t)(r->t - r->side[x]);
  r->side[x] = -1;
  busca_side8_set(r, x, 0);
  r->waiting--;
  r->total_boarded++;
  v->load++;
  if (busca_is_full(v->load, r->def.capacity)) r->full_buses++;
  v->dwell = r->def.dwell - 1;
}

/* ---- parallel ------------------------------------------------------------ */

/* Phase 3 of the parallel update, without walking every vehicle in the
 * shuffled order. Acceleration and loading give each vehicle a new speed
 * that no other vehicle's turn can change; what the order decides is only
 * the lane changes, and a car's change depends on the others only through
 * the occupancy near it and the speed of its trailing vehicle in the target
 * lane (the new one when that vehicle came earlier in the order, the old
 * one otherwise). So:
 * 1. every vehicle in index order: the new speed; its index in its cell
 *    (r->occ as scratch); and for a car, whether a change (or, with a lane-
 *    change draw, an incentive v > dx) is possible at all in any order: its
 *    bit set at its rank in r->cand. dx at its turn is at least dlo, the
 *    empty cells ahead in its lane with the adjacent lanes' vehicles counted
 *    too (only those can move in). With two lanes and p_l = 1 (no draws),
 *    also: the cell beside must be empty (its occupant could only move into
 *    the car's cell) and hhi > dlo, hhi the headway in the other lane
 *    counting only cells occupied in both lanes (neither occupant can
 *    leave), an upper bound of that lane's headway at the car's turn;
 * 2. the candidates in rank order, each with MODEL.md's rule on the maps as
 *    they stand (the earlier candidates' changes applied; no other vehicle
 *    can have changed), the trailing vehicle's speed chosen by rank.
 * The draws come in the reference's order: only cars with v > dx at their
 * turn draw, and every one of them is a candidate. */

/* High bit of each byte of w set iff the byte is nonzero (bytes <= 0x80). */
static inline uint64_t nonzero_bytes(uint64_t w) {
  return ((w + 0x7f7f7f7f7f7f7f7fu) | w) & 0x8080808080808080u;
}

/* Step 1's test for a car at x with new speed v, own row `own`, adjacent
 * rows lo and hi (the same row twice at an edge). */
static inline __attribute__((always_inline)) int32_t may_change(const uint8_t *own,
                                                                const uint8_t *lo,
                                                                const uint8_t *hi, int32_t x,
                                                                int32_t v, int32_t vmax,
                                                                int small, int tight) {
  if (!small) {
    int32_t dlo = busca_min32(gap_ahead_k(own, x, vmax, 0),
                              busca_min32(gap_ahead_k(lo, x, vmax, 0), gap_ahead_k(hi, x, vmax, 0)));
    return v > dlo;
  }
  const uint64_t stop = (uint64_t)0x80 << (8 * vmax);
  uint64_t no = nonzero_bytes(busca_load_word(own + x + 1));
  uint64_t nl = nonzero_bytes(busca_load_word(lo + x + 1));
  uint64_t nh = tight ? nl : nonzero_bytes(busca_load_word(hi + x + 1));
  int32_t dlo = __builtin_ctzll(no | nl | nh | stop) >> 3;
  if (!tight) return v > dlo;
  int32_t hhi = __builtin_ctzll((no & nl) | stop) >> 3;
  return (v > dlo) & (hhi > dlo) & (lo[x] == 0);
}

/* Step 1 for the buses (all in lane 0), then for the cars; `multi`: several
 * lanes. */
static inline __attribute__((always_inline)) void speeds_buses(busca_road *r,
                                                               const busca_rules *k,
                                                               int limited, int multi) {
  const int32_t vmax = k->vmax, cap = k->capacity, n_bus = r->n_bus;
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind;
  int32_t *restrict at = r->occ;
  const uint8_t *side8 = r->side8; /* boarding writes it: not restrict */
  /* a branch on boarding (a few per cent of the buses a step) costs less
   * than doing its books without one */
  for (int32_t b = 0; b < n_bus; ++b) {
    const int32_t i = list[b];
    busca_lane_vehicle *veh = &lv[i];
    const int32_t x = veh->cell, vp = veh->speed;
    veh->vprev = (uint8_t)vp;
    int32_t v = busca_min32(vp + 1, vmax);
    if (limited) {
      int32_t d = veh->dwell;
      veh->dwell = d - (d > 0);
      v = d > 0 ? 0 : v;
    }
    if (side8[x] && !(limited && (cap > 0) & (veh->load >= cap))) {
      board(r, veh, x);
      v = 0;
    }
    veh->speed = (uint8_t)v;
    if (multi) at[x] = i;
  }
}

static inline __attribute__((always_inline)) void speeds_cars(busca_road *r,
                                                              const busca_rules *k, int small,
                                                              int tight, int multi) {
  const int32_t n = r->n, vmax = k->vmax, L = k->L, S = r->o8_stride;
  const int32_t lanes = tight ? 2 : r->N;
  int32_t lo_of[BUSCA_MAX_LANES], hi_of[BUSCA_MAX_LANES]; /* row offsets */
  for (int32_t l = 0; l < BUSCA_MAX_LANES; ++l) {
    int32_t lo = l > 0 ? l - 1 : l + 1, hi = l + 1 < lanes ? l + 1 : l - 1;
    lo_of[l] = (lo >= 0 && lo < lanes ? lo : 0) * S;
    hi_of[l] = (hi >= 0 && hi < lanes ? hi : 0) * S;
  }
  const uint8_t *restrict now = row_of(r->o8, S, 0);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind, *restrict rank = r->scratch;
  int32_t *restrict at = r->occ;
  uint64_t *restrict cand = r->cand;
  for (int32_t c = r->n_bus; c < n; ++c) {
    const int32_t i = list[c];
    busca_lane_vehicle *veh = &lv[i];
    const int32_t x = veh->cell, l = veh->lane, vp = veh->speed;
    veh->vprev = (uint8_t)vp;
    const int32_t v = busca_min32(vp + 1, vmax);
    veh->speed = (uint8_t)v;
    if (!multi) continue;
    at[l * L + x] = i;
    const int32_t lo = tight ? (1 - l) * S : lo_of[l], hi = tight ? lo : hi_of[l];
    uint64_t m = (uint64_t)may_change(now + l * S, now + lo, now + hi, x, v, vmax, small, tight);
    int32_t q = rank[i];
    cand[q >> 6] |= m << (q & 63);
  }
}

static inline __attribute__((always_inline)) void phase_three_speeds(busca_road *r,
                                                                     const busca_rules *k,
                                                                     int small, int limited,
                                                                     int tight) {
  const int32_t n = r->n;
  if (n <= 0) return;
  memset(r->changed, 0, (size_t)n);
  int multi = r->N > 1;
  if (multi) memset(r->cand, 0, (size_t)((n + 63) / 64) * sizeof *r->cand);
  speeds_buses(r, k, limited, multi);
  speeds_cars(r, k, small, tight, multi);
}

/* MODEL.md's safety rule in the parallel update at the turn of rank
 * `turn`: the trailing vehicle's speed is the new one when it came
 * earlier in the order (r->occ names it, r->scratch ranks it). */
static inline int safe_ranked(const busca_road *r, const uint8_t *row, int32_t lane, int32_t x,
                              int32_t v, int32_t turn) {
  int32_t vmax = r->def.vmax, g = gap_behind(row, x, vmax);
  if (g >= vmax) return 1;
  int32_t c = x - 1 - g;
  c += (c >> 31) & r->L;
  int32_t j = r->occ[lane * r->L + c];
  const busca_lane_vehicle *t = &r->lv[j];
  int32_t vj = r->scratch[j] < turn ? t->speed : t->vprev;
  return g + v >= vj - r->def.a_dec;
}

/* Step 2 for candidate i of rank `turn`: lane_change's rule. */
static void change_ranked(busca_road *r, int32_t i, int32_t turn, int small) {
  const int32_t L = r->L, S = r->o8_stride, vmax = r->def.vmax;
  busca_lane_vehicle *veh = &r->lv[i];
  const int32_t l = veh->lane, x = veh->cell, v = veh->speed;
  uint8_t *own = row_of(r->o8, S, l);
  int32_t dx = gap_ahead_k(own, x, vmax, small);
  if (v <= dx) return;
  if (!busca_rng_bernoulli(&r->rng, r->thr_lane)) return;
  int32_t target, h;
  if (l > 0 && l + 1 < r->N) {
    int32_t h_lo = headway_true(own - S, L, x), h_hi = headway_true(own + S, L, x);
    target = busca_pick_lane(&r->rng, l, h_lo, h_hi, &h);
  } else {
    target = l > 0 ? l - 1 : l + 1;
    h = gap_ahead_k(row_of(r->o8, S, target), x, vmax, small);
  }
  uint8_t *row = row_of(r->o8, S, target);
  if (h <= dx || row[x] || !safe_ranked(r, row, target, x, v, turn)) return;
  cell_put(own, L, x, 0);
  cell_put(row, L, x, (uint8_t)(v + 1));
  r->occ[target * L + x] = i;
  veh->lane = (uint8_t)target;
  r->lane_count[l]--;
  r->lane_count[target]++;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

/* Step 2 with two lanes and p_l = 1 (no draws): every candidate in rank
 * order, change_ranked's rule without branches but the one on the outcome
 * (masks, not selects: the compiler turned those into branches that
 * mispredicted). */
static inline __attribute__((always_inline)) void changes_two_ranked(busca_road *r,
                                                                     const busca_rules *k,
                                                                     int small) {
  const int32_t n = r->n, L = k->L, vmax = k->vmax, a_dec = k->a_dec, S = r->o8_stride;
  uint8_t *restrict now = row_of(r->o8, S, 0);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict rank = r->scratch, *restrict order = r->order;
  int32_t *restrict at = r->occ;
  uint8_t *restrict changed = r->changed;
  const uint64_t *restrict cand = r->cand;
  int32_t moves = 0, to_one = 0;
  for (int32_t q = 0; q < (n + 63) / 64; ++q)
    for (uint64_t bits = cand[q]; bits; bits &= bits - 1) {
      const int32_t turn = 64 * q + __builtin_ctzll(bits), i = order[turn];
      busca_lane_vehicle *veh = &lv[i];
      const int32_t l = veh->lane, x = veh->cell, v = veh->speed;
      uint8_t *own = now + l * S, *oth = now + (1 - l) * S;
      int32_t dx = gap_ahead_k(own, x, vmax, small), h = gap_ahead_k(oth, x, vmax, small);
      int32_t g = gap_behind_k(oth, x, vmax, small);
      int32_t c = x - 1 - g;
      c += (c >> 31) & L;
      int32_t far = g >= vmax;
      int32_t *at_oth = at + (1 - l) * L;
      int32_t j = at_oth[c] & (far - 1); /* beyond vmax: a stale entry, any vehicle will do */
      int32_t earlier = -(int32_t)(rank[j] < turn);
      int32_t vj = (lv[j].speed & earlier) | (lv[j].vprev & ~earlier);
      int32_t ok = (v > dx) & (h > dx) & (oth[x] == 0) & (far | (g + v >= vj - a_dec));
      if (!ok) continue;
      cell_put(own, L, x, 0);
      cell_put(oth, L, x, (uint8_t)(v + 1));
      at_oth[x] = i;
      veh->lane = (uint8_t)(1 - l);
      changed[i] = 1;
      moves++;
      to_one += 1 - l;
    }
  r->lane_count[0] += moves - 2 * to_one;
  r->lane_count[1] -= moves - 2 * to_one;
  r->stats.lane_changes += moves;
}

/* Phase 3 with three or four lanes: every vehicle in the shuffled order
 * (acceleration, loading, the new speed published in the map at its turn,
 * lane changes tried). The candidate test above lets through more than half
 * of the cars there (two neighbouring lanes can move in ahead of one), and
 * the rank-order pass then cost more than this walk (bench, 4 lanes). */
static inline __attribute__((always_inline)) void phase_three_walk(busca_road *r,
                                                                   const busca_rules *k,
                                                                   int small, int limited) {
  const int32_t n = r->n, vmax = k->vmax, cap = k->capacity, S = r->o8_stride;
  uint8_t *now = row_of(r->o8, S, 0);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict order = r->order;
  const uint8_t *side8 = r->side8; /* boarding writes it: not restrict */
  if (n <= 0) return;
  memset(r->changed, 0, (size_t)n);
  for (int32_t j = 0; j < n; ++j) {
    const int32_t i = order[j];
    /* the records come at random: fetch ahead (order has BUSCA_ORDER_PAD
     * valid entries past cap: busca_road_internal.h) */
    __builtin_prefetch(&lv[order[j + BUSCA_ORDER_PAD]], 1, 3);
    busca_lane_vehicle *veh = &lv[i];
    const int32_t x = veh->cell, l = veh->lane, vp = veh->speed;
    veh->vprev = (uint8_t)vp;
    int32_t v = busca_min32(vp + 1, vmax);
    if (limited) { /* cars never dwell */
      int32_t d = veh->dwell;
      veh->dwell = d - (d > 0);
      v = d > 0 ? 0 : v;
    }
    if (veh->kind & side8[x] & !(limited && (cap > 0) & (veh->load >= cap))) {
      board(r, veh, x);
      v = 0;
    }
    veh->speed = (uint8_t)v;
    uint8_t *own = now + l * S;
    own[x] = (uint8_t)(v + 1);
    int32_t dx = gap_ahead_k(own, x, vmax, small);
    if ((veh->kind == BUSCA_CAR) & (v > dx)) lane_change(r, i, v, dx);
  }
}

static inline __attribute__((always_inline)) void phase_three_all(busca_road *r,
                                                                  const busca_rules *k,
                                                                  int small, int limited,
                                                                  int tight) {
  const int32_t n = r->n;
  if (r->N > 2) {
    phase_three_walk(r, k, small, limited);
    return;
  }
  phase_three_speeds(r, k, small, limited, tight);
  if (r->N == 1) return;
  if (tight) {
    changes_two_ranked(r, k, small);
    return;
  }
  const uint64_t *cand = r->cand;
  for (int32_t q = 0; q < (n + 63) / 64; ++q)
    for (uint64_t m = cand[q]; m; m &= m - 1) {
      int32_t turn = 64 * q + __builtin_ctzll(m);
      change_ranked(r, r->order[turn], turn, small);
    }
}

/* The slowdown bits of the parallel update: one per vehicle that did not
 * change lanes, in reverse index order, as the reference draws them. In
 * this phase the stream serves only the refills, so all those the step
 * needs are drawn first, in the same order, into one contiguous bit stream;
 * then 8 vehicles at a time take 8 consecutive bits where none of them
 * changed lanes. slow_rev[n-1-i] is vehicle i's bit (0 after a change). */
static inline uint64_t stream_bits(const uint64_t *stream, int32_t p) {
  int32_t q = p >> 6, s = p & 63;
  return (stream[q] >> s) | ((stream[q + 1] << 1) << (63 - s));
}

/* Bits b0..b7 of b as bytes 0..7 (each 0 or 1). */
static inline uint64_t spread_bits(uint64_t b) {
  uint64_t t = (b * 0x0101010101010101u) & 0x8040201008040201u;
  return ((t + 0x7f7f7f7f7f7f7f7fu) >> 7) & 0x0101010101010101u;
}

static void deal_slowdowns(busca_road *r) {
  const int32_t n = r->n, takers = n - r->stats.lane_changes;
  busca_slow_stream_draw(r, takers);
  const uint64_t *stream = r->slow_stream;
  const uint8_t *changed = r->changed;
  uint8_t *slow = r->slow_rev;
  int32_t p = 0, k = 0;
  for (; k + 8 <= n; k += 8) { /* vehicles n-1-k down to n-8-k */
    if (busca_load_word(changed + n - 8 - k) == 0) {
      uint64_t bytes = spread_bits(stream_bits(stream, p) & 0xffu);
      memcpy(slow + k, &bytes, sizeof bytes);
      p += 8;
      continue;
    }
    for (int32_t j = k; j < k + 8; ++j) {
      int take = !changed[n - 1 - j];
      slow[j] = (uint8_t)(stream_bits(stream, p) & (uint64_t)take);
      p += take;
    }
  }
  for (; k < n; ++k) {
    int take = !changed[n - 1 - k];
    slow[k] = (uint8_t)(stream_bits(stream, p) & (uint64_t)take);
    p += take;
  }
}

/* The bus rule of step 4 is v = min(lim, cap(v_prev, p)): every case of
 * busca_bus_brake is lim or min(lim, something of v_prev and p alone). So
 * one table lookup, r->brake_cap[v_prev * (look + 2) + p], with p = look + 1
 * for "no passenger in reach" (the rule's 2 vmax + 1). */
void busca_brake_caps(busca_road *r) {
  const busca_rules k = busca_rules_of(r);
  const int32_t w = k.look + 2;
  for (int32_t vp = 0; vp <= k.vmax; ++vp)
    for (int32_t p = 0; p < w; ++p)
      r->brake_cap[vp * w + p] = (uint8_t)busca_bus_brake(&k, vp, k.vmax, p > k.look ? k.p_none : p);
}

/* Bytes 0..7 of w (each 0 or 1) as bits 0..7: the eight shifted copies of
 * the multiplier put byte i's bit at bit 56 + i, no two terms on one bit. */
static inline uint32_t pack_bytes(uint64_t w) {
  return (uint32_t)((w * 0x0102040810204080u) >> 56);
}

/* Passengers in cells x+1 .. x+16 as bits 0..15 (look <= 14 uses them). */
static inline uint32_t passengers16(const uint8_t *side8, int32_t x) {
  return pack_bytes(busca_load_word(side8 + x + 1)) |
         pack_bytes(busca_load_word(side8 + x + 9)) << 8;
}

/* Phases 4 and 5 of the buses (all in lane 0). */
static inline __attribute__((always_inline)) void move_buses(busca_road *r,
                                                             const busca_rules *k_in,
                                                             int small, int limited) {
  const busca_rules k = *k_in;
  const int32_t L = k.L, vmax = k.vmax, S = r->o8_stride, n_bus = r->n_bus, n1 = r->n - 1;
  const uint8_t *restrict now = row_of(r->o8, S, 0);
  uint8_t *restrict next = row_of(r->o8_next, S, 0);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind;
  const uint8_t *restrict slow = r->slow_rev, *restrict side8 = r->side8;
  const uint8_t *restrict caps = r->brake_cap;
  const int32_t look = k.look, cap_w = look + 2;
  const uint32_t look_mask = ((uint32_t)1 << look) - 1, none_bit = (uint32_t)1 << look;
  int64_t moved = 0;
  int32_t crossings = 0;
  for (int32_t b = 0; b < n_bus; ++b) {
    const int32_t i = list[b];
    busca_lane_vehicle *veh = &lv[i];
    const int32_t x = veh->cell;
    const int32_t lim = busca_min32(veh->speed, gap_ahead_k(now, x, vmax, small));
    int32_t v;
    if (small) { /* look <= 14 */
      int32_t p = __builtin_ctz((passengers16(side8, x) & look_mask) | none_bit) + 1;
      if (limited) p = busca_bus_brakes(&k, veh->load) ? p : look + 1;
      v = busca_min32(lim, caps[veh->vprev * cap_w + p]);
    } else {
      const int32_t braked =
          busca_bus_brake(&k, veh->vprev, lim, busca_passenger_ahead(side8, &k, x));
      v = !limited || busca_bus_brakes(&k, veh->load) ? braked : lim;
    }
    v -= slow[n1 - i] & (v > 0);
    veh->speed = (uint8_t)v;
    moved += v;
    const int32_t over = x + v >= L;
    crossings += over;
    const int32_t to = x + v - (L & -over);
    veh->cell = to;
    next[to] = (uint8_t)(v + 1);
  }
  busca_step_stats *s = &r->stats;
  s->moved[0] += moved;
  s->moved_bus = moved;
  s->bus_crossings = crossings;
}

/* Phases 4 and 5 of the cars; per-lane sums packed in 16-bit fields of one
 * word, flushed every FLUSH cars (FLUSH * vmax < 2^16). */
enum { FLUSH = 2048 };
static inline __attribute__((always_inline)) void move_cars(busca_road *r, const busca_rules *k,
                                                            int small) {
  const int32_t L = k->L, vmax = k->vmax, S = r->o8_stride, n = r->n, n1 = r->n - 1;
  const uint8_t *restrict now = row_of(r->o8, S, 0);
  uint8_t *restrict next = row_of(r->o8_next, S, 0);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind;
  const uint8_t *restrict slow = r->slow_rev;
  int64_t moved_lane[BUSCA_MAX_LANES] = {0, 0, 0, 0}, moved_all = 0;
  for (int32_t lo = r->n_bus; lo < n; lo += FLUSH) {
    const int32_t hi = busca_min32(lo + FLUSH, n);
    uint64_t moved = 0;
    for (int32_t c = lo; c < hi; ++c) {
      const int32_t i = list[c];
      busca_lane_vehicle *veh = &lv[i];
      const int32_t l = veh->lane, x = veh->cell, off = l * S;
      int32_t v = busca_min32(veh->speed, gap_ahead_k(now + off, x, vmax, small));
      v -= slow[n1 - i] & (v > 0);
      veh->speed = (uint8_t)v;
      moved += (uint64_t)v << (16 * l);
      const int32_t to = x + v - (L & -(int32_t)(x + v >= L));
      veh->cell = to;
      next[off + to] = (uint8_t)(v + 1);
    }
    for (int l = 0; l < BUSCA_MAX_LANES; ++l) {
      int64_t m = (int64_t)((moved >> (16 * l)) & 0xffffu);
      moved_lane[l] += m;
      moved_all += m;
    }
  }
  busca_step_stats *s = &r->stats;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) s->moved[l] += moved_lane[l];
  s->moved_car = moved_all;
}

/* small: vmax <= 7; limited: buses may be full and dwell past the boarding
 * step (capacity, T_wait > 1). Constants after inlining. */
static inline __attribute__((always_inline)) void parallel_body(busca_road *r, int small,
                                                                int limited, int tight,
                                                                int paper) {
  const busca_rules k = paper ? busca_paper_rules(busca_rules_of(r)) : busca_rules_of(r);
  if (r->N == 2) busca_step_shuffle_ranked(r, r->scratch);
  else if (r->N > 2) busca_step_shuffle(r);
  phase_three_all(r, &k, small, limited, tight);
  deal_slowdowns(r);
  memset(r->o8_next, 0, (size_t)r->N * (size_t)r->o8_stride);
  move_buses(r, &k, small, limited);
  move_cars(r, &k, small);
}

/* tight: two lanes and p_l = 1, the narrower candidate test; paper:
 * MODEL.md's vmax = 5 and a_dec = 2 */
#define PARALLEL_VARIANT(name, small, limited, tight, paper)  \
  static __attribute__((noinline)) void name(busca_road *r) { \
    parallel_body(r, small, limited, tight, paper);           \
  }
PARALLEL_VARIANT(parallel_small, 1, 0, 0, 0)
PARALLEL_VARIANT(parallel_small_two, 1, 0, 1, 0)
PARALLEL_VARIANT(parallel_paper, 1, 0, 0, 1)
PARALLEL_VARIANT(parallel_paper_two, 1, 0, 1, 1)
PARALLEL_VARIANT(parallel_small_limited, 1, 1, 0, 0)
PARALLEL_VARIANT(parallel_small_limited_two, 1, 1, 1, 0)
PARALLEL_VARIANT(parallel_any, 0, 1, 0, 0)
#undef PARALLEL_VARIANT

int busca_lanes_vector(const busca_road *r) {
  return r->lanes_isa == BUSCA_ISA_AVX512_ && r->N == 2 &&
         r->def.update == BUSCA_UPDATE_PARALLEL && r->thr_lane == UINT64_MAX &&
         r->def.vmax <= 7 && r->def.capacity == 0 && r->def.dwell <= 1 && r->cap < (1 << 25);
}

void busca_lanes_parallel(busca_road *r) {
  if (busca_lanes_vector(r)) {
    busca_lanes_two_avx512(r);
    return;
  }
  prepare(r);
  busca_step_spawn_map(r, row_of(r->o8, r->o8_stride, 0));
  int limited = r->def.capacity > 0 || r->def.dwell > 1;
  int two = r->N == 2 && r->thr_lane == UINT64_MAX;
  if (r->def.vmax > 7) parallel_any(r);
  else if (limited) two ? parallel_small_limited_two(r) : parallel_small_limited(r);
  else {
    const busca_rules k = busca_rules_of(r);
    if (busca_paper_rules_apply(&k)) two ? parallel_paper_two(r) : parallel_paper(r);
    else two ? parallel_small_two(r) : parallel_small(r);
  }
  for (int32_t l = 0; l < r->N; ++l) {
    r->stats.in_lane[l] = r->lane_count[l];
    copy_mirrors(row_of(r->o8_next, r->o8_stride, l), r->L);
  }
  uint8_t *swap = r->o8;
  r->o8 = r->o8_next;
  r->o8_next = swap;
  r->vehicles_stale = BUSCA_STALE_LANES;
  r->occ_stale = 1;
}

/* ---- random-sequential ------------------------------------------------------ */

/* One pass in the shuffled order, each vehicle moving before the next one
 * starts. Kinds come at random in this order, so a branch on the kind
 * mispredicted about every other vehicle: the rules are written for both
 * kinds at once (a car has no dwell, never boards, and with `small` gets
 * the bus rule's "no passenger" cap, which leaves lim), with branches only
 * on boarding and on a lane-change attempt. */
static inline __attribute__((always_inline)) void sequential_body(busca_road *r, int small) {
  const busca_rules k = busca_rules_of(r);
  const int32_t n = r->n, L = r->L, S = r->o8_stride, lanes = r->N;
  const int32_t look = k.look, cap_w = look + 2;
  const uint32_t look_mask = ((uint32_t)1 << look) - 1, none_bit = (uint32_t)1 << look;
  const uint8_t *caps = r->brake_cap;
  uint8_t *now = row_of(r->o8, S, 0);
  busca_lane_vehicle *lv = r->lv;
  const int32_t *order = r->order;
  int64_t moved[BUSCA_MAX_LANES] = {0, 0, 0, 0}, moved_bus = 0, moved_car = 0;
  int32_t in_lane[BUSCA_MAX_LANES] = {0, 0, 0, 0}, crossings = 0;
  for (int32_t j = 0; j < n; ++j) {
    const int32_t i = order[j];
    busca_lane_vehicle *veh = &lv[i];
    r->changed[i] = 0;
    const int32_t x = veh->cell, vp = veh->speed, bus = veh->kind == BUSCA_BUS;
    int32_t v = busca_accelerate(vp, k.vmax);
    veh->vprev = (uint8_t)vp;
    const int32_t d = veh->dwell; /* 0 for a car */
    veh->dwell = d - (d > 0);
    v = d > 0 ? 0 : v;
    if (bus & r->side8[x] & !busca_is_full(veh->load, k.capacity)) {
      board(r, veh, x);
      v = 0;
    }
    veh->speed = (uint8_t)v;
    now[veh->lane * S + x] = (uint8_t)(v + 1);
    if (!bus & (lanes > 1)) {
      int32_t dx = gap_ahead_k(now + veh->lane * S, x, k.vmax, small);
      if (v > dx) lane_change(r, i, v, dx);
    }
    const int32_t l = veh->lane;
    uint8_t *row = now + l * S;
    const int32_t lim = busca_min32(v, gap_ahead_k(row, x, k.vmax, small));
    if (small) {
      int32_t p = __builtin_ctz((passengers16(r->side8, x) & look_mask) | none_bit) + 1;
      p = bus & busca_bus_brakes(&k, veh->load) ? p : look + 1;
      v = busca_min32(lim, caps[vp * cap_w + p]);
    } else {
      v = lim;
      if (bus && busca_bus_brakes(&k, veh->load))
        v = busca_bus_brake(&k, vp, lim, busca_passenger_ahead(r->side8, &k, x));
    }
    if (!r->changed[i]) v = busca_slow_down(&r->slow_bits, &r->rng, v);
    veh->speed = (uint8_t)v;
    moved[l] += v;
    in_lane[l]++;
    moved_bus += v & -bus;
    moved_car += v & (bus - 1);
    crossings += bus & (x + v >= L);
    const int32_t to = busca_advance(L, x, v);
    veh->cell = to;
    cell_put(row, L, x, 0);
    cell_put(row, L, to, (uint8_t)(v + 1));
  }
  busca_step_stats *s = &r->stats;
  for (int32_t l = 0; l < BUSCA_MAX_LANES; ++l) {
    s->moved[l] += moved[l];
    s->in_lane[l] += in_lane[l];
  }
  s->moved_bus += moved_bus;
  s->moved_car += moved_car;
  s->bus_crossings += crossings;
}

static __attribute__((noinline)) void sequential_small(busca_road *r) { sequential_body(r, 1); }
static __attribute__((noinline)) void sequential_any(busca_road *r) { sequential_body(r, 0); }

void busca_lanes_sequential(busca_road *r) {
  prepare(r);
  busca_step_spawn_map(r, row_of(r->o8, r->o8_stride, 0));
  busca_step_shuffle(r);
  if (r->def.vmax <= 7) sequential_small(r);
  else sequential_any(r);
  r->vehicles_stale = BUSCA_STALE_LANES;
  r->occ_stale = 1;
}
