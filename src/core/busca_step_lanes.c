/* busca_step_lanes.c - the bitmap kernel: any number of lanes (L >= 32).
 *
 * Every lane keeps an occupancy bitmap (layout in busca_road_internal.h)
 * next to the exact index grid `occ`: headways ahead and the trailing
 * vehicle of the lane-change safety rule are one unaligned 64-bit read and
 * a count of trailing or leading zeros, never a scan (only the true
 * headways of a middle lane with two candidates, MODEL.md's "largest
 * headway", read on word by word). Same rules, order and draws as the
 * reference kernel, so the same trajectories.
 *
 * Parallel update: phase 3 in the shuffled order updates ob and occ as
 * cars change lanes; phases 4-5 in reverse index order read ob and write
 * the next step's bitmap into ob_next (swapped at the end). Sequential:
 * each vehicle moves in ob and occ before the next one starts. */
#include "busca_step_internal.h"

/* 64 bits of a bitmap row starting at bit b. */
static inline uint64_t bits_at(const uint64_t *row, int32_t b) {
  int32_t q = b >> 6, s = b & 63;
  return (row[q] >> s) | ((row[q + 1] << 1) << (63 - s));
}

static inline void bit_set(uint64_t *row, int32_t b) { row[b >> 6] |= (uint64_t)1 << (b & 63); }
static inline void bit_clear(uint64_t *row, int32_t b) {
  row[b >> 6] &= ~((uint64_t)1 << (b & 63));
}

/* The bits of cell c: its own and its mirrors (the same bit when none). */
typedef struct cell_bits {
  int32_t own, front, back;
} cell_bits;

static inline cell_bits bits_of(int32_t L, int32_t c) {
  cell_bits b;
  b.own = c + BUSCA_OB_BASE;
  b.front = c >= L - BUSCA_OB_MIRROR ? c - L + BUSCA_OB_BASE : b.own;
  b.back = c < BUSCA_OB_MIRROR ? c + L + BUSCA_OB_BASE : b.own;
  return b;
}

static inline void cell_set(uint64_t *row, int32_t L, int32_t c) {
  cell_bits b = bits_of(L, c);
  bit_set(row, b.own);
  bit_set(row, b.front);
  bit_set(row, b.back);
}

static inline void cell_clear(uint64_t *row, int32_t L, int32_t c) {
  cell_bits b = bits_of(L, c);
  bit_clear(row, b.own);
  bit_clear(row, b.front);
  bit_clear(row, b.back);
}

static inline int cell_occupied(const uint64_t *row, int32_t c) {
  return (int)((row[(c + BUSCA_OB_BASE) >> 6] >> ((c + BUSCA_OB_BASE) & 63)) & 1u);
}

/* Empty cells ahead of x, at most lim (<= 31). */
static inline int32_t gap_ahead(const uint64_t *row, int32_t x, int32_t lim) {
  uint64_t w = bits_at(row, x + 1 + BUSCA_OB_BASE);
  return __builtin_ctzll(w | ((uint64_t)1 << lim));
}

/* Empty cells between x and the nearest vehicle behind it, at most lim
 * (<= 31): lim means none within lim cells. */
static inline int32_t gap_behind(const uint64_t *row, int32_t x, int32_t lim) {
  uint64_t w = bits_at(row, x + BUSCA_OB_BASE - 64); /* bit 63: cell x - 1 */
  return __builtin_clzll(w | ((uint64_t)1 << (63 - lim)));
}

/* First set bit of a row in [from, to), or -1. */
static int32_t first_bit(const uint64_t *row, int32_t from, int32_t to) {
  if (from >= to) return -1;
  int32_t q = from >> 6;
  uint64_t w = row[q] & (~(uint64_t)0 << (from & 63));
  for (;;) {
    if (w) {
      int32_t b = (q << 6) + __builtin_ctzll(w);
      return b < to ? b : -1;
    }
    if (((q + 1) << 6) >= to) return -1;
    w = row[++q];
  }
}

/* True headway ahead of x (cells x+1 .. x+L-1), L - 1 when the lane holds
 * no other vehicle: the reference's empty_ahead(lane, x, L - 1). */
static int32_t headway_true(const uint64_t *row, int32_t L, int32_t x) {
  int32_t near = gap_ahead(row, x, BUSCA_OB_MIRROR - 1);
  if (near < BUSCA_OB_MIRROR - 1) return near; /* within the window */
  int32_t b = first_bit(row, x + 1 + BUSCA_OB_BASE, L + BUSCA_OB_BASE);
  if (b >= 0) return b - BUSCA_OB_BASE - x - 1;
  b = first_bit(row, BUSCA_OB_BASE, x + BUSCA_OB_BASE);
  if (b >= 0) return L - x - 1 + (b - BUSCA_OB_BASE);
  return L - 1;
}

/* Builds every lane's bitmap from the vehicles. */
static void rebuild(busca_road *r) {
  memset(r->ob, 0, (size_t)r->N * (size_t)r->ob_words * sizeof(uint64_t));
  for (int32_t i = 0; i < r->n; ++i)
    cell_set(r->ob + (size_t)r->lane[i] * (size_t)r->ob_words, r->L, r->cell[i]);
  r->ob_stale = 0;
}

/* Copies a row's mirrored cells from their own bits (after own bits only
 * were set): front bits 32..63 <- cells L-32..L-1, back bits L+64.. <-
 * cells 0..31. */
static void copy_mirrors(uint64_t *row, int32_t L) {
  uint64_t tail = bits_at(row, L - BUSCA_OB_MIRROR + BUSCA_OB_BASE) & 0xffffffffu;
  uint64_t head = bits_at(row, BUSCA_OB_BASE) & 0xffffffffu;
  row[0] = (row[0] & 0xffffffffu) | (tail << 32);
  for (int32_t k = 0; k < BUSCA_OB_MIRROR; ++k) {
    int32_t b = L + BUSCA_OB_BASE + k;
    if ((head >> k) & 1u) bit_set(row, b);
    else bit_clear(row, b);
  }
}

