/* busca_step_lanes_avx512.c - the lanes kernel's vector path: the parallel
 * update of two lanes with p_l = 1 (no lane-change draws), vmax <= 7, no
 * capacity and T_wait = 1 (the bench's and the paper's two-lane case), on
 * AVX-512 with BMI2, chosen at run time (busca_lanes_isa_detect; the scalar
 * kernel of busca_step_lanes.c everywhere else). Same rules, same draws in
 * the same order, so the same trajectories as the reference
 * (tests/unit/test_core.c, lanes_agree forces both paths).
 *
 * It works on the road's own arrays in index order (r->cell, r->speed,
 * r->vprev, r->lane, r->kind: 16 vehicles a vector, buses and cars told
 * apart by masks), keeps r->occ exact (the index map: the moves scatter
 * into it) and reads occupancy from bitmaps built from occ each step (a
 * row per lane, bit M + c for cell c, M cells mirrored on each side as in
 * the byte maps), so a headway is one 32-bit gather, a shift and a count
 * of zeros for 16 vehicles. A step:
 * 1. spawn (occ) and the shuffle with ranks, as the scalar kernel;
 * 2. bitmaps of occ and of the sidewalk;
 * 3. new speeds for all vehicles; buses beside a passenger board (scalar
 *    books); cars that may change lanes in some order (the scalar kernel's
 *    test for two lanes and p_l = 1) set their rank's bit in r->cand;
 * 4. those in rank order with MODEL.md's rule on the bitmaps and occ as
 *    they stand (scalar: a few per cent of the vehicles);
 * 5. the slowdown bits: the stream drawn as deal_slowdowns does, dealt to
 *    the vehicles that did not change lanes with PDEP, then reversed into
 *    index order;
 * 6. deceleration (bus rule from the int32 cap table by gather), slowdown
 *    and movement, 16 at a time, the new cells scattered into occ.
 * Never allocates. */
#include "busca_step_internal.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>

#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"

#define TARGET_ISA "avx512f,avx512bw,avx512cd,avx512vl,avx512dq,bmi,bmi2,popcnt,lzcnt"
#define KT static inline __attribute__((always_inline, target(TARGET_ISA)))
#define KERNEL __attribute__((target(TARGET_ISA)))
/* the passes: one call a step each (and a line each in a profile) */
#define PASS static __attribute__((noinline, target(TARGET_ISA)))

enum { M = BUSCA_O8_MIRROR };

int busca_lanes_isa_detect(void) {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("popcnt") &&
      __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2"))
    return BUSCA_ISA_AVX512_;
  return 0;
}

static inline uint64_t load64(const uint8_t *p) {
  uint64_t w;
  memcpy(&w, p, sizeof w);
  return w;
}

static inline void store64(uint8_t *p, uint64_t w) { memcpy(p, &w, sizeof w); }

/* At least 57 bits of the bitmap from bit P on. */
static inline uint64_t bits_at(const uint8_t *b, int64_t P) { return load64(b + (P >> 3)) >> (P & 7); }

static inline void bit_put(uint8_t *b, int64_t P, int on) {
  uint8_t m = (uint8_t)(1u << (P & 7));
  b[P >> 3] = on ? (uint8_t)(b[P >> 3] | m) : (uint8_t)(b[P >> 3] & ~m);
}

/* Cell c of a row and its mirrors (as cell_put of the byte maps). */
static inline void cell_bit(uint8_t *row, int32_t L, int32_t c, int on) {
  bit_put(row, M + c, on);
  if (c < M) bit_put(row, M + L + c, on);
  if (c >= L - M) bit_put(row, M + c - L, on);
}

/* 16 windows of the bitmap at base: bits P .. P + 24 of each lane at bit 0. */
KT __m512i gather_bits(__mmask16 k, const void *base, __m512i P) {
  __m512i w = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), k, _mm512_srli_epi32(P, 3),
                                          base, 1);
  return _mm512_srlv_epi32(w, _mm512_and_si512(P, _mm512_set1_epi32(7)));
}

/* Trailing zeros of nonzero lanes. */
KT __m512i tz32(__m512i y) {
  __m512i low = _mm512_and_si512(y, _mm512_sub_epi32(_mm512_setzero_si512(), y));
  return _mm512_sub_epi32(_mm512_set1_epi32(31), _mm512_lzcnt_epi32(low));
}

