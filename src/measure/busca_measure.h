/* busca_measure.h - MODEL.md observables of one realisation.
 *
 * Feed busca_measure_observe after every step of the run (transient
 * included: T_cap counts from step 1); only steps T_tau+1 .. T_tau+T enter
 * flow, speeds, waiting times and bus headways. No I/O, no allocation after
 * create. */
#ifndef BUSCA_MEASURE_H
#define BUSCA_MEASURE_H

#include <stdint.h>

#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One cell is 5.5 m, one step 1.65 s (MODEL.md). */
#define BUSCA_CELL_METRES 5.5
#define BUSCA_STEP_SECONDS 1.65

/* Observables of one realisation. Values that do not exist (no buses, no
 * boardings, never all full) are NaN, or -1 for integer t_cap. */
typedef struct busca_observables {
  int64_t vehicles, buses;            /* n and n_bus */
  double density;                     /* realised n / (L N) */
  double flow;                        /* q, vehicles per cell per step */
  double flow_lane[BUSCA_MAX_LANES];  /* per lane, over L; NaN past N */
  double speed, speed_bus, speed_car; /* cells per step */
  int64_t boarded;                    /* boardings in the window */
  double wait_mean, wait_median, wait_q1, wait_q3; /* steps */
  int64_t wait_max;                   /* steps, -1 with no boardings */
  int64_t spawned;                    /* appearances in the window */
  int64_t still_waiting;              /* on the sidewalk at the end (censored) */
  int64_t full_buses;                 /* full at the end */
  int64_t t_cap;                      /* first step all buses full, or -1 */
  int64_t bus_headways;               /* bus time headways at cell 0 */
  double headway_mean, headway_cv;    /* steps; CV = sd / mean (bunching) */
  int64_t lane_changes;               /* in the window */
} busca_observables;

typedef struct busca_measure busca_measure;

/* Creates a measurement for a run of `transient` + `steps` steps on `road`
 * (its current time must be 0). */
busca_measure *busca_measure_create(const busca_road *road, int64_t transient,
                                    int64_t steps, busca_diag *diag);
void busca_measure_destroy(busca_measure *m);

/* Takes the road's last step into account; call after every step. */
void busca_measure_observe(busca_measure *m, const busca_road *road);

/* Results so far (complete after transient + steps observed). */
void busca_measure_result(const busca_measure *m, const busca_road *road,
                          busca_observables *out);

/* Quantile (type 7, as numpy's default and R's) of a histogram of integer
 * values 0..n-1 with counts; NaN when empty. Exposed for tests. */
double busca_histogram_quantile(const int64_t *counts, int64_t n, double q);

/* The wait columns of out (wait_mean, wait_median, wait_q1, wait_q3,
 * wait_max) from a histogram of waits 0..n-1; NaN (max -1) when empty.
 * For the SUMO controllers, which keep such a histogram. */
void busca_wait_stats(const int64_t *counts, int64_t n, busca_observables *out);

/* Mean and coefficient of variation (sd / mean, population sd) of count
 * headways with the given sum and sum of squares; NaN when undefined (no
 * headway; CV also for one, or a mean of 0). */
void busca_headway_stats(int64_t count, double sum, double sumsq, double *mean, double *cv);

/* Space-time buffer: one byte per (lane, cell, step) in a step window,
 * plus the sidewalk row. Codes below. */
enum {
  BUSCA_ST_EMPTY = 0,
  BUSCA_ST_CAR = 1,
  BUSCA_ST_BUS = 2,
  BUSCA_ST_PASSENGER = 3, /* only in the sidewalk row */
  BUSCA_ST_FULL_BUS = 4   /* a bus at capacity (where loads are known) */
};
typedef struct busca_spacetime {
  int32_t cells, lanes;
  int64_t first_step, steps; /* window [first_step, first_step + steps) */
  int64_t recorded;          /* rows filled so far */
  uint8_t *road;     /* [row][lane][cell], row = step - first_step */
  uint8_t *sidewalk; /* [row][cell] */
} busca_spacetime;

/* Allocates a buffer for steps first_step .. first_step + steps - 1. */
busca_spacetime *busca_spacetime_create(int cells, int lanes, int64_t first_step,
                                        int64_t steps, busca_diag *diag);
void busca_spacetime_destroy(busca_spacetime *st);
/* Records the road's state if its current time falls in the window. */
void busca_spacetime_record(busca_spacetime *st, const busca_road *road);

#ifdef __cplusplus
}
#endif
#endif
