/* busca_road_internal.h - the road's layout, for the core's own files.
 *
 * Hot data is struct-of-arrays over vehicle indices 0..n-1; `occ` maps
 * (lane, cell) to a vehicle index or -1 and is exact between steps unless
 * `occ_stale` (the lanes kernel does not keep it: busca_road_sync_occ
 * rebuilds it for the views, the checks and the other kernels);
 * the sidewalk is an array of appearance steps (-1 empty) mirrored by a
 * byte map for the bounded passenger look-ahead, whose first `look` cells
 * are repeated past its end so that a look-ahead never wraps. On single-lane roads the
 * vehicle indices are in ring order (i+1 is i's leader, n-1's leader is 0),
 * which no step can change since vehicles never overtake in one lane. */
#ifndef BUSCA_ROAD_INTERNAL_H
#define BUSCA_ROAD_INTERNAL_H

#include "busca_rng.h"
#include "busca_road.h"

enum { BUSCA_SIDE_PAD = 80 };
enum { BUSCA_ORDER_PAD = 16 }; /* r->order entries past cap (prefetch distance) */ /* side8 bytes past L: mirror + word reads */

/* Occupancy byte maps of the lanes kernel (busca_step_lanes.c), one row of
 * L + 2 M bytes per lane, cell c at byte M + c (0 = empty, else the speed
 * of the vehicle there + 1, exact in the own cells only), with cells
 * L-M .. L-1 repeated before cell 0 and cells 0 .. M-1 after cell L-1, so
 * that the M cells ahead of or behind any cell are contiguous: headways are
 * one unaligned 64-bit read and a count of zeros. Needs L >= M. */
enum { BUSCA_O8_MIRROR = 32, BUSCA_LANES_MIN_CELLS = 32 };

struct busca_road {
  busca_road_def def;
  int32_t L, N, cap; /* cells, lanes, L*N */
  int32_t n, n_bus;

  /* vehicles (capacity cap) */
  int32_t *id, *cell, *lane, *speed, *vprev, *load, *dwell, *ncell;
  uint8_t *kind, *changed;
  int32_t *order;   /* processing order (shuffled on multi-lane roads), with
                       BUSCA_ORDER_PAD entries of valid indices past cap, read
                       by the lanes kernel's prefetch ahead of the walk */
  int32_t *scratch; /* L*N entries, for placement and re-sorting; in a step
                       of the lanes kernel, each vehicle's rank in the
                       shuffled order */

  int32_t *occ;        /* [lane * L + cell] -> vehicle index, or -1; while
                          stale, the lanes kernel's scratch (the index in each
                          occupied cell during phase 3) */
  int64_t *side;       /* sidewalk appearance step, -1 empty */
  uint8_t *side8; /* 1 iff side[x] >= 0; cells 0..look-1 mirrored at L.. */

  int32_t *waits; /* waits of this step's boardings (at most n_bus) */

  uint8_t *o8, *o8_next; /* occupancy byte maps (allocated with several lanes
                            and L >= 32, or when LANES is forced), and the
                            parallel update's maps for the next step */
  int32_t o8_stride;      /* bytes per lane row, L + 2 M */
  int o8_stale;           /* o8 and lane_count must be rebuilt */
  int occ_stale;          /* occ must be rebuilt (busca_road_sync_occ) */

  struct busca_batch *batch; /* the batch the road is a member of, or NULL */
  int32_t member;            /* its index there */
  int vehicles_stale;        /* the vehicle arrays are stale: STALE_BATCH (the
                                batch's vector state holds them) or STALE_LANES
                                (the lanes kernel's records do) */
  struct busca_lane_vehicle *lv; /* the lanes kernel's records (with o8) */
  int lv_valid;                  /* lv holds the vehicles' state */
  int32_t lane_count[BUSCA_MAX_LANES]; /* vehicles per lane (lanes kernel) */
  int32_t *by_kind;       /* vehicle indices, buses first, then cars */
  uint8_t *slow_rev;      /* this step's slowdown bits by reverse index */
  uint64_t *slow_stream;  /* the bits drawn for them */
  uint64_t *cand;         /* lane-change candidates by rank (lanes kernel) */
  uint8_t *brake_cap;     /* [v_prev * (look + 2) + p]: the speed cap of the bus
                             rule for a passenger at distance p (look + 1: none) */
  int kinds_stale;        /* by_kind must be rebuilt */
  /* The vector path of the lanes kernel (two lanes, busca_step_lanes_avx512.c):
   * occupancy bitmaps of both lanes (bit M + c of a row = cell c, with M
   * mirrored cells on each side, as in o8), the sidewalk as bits (side8's
   * cells 0 .. L + look - 1), this step's changed cars by reverse index, and
   * the slowdown bits by reverse and by forward index. */
  uint64_t *vb_occ, *vb_side, *vb_crev, *vb_rev, *vb_fwd;
  int32_t vb_row;         /* bits per bitmap row (a multiple of 64) */
  int lanes_isa;          /* busca_isa the lanes kernel uses (SCALAR or AVX512) */
  int lanes_isa_best;     /* what this CPU offers it */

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

/* Rebuilds occ from the vehicles when the lanes kernel left it stale. The
 * const views call it too (a cache; roads are never const objects). */
void busca_road_sync_occ(struct busca_road *r);

/* The lanes kernel's hot state of one vehicle, 16 bytes: one cache line
 * per random access in the shuffled pass (busca_step_lanes.c). */
typedef struct busca_lane_vehicle {
  int32_t cell, load, dwell;
  uint8_t speed, vprev, lane, kind;
} busca_lane_vehicle;

enum { BUSCA_STALE_BATCH = 1, BUSCA_STALE_LANES = 2 };

/* Bring the vehicle arrays up to date from a batch's vector state
 * (busca_batch.c) or the lanes kernel's records (busca_step_lanes.c). */
void busca_batch_sync_member(struct busca_batch *b, int32_t member);
void busca_lanes_sync_out(struct busca_road *r);

/* The lanes kernel's best path on this CPU: BUSCA_ISA_AVX512 (with BMI2)
 * or BUSCA_ISA_SCALAR (busca_step_lanes_avx512.c). */
int busca_lanes_isa_detect(void);

/* Whether busca_lanes_parallel takes that path on r (busca_step_lanes.c;
 * the rank << 6 packing of its safety rule needs fewer than 2^25 cells). */
int busca_lanes_vector(const struct busca_road *r);

/* Fills r->brake_cap from the rules (busca_step_lanes.c). */
void busca_brake_caps(struct busca_road *r);
static inline void busca_road_sync_vehicles(struct busca_road *r) {
  if (r->vehicles_stale == BUSCA_STALE_BATCH) busca_batch_sync_member(r->batch, r->member);
  else if (r->vehicles_stale == BUSCA_STALE_LANES) busca_lanes_sync_out(r);
}

/* Sets the sidewalk byte map at cell x (and its mirror). */
static inline void busca_side8_set(struct busca_road *r, int32_t x, uint8_t on) {
  r->side8[x] = on;
  if (x < r->look) r->side8[r->L + x] = on;
}

#endif