KT __mmask16 head_mask(int32_t left) {
  return left >= 16 ? (__mmask16)0xffff : (__mmask16)((1u << left) - 1);
}

/* Step 2: the bitmap rows of both lanes from occ, and the sidewalk's. */
PASS void build_bitmaps(busca_road *r) {
  const int32_t L = r->L, rb = r->vb_row / 8; /* bytes per row */
  uint8_t *bm = (uint8_t *)r->vb_occ;
  for (int32_t l = 0; l < 2; ++l) {
    uint8_t *row = bm + (size_t)l * (size_t)rb;
    const int32_t *occ = r->occ + (size_t)l * (size_t)L;
    memset(row, 0, (size_t)rb);
    for (int32_t c = 0; c < L; c += 16) {
      __mmask16 k = head_mask(L - c);
      __m512i o = _mm512_maskz_loadu_epi32(k, occ + c);
      uint16_t m = _mm512_mask_cmpge_epi32_mask(k, o, _mm512_setzero_si512());
      memcpy(row + (M + c) / 8, &m, sizeof m);
    }
    uint32_t before = (uint32_t)bits_at(row, L); /* cells L - M .. L - 1 */
    uint32_t after;                               /* cells 0 .. M - 1 */
    memcpy(row, &before, sizeof before);
    memcpy(&after, row + M / 8, sizeof after);
    int64_t P = M + L;
    store64(row + (P >> 3), load64(row + (P >> 3)) | ((uint64_t)after << (P & 7)));
  }
  const int32_t cells = L + r->look;
  const uint8_t *side8 = r->side8;
  uint64_t *sb = r->vb_side;
  for (int32_t c = 0; c < cells; c += 64) {
    int32_t left = cells - c;
    __mmask64 k = left >= 64 ? ~(__mmask64)0 : (((__mmask64)1 << left) - 1);
    __m512i s = _mm512_maskz_loadu_epi8(k, side8 + c);
    sb[c / 64] = _mm512_test_epi8_mask(s, s);
  }
}

/* Bus loading of bus i at x: busca_step_board's books, and the bitmap. */
static __attribute__((noinline)) void board(busca_road *r, int32_t i, int32_t x) {
  busca_step_board(r, i, x);
  uint8_t *sb = (uint8_t *)r->vb_side;
  bit_put(sb, x, 0);
  if (x < r->look) bit_put(sb, r->L + x, 0);
}

/* Step 3, new speeds. */
PASS void speeds(busca_road *r) {
  const int32_t n = r->n, vmax = r->def.vmax;
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i vvmax = _mm512_set1_epi32(vmax);
  for (int32_t i0 = 0; i0 < n; i0 += 16) {
    const __mmask16 k = head_mask(n - i0);
    const __m512i vp = _mm512_maskz_loadu_epi32(k, r->speed + i0);
    _mm512_mask_storeu_epi32(r->vprev + i0, k, vp);
    __m512i v = _mm512_min_epi32(_mm512_add_epi32(vp, one), vvmax);
    const __m128i kinds = _mm_maskz_loadu_epi8(k, r->kind + i0);
    const __mmask16 kbus = _mm_mask_cmpeq_epi8_mask(k, kinds, _mm_set1_epi8(BUSCA_BUS));
    if (kbus) {
      const __m512i x = _mm512_maskz_loadu_epi32(k, r->cell + i0);
      __m512i s = gather_bits(kbus, r->vb_side, x);
      __mmask16 kb = _mm512_mask_test_epi32_mask(kbus, s, one);
      if (kb) {
        for (uint32_t m = kb; m; m &= m - 1) {
          int32_t i = i0 + __builtin_ctz(m);
          board(r, i, r->cell[i]);
        }
        v = _mm512_mask_mov_epi32(v, kb, zero);
      }
    }
    _mm512_mask_storeu_epi32(r->speed + i0, k, v);
  }
}

/* Step 3, the cars that change lanes if no change before their turn
 * comes within vmax cells of them: MODEL.md's rule on the bitmaps as they
 * stand before any change (the trailing vehicle's speed by rank), their
 * rank's bit set in r->cand. A car's rule reads only cells within vmax of
 * its own, in both lanes, so with no earlier change there its outcome is
 * this one; step 4 re-decides the others. */