/* The lane-change safety rule for car (v) moving beside x into `lane`. */
static inline int safe(const busca_road *r, const uint64_t *row, int32_t lane, int32_t x,
                       int32_t v) {
  int32_t vmax = r->def.vmax, g = gap_behind(row, x, vmax);
  if (g >= vmax) return 1;
  int32_t c = x - 1 - g;
  c += (c >> 31) & r->L;
  int32_t j = r->occ[lane * r->L + c];
  return g + v >= r->speed[j] - r->def.a_dec;
}

/* MODEL.md step 3, lane change of car i (speed v already accelerated). */
static void lane_change(busca_road *r, int32_t i) {
  const int32_t L = r->L, W = r->ob_words, vmax = r->def.vmax;
  int32_t l = r->lane[i], x = r->cell[i], v = r->speed[i];
  uint64_t *own = r->ob + (size_t)l * (size_t)W;
  int32_t dx = gap_ahead(own, x, vmax);
  if (v <= dx) return;
  if (!busca_rng_bernoulli(&r->rng, r->thr_lane)) return;
  int32_t target, h;
  if (l > 0 && l + 1 < r->N) {
    int32_t h_lo = headway_true(own - W, L, x), h_hi = headway_true(own + W, L, x);
    if (h_lo == h_hi) {
      target = (busca_rng_next(&r->rng) >> 63) ? l + 1 : l - 1;
      h = h_lo;
    } else {
      target = h_lo > h_hi ? l - 1 : l + 1;
      h = h_lo > h_hi ? h_lo : h_hi;
    }
  } else {
    target = l > 0 ? l - 1 : l + 1;
    h = gap_ahead(r->ob + (size_t)target * (size_t)W, x, vmax);
  }
  uint64_t *row = r->ob + (size_t)target * (size_t)W;
  if (h <= dx || cell_occupied(row, x) || !safe(r, row, target, x, v)) return;
  cell_clear(own, L, x);
  cell_set(row, L, x);
  r->occ[l * L + x] = -1;
  r->occ[target * L + x] = i;
  r->lane[i] = target;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

static inline void phase_three(busca_road *r, const busca_rules *k, int32_t i) {
  r->changed[i] = 0;
  r->speed[i] = busca_accelerate_and_load(r, k, i);
  if (r->N > 1 && r->kind[i] == BUSCA_CAR) lane_change(r, i);
}

/* Deceleration and random slowdown of vehicle i in lane row `row`. */
static inline int32_t phase_four(busca_road *r, const busca_rules *k, const uint64_t *row,
                                 int32_t i) {
  int32_t x = r->cell[i];
  int32_t v = busca_min32(r->speed[i], gap_ahead(row, x, k->vmax));
  if (r->kind[i] == BUSCA_BUS && busca_bus_brakes(k, r->load[i]))
    v = busca_bus_brake(k, r->vprev[i], v, busca_passenger_ahead(r->side8, k, x));
  if (!r->changed[i]) v = busca_slow_down(&r->slow_bits, &r->rng, v);
  return v;
}

void busca_lanes_parallel(busca_road *r) {
  busca_step_spawn(r);
  if (r->ob_stale) rebuild(r);
  const busca_rules k = busca_rules_of(r);
  const int32_t n = r->n, L = r->L, W = r->ob_words;
  int shuffle = r->N > 1;
  if (shuffle) busca_step_shuffle(r);
  for (int32_t j = 0; j < n; ++j) phase_three(r, &k, shuffle ? r->order[j] : j);
  memset(r->ob_next, 0, (size_t)r->N * (size_t)W * sizeof(uint64_t));
  for (int32_t i = n - 1; i >= 0; --i) {
    int32_t l = r->lane[i], x = r->cell[i];
    int32_t v = phase_four(r, &k, r->ob + (size_t)l * (size_t)W, i);
    r->speed[i] = v;
    busca_count_move(r, i, x, v);
    int32_t to = busca_advance(L, x, v);
    r->cell[i] = to;
    bit_set(r->ob_next + (size_t)l * (size_t)W, to + BUSCA_OB_BASE);
    /* occ: a vehicle behind may already have moved into x */
    if (r->occ[l * L + x] == i) r->occ[l * L + x] = -1;
    r->occ[l * L + to] = i;
  }
  for (int32_t l = 0; l < r->N; ++l) copy_mirrors(r->ob_next + (size_t)l * (size_t)W, L);
  uint64_t *swap = r->ob;
  r->ob = r->ob_next;
  r->ob_next = swap;
}

void busca_lanes_sequential(busca_road *r) {
  busca_step_spawn(r);
  if (r->ob_stale) rebuild(r);
  const busca_rules k = busca_rules_of(r);
  const int32_t n = r->n, L = r->L, W = r->ob_words;
  busca_step_shuffle(r);
  for (int32_t j = 0; j < n; ++j) {
    int32_t i = r->order[j];
    phase_three(r, &k, i);
    int32_t l = r->lane[i], x = r->cell[i];
    uint64_t *row = r->ob + (size_t)l * (size_t)W;
    int32_t v = phase_four(r, &k, row, i);
    r->speed[i] = v;
    busca_count_move(r, i, x, v);
    int32_t to = busca_advance(L, x, v);
    r->cell[i] = to;
    cell_clear(row, L, x);
    cell_set(row, L, to);
    r->occ[l * L + x] = -1;
    r->occ[l * L + to] = i;
  }
}
