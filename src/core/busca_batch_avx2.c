/* busca_batch_avx2.c - the batch kernel for AVX2: the code of AVX-512
 * (busca_batch_kernel.inc) on 8 lanes, each 16-member row in two halves,
 * gathers in hardware, compress stores from a permutation table. Runs
 * only when busca_isa_detect finds AVX2. */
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

#define TARGET_ISA "avx2,popcnt"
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

/* k_compress_store's permutations: for lane mask m, nibble k holds the
 * k-th lane set in m (generated: lanes in increasing order, 0 past them). */
static const uint32_t k_pack_nibbles[256] = {
    0x00000000, 0x00000000, 0x00000001, 0x00000010, 0x00000002, 0x00000020,
    0x00000021, 0x00000210, 0x00000003, 0x00000030, 0x00000031, 0x00000310,
    0x00000032, 0x00000320, 0x00000321, 0x00003210, 0x00000004, 0x00000040,
    0x00000041, 0x00000410, 0x00000042, 0x00000420, 0x00000421, 0x00004210,
    0x00000043, 0x00000430, 0x00000431, 0x00004310, 0x00000432, 0x00004320,
    0x00004321, 0x00043210, 0x00000005, 0x00000050, 0x00000051, 0x00000510,
    0x00000052, 0x00000520, 0x00000521, 0x00005210, 0x00000053, 0x00000530,
    0x00000531, 0x00005310, 0x00000532, 0x00005320, 0x00005321, 0x00053210,
    0x00000054, 0x00000540, 0x00000541, 0x00005410, 0x00000542, 0x00005420,
    0x00005421, 0x00054210, 0x00000543, 0x00005430, 0x00005431, 0x00054310,
    0x00005432, 0x00054320, 0x00054321, 0x00543210, 0x00000006, 0x00000060,
    0x00000061, 0x00000610, 0x00000062, 0x00000620, 0x00000621, 0x00006210,
    0x00000063, 0x00000630, 0x00000631, 0x00006310, 0x00000632, 0x00006320,
    0x00006321, 0x00063210, 0x00000064, 0x00000640, 0x00000641, 0x00006410,
    0x00000642, 0x00006420, 0x00006421, 0x00064210, 0x00000643, 0x00006430,
    0x00006431, 0x00064310, 0x00006432, 0x00064320, 0x00064321, 0x00643210,
    0x00000065, 0x00000650, 0x00000651, 0x00006510, 0x00000652, 0x00006520,
    0x00006521, 0x00065210, 0x00000653, 0x00006530, 0x00006531, 0x00065310,
    0x00006532, 0x00065320, 0x00065321, 0x00653210, 0x00000654, 0x00006540,
    0x00006541, 0x00065410, 0x00006542, 0x00065420, 0x00065421, 0x00654210,
    0x00006543, 0x00065430, 0x00065431, 0x00654310, 0x00065432, 0x00654320,
    0x00654321, 0x06543210, 0x00000007, 0x00000070, 0x00000071, 0x00000710,
    0x00000072, 0x00000720, 0x00000721, 0x00007210, 0x00000073, 0x00000730,
    0x00000731, 0x00007310, 0x00000732, 0x00007320, 0x00007321, 0x00073210,
    0x00000074, 0x00000740, 0x00000741, 0x00007410, 0x00000742, 0x00007420,
    0x00007421, 0x00074210, 0x00000743, 0x00007430, 0x00007431, 0x00074310,
    0x00007432, 0x00074320, 0x00074321, 0x00743210, 0x00000075, 0x00000750,
    0x00000751, 0x00007510, 0x00000752, 0x00007520, 0x00007521, 0x00075210,
    0x00000753, 0x00007530, 0x00007531, 0x00075310, 0x00007532, 0x00075320,
    0x00075321, 0x00753210, 0x00000754, 0x00007540, 0x00007541, 0x00075410,
    0x00007542, 0x00075420, 0x00075421, 0x00754210, 0x00007543, 0x00075430,
    0x00075431, 0x00754310, 0x00075432, 0x00754320, 0x00754321, 0x07543210,
    0x00000076, 0x00000760, 0x00000761, 0x00007610, 0x00000762, 0x00007620,
    0x00007621, 0x00076210, 0x00000763, 0x00007630, 0x00007631, 0x00076310,
    0x00007632, 0x00076320, 0x00076321, 0x00763210, 0x00000764, 0x00007640,
    0x00007641, 0x00076410, 0x00007642, 0x00076420, 0x00076421, 0x00764210,
    0x00007643, 0x00076430, 0x00076431, 0x00764310, 0x00076432, 0x00764320,
    0x00764321, 0x07643210, 0x00000765, 0x00007650, 0x00007651, 0x00076510,
    0x00007652, 0x00076520, 0x00076521, 0x00765210, 0x00007653, 0x00076530,
    0x00076531, 0x00765310, 0x00076532, 0x00765320, 0x00765321, 0x07653210,
    0x00007654, 0x00076540, 0x00076541, 0x00765410, 0x00076542, 0x00765420,
    0x00765421, 0x07654210, 0x00076543, 0x00765430, 0x00765431, 0x07654310,
    0x00765432, 0x07654320, 0x07654321, 0x76543210,
};

/* The lanes of v in m, packed to the front, stored at dst (VW entries
 * written); returns their number. */
KT int32_t k_compress_store(int32_t *dst, vi v, uint32_t m) {
  __m256i idx = _mm256_srlv_epi32(_mm256_set1_epi32((int)k_pack_nibbles[m & 255u]),
                                  _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28));
  __m256i packed = _mm256_permutevar8x32_epi32((__m256i)v, idx & _mm256_set1_epi32(7));
  _mm256_storeu_si256((__m256i *)(void *)dst, packed);
  return __builtin_popcount(m);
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
