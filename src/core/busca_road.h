/* busca_road.h - the Dailisan & Lim bus-car cellular automaton (MODEL.md).
 *
 * A road of `lanes` x `cells` cells on a ring, a sidewalk beside lane 0, cars
 * and buses. Lane 0 here is the paper's lane 1 (beside the sidewalk); files
 * and CSV number lanes from 1. The core does no I/O and never allocates in
 * busca_road_step. Invariants after every step: each vehicle sits in exactly
 * one cell and no two share one; buses are in lane 0; passengers appeared =
 * boarded + waiting; a sidewalk cell holds at most one passenger. */
#ifndef BUSCA_ROAD_H
#define BUSCA_ROAD_H

#include <stdint.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { BUSCA_MAX_LANES = 4 };

typedef enum busca_update {
  BUSCA_UPDATE_PARALLEL = 0,   /* MODEL.md step 3 for all, then 4, then 5 */
  BUSCA_UPDATE_SEQUENTIAL = 1  /* each vehicle runs 3-5 and moves in turn */
} busca_update;

typedef enum busca_kind { BUSCA_CAR = 0, BUSCA_BUS = 1 } busca_kind;

/* What a full bus does about waiting passengers (it never boards them). */
typedef enum busca_full_bus {
  BUSCA_FULL_BUS_IGNORE = 0, /* MODEL.md: it treats the sidewalk as empty */
  BUSCA_FULL_BUS_BRAKE = 1   /* the authors' code: it still applies the bus
                                deceleration rule toward the nearest one */
} busca_full_bus;

/* Model parameters (MODEL.md names in brackets). */
typedef struct busca_road_def {
  int cells;           /* L, cells per lane (>= 2) */
  int lanes;           /* N, 1..4 */
  int vmax;            /* vmax, cells/step (1..31: look-ahead fits a word) */
  double p_slow;       /* p_slow, random slowdown probability */
  int a_dec;           /* a_dec, bus braking for passengers, cells/step^2 */
  double density;      /* rho, requested vehicles per cell, in (0, 1] */
  double bus_fraction; /* f_B, in [0, 1/N] */
  double alpha;        /* alpha, passenger arrival per stop cell per step */
  int stop_spacing;    /* d: stop cells are x = 0 (mod d); 1 = load anywhere */
  int capacity;        /* c, passengers per bus; 0 = unlimited */
  int dwell;           /* T_wait, steps a bus stands per boarding (>= 1) */
  double p_lane;       /* p_l of cars (buses never change lanes) */
  busca_update update; /* parallel (default) or random-sequential */
  busca_full_bus full_bus; /* ignore (default) or brake */
} busca_road_def;

/* MODEL.md defaults: L=500, N=1, vmax=5, p_slow=0.1, a_dec=2, rho=0.2,
 * f_B=1, alpha=0.01, d=1, c unlimited, T_wait=1, p_l=1, parallel,
 * full_bus = ignore. */
busca_road_def busca_road_def_default(void);

/* Checks every field and the cross-field rule f_B <= 1/N. */
busca_status busca_road_def_validate(const busca_road_def *def, busca_diag *diag);

/* floor(x) guarded against rounding (0.57 * 100 gives 57). */
int64_t busca_floor_guarded(double x);

/* Vehicle count n = floor(rho L N) and bus count floor(n f_B) of a def. */
int64_t busca_road_def_vehicles(const busca_road_def *def);
int64_t busca_road_def_buses(const busca_road_def *def);

typedef struct busca_road busca_road;

/* Creates an empty road (no vehicles, empty sidewalk, step 0) with room for
 * L*N vehicles; NULL on invalid def or no memory (diag says which). */
busca_road *busca_road_create(const busca_road_def *def, busca_diag *diag);
void busca_road_destroy(busca_road *road);

/* Seeds the road's random stream (one per realisation). */
void busca_road_seed(busca_road *road, uint64_t seed, uint64_t stream);

/* Empties road and sidewalk and resets the step counter and statistics. */
void busca_road_clear(busca_road *road);

/* MODEL.md initial condition: clears, then places floor(rho L N) vehicles,
 * floor(n f_B) of them buses (lane 0), on distinct uniformly random cells,
 * all at speed vmax; sidewalk empty. Uses the road's random stream. */
busca_status busca_road_place_random(busca_road *road, busca_diag *diag);

