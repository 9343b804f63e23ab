/* busca_batch_vec.h - the vector types of the batch kernels (GCC/Clang
 * vector extensions) for VW lanes of 32 bits (16 with AVX-512, 8 with
 * AVX2), defined by the including file: vi, vu, vf with VW lanes, vq and vh
 * with VW / 2. Included only by the per-instruction-set kernel files, whose
 * every function carries a target attribute. */
#ifndef BUSCA_BATCH_VEC_H
#define BUSCA_BATCH_VEC_H

#include <stdint.h>

typedef int32_t vi __attribute__((vector_size(4 * VW)));
typedef uint32_t vu __attribute__((vector_size(4 * VW)));
typedef uint64_t vq __attribute__((vector_size(4 * VW)));
typedef int64_t vl __attribute__((vector_size(4 * VW)));
typedef double vd __attribute__((vector_size(4 * VW)));
typedef int32_t vh __attribute__((vector_size(2 * VW)));
typedef float vf __attribute__((vector_size(4 * VW)));

#endif
