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
 * of zeros for 16 vehicles. On this CPU (Zen) a gather costs about the
 * same whatever its mask, and a branch on a gather's result waits for it
 * at each misprediction: the passes below do few gathers and branch on
 * none of their results but one that is rarely taken. A step:
 * 1. spawn (occ) and the shuffle with ranks, as the scalar kernel;
 * 2. bitmaps of occ and of the sidewalk;
 * 3. new speeds of all vehicles; boardings found from the bitmaps (buses
 *    in lane 1 beside a passenger: scalar books); the cars' cells, lanes,
 *    speeds and ranks compressed into arrays of their own (r->lv as
 *    scratch: the gathers then serve only cars); for every car, whether
 *    it may change lanes in some order (the scalar kernel's test for two
 *    lanes and p_l = 1) and whether it changes when no change before its
 *    turn comes within vmax cells (MODEL.md's rule on the state before any
 *    change; the trailing vehicle's speed by rank), as bitmaps by rank;
 * 4. the first kind in rank order: a car with no earlier change within
 *    vmax cells does what step 3 found, the others are decided on the
 *    bitmaps and occ as they stand (changes_two_ranked's rule);
 * 5. the slowdown bits: the stream drawn as deal_slowdowns does, dealt to
 *    the vehicles that did not change lanes with PDEP, then reversed into
 *    index order;
 * 6. deceleration (the bus rule by masks), slowdown and movement, 16 at a
 *    time, the new cells scattered into occ.
 * The bus boardings' books are kept in cell order (the scalar kernel: bus
 * index order; the reference: the shuffled order): only the order of this
 * step's waits differs. Memory beyond the scalar kernel's: the bitmaps,
 * about (2 L + 2 L + 3 n) / 8 bytes.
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

/* Step 3, new speeds, and each vehicle's rank, new and old speed in one
 * word (r->by_kind as scratch: rank << 6 | v_prev << 3 | v) for step 3's
 * safety rule, one gather instead of three. Then the boardings: the lane-1
 * cells beside a passenger, from the bitmaps (no gather: on this CPU a
 * gather costs about as much for 1 lane as for 16). */
PASS int32_t speeds(busca_road *r) {
  const int32_t n = r->n, vmax = r->def.vmax, L = r->L;
  const __m512i one = _mm512_set1_epi32(1), vvmax = _mm512_set1_epi32(vmax);
  int32_t *packed = r->by_kind;
  const int32_t *rank = r->scratch;
  int32_t *cars = (int32_t *)(void *)r->lv, n_cars = 0;
  for (int32_t i0 = 0; i0 < n; i0 += 16) {
    const __mmask16 k = head_mask(n - i0);
    const __m512i vp = _mm512_maskz_loadu_epi32(k, r->speed + i0);
    _mm512_mask_storeu_epi32(r->vprev + i0, k, vp);
    const __m512i v = _mm512_min_epi32(_mm512_add_epi32(vp, one), vvmax);
    _mm512_mask_storeu_epi32(r->speed + i0, k, v);
    const __m512i ri = _mm512_maskz_loadu_epi32(k, rank + i0);
    const __m512i pk = _mm512_or_si512(_mm512_or_si512(_mm512_slli_epi32(ri, 6), _mm512_slli_epi32(vp, 3)), v);
    _mm512_mask_storeu_epi32(packed + i0, k, pk);
    /* the cars apart (cell | lane << 28, speed, rank), for candidates() */
    const __m128i kinds = _mm_maskz_loadu_epi8(k, r->kind + i0);
    const __mmask16 kcar = _mm_mask_cmpeq_epi8_mask(k, kinds, _mm_set1_epi8(BUSCA_CAR));
    const __m512i xl = _mm512_or_si512(_mm512_maskz_loadu_epi32(k, r->cell + i0),
                                       _mm512_slli_epi32(_mm512_maskz_loadu_epi32(k, r->lane + i0), 28));
    _mm512_storeu_si512(cars + n_cars, _mm512_maskz_compress_epi32(kcar, xl));
    _mm512_storeu_si512(cars + (n + 16) + n_cars, _mm512_maskz_compress_epi32(kcar, v));
    _mm512_storeu_si512(cars + 2 * (n + 16) + n_cars, _mm512_maskz_compress_epi32(kcar, ri));
    n_cars += __builtin_popcount(kcar);
  }
  const uint8_t *row0 = (const uint8_t *)r->vb_occ;
  const uint64_t *sb = r->vb_side;
  for (int32_t w = 0; w < (L + 63) / 64; ++w) {
    uint64_t lane1; /* lane 1's cells 64 w .. 64 w + 63: row bits M + 64 w .. */
    memcpy(&lane1, row0 + 8 * w + M / 8, sizeof lane1);
    uint64_t m = sb[w] & lane1;
    if (L - 64 * w < 64) m &= ((uint64_t)1 << (L - 64 * w)) - 1;
    for (; m; m &= m - 1) {
      const int32_t x = 64 * w + __builtin_ctzll(m), i = r->occ[x];
      if (r->kind[i] != BUSCA_BUS) continue;
      board(r, i, x);
      r->speed[i] = 0;
      packed[i] &= ~7;
    }
  }
  return n_cars;
}

/* Step 3, the cars step 4 looks at, by rank: bit 0 of r->ncell[rank] for
 * a car that may change lanes in some order (the scalar kernel's test for
 * two lanes and p_l = 1, changes_two_ranked's candidates), bit 1 for one
 * that changes if no change before its turn comes within vmax cells of it
 * (MODEL.md's rule on the bitmaps before any change, the trailing
 * vehicle's speed by rank). A car's rule reads only cells within vmax of
 * its own, in both lanes, so with no earlier change there its outcome is
 * bit 1. The car's cell in the bits above (step 4 reads it in rank order,
 * without following order[] and cell[]); r->cand: bit 0 by rank. */
PASS void candidates(busca_road *r, int32_t n_cars) {
  const int32_t n = r->n, L = r->L, vmax = r->def.vmax, rbits = r->vb_row;
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i stop = _mm512_set1_epi32(1 << vmax), back_stop = _mm512_set1_epi32(1 << (7 - vmax));
  const __m512i vrb = _mm512_set1_epi32(rbits), vM = _mm512_set1_epi32(M), vL = _mm512_set1_epi32(L);
  const __m512i vvmax = _mm512_set1_epi32(vmax), va_dec = _mm512_set1_epi32(r->def.a_dec);
  const __m512i byte = _mm512_set1_epi32(0xff), c24 = _mm512_set1_epi32(24);
  const __m512i three = _mm512_set1_epi32(3);
  const uint8_t *bm = (const uint8_t *)r->vb_occ;
  int32_t *flags = r->ncell;
  const int32_t *cars = (const int32_t *)(const void *)r->lv;
  memset(flags, 0, (size_t)n * sizeof *flags);
  for (int32_t c0 = 0; c0 < n_cars; c0 += 16) {
    const __mmask16 k = head_mask(n_cars - c0), kcar = k;
    const __m512i xl = _mm512_maskz_loadu_epi32(k, cars + c0);
    const __m512i v = _mm512_maskz_loadu_epi32(k, cars + (n + 16) + c0);
    const __m512i ri = _mm512_maskz_loadu_epi32(k, cars + 2 * (n + 16) + c0);
    __m512i f;
    {
      const __m512i x = _mm512_and_si512(xl, _mm512_set1_epi32((1 << 28) - 1));
      const __m512i l = _mm512_srli_epi32(xl, 28);
      const __m512i own_row = _mm512_and_si512(_mm512_sub_epi32(zero, l), vrb);
      const __m512i oth_row = _mm512_sub_epi32(vrb, own_row);
      const __m512i base = _mm512_add_epi32(x, vM);
      const __m512i own = gather_bits(kcar, bm, _mm512_add_epi32(_mm512_add_epi32(own_row, base), one));
      /* the other lane from x - 8 on: bits 0..7 behind, 8 beside, 9.. ahead */
      const __m512i wide = gather_bits(kcar, bm, _mm512_add_epi32(oth_row, _mm512_sub_epi32(base, _mm512_set1_epi32(8))));
      const __m512i oth = _mm512_srli_epi32(wide, 8), oth1 = _mm512_srli_epi32(oth, 1);
      /* may change in some order */
      const __m512i dlo = tz32(_mm512_or_si512(_mm512_or_si512(own, oth1), stop));
      const __m512i hhi = tz32(_mm512_or_si512(_mm512_and_si512(own, oth1), stop));
      __mmask16 kw = _mm512_mask_cmpgt_epi32_mask(kcar, v, dlo);
      kw = _mm512_mask_cmpgt_epi32_mask(kw, hhi, dlo);
      kw = _mm512_mask_testn_epi32_mask(kw, oth, one);
      /* changes on the state before any change */
      const __m512i dx = tz32(_mm512_or_si512(own, stop));
      const __m512i h = tz32(_mm512_or_si512(oth1, stop));
      __mmask16 kc = _mm512_mask_cmpgt_epi32_mask(kw, v, dx);
      kc = _mm512_mask_cmpgt_epi32_mask(kc, h, dx);
      const __m512i beh = _mm512_or_si512(_mm512_and_si512(wide, byte), back_stop);
      const __m512i g = _mm512_sub_epi32(_mm512_lzcnt_epi32(beh), c24);
      const __mmask16 near = _mm512_mask_cmplt_epi32_mask(kc, g, vvmax);
      if (near) {
        __m512i c = _mm512_sub_epi32(_mm512_sub_epi32(x, one), g);
        c = _mm512_mask_add_epi32(c, _mm512_cmplt_epi32_mask(c, zero), c, vL);
        const __m512i oth_occ = _mm512_andnot_si512(_mm512_sub_epi32(zero, l), vL); /* (1 - l) L */
        const __m512i j = _mm512_mask_i32gather_epi32(zero, near, _mm512_add_epi32(oth_occ, c), r->occ, 4);
        const __m512i pk = _mm512_mask_i32gather_epi32(zero, near, j, r->by_kind, 4);
        const __mmask16 earlier = _mm512_mask_cmplt_epi32_mask(near, _mm512_srli_epi32(pk, 6), ri);
        const __m512i seven = _mm512_set1_epi32(7);
        const __m512i vj = _mm512_mask_mov_epi32(_mm512_and_si512(_mm512_srli_epi32(pk, 3), seven),
                                                 earlier, _mm512_and_si512(pk, seven));
        const __mmask16 unsafe = _mm512_mask_cmplt_epi32_mask(near, _mm512_add_epi32(g, v),
                                                              _mm512_sub_epi32(vj, va_dec));
        kc &= (__mmask16)~unsafe;
      }
      f = _mm512_mask_mov_epi32(_mm512_maskz_mov_epi32(kw, one), kc, three);
      f = _mm512_or_si512(f, _mm512_slli_epi32(x, 2)); /* the cell for step 4 */
    }
    _mm512_mask_i32scatter_epi32(flags, k, ri, f, 4);
  }
  uint8_t *visit = (uint8_t *)r->cand;
  for (int32_t q0 = 0; q0 < n; q0 += 16) {
    const __mmask16 k = head_mask(n - q0);
    const __m512i f = _mm512_maskz_loadu_epi32(k, flags + q0);
    const uint16_t mv = _mm512_mask_test_epi32_mask(k, f, one);
    memcpy(visit + q0 / 8, &mv, sizeof mv);
  }
}

/* Cells a .. b (0 <= a <= b < L) in a bitmap. */
static inline void set_cells(uint64_t *bits, int32_t a, int32_t b) {
  const uint64_t m = ((uint64_t)1 << (b - a + 1)) - 1; /* b - a < 63 */
  const int32_t s = a & 63;
  bits[a >> 6] |= m << s;
  bits[(a >> 6) + 1] |= s ? m >> (64 - s) : 0;
}

/* Step 4: the cars of r->cand in rank order. One whose cell no earlier
 * change came within vmax of (r->vb_fwd: those cells as a bitmap) does what
 * step 3 found (bit 1 of r->ncell[rank]); the others are decided with changes_two_ranked's
 * rule on the bitmaps and occ as they stand. Returns the changes. */
PASS int32_t changes(busca_road *r) {
  const int32_t n = r->n, L = r->L, vmax = r->def.vmax, a_dec = r->def.a_dec;
  const int32_t rb = r->vb_row / 8;
  uint8_t *bm = (uint8_t *)r->vb_occ;
  int32_t *occ = r->occ, *lane = r->lane;
  const int32_t *rank = r->scratch, *order = r->order, *speed = r->speed, *vprev = r->vprev;
  uint8_t *changed = r->changed;
  uint64_t *crev = r->vb_crev, *near = r->vb_fwd;
  const uint64_t *cand = r->cand;
  const int32_t *flags = r->ncell;
  const uint64_t stop = (uint64_t)1 << vmax, back_stop = (uint64_t)1 << (7 - vmax);
  memset(near, 0, (size_t)(L / 64 + 2) * sizeof *near);
  int32_t moves = 0;
  for (int32_t q = 0; q < (n + 63) / 64; ++q)
    for (uint64_t bits = cand[q]; bits; bits &= bits - 1) {
      const int32_t turn = 64 * q + __builtin_ctzll(bits), f = flags[turn], x = f >> 2;
      const int32_t fresh = !((near[x >> 6] >> (x & 63)) & 1);
      if (fresh & !(f & 2)) continue;
      const int32_t i = order[turn], l = lane[i], v = speed[i];
      uint8_t *own = bm + (size_t)l * (size_t)rb, *oth = bm + (size_t)(1 - l) * (size_t)rb;
      int32_t *occ_oth = occ + (size_t)(1 - l) * (size_t)L;
      if (!fresh) {
        const int32_t dx = __builtin_ctzll(bits_at(own, M + x + 1) | stop);
        const uint64_t ahead = bits_at(oth, M + x);
        const int32_t h = __builtin_ctzll((ahead >> 1) | stop);
        const int32_t g = __builtin_clzll(((bits_at(oth, M + x - 8) & 0xff) | back_stop) << 56);
        int32_t c = x - 1 - g;
        c += (c >> 31) & L;
        const int32_t far = g >= vmax;
        const int32_t j = occ_oth[c] & (far - 1); /* beyond vmax: any vehicle will do */
        const int32_t vj = rank[j] < turn ? speed[j] : vprev[j];
        const int32_t go = (v > dx) & (h > dx) & !(ahead & 1) & (far | (g + v >= vj - a_dec));
        if (!go) continue;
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
      const int32_t a = x - vmax, b = x + vmax;
      if (a < 0) {
        set_cells(near, a + L, L - 1);
        set_cells(near, 0, b);
      } else if (b >= L) {
        set_cells(near, a, L - 1);
        set_cells(near, 0, b - L);
      } else {
        set_cells(near, a, b);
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
  busca_slow_stream_draw(r, takers);
  const uint64_t *stream = r->slow_stream;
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
    { /* no branch on kbus: it is rarely empty */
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
  candidates(r, speeds(r));
  const int32_t changes_made = changes(r);
  r->stats.lane_changes += changes_made;
  slowdowns(r, changes_made);
  moves(r);
  r->lv_valid = 0;
  r->o8_stale = 1;
  r->occ_stale = 0;
  r->vehicles_stale = 0;
  r->kinds_stale = 1; /* by_kind was scratch, and lv (lv_valid = 0 above) */
}

#else

int busca_lanes_isa_detect(void) { return 0; }

void busca_lanes_two_avx512(busca_road *r) { (void)r; }

#endif
