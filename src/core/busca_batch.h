/* busca_batch.h - K realisations of one road def stepped together: the
 * trials of one grid point in lockstep.
 *
 * Member k is a busca_road seeded with (seed, trial0 + k): it gives the same
 * trajectory, step counts and so rows as a busca_road seeded so and stepped
 * alone (tests/unit/test_core.c proves it for every path). On single-lane
 * roads with the parallel update, vmax <= 12 and L >= 2 vmax + 1, members
 * advance 16 at a time in vector registers (AVX-512 or AVX2, chosen at run
 * time from the CPU), each vector lane with its member's own random stream;
 * otherwise, and for the members left over, one by one with the scalar
 * kernels. Never allocates after create. */
#ifndef BUSCA_BATCH_H
#define BUSCA_BATCH_H

#include <stdint.h>

#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_batch busca_batch;

/* Members per vector group: a batch advances full groups of this many in
 * vector registers, the members left over one by one. */
enum { BUSCA_BATCH_WIDTH = 16 };

/* A batch of `members` (>= 1) empty roads of one def; NULL on an invalid
 * def or no memory (diag says which). */
busca_batch *busca_batch_create(const busca_road_def *def, int32_t members,
                                busca_diag *diag);
void busca_batch_destroy(busca_batch *batch);

int32_t busca_batch_members(const busca_batch *batch);

/* Seeds member k with the stream (seed, trial0 + k). */
void busca_batch_seed(busca_batch *batch, uint64_t seed, uint64_t trial0);

/* MODEL.md's initial condition on every member (busca_road_place_random). */
busca_status busca_batch_place_random(busca_batch *batch, busca_diag *diag);

/* One step of every member. Never allocates. */
void busca_batch_step(busca_batch *batch);

/* Member k's counts of the last step (as busca_road_last_step): valid
 * after every step without any copying. */
const busca_step_stats *busca_batch_last_step(const busca_batch *batch, int32_t k);

/* Member k as a road, for every view of busca_road.h (vehicles, sidewalk,
 * check, measurement): the views bring it up to date when they are called
 * (O(n) after vector steps). Owned by the batch: never step or modify it. */
const busca_road *busca_batch_member(const busca_batch *batch, int32_t k);

/* Instruction sets of the vector path. */
typedef enum busca_isa {
  BUSCA_ISA_SCALAR = 0, /* members one by one (every CPU) */
  BUSCA_ISA_AVX2 = 1,
  BUSCA_ISA_AVX512 = 2
} busca_isa;

/* The best this CPU runs (and its OS enables). */
busca_isa busca_isa_detect(void);
const char *busca_isa_name(busca_isa isa);

/* The path a batch of `def` takes on this CPU: the detected ISA when the
 * vector kernel covers the def, else SCALAR (a batch then gains nothing
 * over its members stepped one after another). */
busca_isa busca_batch_isa_of_def(const busca_road_def *def);

/* Testing hook: the path the following steps take. BUSCA_ERR_UNSUPPORTED
 * (no change) when the CPU lacks it. Results never depend on it. */
busca_status busca_batch_force_isa(busca_batch *batch, busca_isa isa, busca_diag *diag);

/* The path the next step takes: the forced or detected ISA, or SCALAR
 * when the def is outside what the vector kernel covers. */
busca_isa busca_batch_isa(const busca_batch *batch);

/* Testing hook: the path the lanes kernel takes on this road (SCALAR, or
 * AVX512 for the two-lane parallel update it covers: p_l = 1, vmax <= 7,
 * no capacity, T_wait = 1). BUSCA_ERR_UNSUPPORTED (no change) when the CPU
 * lacks it. Results never depend on it. */
busca_status busca_road_force_isa(busca_road *road, busca_isa isa, busca_diag *diag);

/* The path the road's next step takes: AVX512 when it is the lanes
 * kernel's vector path, else SCALAR. */
busca_isa busca_road_isa(const busca_road *road);

#ifdef __cplusplus
}
#endif
#endif
