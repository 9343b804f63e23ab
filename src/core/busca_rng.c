/* busca_rng.c - seeding and derived draws for xoshiro256** streams. */
#include "busca_rng.h"


static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

void busca_rng_seed(busca_rng *rng, uint64_t seed, uint64_t stream) {
  /* Mix the stream index into the seed first so that nearby (seed, stream)
   * pairs give unrelated states. */
  uint64_t x = seed;
  uint64_t mixed = splitmix64(&x) ^ (stream * 0xd1342543de82ef95u + 0x2545f4914f6cdd1du);
  x = mixed;
  for (int i = 0; i < 4; ++i) rng->s[i] = splitmix64(&x);
  if (!(rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3])) rng->s[0] = 1;
}

uint64_t busca_rng_threshold(double p) {
  if (!(p > 0.0)) return 0;
  if (p >= 1.0) return UINT64_MAX;
  /* p * 2^64, computed in long double where available. */
  long double t = (long double)p * 18446744073709551616.0L;
  if (t >= 18446744073709551615.0L) return UINT64_MAX - 1;
  return (uint64_t)t;
}

uint64_t busca_rng_bernoulli_mask(busca_rng *rng, uint64_t threshold) {
  if (threshold == UINT64_MAX) return UINT64_MAX; /* p = 1 */
  uint64_t undecided = UINT64_MAX, success = 0;
  for (int level = 63; level >= 0 && undecided; --level) {
    uint64_t u = busca_rng_next(rng); /* bit `level` of each lane's U */
    if ((threshold >> level) & 1u) {
      success |= undecided & ~u; /* U's bit 0 < threshold's 1: U < threshold */
      undecided &= u;
    } else {
      undecided &= ~u; /* U's bit 1 > threshold's 0: U > threshold */
    }
  }
  return success; /* lanes still undecided have U == threshold: not below */
}

void busca_geometric_init(busca_geometric *g, double p) {
  double q = 1.0 - p, power = 1.0;
  for (int k = 0; k < BUSCA_GEOMETRIC_BLOCK; ++k) {
    power *= q;
    g->pow_q[k] = power;
  }
  int k = 0; /* entries >= (j + 1) / GUIDE, j decreasing: k only grows */
  for (int j = BUSCA_GEOMETRIC_GUIDE - 1; j >= 0; --j) {
    double bound = (double)(j + 1) / BUSCA_GEOMETRIC_GUIDE; /* exact: power of 2 */
    while (k < BUSCA_GEOMETRIC_BLOCK && g->pow_q[k] >= bound) ++k;
    g->guide[j] = (uint16_t)k;
  }
}
