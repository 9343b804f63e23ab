/* busca_batch_avx512.c - the batch kernel for AVX-512 (F, BW, DQ, VL, CD):
 * 16 members in one register per quantity, gathers and scatters in
 * hardware. Runs only when busca_isa_detect finds them (target attribute
 * per function: the rest of busca builds for the baseline CPU). */
#include <string.h>

#include "busca_batch_internal.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>

/* Without optimisation GCC's gather/scatter intrinsics are macros whose own
 * casts trip -Wconversion in this file: not our conversions. */
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"

#define VW 16
#define K_LANES 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15
#define K_LO 0, 1, 2, 3, 4, 5, 6, 7
#define K_HI 8, 9, 10, 11, 12, 13, 14, 15
#include "busca_batch_vec.h"

#define TARGET_ISA "avx512f,avx512bw,avx512dq,avx512vl,avx512cd,popcnt"
#define KT static inline __attribute__((always_inline, target(TARGET_ISA)))
#define KERNEL_TARGET __attribute__((target(TARGET_ISA)))
#define KERNEL_NAME busca_batch_step_avx512

KT vi k_gather_bytes(const void *base, vi offsets) {
  return (vi)_mm512_i32gather_epi32((__m512i)offsets, base, 1);
}

KT vi k_gather_u16(const uint16_t *base, vi index) {
  return (vi)_mm512_i32gather_epi32((__m512i)index, base, 2) & 0xffff;
}

KT vi k_gather_u32(const uint32_t *base, vi index) {
  return (vi)_mm512_i32gather_epi32((__m512i)index, base, 4);
}

KT vd k_gather_f64(const double *base, vh index) {
  return (vd)_mm512_i32gather_pd((__m256i)index, base, 8);
}

KT vq k_gather_u64(const uint64_t *base, vh index) {
  return (vq)_mm512_i32gather_epi64((__m256i)index, base, 8);
}

/* The lanes of v in m, packed to the front, stored at dst (VW entries
 * written); returns their number. */
KT int32_t k_compress_store(int32_t *dst, vi v, uint32_t m) {
  _mm512_storeu_si512(dst, _mm512_maskz_compress_epi32((__mmask16)m, (__m512i)v));
  return __builtin_popcount(m);
}

KT uint32_t k_movemask(vi mask) { return _mm512_movepi32_mask((__m512i)mask); }
KT uint32_t k_nonzero(vi a) { return _mm512_test_epi32_mask((__m512i)a, (__m512i)a); }
KT vi k_min(vi a, vi b) { return (vi)_mm512_min_epi32((__m512i)a, (__m512i)b); }
KT vi k_max(vi a, vi b) { return (vi)_mm512_max_epi32((__m512i)a, (__m512i)b); }
KT int k_any(vi mask) { return k_movemask(mask) != 0; }
KT int k_anyq(vq mask) { return _mm512_test_epi64_mask((__m512i)mask, (__m512i)mask) != 0; }

#include "busca_batch_kernel.inc"

#else
void busca_batch_step_avx512(busca_batch *b, busca_batch_group *g) {
  (void)b;
  (void)g; /* never chosen: busca_isa_detect finds no AVX-512 here */
}
#endif