PASS void candidates(busca_road *r) {
  const int32_t n = r->n, L = r->L, vmax = r->def.vmax, rbits = r->vb_row;
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i stop = _mm512_set1_epi32(1 << vmax), back_stop = _mm512_set1_epi32(1 << (7 - vmax));
  const __m512i vrb = _mm512_set1_epi32(rbits), vM = _mm512_set1_epi32(M), vL = _mm512_set1_epi32(L);
  const __m512i vvmax = _mm512_set1_epi32(vmax), va_dec = _mm512_set1_epi32(r->def.a_dec);
  const __m512i byte = _mm512_set1_epi32(0xff), c24 = _mm512_set1_epi32(24);
  const uint8_t *bm = (const uint8_t *)r->vb_occ;
  const int32_t *rank = r->scratch;
  uint64_t *cand = r->cand;
  for (int32_t i0 = 0; i0 < n; i0 += 16) {
    const __mmask16 k = head_mask(n - i0);
    const __m128i kinds = _mm_maskz_loadu_epi8(k, r->kind + i0);
    const __mmask16 kcar = _mm_mask_cmpeq_epi8_mask(k, kinds, _mm_set1_epi8(BUSCA_CAR));
    if (!kcar) continue;
    const __m512i x = _mm512_maskz_loadu_epi32(k, r->cell + i0);
    const __m512i l = _mm512_maskz_loadu_epi32(k, r->lane + i0);
    const __m512i v = _mm512_maskz_loadu_epi32(k, r->speed + i0);
    const __m512i own_row = _mm512_and_si512(_mm512_sub_epi32(zero, l), vrb);
    const __m512i oth_row = _mm512_sub_epi32(vrb, own_row);
    const __m512i base = _mm512_add_epi32(x, vM);
    const __m512i own = gather_bits(kcar, bm, _mm512_add_epi32(_mm512_add_epi32(own_row, base), one));
    const __m512i oth = gather_bits(kcar, bm, _mm512_add_epi32(oth_row, base));
    const __m512i dx = tz32(_mm512_or_si512(own, stop));
    const __m512i h = tz32(_mm512_or_si512(_mm512_srli_epi32(oth, 1), stop));
    __mmask16 kc = _mm512_mask_cmpgt_epi32_mask(kcar, v, dx);
    kc = _mm512_mask_cmpgt_epi32_mask(kc, h, dx);
    kc = _mm512_mask_testn_epi32_mask(kc, oth, one);
    if (!kc) continue;
    __m512i beh = gather_bits(kc, bm, _mm512_sub_epi32(_mm512_add_epi32(oth_row, base), _mm512_set1_epi32(8)));
    beh = _mm512_or_si512(_mm512_and_si512(beh, byte), back_stop);
    const __m512i g = _mm512_sub_epi32(_mm512_lzcnt_epi32(beh), c24);
    const __mmask16 near = _mm512_mask_cmplt_epi32_mask(kc, g, vvmax);
    if (near) {
      __m512i c = _mm512_sub_epi32(_mm512_sub_epi32(x, one), g);
      c = _mm512_mask_add_epi32(c, _mm512_cmplt_epi32_mask(c, zero), c, vL);
      const __m512i oth_occ = _mm512_andnot_si512(_mm512_sub_epi32(zero, l), vL); /* (1 - l) L */
      const __m512i j = _mm512_mask_i32gather_epi32(zero, near, _mm512_add_epi32(oth_occ, c), r->occ, 4);
      const __m512i rj = _mm512_mask_i32gather_epi32(zero, near, j, rank, 4);
      const __m512i ri = _mm512_maskz_loadu_epi32(k, rank + i0);
      const __mmask16 earlier = _mm512_mask_cmplt_epi32_mask(near, rj, ri);
      __m512i vj = _mm512_mask_i32gather_epi32(zero, near & (__mmask16)~earlier, j, r->vprev, 4);
      vj = _mm512_mask_i32gather_epi32(vj, earlier, j, r->speed, 4);
      const __mmask16 unsafe = _mm512_mask_cmplt_epi32_mask(near, _mm512_add_epi32(g, v),
                                                            _mm512_sub_epi32(vj, va_dec));
      kc &= (__mmask16)~unsafe;
    }
    for (uint32_t m = kc; m; m &= m - 1) {
      int32_t q = rank[i0 + __builtin_ctz(m)];
      cand[q >> 6] |= (uint64_t)1 << (q & 63);
    }
  }
}

