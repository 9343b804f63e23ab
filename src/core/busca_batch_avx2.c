/* busca_batch_avx2.c - the batch kernel for AVX2: the code of AVX-512
 * (busca_batch_kernel.inc) on 8 lanes, each 16-member row in two halves,
 * gathers in hardware, the stamps stored one by one (AVX2 has no
 * scatter). Runs only when busca_isa_detect finds AVX2. */
#include <string.h>

#include "busca_batch_internal.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>

/* Without optimisation GCC's gather/scatter intrinsics are macros whose own
 * casts trip -Wconversion in this file: not our conversions. */
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"

#define VW 8
#define K_LANES 0, 1, 2, 3, 4, 5, 6, 7
#define K_LO 0, 1, 2, 3
#define K_HI 4, 5, 6, 7
#include "busca_batch_vec.h"

#define TARGET_ISA "avx2"
#define KT static inline __attribute__((always_inline, target(TARGET_ISA)))
#define KERNEL_TARGET __attribute__((target(TARGET_ISA)))
#define KERNEL_NAME busca_batch_step_avx2

KT vi k_gather_bytes(const void *base, vi offsets) {
  return (vi)_mm256_i32gather_epi32((const int *)base, (__m256i)offsets, 1);
}

KT vi k_gather_u16(const uint16_t *base, vi index) {
  return (vi)_mm256_i32gather_epi32((const int *)base, (__m256i)index, 2) & 0xffff;
}

KT vi k_gather_u32(const uint32_t *base, vi index) {
  return (vi)_mm256_i32gather_epi32((const int *)base, (__m256i)index, 4);
}

KT vd k_gather_f64(const double *base, vh index) {
  return (vd)_mm256_i32gather_pd(base, (__m128i)index, 8);
}

KT vq k_gather_u64(const uint64_t *base, vh index) {
  return (vq)_mm256_i32gather_epi64((const long long *)base, (__m128i)index, 8);
}

KT void k_scatter_u32(uint32_t *base, vi index, uint32_t value) {
  for (int j = 0; j < VW; ++j) base[index[j]] = value;
}

KT uint32_t k_movemask(vi mask) { return (uint32_t)_mm256_movemask_ps((__m256)mask); }
KT uint32_t k_nonzero(vi a) { return k_movemask(a != 0); }
KT vi k_min(vi a, vi b) { return (vi)_mm256_min_epi32((__m256i)a, (__m256i)b); }
KT vi k_max(vi a, vi b) { return (vi)_mm256_max_epi32((__m256i)a, (__m256i)b); }
KT int k_any(vi mask) { return !_mm256_testz_si256((__m256i)mask, (__m256i)mask); }
KT int k_anyq(vq mask) { return !_mm256_testz_si256((__m256i)mask, (__m256i)mask); }

#include "busca_batch_kernel.inc"

#else
void busca_batch_step_avx2(busca_batch *b, busca_batch_group *g) {
  (void)b;
  (void)g; /* never chosen: busca_isa_detect finds no AVX2 here */
}
#endif
