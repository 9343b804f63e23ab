/* busca_rng.h - xoshiro256** random streams, one per realisation.
 *
 * A stream is seeded from (seed, stream index) through splitmix64, so that
 * realisation k of a scenario with seed s always sees the same numbers,
 * whatever thread runs it. No global state. */
#ifndef BUSCA_RNG_H
#define BUSCA_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_rng {
  uint64_t s[4];
} busca_rng;

/* Seeds rng from a scenario seed and a stream (realisation) index. */
void busca_rng_seed(busca_rng *rng, uint64_t seed, uint64_t stream);

/* Next 64 random bits. */
static inline uint64_t busca_rng_next(busca_rng *rng) {
  uint64_t *s = rng->s;
  uint64_t x = s[1] * 5u;
  uint64_t result = ((x << 7) | (x >> 57)) * 9u;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = (s[3] << 45) | (s[3] >> 19);
  return result;
}

/* Uniform double in [0, 1) with 53 random bits. */
static inline double busca_rng_uniform(busca_rng *rng) {
  return (double)(busca_rng_next(rng) >> 11) * 0x1.0p-53;
}

/* Threshold t for Bernoulli(p) draws: `busca_rng_next(r) < t` has
 * probability p (to 2^-64); p >= 1 gives UINT64_MAX and is special-cased by
 * busca_rng_bernoulli. */
uint64_t busca_rng_threshold(double p);

/* One Bernoulli draw against a threshold from busca_rng_threshold. */
static inline int busca_rng_bernoulli(busca_rng *rng, uint64_t threshold) {
  if (threshold == UINT64_MAX) return 1;
  if (threshold == 0) return 0;
  return busca_rng_next(rng) < threshold;
}

/* 64 independent Bernoulli draws at once, bit k of the result being
 * 1 with probability threshold / 2^64 (as busca_rng_bernoulli). Each lane
 * compares a uniform U with the threshold bit by bit from the top, drawing
 * a random bit only while undecided: about 8 words for 64 draws instead of
 * 64, with the same exact probability. */
uint64_t busca_rng_bernoulli_mask(busca_rng *rng, uint64_t threshold);

/* A stream of Bernoulli bits served 64 at a time. */
typedef struct busca_bits {
  uint64_t threshold, bits;
  int left;
} busca_bits;

static inline void busca_bits_init(busca_bits *b, uint64_t threshold) {
  b->threshold = threshold;
  b->bits = 0;
  b->left = 0;
}

/* Next Bernoulli bit of the stream. */
static inline int busca_bits_next(busca_bits *b, busca_rng *rng) {
  if (b->left == 0) {
    b->bits = busca_rng_bernoulli_mask(rng, b->threshold);
    b->left = 64;
  }
  int bit = (int)(b->bits & 1u);
  b->bits >>= 1;
  b->left--;
  return bit;
}

/* Uniform integer in [0, n), n >= 1 (Lemire's nearly-divisionless method). */
static inline uint32_t busca_rng_below(busca_rng *rng, uint32_t n) {
  uint64_t m = (uint64_t)(uint32_t)(busca_rng_next(rng) >> 32) * n;
  uint32_t low = (uint32_t)m;
  if (low < n) {
    uint32_t threshold = (uint32_t)(-n) % n;
    while (low < threshold) {
      m = (uint64_t)(uint32_t)(busca_rng_next(rng) >> 32) * n;
      low = (uint32_t)m;
    }
  }
  return (uint32_t)(m >> 32);
}


/* Geometric draws for one success probability p in (0, 1): the number of
 * failures before the first success of Bernoulli(p) trials, with the same
 * distribution as drawing trial by trial. One uniform u decides a block of
 * 256 trials at once (all failures with probability (1-p)^256); otherwise
 * the first success in the block is the number of table entries
 * (1-p)^(k+1) above u, found from a guide table indexed by u's leading bits
 * (Chen and Asau's indexed search: on average one or two comparisons). */
enum { BUSCA_GEOMETRIC_BLOCK = 256, BUSCA_GEOMETRIC_GUIDE = 512 };
typedef struct busca_geometric {
  double pow_q[BUSCA_GEOMETRIC_BLOCK]; /* (1 - p)^(k + 1), decreasing */
  /* guide[j] = entries >= (j + 1) / GUIDE: all above any u in that slice;
   * two spare entries: vector code reads it 32 bits at a time */
  uint16_t guide[BUSCA_GEOMETRIC_GUIDE + 2];
} busca_geometric;

void busca_geometric_init(busca_geometric *g, double p);

/* One geometric draw, capped at cap. A uniform u decides a block: the
 * first success is trial k of the block iff q^(k+1) <= u < q^k; none in
 * the block iff u < q^B. Past that test k < B, so the table is never read
 * past its end; the first two steps of the search take no branch (the
 * guide leaves at most one or two entries to pass for alpha >= 0.005). */
static inline int64_t busca_geometric_draw(const busca_geometric *g, busca_rng *rng,
                                           int64_t cap) {
  const int64_t B = BUSCA_GEOMETRIC_BLOCK;
  for (int64_t base = 0; base < cap; base += B) {
    double u = busca_rng_uniform(rng);
    if (u < g->pow_q[B - 1]) continue;
    /* k = number of entries > u: at least those >= the slice's upper end */
    int64_t k = g->guide[(int)(u * BUSCA_GEOMETRIC_GUIDE)];
    k += g->pow_q[k] > u;
    k += g->pow_q[k] > u;
    while (g->pow_q[k] > u) ++k;
    return base + k < cap ? base + k : cap;
  }
  return cap;
}

#ifdef __cplusplus
}
#endif
#endif