/* Step 4: the cars of r->cand in rank order. One that no earlier change
 * came near changes as step 3 found; after each change the later cars
 * within vmax cells (both lanes) are marked (r->slow_rev as scratch) and
 * added to r->cand, and re-decided at their turn with changes_two_ranked's
 * rule on the bitmaps and occ as they stand. Returns the changes. */
PASS int32_t changes(busca_road *r) {
  const int32_t n = r->n, L = r->L, vmax = r->def.vmax, a_dec = r->def.a_dec;
  const int32_t rb = r->vb_row / 8;
  uint8_t *bm = (uint8_t *)r->vb_occ;
  int32_t *occ = r->occ, *lane = r->lane;
  const int32_t *rank = r->scratch, *order = r->order, *speed = r->speed, *vprev = r->vprev;
  const int32_t *cell = r->cell;
  const uint8_t *kind = r->kind;
  uint8_t *changed = r->changed, *dirty = r->slow_rev;
  uint64_t *crev = r->vb_crev;
  uint64_t *cand = r->cand;
  const uint64_t stop = (uint64_t)1 << vmax, back_stop = (uint64_t)1 << (7 - vmax);
  const uint64_t window = ((uint64_t)1 << (2 * vmax + 1)) - 1;
  int32_t moves = 0;
  for (int32_t q = 0; q < (n + 63) / 64; ++q)
    for (uint64_t bits = cand[q]; bits; bits &= bits - 1) {
      const int32_t turn = 64 * q + __builtin_ctzll(bits), i = order[turn];
      const int32_t l = lane[i], x = cell[i], v = speed[i];
      uint8_t *own = bm + (size_t)l * (size_t)rb, *oth = bm + (size_t)(1 - l) * (size_t)rb;
      int32_t *occ_oth = occ + (size_t)(1 - l) * (size_t)L;
      if (dirty[i]) {
        const int32_t dx = __builtin_ctzll(bits_at(own, M + x + 1) | stop);
        const uint64_t ahead = bits_at(oth, M + x);
        const int32_t h = __builtin_ctzll((ahead >> 1) | stop);
        const int32_t g = __builtin_clzll(((bits_at(oth, M + x - 8) & 0xff) | back_stop) << 56);
        int32_t c = x - 1 - g;
        c += (c >> 31) & L;
        const int32_t far = g >= vmax;
        const int32_t j = occ_oth[c] & (far - 1); /* beyond vmax: any vehicle will do */
        const int32_t vj = rank[j] < turn ? speed[j] : vprev[j];
        const int32_t ok = (v > dx) & (h > dx) & !(ahead & 1) & (far | (g + v >= vj - a_dec));
        if (!ok) continue;
      }
      cell_bit(own, L, x, 0);
      cell_bit(oth, L, x, 1);
      occ[(size_t)l * (size_t)L + x] = -1;
      occ_oth[x] = i;
      lane[i] = 1 - l;
      changed[i] = 1;
      const int32_t rv = n - 1 - i;
      crev[rv >> 6] |= (uint64_t)1 << (rv & 63);
      moves++;
      for (int32_t ln = 0; ln < 2; ++ln) {
        const int32_t *occ_ln = occ + (size_t)ln * (size_t)L;
        for (uint64_t w = bits_at(bm + (size_t)ln * (size_t)rb, M + x - vmax) & window; w;
             w &= w - 1) {
          int32_t c = x - vmax + __builtin_ctzll(w);
          c += (c >> 31) & L;
          c -= c >= L ? L : 0;
          /* without branches: they mispredicted */
          const int32_t j = occ_ln[c], rj = rank[j];
          const uint64_t later = (uint64_t)((rj > turn) & (kind[j] == BUSCA_CAR));
          dirty[j] |= (uint8_t)later;
          const uint64_t bit = later << (rj & 63);
          cand[rj >> 6] |= bit;
          bits |= bit & -(uint64_t)(rj >> 6 == q);
        }
      }
    }
  return moves;
}

static inline uint64_t stream_bits(const uint64_t *stream, int32_t p) {
  int32_t q = p >> 6, s = p & 63;
  return (stream[q] >> s) | ((stream[q + 1] << 1) << (63 - s));
}

static inline uint64_t reverse64(uint64_t x) {
  x = __builtin_bswap64(x);
  x = ((x >> 4) & 0x0f0f0f0f0f0f0f0fu) | ((x & 0x0f0f0f0f0f0f0f0fu) << 4);
  x = ((x >> 2) & 0x3333333333333333u) | ((x & 0x3333333333333333u) << 2);
  return ((x >> 1) & 0x5555555555555555u) | ((x & 0x5555555555555555u) << 1);
}

