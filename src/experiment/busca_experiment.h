/* busca_experiment.h - the grid of a scenario, for both model families.
 *
 * An experiment is a scenario file (or one point of defaults) plus the
 * parameter flags of the command line, which override the file at every
 * point (a flag may not set a swept key). Its grid is points x trials
 * realisations, r = point * trials + trial. Each point's parameters come
 * from the registry (busca_params.h): a point whose model is "ca" is a CA
 * point (a THREAD realisation: busca_run_realisation), any other model a
 * SUMO point (a PROCESS realisation: busca_cosim_run, one SUMO session per
 * process). Every point is checked when the experiment is created, so a
 * bad combination fails before any work, naming the point.
 *
 * Families: without a `model` axis every point has one family and a given
 * setting that does not apply to it is refused (busca_params_check_family);
 * with a `model` axis CA-only keys apply to the CA points and SUMO-only
 * keys to the SUMO points (not an error). The row of realisation r is the
 * row the single-point run of that point writes (`busca run` for a CA
 * point, `busca sumo` for a SUMO point), byte for byte: both call
 * busca_experiment_row / busca_experiment_format_row.
 *
 * The grid is the busca_grid of busca_exec.h: rows go through an executor
 * (busca_exec_local: threads + worker processes; busca_exec_mpi). */
#ifndef BUSCA_EXPERIMENT_H
#define BUSCA_EXPERIMENT_H

#include <stddef.h>
#include <stdint.h>

#include "busca_csv.h"
#include "busca_exec.h"
#include "busca_measure.h"
#include "busca_params.h"
#include "busca_scenario_xml.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most parameter flags of one command line. */
enum { BUSCA_EXPERIMENT_MAX_OVERRIDES = 64 };

typedef struct busca_override {
  const char *key;   /* parameter key ("p_slow") */
  const char *value; /* as given */
} busca_override;

typedef struct busca_experiment_def {
  const busca_scenario *sc;  /* NULL: one point of MODEL.md's defaults */
  const char *source;        /* name for messages ("busca sumo" without a file) */
  const busca_override *ov;  /* flags, applied to every point in order */
  size_t n_ov;
  /* SUMO model of the points that set no model (busca sumo: "Krauss" or
   * the scenario's <sumo car_following>); NULL: such points are CA points */
  const char *default_model;
  /* 1: every point must be a SUMO point (busca sumo), 2: a CA point */
  int require_family;
} busca_experiment_def;

typedef struct busca_experiment busca_experiment;

/* Checks every point and builds the grid. NULL and a one-line diag on
 * failure: "FILE: point 3 (density=0.9, model=IDM): ...", or a flag that
 * sets a swept key "--density sets density, which FILE:4 sweeps: drop the
 * flag or the <sweep>" (BUSCA_ERR_INVALID). */
busca_experiment *busca_experiment_create(const busca_experiment_def *def, busca_diag *diag);

void busca_experiment_destroy(busca_experiment *e);

int64_t busca_experiment_points(const busca_experiment *e);
int32_t busca_experiment_trials(const busca_experiment *e);
int64_t busca_experiment_total(const busca_experiment *e);

/* 1 when the grid has a `model` axis. */
int busca_experiment_mixed(const busca_experiment *e);

/* Resolved parameters of point k (checked at create). */
const busca_params *busca_experiment_point(const busca_experiment *e, int64_t k);

/* The same before busca_params_resolve (for busca_sweep, which resolves). */
const busca_params *busca_experiment_point_unresolved(const busca_experiment *e, int64_t k);

/* "(density=0.25, model=IDM)": the swept values of point k ("" without axes). */
void busca_experiment_describe_point(const busca_experiment *e, int64_t k, char *buf,
                                     size_t size);

/* The CSV row identity of point p's realisation: lead columns of p's family
 * (CA: "ca", "nasch", 1.65; SUMO: "sumo", the model, p's step length). */
busca_csv_row busca_experiment_csv_row(const busca_params *p, int64_t point, int32_t trial,
                                       const busca_observables *obs);

/* Formats realisation (point, trial)'s row (no newline) into a malloc'd
 * string. NULL on no memory. */
char *busca_experiment_format_row(const busca_params *p, int64_t point, int32_t trial,
                                  const busca_observables *obs);

/* busca_resume_row_fn over the experiment (user = the experiment). */
busca_status busca_experiment_expected_row(void *user, int64_t r, busca_csv_row *row,
                                           busca_params *params, busca_diag *diag);

/* Estimated seconds of realisation r on one core (the --dry-run cost
 * model: CA vehicle-updates, SUMO set-up plus vehicle-substeps). */
double busca_experiment_cost(const busca_experiment *e, int64_t r);

/* Number of SUMO points. */
int64_t busca_experiment_sumo_points(const busca_experiment *e);

/* The grid for an executor: kind, cost and row of busca_experiment_row. */
busca_grid busca_experiment_grid(busca_experiment *e);

/* Runs realisation r and formats its row. A SUMO realisation runs in this
 * process (one at a time: libsumo) in a work directory of its own: the
 * directory $BUSCA_WORK_DIR when set (a worker process: its parent owns and
 * removes it), else a temporary one removed by busca_experiment_destroy.
 * Built without SUMO, a SUMO realisation fails (BUSCA_ERR_UNSUPPORTED). */
busca_status busca_experiment_row(busca_experiment *e, int64_t r, char **row,
                                  busca_diag *diag);

/* Removes the files busca wrote into a work directory, then the directory. */
void busca_experiment_remove_dir(const char *dir);

#ifdef __cplusplus
}
#endif
#endif