/* Explicit states: adds one vehicle (lane 0-based) or waiting passenger.
 * Errors name the bad value: occupied cell, bus outside lane 0, speed out of
 * [0, vmax], cell out of range, passenger on a non-stop cell or beside... */
busca_status busca_road_add_vehicle(busca_road *road, busca_kind kind, int lane,
                                    int cell, int speed, busca_diag *diag);
/* A passenger waiting at sidewalk cell `cell` since step `appeared` (<= 0
 * for "before the run"; stored as 0 and the wait counted from step 0). */
busca_status busca_road_add_passenger(busca_road *road, int cell, int64_t appeared,
                                      busca_diag *diag);

/* Advances one step (MODEL.md steps 1-5). Never allocates. */
void busca_road_step(busca_road *road);

/* Read-only views ------------------------------------------------------- */

const busca_road_def *busca_road_def_of(const busca_road *road);

/* Steps done so far; the step being or last executed is numbered this. */
int64_t busca_road_time(const busca_road *road);

/* Vehicles, struct-of-arrays, index 0..n-1. Index order is an internal
 * detail (single-lane roads keep it in ring order); `id` is the stable
 * identity (order of placement or addition). */
typedef struct busca_vehicles {
  int32_t n;
  int32_t n_bus;
  const int32_t *id;
  const uint8_t *kind;   /* busca_kind */
  const int32_t *lane;   /* 0-based */
  const int32_t *cell;
  const int32_t *speed;  /* cells moved in the last step */
  const int32_t *load;   /* passengers on board (buses) */
  const int32_t *dwell;  /* remaining steps to stand (buses) */
} busca_vehicles;
busca_vehicles busca_road_vehicles(const busca_road *road);

/* Vehicle index at (lane, cell), or -1. */
int32_t busca_road_vehicle_at(const busca_road *road, int lane, int cell);

/* Sidewalk: appearance step of the passenger at each cell, -1 when empty
 * (array of `cells` entries). */
const int64_t *busca_road_sidewalk(const busca_road *road);

/* What happened in the last step, for measurement. */
typedef struct busca_step_stats {
  int64_t step;                       /* the step these refer to */
  int64_t moved[BUSCA_MAX_LANES];     /* sum of cells moved, by lane at move */
  int32_t in_lane[BUSCA_MAX_LANES];   /* vehicles in each lane at move */
  int64_t moved_bus, moved_car;       /* sum of cells moved by kind */
  int32_t spawned;                    /* passengers that appeared */
  int32_t boarded;                    /* boardings; waits in `waits` */
  const int32_t *waits;               /* boarding step - appearance step */
  int32_t bus_crossings;              /* buses crossing from cell L-1 to 0 */
  int32_t full_buses;                 /* buses at capacity at step end */
  int32_t waiting;                    /* passengers on the sidewalk at end */
  int32_t lane_changes;               /* cars that changed lane */
} busca_step_stats;
const busca_step_stats *busca_road_last_step(const busca_road *road);

/* Buses on the road (cheap: no view is built). */
int32_t busca_road_bus_count(const busca_road *road);

/* Totals since the last clear: passengers appeared and boarded. */
int64_t busca_road_total_spawned(const busca_road *road);
int64_t busca_road_total_boarded(const busca_road *road);

/* Checks the invariants in the header comment; BUSCA_ERR_STATE and a
 * message naming the broken one. O(L N). */
busca_status busca_road_check(const busca_road *road, busca_diag *diag);

/* The step kernels. All give identical trajectories for the same stream
 * (tests/unit/test_core.c proves it); AUTO picks the fastest that applies. */
typedef enum busca_kernel {
  BUSCA_KERNEL_AUTO = 0,
  BUSCA_KERNEL_REFERENCE = 1, /* plain occupancy scans, rule by rule */
  BUSCA_KERNEL_RING = 2,      /* one lane: headways from the leader's cell */
  BUSCA_KERNEL_LANES = 3      /* occupancy bitmaps: any lanes, L >= 32 */
} busca_kernel;

/* Testing hook: the kernel the following steps use. BUSCA_ERR_UNSUPPORTED
 * (and no change) when it does not apply to the road (RING with several
 * lanes, LANES with L < 32). */
busca_status busca_road_force_kernel(busca_road *road, busca_kernel kernel,
                                     busca_diag *diag);

/* The kernel the next step runs (never AUTO). */
busca_kernel busca_road_kernel(const busca_road *road);

#ifdef __cplusplus
}
#endif
#endif