/* Step 5: deal_slowdowns' stream (same draws), bit p of it to the p-th
 * vehicle from the top that did not change lanes; r->vb_fwd[i / 64] bit
 * i % 64 is vehicle i's bit. */
PASS void slowdowns(busca_road *r, int32_t lane_changes) {
  const int32_t n = r->n, takers = n - lane_changes;
  busca_bits b = r->slow_bits;
  busca_rng rng = r->rng;
  uint64_t *stream = r->slow_stream;
  int32_t need = takers > b.left ? (takers - b.left + 63) / 64 : 0;
  int32_t fill = b.left, q = 0;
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
  const int32_t words = (n + 63) / 64;
  const uint64_t *crev = r->vb_crev;
  uint64_t *rev = r->vb_rev, *fwd = r->vb_fwd;
  int32_t p = 0;
  for (int32_t w = 0; w < words; ++w) {
    int32_t left = n - 64 * w;
    uint64_t take = ~crev[w] & (left >= 64 ? ~(uint64_t)0 : ((uint64_t)1 << left) - 1);
    rev[w] = _pdep_u64(stream_bits(stream, p), take);
    p += __builtin_popcountll(take);
  }
  rev[words] = 0;
  /* fwd bit t of word w is vehicle 64 w + t, rev bit n - 1 - 64 w - t */
  for (int32_t w = 0; w < words; ++w) {
    int32_t R = n - 64 - 64 * w; /* rev bit of vehicle 64 w + 63 */
    uint64_t window = R >= 0 ? stream_bits(rev, R) : rev[0] << -R;
    fwd[w] = reverse64(window);
  }
  fwd[words] = 0;
  if (need == 0) {
    b.bits = takers >= 64 ? 0 : b.bits >> takers;
    b.left -= takers;
  } else {
    int32_t used = takers - b.left - 64 * (need - 1);
    b.bits = used >= 64 ? 0 : last >> used;
    b.left = 64 - used;
  }
  r->slow_bits = b;
  r->rng = rng;
}

