/* busca_outputs.h - per-step outputs of a run, as busca_run_hooks.
 *
 * Trajectories CSV `step,id,kind,lane,cell,speed` (kind car|bus, lane from
 * 1, id the stable busca_vehicles id, rows of a step in id order, speed the
 * cells moved in that step; step 0 is the initial state). Time series CSV
 * `model,step,time,` + the observables of busca_obs_table() (the result
 * table's columns), one row per CA step >= 1 from its busca_step_record: the
 * observables of a window of that one step (flow = cells moved that step /
 * (L N), still_waiting at its end, waits of its boardings, ...); the same
 * writer serves the CA, the FCD analysis and the SUMO runs, so their series
 * overlay. Both write only
 * the steps in their window [from, to] (to < 0: to the end) of one
 * realisation, through busca_atomic: finish commits, abort removes, and both
 * free the writer. A hook that fails to write returns BUSCA_ERR_IO, which
 * stops the run; the caller then aborts. Writers format integers by hand
 * into their own buffer (no allocation per step).
 *
 * Also: a hook filling a busca_spacetime buffer, and a fixed-size hook list
 * calling several hooks in order (stopping at the first error). */
#ifndef BUSCA_OUTPUTS_H
#define BUSCA_OUTPUTS_H

#include <stddef.h>
#include <stdint.h>

#include "busca_measure.h"
#include "busca_run.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Trajectories -------------------------------------------------------------- */

typedef struct busca_trajectory_writer busca_trajectory_writer;

/* Opens `path` ("-" = stdout) for steps from..to (to < 0: all) and writes
 * the header. NULL and diag on failure. */
busca_trajectory_writer *busca_trajectory_writer_open(const char *path, int64_t from,
                                                      int64_t to, busca_diag *diag);

/* Hooks writing the road's vehicles at every step in the window. */
busca_run_hooks busca_trajectory_writer_hooks(busca_trajectory_writer *w);

/* Rows written so far. */
int64_t busca_trajectory_writer_rows(const busca_trajectory_writer *w);

/* Flushes and commits the file; frees w. */
busca_status busca_trajectory_writer_finish(busca_trajectory_writer *w, busca_diag *diag);

/* Removes the temporary file; frees w (NULL is a no-op). */
void busca_trajectory_writer_abort(busca_trajectory_writer *w);

/* Time series ------------------------------------------------------------------ */

/* Rows of step records, for any model family: `model` labels the rows
 * ("ca", a SUMO car-following model, ...), the ring has cells x lanes;
 * records of steps from..to (to < 0: all) are written, one row each. */
typedef struct busca_series_writer busca_series_writer;

busca_series_writer *busca_series_writer_open(const char *path, const char *model, int cells,
                                              int lanes, int64_t from, int64_t to,
                                              busca_diag *diag);
busca_status busca_series_writer_add(busca_series_writer *w, const busca_step_record *r,
                                     busca_diag *diag);
busca_status busca_series_writer_finish(busca_series_writer *w, busca_diag *diag);
void busca_series_writer_abort(busca_series_writer *w);

/* The CA's time series (model "ca"): hooks making each step's record
 * (busca_measure_record) for a series writer. */
typedef struct busca_timeseries_writer busca_timeseries_writer;

busca_timeseries_writer *busca_timeseries_writer_open(const char *path,
                                                      const busca_road_def *def, int64_t from,
                                                      int64_t to, busca_diag *diag);
busca_run_hooks busca_timeseries_writer_hooks(busca_timeseries_writer *w);
busca_status busca_timeseries_writer_finish(busca_timeseries_writer *w, busca_diag *diag);
void busca_timeseries_writer_abort(busca_timeseries_writer *w);

/* Space-time buffer --------------------------------------------------------------- */

/* Hooks calling busca_spacetime_record(st, road) at every call. */
busca_run_hooks busca_spacetime_hooks(busca_spacetime *st);

/* Hook lists ------------------------------------------------------------------------ */

enum { BUSCA_HOOK_LIST_MAX = 8 };

typedef struct busca_hook_list {
  size_t count;
  busca_run_hooks hooks[BUSCA_HOOK_LIST_MAX];
} busca_hook_list;

/* Empties the list. */
void busca_hook_list_init(busca_hook_list *list);

/* Appends hooks (ignored when on_step is NULL); BUSCA_ERR_RANGE when full. */
busca_status busca_hook_list_add(busca_hook_list *list, busca_run_hooks hooks,
                                 busca_diag *diag);

/* Hooks calling every hook of the list in order; the list must outlive the
 * run. */
busca_run_hooks busca_hook_list_hooks(busca_hook_list *list);

#ifdef __cplusplus
}
#endif
#endif
