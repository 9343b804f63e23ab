/* busca_run.h - one realisation of a scenario: set-up, transient,
 * measurement, with per-step hooks for outputs (trajectories, space-time
 * diagrams, FCD, progress).
 *
 * Realisation `trial` of a scenario with seed s uses the random stream
 * (s, trial): the same trial gives the same numbers in `busca run` and in
 * any sweep point with the same parameters, on any thread. */
#ifndef BUSCA_RUN_H
#define BUSCA_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "busca_batch.h"
#include "busca_measure.h"
#include "busca_params.h"
#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An explicit initial state (from a state file): vehicles and passengers. */
typedef enum busca_item_kind {
  BUSCA_ITEM_CAR = 0,
  BUSCA_ITEM_BUS = 1,
  BUSCA_ITEM_PASSENGER = 2
} busca_item_kind;

typedef struct busca_state_item {
  busca_item_kind kind;
  int32_t lane;  /* 0-based (file lane 1 is 0); ignored for passengers */
  int32_t cell;
  int32_t speed; /* ignored for passengers */
  int32_t line;  /* source line for error messages, 0 if none */
} busca_state_item;

typedef struct busca_state {
  size_t count;
  busca_state_item *items;
  const char *source; /* file name for error messages, may be NULL */
} busca_state;

/* Loads an explicit state onto a cleared road; errors name the file, line
 * and bad value (two vehicles in a cell, bus outside lane 1, ...). */
busca_status busca_state_apply(const busca_state *state, busca_road *road,
                               busca_diag *diag);

/* Checks that an explicit state loads onto a road of resolved params `p`
 * (before any output is written): BUSCA_OK, or the error of
 * busca_state_apply naming the file, line and bad value. */
busca_status busca_state_fits(const busca_params *p, const busca_state *state,
                              busca_diag *diag);

/* Called once after set-up (time 0) and after every step. A non-OK status
 * stops the run and is returned by busca_run_realisation. */
typedef struct busca_run_hooks {
  void *user;
  busca_status (*on_step)(void *user, const busca_road *road, busca_diag *diag);
} busca_run_hooks;

/* Runs realisation `trial` of resolved params `p` (see busca_params_resolve):
 * random placement, or `initial` when non-NULL (vehicle count and realised
 * density then come from the state); transient + steps steps; fills `out`.
 * hooks may be NULL. With check_invariants, busca_road_check runs after
 * every step (slow; for tests). */
busca_status busca_run_realisation(const busca_params *p, int32_t trial,
                                   const busca_state *initial,
                                   const busca_run_hooks *hooks,
                                   int check_invariants,
                                   busca_observables *out, busca_diag *diag);

/* Most trials of one task (busca_run_trials). */
enum { BUSCA_RUN_BATCH_MAX = 64 };

/* Trials t0 .. t0+count-1 of one point (count <= BUSCA_RUN_BATCH_MAX):
 * out[k] gets trial t0+k; hooks (may be NULL) observe trial t0 only. The
 * same numbers, bit for bit, as busca_run_realisation trial by trial
 * (tests/unit/test_core.c, trials_rows): without an initial state or
 * invariant checks the trials run together in a busca_batch (SIMD lockstep
 * where the CPU and the def allow; trial t0 alone when hooks observe it).
 * On failure *done tells how many trials finished (their out[] are valid);
 * diag names the failing trial. */
busca_status busca_run_trials(const busca_params *p, int32_t t0, int32_t count,
                              const busca_state *initial, const busca_run_hooks *hooks,
                              int check_invariants, busca_observables *out, int32_t *done,
                              busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
