/* busca_observe.h - the one observation path: a per-step record, one
 * accumulator, and the table of observables.
 *
 * Every model family fills one busca_step_record per CA step (1.65 s): the
 * CA from its step statistics (busca_measure.c), the SUMO co-simulation
 * from its substeps (busca_cosim.c), the FCD analysis from the timesteps of
 * a CA step (busca_fcd_read.c). One busca_obs_acc accumulates records over
 * a window of CA steps into busca_observables, and busca_obs_table() lists
 * every observable (CSV column, unit, meaning, how it comes from the
 * records, format), so the result CSV, the time series and the FCD analysis
 * write the same columns with the same meaning. A new observable is a field
 * of busca_observables, its sum in busca_obs_sums (if it needs one), one
 * line in busca_obs_acc_result and one table entry.
 *
 * Speeds in a record are rates in cells per CA step (5.5 m per 1.65 s),
 * summed over the vehicles and averaged over the record's samples (the CA:
 * one sample, the cells moved; SUMO: its substeps of the step; an FCD: its
 * timesteps in the step). No I/O; no allocation after create. */
#ifndef BUSCA_OBSERVE_H
#define BUSCA_OBSERVE_H

#include <stddef.h>
#include <stdint.h>

#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One cell is 5.5 m, one step 1.65 s (MODEL.md). */
#define BUSCA_CELL_METRES 5.5
#define BUSCA_STEP_SECONDS 1.65

/* Observables of one window. Values that do not exist (no buses, no
 * boardings, never all full) or that the source cannot know (an FCD has no
 * passengers) are NaN, or -1 for the integers. */
typedef struct busca_observables {
  int64_t vehicles, buses;            /* n and n_bus (most in one step) */
  double density;                     /* realised n / (L N) (mean over steps) */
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
  double load_bus;                    /* passengers on board per bus, mean over steps */
} busca_observables;

/* What a record's source cannot know (bits of busca_step_record.unknown). */
enum {
  BUSCA_REC_NO_PASSENGERS = 1,  /* spawned, boarded, waits, waiting */
  BUSCA_REC_NO_FULL = 2,        /* full_buses (capacity unknown), t_cap */
  BUSCA_REC_NO_HEADWAYS = 4,    /* bus crossings of the cell boundary L-1 -> 0 */
  BUSCA_REC_NO_LANE_CHANGES = 8,
  BUSCA_REC_NO_LOADS = 16       /* passengers on board */
};

/* One CA step (step >= 1): its motion and events, the state at its end. */
typedef struct busca_step_record {
  int64_t step;                         /* CA step, 1-based; time = 1.65 step s */
  double vehicles, buses, cars;         /* on the ring during the step (mean of samples) */
  double rate_lane[BUSCA_MAX_LANES];    /* sum of speeds (cells/step) by lane */
  double rate_more;                     /* of lane indices past BUSCA_MAX_LANES (an open
                                           network's): in flow, in no flow_lane */
  double rate_bus, rate_car;            /* the same by kind */
  int32_t spawned, boarded;             /* passengers appeared / boarded in the step */
  const int32_t *waits;                 /* boarded waits (steps), or NULL */
  int32_t crossings;                    /* buses crossing from cell L-1 to 0 */
  const double *crossing_times;         /* their times in CA steps, or NULL: all at `step` */
  int32_t lane_changes;
  int32_t waiting;                      /* passengers on the sidewalk at the end */
  int32_t full_buses;                   /* buses at capacity at the end */
  int64_t load_sum, load_count;         /* passengers on board summed over bus samples
                                           that give it, and their number */
  unsigned unknown;                     /* BUSCA_REC_NO_* */
} busca_step_record;

/* Empties r (all zero, no waits, step 0). */
void busca_step_record_clear(busca_step_record *r);

/* Sums over the window (kept by the accumulator; exposed for tests). */
typedef struct busca_obs_sums {
  int64_t steps;                            /* records in the window */
  double vehicles, buses, cars;             /* summed occupancies */
  int64_t vehicles_max, buses_max;
  double rate_lane[BUSCA_MAX_LANES], rate_more, rate_bus, rate_car;
  int64_t spawned, boarded, lane_changes;
  int64_t headways;
  double last_crossing, headway_sum, headway_sumsq;
  int64_t load_sum, load_count;
  int64_t waiting, full_buses;              /* of the last record seen */
  int64_t t_cap;                            /* first step all buses were full, -1 */
  unsigned unknown;
} busca_obs_sums;

