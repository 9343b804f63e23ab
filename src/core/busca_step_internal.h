/* busca_step_internal.h - what the step kernels share: the rule constants,
 * MODEL.md's per-vehicle rules as inline functions, and the out-of-line
 * pieces (spawn, shuffle, boarding) every kernel calls in the same order.
 *
 * The order of random draws is part of the model's definition here, since
 * every kernel must reproduce the reference's trajectories for a stream:
 * per step, the spawn draws (busca_step_spawn); with several lanes or the
 * sequential update one shuffle of the processing order; then per vehicle
 * in processing order its lane-change draws (parallel: all of phase 3
 * before any slowdown); one slowdown bit per vehicle that did not change
 * lanes (parallel: in reverse index order), served 64 at a time by
 * busca_bits. No allocation anywhere. */
#ifndef BUSCA_STEP_INTERNAL_H
#define BUSCA_STEP_INTERNAL_H

#include <string.h>

#include "busca_road_internal.h"

static inline int32_t busca_min32(int32_t a, int32_t b) { return a < b ? a : b; }
static inline int32_t busca_max32(int32_t a, int32_t b) { return a > b ? a : b; }

/* The rule constants, copied by each kernel into locals (registers): stores
 * through the int32 vehicle arrays could otherwise alias the road's fields. */
typedef struct busca_rules {
  int32_t L, vmax, a_dec, K, S_const, look, capacity, p_none;
  int32_t full_brakes; /* full_bus = brake: full buses still brake */
  uint64_t thr_slow;
  uint64_t mask0, mask1; /* look-ahead bytes of the first two words */
} busca_rules;

static inline uint64_t busca_byte_mask(int32_t bytes) {
  if (bytes <= 0) return 0;
  return bytes >= 8 ? ~(uint64_t)0 : ((uint64_t)1 << (8 * bytes)) - 1;
}

static inline busca_rules busca_rules_of(const busca_road *r) {
  busca_rules k = {r->L,
                   r->def.vmax,
                   r->def.a_dec,
                   r->K,
                   r->S_const,
                   r->look,
                   r->def.capacity,
                   2 * r->def.vmax + 1,
                   r->def.full_bus == BUSCA_FULL_BUS_BRAKE,
                   r->thr_slow,
                   busca_byte_mask(r->look),
                   busca_byte_mask(r->look - 8)};
  return k;
}

/* MODEL.md's vmax = 5, a_dec = 2 as compile-time constants, for the kernels'
 * specialised loops (fewer live registers); busca_paper_rules_apply says
 * whether a road has them. */
static inline busca_rules busca_paper_rules(busca_rules k) {
  k.vmax = 5;
  k.a_dec = 2;
  k.K = 2;
  k.S_const = 6;
  k.look = 10;
  k.p_none = 11;
  k.mask0 = ~(uint64_t)0;
  k.mask1 = 0xffff;
  return k;
}

static inline int busca_paper_rules_apply(const busca_rules *k) {
  return k->vmax == 5 && k->a_dec == 2 && k->look == 10;
}

static inline int32_t busca_accelerate(int32_t v, int32_t vmax) {
  return v < vmax ? v + 1 : vmax;
}

static inline int busca_is_full(int32_t load, int32_t capacity) {
  return capacity > 0 && load >= capacity;
}

/* A bus applies the passenger rule of step 4 unless it is full and full
 * buses ignore the sidewalk. */
static inline int busca_bus_brakes(const busca_rules *k, int32_t load) {
  return !busca_is_full(load, k->capacity) || k->full_brakes;
}

