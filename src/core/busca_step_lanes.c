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
 * phase 3 in the shuffled order (acceleration, loading, the new speed
 * published in the map at the vehicle's turn, so that the safety rule sees
 * "already updated if earlier in the order", lane changes); the slowdown
 * bits of every vehicle that did not change lanes, in reverse index order as
 * the reference draws them; then deceleration and movement, buses and cars
 * in separate loops (by_kind), into the next step's maps. Sequential
 * update: each vehicle in the shuffled order moves in the maps before the
 * next one starts. Never allocates. */
#include "busca_step_internal.h"

enum { M = BUSCA_O8_MIRROR, PREFETCH = BUSCA_ORDER_PAD };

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
 * vmax means none within vmax cells. */
static inline int32_t gap_behind(const uint8_t *row, int32_t x, int32_t vmax) {
  if (vmax <= 7) { /* byte 7 is cell x - 1 */
    uint64_t w = busca_load_word(row + x - 8) | ((uint64_t)1 << (8 * (7 - vmax)));
    return __builtin_clzll(w) >> 3;
  }
  for (int32_t off = 0; off < vmax; off += 8) {
    uint64_t w = busca_load_word(row + x - 8 - off);
    if (w) return busca_min32(off + (__builtin_clzll(w) >> 3), vmax);
  }
  return vmax;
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

/* Two lanes, p_l = 1 (no draw): the whole lane-change rule for car i (own
 * row `own`, the other `oth`) with selects only; 1 when it changes. */
static inline int32_t changes_two(const uint8_t *own, const uint8_t *oth, int32_t L, int32_t x,
                                  int32_t v, int32_t vmax, int32_t a_dec, int small) {
  int32_t dx = gap_ahead_k(own, x, vmax, small);
  int32_t h = gap_ahead_k(oth, x, vmax, small);
  int32_t g = gap_behind(oth, x, vmax);
  int32_t c = x - 1 - g;
  c += (c >> 31) & L;
  int32_t safe = (g >= vmax) | (g + v >= oth[c] - 1 - a_dec);
  return (v > dx) & (h > dx) & (oth[x] == 0) & safe;
}

/* Moves car i beside x from lane l to lane 1 - l (the rule said so). */
static void change_two(busca_road *r, int32_t i, int32_t l, int32_t x, int32_t v) {
  uint8_t *own = row_of(r->o8, r->o8_stride, l), *oth = row_of(r->o8, r->o8_stride, 1 - l);
  cell_put(own, r->L, x, 0);
  cell_put(oth, r->L, x, (uint8_t)(v + 1));
  r->lv[i].lane = (uint8_t)(1 - l);
  r->lane_count[l]--;
  r->lane_count[1 - l]++;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

/* ---- parallel ------------------------------------------------------------ */

/* The lane rows of the current and the next step's maps. */
typedef struct rows {
  uint8_t *now[BUSCA_MAX_LANES], *next[BUSCA_MAX_LANES];
} rows;

static rows rows_of(busca_road *r) {
  rows w;
  for (int32_t l = 0; l < BUSCA_MAX_LANES; ++l) {
    int32_t m = l < r->N ? l : 0;
    w.now[l] = row_of(r->o8, r->o8_stride, m);
    w.next[l] = row_of(r->o8_next, r->o8_stride, m);
  }
  return w;
}

/* Phase 3 for every vehicle in processing order (shuffled with several
 * lanes, index order on one): acceleration, loading (rare: the only
 * branch on the vehicle), the new speed published, lane changes tried. */
static inline __attribute__((always_inline)) void phase_three_all(busca_road *r,
                                                                  const busca_rules *k,
                                                                  int small, int limited,
                                                                  int two_sure) {
  const int32_t n = r->n, vmax = k->vmax, cap = k->capacity, lanes = r->N;
  const rows w = rows_of(r);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict order = r->order;
  const uint8_t *side8 = r->side8; /* boarding writes it: not restrict */
  memset(r->changed, 0, (size_t)n);
  for (int32_t j = 0; j < n; ++j) {
    const int32_t i = lanes > 1 ? order[j] : j;
    /* the shuffled order visits the records at random: fetch ahead (order
     * has PREFETCH valid entries past cap: busca_road_internal.h) */
    if (lanes > 1) __builtin_prefetch(&lv[order[j + PREFETCH]], 1, 3);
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
    w.now[l][x] = (uint8_t)(v + 1);
    if (two_sure) {
      int32_t ch = changes_two(w.now[l], w.now[1 - l], k->L, x, v, vmax, k->a_dec, small);
      if (ch & (veh->kind == BUSCA_CAR)) change_two(r, i, l, x, v);
    } else if (lanes > 1) {
      int32_t dx = gap_ahead_k(w.now[l], x, vmax, small);
      if ((veh->kind == BUSCA_CAR) & (v > dx)) lane_change(r, i, v, dx);
    }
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
  busca_bits b = r->slow_bits;
  busca_rng rng = r->rng;
  uint64_t *stream = r->slow_stream;
  int32_t need = takers > b.left ? (takers - b.left + 63) / 64 : 0;
  int32_t fill = b.left, q = 0; /* bits of cur that belong to the stream */
  uint64_t cur = b.left ? b.bits : 0, last = 0;
  for (int32_t t = 0; t < need; ++t) {
    last = busca_rng_bernoulli_mask(&rng, b.threshold);
    if (fill == 0) {
      cur = last;
      fill = 64;
    } else if (fill == 64) {
      stream[q++] = cur;
      cur = last;
    } else {
      stream[q++] = cur | (last << fill);
      cur = last >> (64 - fill);
    }
  }
  stream[q] = cur;
  stream[q + 1] = 0;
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
  if (need == 0) {
    b.bits = takers >= 64 ? 0 : b.bits >> takers;
    b.left -= takers;
  } else {
    int32_t used = takers - b.left - 64 * (need - 1); /* of the last word: 1..64 */
    b.bits = used >= 64 ? 0 : last >> used;
    b.left = 64 - used;
  }
  r->slow_bits = b;
  r->rng = rng;
}

/* Phases 4 and 5 of the buses (all in lane 0). */
static inline __attribute__((always_inline)) void move_buses(busca_road *r,
                                                             const busca_rules *k,
                                                             int small, int limited) {
  const int32_t L = k->L, vmax = k->vmax;
  const rows w = rows_of(r);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind;
  const uint8_t *restrict slow = r->slow_rev, *restrict side8 = r->side8;
  const int32_t n1 = r->n - 1;
  int64_t moved = 0;
  int32_t crossings = 0;
  for (int32_t b = 0; b < r->n_bus; ++b) {
    int32_t i = list[b];
    busca_lane_vehicle *veh = &lv[i];
    int32_t x = veh->cell;
    int32_t lim = busca_min32(veh->speed, gap_ahead_k(w.now[0], x, vmax, small));
    int32_t braked = busca_bus_brake(k, veh->vprev, lim, busca_passenger_ahead(side8, k, x));
    int32_t v = !limited || busca_bus_brakes(k, veh->load) ? braked : lim;
    v -= slow[n1 - i] & (v > 0);
    veh->speed = (uint8_t)v;
    moved += v;
    crossings += x + v >= L;
    int32_t to = x + v - (x + v >= L ? L : 0);
    veh->cell = to;
    w.next[0][to] = (uint8_t)(v + 1);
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
  const int32_t L = k->L, vmax = k->vmax;
  const rows w = rows_of(r);
  busca_lane_vehicle *restrict lv = r->lv;
  const int32_t *restrict list = r->by_kind;
  const uint8_t *restrict slow = r->slow_rev;
  const int32_t n1 = r->n - 1;
  busca_step_stats *s = &r->stats;
  int64_t moved_all = 0;
  for (int32_t lo = r->n_bus; lo < r->n; lo += FLUSH) {
    int32_t hi = busca_min32(lo + FLUSH, r->n);
    uint64_t moved = 0;
    for (int32_t c = lo; c < hi; ++c) {
      int32_t i = list[c];
      busca_lane_vehicle *veh = &lv[i];
      int32_t l = veh->lane, x = veh->cell;
      int32_t v = busca_min32(veh->speed, gap_ahead_k(w.now[l], x, vmax, small));
      v -= slow[n1 - i] & (v > 0);
      veh->speed = (uint8_t)v;
      moved += (uint64_t)v << (16 * l);
      int32_t to = x + v - (x + v >= L ? L : 0);
      veh->cell = to;
      w.next[l][to] = (uint8_t)(v + 1);
    }
    for (int l = 0; l < BUSCA_MAX_LANES; ++l) {
      int64_t m = (int64_t)((moved >> (16 * l)) & 0xffffu);
      s->moved[l] += m;
      moved_all += m;
    }
  }
  s->moved_car = moved_all;
}

/* small: vmax <= 7; limited: buses may be full and dwell past the boarding
 * step (capacity, T_wait > 1). Constants after inlining. */
static inline __attribute__((always_inline)) void parallel_body(busca_road *r, int small,
                                                                int limited, int two_sure) {
  const busca_rules k = busca_rules_of(r);
  if (r->N > 1) busca_step_shuffle(r);
  phase_three_all(r, &k, small, limited, two_sure);
  deal_slowdowns(r);
  memset(r->o8_next, 0, (size_t)r->N * (size_t)r->o8_stride);
  move_buses(r, &k, small, limited);
  move_cars(r, &k, small);
}

/* two_sure: two lanes and p_l = 1, the lane-change rule without branches */
#define PARALLEL_VARIANT(name, small, limited, two_sure)      \
  static __attribute__((noinline)) void name(busca_road *r) { \
    parallel_body(r, small, limited, two_sure);               \
  }
PARALLEL_VARIANT(parallel_small, 1, 0, 0)
PARALLEL_VARIANT(parallel_small_two, 1, 0, 1)
PARALLEL_VARIANT(parallel_small_limited, 1, 1, 0)
PARALLEL_VARIANT(parallel_any, 0, 1, 0)
#undef PARALLEL_VARIANT

void busca_lanes_parallel(busca_road *r) {
  prepare(r);
  busca_step_spawn_map(r, row_of(r->o8, r->o8_stride, 0));
  int limited = r->def.capacity > 0 || r->def.dwell > 1;
  if (r->def.vmax > 7) parallel_any(r);
  else if (limited) parallel_small_limited(r);
  else if (r->N == 2 && r->thr_lane == UINT64_MAX) parallel_small_two(r);
  else parallel_small(r);
  for (int32_t l = 0; l < r->N; ++l) {
    r->stats.in_lane[l] = r->lane_count[l];
    copy_mirrors(row_of(r->o8_next, r->o8_stride, l), r->L);
  }
  uint8_t *swap = r->o8;
  r->o8 = r->o8_next;
  r->o8_next = swap;
  r->vehicles_stale = BUSCA_STALE_LANES;
}

/* ---- random-sequential ------------------------------------------------------ */

void busca_lanes_sequential(busca_road *r) {
  prepare(r);
  busca_step_spawn_map(r, row_of(r->o8, r->o8_stride, 0));
  const busca_rules k = busca_rules_of(r);
  const int32_t n = r->n, L = r->L, S = r->o8_stride;
  busca_step_shuffle(r);
  for (int32_t j = 0; j < n; ++j) {
    int32_t i = r->order[j];
    busca_lane_vehicle *veh = &r->lv[i];
    r->changed[i] = 0;
    int32_t x = veh->cell, vp = veh->speed, v = busca_accelerate(vp, k.vmax);
    veh->vprev = (uint8_t)vp;
    if (veh->kind == BUSCA_BUS) {
      if (veh->dwell > 0) {
        veh->dwell--;
        v = 0;
      }
      if (r->side8[x] && !busca_is_full(veh->load, k.capacity)) {
        board(r, veh, x);
        v = 0;
      }
    }
    veh->speed = (uint8_t)v;
    row_of(r->o8, S, veh->lane)[x] = (uint8_t)(v + 1);
    if (veh->kind == BUSCA_CAR) {
      int32_t dx = gap_ahead(row_of(r->o8, S, veh->lane), x, k.vmax);
      if (r->N > 1 && v > dx) lane_change(r, i, v, dx);
    }
    uint8_t *row = row_of(r->o8, S, veh->lane);
    int32_t lim = busca_min32(v, gap_ahead(row, x, k.vmax));
    v = lim;
    if (veh->kind == BUSCA_BUS && busca_bus_brakes(&k, veh->load))
      v = busca_bus_brake(&k, vp, lim, busca_passenger_ahead(r->side8, &k, x));
    if (!r->changed[i]) v = busca_slow_down(&r->slow_bits, &r->rng, v);
    veh->speed = (uint8_t)v;
    busca_step_stats *s = &r->stats;
    s->moved[veh->lane] += v;
    s->in_lane[veh->lane]++;
    if (veh->kind == BUSCA_BUS) {
      s->moved_bus += v;
      s->bus_crossings += x + v >= L;
    } else {
      s->moved_car += v;
    }
    int32_t to = busca_advance(L, x, v);
    veh->cell = to;
    cell_put(row, L, x, 0);
    cell_put(row, L, to, (uint8_t)(v + 1));
  }
  r->vehicles_stale = BUSCA_STALE_LANES;
}