/* Accumulator over the window of CA steps first .. last (inclusive). Records
 * of any step may be added (t_cap counts from step 1); only window steps
 * enter the sums (a record of step 0, the initial state, only gives the
 * vehicles of a window without steps, unless the window starts at 0: an
 * FCD analysis asked to include its timestep 0). Waiting times go into a histogram of wait_bins bins (a
 * wait of wait_bins - 1 or more lands in the last), so quantiles are exact;
 * wait_bins 0 keeps instead up to wait_list waits of the window in a list
 * (sorted when the result is taken: for one-step windows). */
typedef struct busca_obs_acc busca_obs_acc;

busca_obs_acc *busca_obs_acc_create(int cells, int lanes, int64_t first, int64_t last,
                                    int64_t wait_bins, int64_t wait_list, busca_diag *diag);
void busca_obs_acc_destroy(busca_obs_acc *a);

/* Another geometry than L cells x N lanes (an open network, busca_netsim):
 * cells of each lane index (flow_lane = its speeds / (T cells)) and of all
 * lanes (flow and density divide by T cells_total). */
void busca_obs_acc_set_lanes(busca_obs_acc *a, int lanes, const double *lane_cells,
                             double cells_total);

/* Empties the sums (and the waits) for a new window. */
void busca_obs_acc_reset(busca_obs_acc *a, int64_t first, int64_t last);

/* Room for at least n listed waits (list mode); BUSCA_ERR_NOMEM on failure. */
busca_status busca_obs_acc_reserve(busca_obs_acc *a, int64_t n, busca_diag *diag);

void busca_obs_acc_add(busca_obs_acc *a, const busca_step_record *r);

/* The observables of the records added (complete once the window is). */
void busca_obs_acc_result(const busca_obs_acc *a, busca_observables *out);

const busca_obs_sums *busca_obs_acc_sums(const busca_obs_acc *a);

/* Quantile (type 7, as numpy's default and R's) of a histogram of integer
 * values 0..n-1 with counts; NaN when empty. Exposed for tests. */
double busca_histogram_quantile(const int64_t *counts, int64_t n, double q);

/* The wait columns of out (wait_mean, wait_median, wait_q1, wait_q3,
 * wait_max) from a histogram of waits 0..n-1; NaN (max -1) when empty. */
void busca_wait_stats(const int64_t *counts, int64_t n, busca_observables *out);

/* Mean and coefficient of variation (sd / mean, population sd) of count
 * headways with the given sum and sum of squares; NaN when undefined (no
 * headway; CV also for one, or a mean of 0). */
void busca_headway_stats(int64_t count, double sum, double sumsq, double *mean, double *cv);

/* The table ------------------------------------------------------------------ */

typedef enum busca_obs_type {
  BUSCA_OBS_INT = 0,   /* int64_t field; negative = missing (empty) */
  BUSCA_OBS_DOUBLE = 1 /* double field x scale; NaN = missing */
} busca_obs_type;

typedef struct busca_obs_info {
  const char *column; /* CSV column */
  const char *unit;   /* "steps", "cells/step", "m/s", "1", ... */
  const char *help;   /* meaning, and how it comes from the records */
  busca_obs_type type;
  size_t offset;      /* of the field in busca_observables */
  double mul, div;    /* BUSCA_OBS_DOUBLE: value = field x mul / div (unit columns) */
  int lane;           /* 1..4: a per-lane column, missing past the run's lanes; 0 */
} busca_obs_info;

/* The observables in CSV order; *count receives their number. */
const busca_obs_info *busca_obs_table(size_t *count);

/* An entry by column name, or NULL. */
const busca_obs_info *busca_obs_find(const char *column);

/* Entry e of o as an integer (BUSCA_OBS_INT; -1 = missing) or a double
 * (BUSCA_OBS_DOUBLE, x mul / div; NaN = missing), with lanes beyond `lanes`
 * missing. */
int64_t busca_obs_int(const busca_obs_info *e, const busca_observables *o);
double busca_obs_double(const busca_obs_info *e, const busca_observables *o, int lanes);

#ifdef __cplusplus
}
#endif
#endif
