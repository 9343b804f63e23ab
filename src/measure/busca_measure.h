/* busca_measure.h - MODEL.md observables of one CA realisation, through
 * the one observation path (busca_observe.h): each step becomes a
 * busca_step_record fed to a busca_obs_acc.
 *
 * Feed busca_measure_observe after every step of the run (transient
 * included: T_cap counts from step 1); only steps T_tau+1 .. T_tau+T enter
 * flow, speeds, waiting times and bus headways. No I/O, no allocation after
 * create. */
#ifndef BUSCA_MEASURE_H
#define BUSCA_MEASURE_H

#include <stdint.h>

#include "busca_observe.h"
#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_measure busca_measure;

/* Creates a measurement for a run of `transient` + `steps` steps on `road`
 * (its current time must be 0). */
busca_measure *busca_measure_create(const busca_road *road, int64_t transient,
                                    int64_t steps, busca_diag *diag);
void busca_measure_destroy(busca_measure *m);

/* Takes the road's last step into account; call after every step. */
void busca_measure_observe(busca_measure *m, const busca_road *road);

/* The record of the road's last step (as busca_measure_observe makes it;
 * `waits` points into the road's step statistics). load_sum is the
 * passengers on board, counted as boardings since step 1 (the CA has no
 * alighting and starts with empty buses), so it needs the measurement's
 * running count: pass the boardings before this step. */
void busca_measure_record(const busca_road *road, int32_t vehicles, int64_t boarded_before,
                          busca_step_record *out);

/* Results so far (complete after transient + steps observed). */
void busca_measure_result(const busca_measure *m, const busca_road *road,
                          busca_observables *out);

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