/* Step 6. */
PASS void moves(busca_road *r) {
  const int32_t n = r->n, L = r->L, vmax = r->def.vmax, rbits = r->vb_row;
  const int32_t look = r->look;
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i stop = _mm512_set1_epi32(1 << vmax), vL = _mm512_set1_epi32(L);
  const __m512i vrb = _mm512_set1_epi32(rbits), vM1 = _mm512_set1_epi32(M + 1);
  const __m512i look_mask = _mm512_set1_epi32((1 << look) - 1);
  const __m512i none_bit = _mm512_set1_epi32(1 << look), va_dec = _mm512_set1_epi32(r->def.a_dec);
  int32_t sums[16]; /* S of MODEL.md's bus rule by v_prev (<= 7) */
  for (int32_t vp = 0; vp < 16; ++vp) sums[vp] = r->K * vp - r->S_const;
  const __m512i sum_of = _mm512_loadu_si512(sums);
  const __m512i lanes_idx = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const uint8_t *bm = (const uint8_t *)r->vb_occ;
  const uint64_t *fwd = r->vb_fwd;
  __m512i moved1 = zero, moved_bus = zero, moved_all = zero;
  int32_t crossings = 0, in1 = 0;
  for (int32_t c = 0; c < r->cap; c += 16)
    _mm512_mask_storeu_epi32(r->occ + c, head_mask(r->cap - c), _mm512_set1_epi32(-1));
  for (int32_t i0 = 0; i0 < n; i0 += 16) {
    const __mmask16 k = head_mask(n - i0);
    const __m128i kinds = _mm_maskz_loadu_epi8(k, r->kind + i0);
    const __mmask16 kbus = _mm_mask_cmpeq_epi8_mask(k, kinds, _mm_set1_epi8(BUSCA_BUS));
    const __m512i x = _mm512_maskz_loadu_epi32(k, r->cell + i0);
    const __m512i l = _mm512_maskz_loadu_epi32(k, r->lane + i0);
    __m512i v = _mm512_maskz_loadu_epi32(k, r->speed + i0);
    const __m512i own_row = _mm512_and_si512(_mm512_sub_epi32(zero, l), vrb);
    const __m512i own = gather_bits(k, bm, _mm512_add_epi32(_mm512_add_epi32(own_row, x), vM1));
    v = _mm512_min_epi32(v, tz32(_mm512_or_si512(own, stop)));
    if (kbus) {
      const __m512i vp = _mm512_maskz_loadu_epi32(k, r->vprev + i0);
      __m512i s = gather_bits(kbus, r->vb_side, _mm512_add_epi32(x, one));
      s = _mm512_or_si512(_mm512_and_si512(s, look_mask), none_bit);
      const __m512i p = _mm512_add_epi32(tz32(s), one); /* look + 1 = 2 vmax + 1: none */
      /* busca_bus_brake's cases, by masks */
      const __m512i S = _mm512_permutexvar_epi32(vp, sum_of);
      const __mmask16 passes = _mm512_mask_cmpgt_epi32_mask(kbus, S, p);
      __mmask16 early = _mm512_mask_cmpge_epi32_mask(kbus & (__mmask16)~passes,
                                                     _mm512_add_epi32(vp, va_dec), p);
      early = _mm512_mask_cmpge_epi32_mask(early, p, va_dec);
      __m512i cap = _mm512_mask_mov_epi32(p, early, _mm512_max_epi32(_mm512_sub_epi32(vp, va_dec), va_dec));
      v = _mm512_mask_min_epi32(v, kbus & (__mmask16)~passes, v, cap);
    }
    const __mmask16 ks = (__mmask16)(fwd[i0 >> 6] >> (i0 & 63));
    const __mmask16 kdec = _mm512_mask_cmpgt_epi32_mask(k & ks, v, zero);
    v = _mm512_mask_sub_epi32(v, kdec, v, one);
    const __mmask16 k1 = _mm512_mask_cmpeq_epi32_mask(k, l, one);
    moved_all = _mm512_add_epi32(moved_all, v);
    moved1 = _mm512_mask_add_epi32(moved1, k1, moved1, v);
    moved_bus = _mm512_mask_add_epi32(moved_bus, kbus, moved_bus, v);
    in1 += __builtin_popcount(k1);
    __m512i to = _mm512_add_epi32(x, v);
    const __mmask16 over = _mm512_mask_cmpge_epi32_mask(k, to, vL);
    to = _mm512_mask_sub_epi32(to, over, to, vL);
    crossings += __builtin_popcount(over & kbus);
    _mm512_mask_storeu_epi32(r->speed + i0, k, v);
    _mm512_mask_storeu_epi32(r->cell + i0, k, to);
    const __m512i dest = _mm512_add_epi32(_mm512_and_si512(_mm512_sub_epi32(zero, l), vL), to);
    _mm512_mask_i32scatter_epi32(r->occ, k, dest,
                                 _mm512_add_epi32(lanes_idx, _mm512_set1_epi32(i0)), 4);
  }
  busca_step_stats *st = &r->stats;
  const int64_t all = _mm512_reduce_add_epi32(moved_all), m1 = _mm512_reduce_add_epi32(moved1);
  const int64_t bus = _mm512_reduce_add_epi32(moved_bus);
  st->moved[0] += all - m1;
  st->moved[1] += m1;
  st->moved_bus = bus;
  st->moved_car = all - bus;
  st->bus_crossings = crossings;
  st->in_lane[0] = n - in1;
  st->in_lane[1] = in1;
}

KERNEL void busca_lanes_two_avx512(busca_road *r) {
  if (r->vehicles_stale) busca_road_sync_vehicles(r);
  busca_road_sync_occ(r);
  const int32_t n = r->n;
  busca_step_spawn(r);
  busca_step_shuffle_ranked(r, r->scratch);
  build_bitmaps(r);
  const int32_t words = (n + 63) / 64;
  memset(r->cand, 0, (size_t)(words + 1) * sizeof *r->cand);
  memset(r->vb_crev, 0, (size_t)(words + 1) * sizeof *r->vb_crev);
  memset(r->changed, 0, (size_t)n);
  memset(r->slow_rev, 0, (size_t)n);
  speeds(r);
  candidates(r);
  const int32_t changes_made = changes(r);
  r->stats.lane_changes += changes_made;
  slowdowns(r, changes_made);
  moves(r);
  r->lv_valid = 0;
  r->o8_stale = 1;
  r->occ_stale = 0;
  r->vehicles_stale = 0;
}

#else

int busca_lanes_isa_detect(void) { return 0; }

void busca_lanes_two_avx512(busca_road *r) { (void)r; }

#endif
