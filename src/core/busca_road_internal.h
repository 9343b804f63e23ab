/* busca_road_internal.h - the road's layout, for the core's own files.
 *
 * Hot data is struct-of-arrays over vehicle indices 0..n-1; `occ` maps
 * (lane, cell) to a vehicle index or -1 and is kept exact between steps;
 * the sidewalk is an array of appearance steps (-1 empty) mirrored by a
 * byte map for the bounded passenger look-ahead, whose first `look` cells
 * are repeated past its end so that a look-ahead never wraps. On single-lane roads the
 * vehicle indices are in ring order (i+1 is i's leader, n-1's leader is 0),
 * which no step can change since vehicles never overtake in one lane. */
#ifndef BUSCA_ROAD_INTERNAL_H
#define BUSCA_ROAD_INTERNAL_H

#include "busca_rng.h"
#include "busca_road.h"

enum { BUSCA_SIDE_PAD = 80 }; /* side8 bytes past L: mirror + word reads */

/* Occupancy bitmaps of the bitmap kernel (busca_step_lanes.c), one row of
 * `ob_words` words per lane: bit c + 64 is cell c; cells L-32 .. L-1 are
 * repeated at bits 32 .. 63 and cells 0 .. 31 at bits L+64 .. L+95, so that
 * a window of 31 cells ahead of or behind any cell is one unaligned 64-bit
 * read. Needs L >= BUSCA_LANES_MIN_CELLS. */
enum { BUSCA_OB_BASE = 64, BUSCA_OB_MIRROR = 32, BUSCA_LANES_MIN_CELLS = 32 };

struct busca_road {
  busca_road_def def;
  int32_t L, N, cap; /* cells, lanes, L*N */
  int32_t n, n_bus;

  /* vehicles (capacity cap) */
  int32_t *id, *cell, *lane, *speed, *vprev, *load, *dwell, *ncell;
  uint8_t *kind, *changed;
  int32_t *order;   /* processing order (shuffled on multi-lane roads) */
  int32_t *scratch; /* L*N entries, for placement and re-sorting */

  int32_t *occ;        /* [lane * L + cell] -> vehicle index, or -1 */
  int64_t *side;       /* sidewalk appearance step, -1 empty */
  uint8_t *side8; /* 1 iff side[x] >= 0; cells 0..look-1 mirrored at L.. */

  int32_t *waits; /* waits of this step's boardings (at most n_bus) */

  uint64_t *ob, *ob_next; /* occupancy bitmaps (NULL when L < 32), and the
                             parallel update's buffer for the next step */
  int32_t ob_words;       /* words per lane row */
  int ob_stale;           /* ob must be rebuilt from the vehicles */

  busca_rng rng;
  busca_bits slow_bits; /* random slowdown draws, Bernoulli(p_slow) */
  int64_t t;
  uint64_t thr_slow, thr_lane, thr_alpha;
  busca_geometric spawn_gaps; /* gaps between Bernoulli(alpha) successes */
  int32_t n_stops; /* stop cells 0, d, 2d, ... < L */
  int32_t K;       /* floor(vmax / a_dec) */
  int32_t S_const; /* a_dec K (K+1) / 2 */
  int32_t look;    /* passenger look-ahead, min(2 vmax, L - 1) */

  int32_t next_id;
  int32_t full_buses, waiting;
  int64_t total_spawned, total_boarded, initial_passengers;
  int order_dirty;   /* vehicles added since the last ring-order sort */
  busca_kernel forced; /* testing: AUTO, or the kernel every step uses */
  busca_step_stats stats;
};

/* Sets the sidewalk byte map at cell x (and its mirror). */
static inline void busca_side8_set(struct busca_road *r, int32_t x, uint8_t on) {
  r->side8[x] = on;
  if (x < r->look) r->side8[r->L + x] = on;
}

#endif
