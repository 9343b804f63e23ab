/* busca_sweep.h - many realisations of a scenario on several threads.
 *
 * A sweep is `points` grid points x `trials` trials; realisation
 * r = point * trials + trial. Worker threads take realisations in index
 * order from a shared counter, a block of consecutive trials of one point
 * at a time (up to BUSCA_BATCH_WIDTH, never across points), and run them
 * with busca_run_trials (in SIMD lockstep where it applies; the same rows,
 * bit for bit, as busca_run_realisation trial by trial, which `lockstep`
 * = 0 asks for); a reorder buffer hands the results to `on_result` strictly in
 * realisation order, from the thread that called busca_sweep_run, so any
 * output built from them is byte-identical for every thread count.
 *
 * The sweep does no I/O: parameters, results and progress go through the
 * caller's callbacks. Realisations before `start` are skipped (resume); a
 * cancel flag (set from a signal handler) stops the sweep between
 * realisations after delivering every result of the completed prefix. */
#ifndef BUSCA_SWEEP_H
#define BUSCA_SWEEP_H

#include <signal.h>
#include <stdint.h>

#include "busca_measure.h"
#include "busca_params.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fills `out` with the (unresolved) parameters of grid point `point`; the
 * sweep resolves them. Called from worker threads, one call at a time. */
typedef busca_status (*busca_sweep_fill_fn)(void *user, int64_t point,
                                            busca_params *out, busca_diag *diag);

/* Receives one result, in realisation order, on the calling thread. `p` is
 * the resolved parameter set. A non-OK status stops the sweep. */
typedef busca_status (*busca_sweep_result_fn)(void *user, int64_t point,
                                              int32_t trial,
                                              const busca_params *p,
                                              const busca_observables *obs,
                                              busca_diag *diag);

/* Progress: `done` realisations delivered (skipped ones included) of
 * `total`, `elapsed` seconds since busca_sweep_run started. Called on the
 * calling thread, at most once per progress_interval, and once at the end. */
typedef void (*busca_sweep_progress_fn)(void *user, int64_t done, int64_t total,
                                        double elapsed);

typedef struct busca_sweep_def {
  int64_t points;   /* grid points (>= 1) */
  int32_t trials;   /* trials per point (>= 1) */
  int64_t start;    /* first realisation to run, 0..points*trials */
  int threads;      /* worker threads; 0 = online CPUs */
  int lockstep;     /* 1 (default): blocks of trials in busca_run_trials;
                       0: one realisation at a time (the same rows) */
  void *user;       /* passed to every callback */
  busca_sweep_fill_fn fill_params;       /* required */
  busca_sweep_result_fn on_result;       /* required */
  busca_sweep_progress_fn on_progress;   /* may be NULL */
  double progress_interval;              /* seconds (default 0.25) */
  volatile sig_atomic_t *cancel;         /* may be NULL; nonzero = stop */
} busca_sweep_def;

/* What a sweep did. `next` is the first realisation not delivered: the
 * total when complete, the index to resume from otherwise. */
typedef struct busca_sweep_summary {
  int64_t total;     /* points * trials */
  int64_t next;      /* resume index */
  int64_t delivered; /* results delivered by this call */
  int threads;       /* worker threads used */
  double elapsed;    /* seconds */
} busca_sweep_summary;

/* Defaults: no points, 1 trial, start 0, all CPUs, lockstep, interval
 * 0.25 s. */
busca_sweep_def busca_sweep_def_default(void);

/* Number of online CPUs (at least 1). */
int busca_sweep_online_cpus(void);

/* Runs the sweep. Returns BUSCA_OK when every realisation from `start` on
 * was delivered; BUSCA_ERR_INTERRUPTED when cancelled; otherwise the first
 * failure in realisation order (its diag names the point and trial), after
 * delivering the results before it. `summary` may be NULL. */
busca_status busca_sweep_run(const busca_sweep_def *def,
                             busca_sweep_summary *summary, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