static inline uint64_t busca_load_word(const uint8_t *p) {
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
static inline int32_t busca_passenger_ahead(const uint8_t *side8, const busca_rules *k,
                                            int32_t x) {
  const uint8_t *ahead = side8 + x + 1;
  if (k->look <= 16) { /* vmax <= 8: two words, no loop */
    uint64_t w0 = busca_load_word(ahead) & k->mask0, w1 = busca_load_word(ahead + 8) & k->mask1;
    if (w0) return (__builtin_ctzll(w0) >> 3) + 1;
    return w1 ? (__builtin_ctzll(w1) >> 3) + 9 : k->p_none;
  }
  for (int32_t off = 0; off < k->look; off += 8) {
    uint64_t w = busca_load_word(ahead + off);
    int32_t rem = k->look - off;
    if (rem < 8) w &= ((uint64_t)1 << (8 * rem)) - 1;
    if (w) return off + (__builtin_ctzll(w) >> 3) + 1;
  }
  return k->p_none;
}

/* MODEL.md step 4 for a bus that brakes: lim = min(v, dx), p the distance
 * to the nearest passenger ahead (2 vmax + 1 for none), vp = v_prev. Case 1
 * (too fast to stop: S > p) leaves lim; case 2 brakes early but never
 * harder than a_dec; otherwise the bus stops no further than the passenger.
 * With no passenger within 2 vmax every case gives lim, and lim = 0 gives 0.
 * Branches, not selects: the common case (no passenger near) predicts well
 * and the select version was 10 % slower on the ring kernel. */
static inline int32_t busca_bus_brake(const busca_rules *k, int32_t vp, int32_t lim,
                                      int32_t p) {
  int32_t S = k->K * vp - k->S_const; /* sum_{j=1..K} (vp - j a_dec) */
  if (S > p) return lim;
  if (vp + k->a_dec >= p && p >= k->a_dec)
    return busca_min32(lim, busca_max32(vp - k->a_dec, k->a_dec));
  return busca_min32(lim, p);
}

/* MODEL.md step 4, random slowdown: one Bernoulli(p_slow) bit per vehicle
 * (also at v = 0, where it cannot change anything: drawing keeps the loops
 * free of data-dependent branches); callers skip it after a lane change. */
static inline int32_t busca_slow_down(busca_bits *bits, busca_rng *rng, int32_t v) {
  return v - ((v > 0) & busca_bits_next(bits, rng));
}

static inline int32_t busca_advance(int32_t L, int32_t x, int32_t v) {
  x += v;
  return x >= L ? x - L : x;
}

/* Empty cells between x and its leader at leader_cell on a ring of L. */
static inline int32_t busca_ring_gap(int32_t L, int32_t x, int32_t leader_cell) {
  int32_t dx = leader_cell - x - 1;
  return dx + ((dx >> 31) & L);
}

/* Adds vehicle i's move of v cells from cell `from` to the step's counts. */
static inline void busca_count_move(busca_road *r, int32_t i, int32_t from, int32_t v) {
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

/* MODEL.md's lane choice for a car in a middle lane l: the neighbour with
 * the larger headway (h_lo of lane l - 1, h_hi of l + 1), ties by a fair
 * draw; sets *h to the chosen headway and returns the lane. */
static inline int32_t busca_pick_lane(busca_rng *rng, int32_t l, int32_t h_lo, int32_t h_hi,
                                      int32_t *h) {
  if (h_lo == h_hi) {
    *h = h_lo;
    return (busca_rng_next(rng) >> 63) ? l + 1 : l - 1;
  }
  *h = h_lo > h_hi ? h_lo : h_hi;
  return h_lo > h_hi ? l - 1 : l + 1;
}

/* Bus loading: the passenger beside bus i (at cell x) boards. */
void busca_step_board(busca_road *r, int32_t i, int32_t x);

/* MODEL.md step 1 (Bernoulli(alpha) per stop cell, drawn as geometric gaps
 * between successes; a passenger appears where the sidewalk cell is empty
 * and no vehicle stands in lane 1 beside it). */
void busca_step_spawn(busca_road *r);

/* The same, with lane 1's occupancy from a byte map (0 = empty) instead
 * of occ: the lanes kernel's. */
void busca_step_spawn_map(busca_road *r, const uint8_t *occ8);

/* Fisher-Yates shuffle of r->order with busca_rng_below, from the top. */
void busca_step_shuffle(busca_road *r);

/* The same shuffle (same draws, same order), also writing each vehicle's
 * place in it: rank[order[j]] = j. */
void busca_step_shuffle_ranked(busca_road *r, int32_t *rank);

/* MODEL.md step 3's first two rules for vehicle i: acceleration (a dwelling
 * bus counts down and stays at 0), then bus loading. Returns the new speed;
 * records v_prev. */
static inline int32_t busca_accelerate_and_load(busca_road *r, const busca_rules *k,
                                                int32_t i) {
  int32_t v = r->speed[i];
  r->vprev[i] = v;
  if (r->kind[i] != BUSCA_BUS) return busca_accelerate(v, k->vmax);
  if (r->dwell[i] > 0) {
    r->dwell[i]--;
    v = 0;
  } else {
    v = busca_accelerate(v, k->vmax);
  }
  int32_t x = r->cell[i];
  if (r->side8[x] && !busca_is_full(r->load[i], k->capacity)) {
    busca_step_board(r, i, x);
    v = 0;
  }
  return v;
}

/* The kernels: one whole step (spawn included) after busca_road_step has
 * advanced the clock and zeroed r->stats, which they fill except for the
 * end-of-step counts. busca_step_ref.c, busca_step_ring.c,
 * busca_step_lanes.c. */
void busca_ref_parallel(busca_road *r);
void busca_ref_sequential(busca_road *r);
void busca_ring_parallel(busca_road *r);
void busca_ring_sequential(busca_road *r);
void busca_lanes_parallel(busca_road *r);
void busca_lanes_sequential(busca_road *r);


/* Step 5's slowdown draws for the lanes kernels: the bits of the `takers`
 * vehicles that did not change lanes, drawn from r->rng in the reference's
 * order, into r->slow_stream (bit p is the p-th taker's; two words past the
 * last one are readable), then r->slow_bits and r->rng advanced past them.
 * The scalar kernel and the AVX-512 path deal the stream out differently. */
static inline void busca_slow_stream_draw(busca_road *r, int32_t takers) {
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

/* The lanes kernel's vector path (busca_step_lanes_avx512.c): the parallel
 * update of two lanes with p_l = 1, vmax <= 7, no capacity and T_wait = 1,
 * on the road's own arrays (r->cell, r->speed, ...; occ kept exact), with
 * the same draws in the same order as the reference. Only called when
 * busca_lanes_isa_detect found AVX-512 and BMI2. BUSCA_ISA_AVX512_ is
 * busca_batch.h's BUSCA_ISA_AVX512 (not included here). */
enum { BUSCA_ISA_AVX512_ = 2 };
void busca_lanes_two_avx512(busca_road *r);

#endif
