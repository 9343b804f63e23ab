/* busca_batch_internal.h - the batch's layout, for busca_batch.c and the
 * vector kernels (busca_batch_avx512.c, busca_batch_avx2.c, both built from
 * busca_batch_kernel.inc).
 *
 * Members are busca_roads. Full groups of BUSCA_BATCH_WIDTH members may run
 * the vector kernel; a group then holds its members' vehicle state
 * interleaved ([vehicle][lane], one 64-byte row per vehicle index, the
 * members' ring orders side by side), their random streams and slowdown
 * buffers lane by lane, and structures the scalar kernels do without:
 * - pbits[lane]: the sidewalk as bits (cells 0..31 repeated past L), for the
 *   passenger look-ahead as one 32-bit gather per row;
 * - pb[row][lane]: -1 when a passenger waits beside the vehicle at the
 *   end of the last step (known from its look-ahead); a passenger beside
 *   it that pb does not know is one of this step's spawn candidates, booked
 *   without looking at the vehicles (no occupancy is kept) and withdrawn;
 * - list: packed entries (compress stores) of the step's spawn bookings,
 *   then of the passengers that leave in phase 3 (boarded or withdrawn),
 *   whose bits and books follow the rows (busca_batch_kernel.inc).
 * While a group is `in_vector` its roads' vehicle arrays, streams, occ and
 * sidewalk byte maps are stale (vehicles_stale: the views call
 * busca_batch_sync_member); the sidewalk, counts, totals and step counts
 * of the roads are exact after every step. */
#ifndef BUSCA_BATCH_INTERNAL_H
#define BUSCA_BATCH_INTERNAL_H

#include <string.h>

#include "busca_batch.h"
#include "busca_road_internal.h"

/* BUSCA_BATCH_WIDTH (busca_batch.h): 32-bit lanes of 512 bits */
enum {
  BUSCA_BATCH_VMAX = 12,    /* look-ahead 2 vmax <= 24 bits: one 32-bit window */
  BUSCA_BATCH_MIRROR = 32,  /* pbits: cells repeated past L */
  BUSCA_BATCH_FLUSH = 4096, /* rows between 32-bit sum flushes (4096 * 31 < 2^31) */
  BUSCA_BATCH_SLICES = 2048 /* spawn_slices: a finer guide for the vector search */
};

typedef struct busca_batch_group {
  int in_vector;
  int32_t *cell, *speed, *load, *dwell, *kind, *pb; /* [n][W]; kind, pb: 0 / -1 */
  int32_t *vprev;   /* [n][W]: v_prev of rows whose phase 3 ran early */
  uint64_t *rng;    /* [4][W]: xoshiro256** state word s, lane j */
  uint64_t *bits;   /* [W]: slowdown bits left (busca_bits.bits) */
  int32_t left;     /* busca_bits.left, the same for every lane */
  uint8_t *pbits;   /* [W][pstride] */
  int32_t *list;    /* [W L + 2 W]: packed entries (cell | flag << 25 | lane << 26):
                     * the step's spawned passengers, then the rows' events */
} busca_batch_group;

/* The geometric search of busca_geometric_draw in integers, for the vector
 * spawn: u = U 2^-53 with U = the draw >> 11, and pow_q[k] > u iff
 * C(k) >= U with C(k) = ceil(pow_q[k] 2^53) - 1 (exact). Slice j of
 * BUSCA_BATCH_SLICES (U >> 42) packs g = the entries above the slice (bits
 * 53..61), the number of entries in it (0, 1, 2 = more; bits 62..63) and
 * C(g) (bits 0..52): k = g + (count >= 1 and C(g) >= U), searched on in
 * pow_q only when count is 2 and C(g) >= U. spawn_skip = C(B - 1): the
 * block holds no success iff spawn_skip >= U. */
enum { BUSCA_SLICE_C_BITS = 53 };

struct busca_batch {
  busca_road_def def;
  uint64_t *spawn_slices;     /* NULL unless 0 < alpha < 1 */
  uint64_t *spawn_thresholds; /* C(k), k = 0 .. B - 1 */
  uint64_t spawn_skip;
  int32_t K, groups;  /* members; full vector groups */
  int32_t n, L;       /* vehicles per member (after placement), cells */
  int32_t pstride;    /* bytes per lane of pbits */
  busca_road **roads;
  busca_batch_group *group;
  int vector_ok;      /* the def is within the vector kernel's cover */
  busca_isa detected;
  int forced;         /* -1, or the forced busca_isa */
};

/* The vector kernels: one step of group g (its members' time included). */
void busca_batch_step_avx512(busca_batch *b, busca_batch_group *g);
void busca_batch_step_avx2(busca_batch *b, busca_batch_group *g);

/* Scalar pieces the kernels call (busca_batch.c). */
/* Begins the step of every member; spawns with scalar code unless
 * `vector_spawn` (the kernel then spawns itself; alpha in (0, 1)). */
void busca_batch_begin_step(busca_batch *b, busca_batch_group *g, int vector_spawn);
void busca_batch_end_step(busca_batch *b, busca_batch_group *g, const int64_t *moved_bus,
                          const int64_t *moved_car, const int32_t *crossings);

/* What busca_road_step does around a kernel (inline: the batch calls
 * them for every member and step). */
static inline void busca_road_begin_step(busca_road *r) {
  r->t++;
  busca_step_stats *s = &r->stats;
  const int32_t *waits = s->waits;
  memset(s, 0, sizeof *s);
  s->waits = waits;
  s->step = r->t;
}

static inline void busca_road_end_step(busca_road *r) {
  busca_step_stats *s = &r->stats;
  r->total_spawned += s->spawned;
  s->full_buses = r->full_buses;
  s->waiting = r->waiting;
}

#endif
