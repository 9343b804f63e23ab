/* busca_crossover.h - where a curve y(x) drops (or jumps) between two
 * plateaus: alpha*(rho) from speed vs alpha, rho*(alpha) from speed or flow
 * vs density. Two rules, and a bootstrap interval over trials.
 *
 * midpoint (the default), on the mean of y at each x:
 *   1. the steepest step: the largest |m[i+1] - m[i]| between neighbouring x
 *      (the first on ties); its sign is the direction of the change;
 *   2. the transition: that step, grown on both sides by one x while the
 *      step to it goes in the same direction by at least steep_fraction
 *      (1/4) of the steepest, or by two x while the change over both does
 *      (so that one noisy step inside a broad drop does not end it);
 *   3. the plateaus: the medians of the plateau_points (3) means ending at
 *      the transition's first x (before) and starting at its last x (after)
 *      (medians, so that one point still on the slope, or one noisy point,
 *      does not move them);
 *   4. no crossover when |after - before| < min_change (an absolute value,
 *      or a fraction of max(|before|, |after|); default 5 %), or when the
 *      transition starts at the first x or ends at the last one (a plateau
 *      is not seen: status at_start / at_end);
 *   5. x* is where the means cross (before + after) / 2 inside the
 *      transition, interpolated linearly in log10 x on a log-spaced axis
 *      (in x otherwise).
 * authors (Dailisan & Lim's procedure, as measured on their code): on the
 * MEDIAN of y at each x, the gradient as numpy.gradient computes it with
 * unit spacing (central differences (m[i+1] - m[i-1]) / 2 inside, one-sided
 * m[1] - m[0] and m[n-1] - m[n-2] at the ends); x* is the x of the largest
 * |gradient| (the first on ties) if that exceeds `threshold` (0.06, per grid
 * step), else there is none. x* is a grid value: the result depends on the
 * grid (theirs is geomspace(1e-4, 1, 49)).
 *
 * Axis: log-spaced when every x > 0 and the steps of log10 x are more even
 * (max - min relative to their mean) than the steps of x; or as set.
 *
 * Bootstrap (boot replicates): each replicate resamples, with replacement,
 * the trials of each x and applies the rule again. When every x has the same
 * trial labels, once each (a sweep: busca's realisation k uses the same
 * random stream at every grid point), whole trials are drawn, the same draw
 * at every x ("paired"), which keeps the correlation between the x values
 * of one trial; otherwise each x is resampled on its own. The interval is
 * the (1 - level) / 2 and (1 + level) / 2 quantiles (numpy's default) of the
 * replicates that found a crossover, taken in log10 x on a log axis. The
 * replicate stream is seeded from (seed, stream), so a result is the same
 * for a given seed whatever else is analysed with it. */
#ifndef BUSCA_CROSSOVER_H
#define BUSCA_CROSSOVER_H

#include <stddef.h>
#include <stdint.h>

#include "busca_series.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum busca_crossover_rule {
  BUSCA_CROSSOVER_MIDPOINT,
  BUSCA_CROSSOVER_AUTHORS
} busca_crossover_rule;

typedef enum busca_scale { BUSCA_SCALE_AUTO, BUSCA_SCALE_LINEAR, BUSCA_SCALE_LOG } busca_scale;

/* Outcomes, with their CSV names. */
#define BUSCA_CROSSOVER_STATUS_LIST(X)                                    \
  X(BUSCA_CROSSOVER_FOUND, "found")                                       \
  X(BUSCA_CROSSOVER_SMALL_CHANGE, "small_change")     /* midpoint */      \
  X(BUSCA_CROSSOVER_AT_START, "at_start")             /* midpoint */      \
  X(BUSCA_CROSSOVER_AT_END, "at_end")                 /* midpoint */      \
  X(BUSCA_CROSSOVER_NOT_CROSSED, "not_crossed")       /* midpoint */      \
  X(BUSCA_CROSSOVER_BELOW_THRESHOLD, "below_threshold") /* authors */

typedef enum busca_crossover_status {
#define BUSCA_CROSSOVER_ENUM(name, text) name,
  BUSCA_CROSSOVER_STATUS_LIST(BUSCA_CROSSOVER_ENUM)
#undef BUSCA_CROSSOVER_ENUM
} busca_crossover_status;

const char *busca_crossover_status_str(busca_crossover_status st);
const char *busca_crossover_rule_str(busca_crossover_rule rule);

typedef struct busca_crossover_def {
  busca_crossover_rule rule;
  busca_scale scale;
  double min_change;       /* midpoint: least |after - before| ... */
  int min_change_relative; /* ... as a fraction of max(|before|, |after|) */
  double steep_fraction;   /* midpoint: steps that join the transition */
  int plateau_points;      /* midpoint: means in each plateau's median */
  double threshold;        /* authors: least |gradient| per grid step */
  int boot;                /* bootstrap replicates, 0 for none */
  uint64_t seed;
  double level;            /* interval coverage */
} busca_crossover_def;

/* midpoint, auto axis, 5 % relative change, 1/4, 3 points, threshold 0.06,
 * 1000 replicates, seed 1, level 0.95. */
busca_crossover_def busca_crossover_def_default(void);

/* One curve's crossover. */
typedef struct busca_crossover_point {
  busca_crossover_status status;
  double x_star;        /* NaN unless found */
  double before, after; /* midpoint plateaus (NaN for authors) */
  double change;        /* midpoint: after - before; authors: the largest gradient */
} busca_crossover_point;

typedef struct busca_crossover_result {
  busca_crossover_point estimate;
  double x_lo, x_hi; /* bootstrap interval; NaN without one */
  size_t points;     /* x values */
  size_t trials;     /* the fewest rows at one x */
  int log_scale;     /* the axis was taken as log-spaced */
  int boot;          /* replicates drawn */
  int boot_found;    /* replicates that found a crossover */
  int paired;        /* whole trials were drawn */
} busca_crossover_result;

/* 1 when x[0..n) (sorted, distinct) is log-spaced by the rule above. */
int busca_crossover_log_spaced(const double *x, size_t n);

/* The rule on one curve: x[0..n) sorted and distinct, y the means (midpoint)
 * or medians (authors); log_scale as decided for the axis. n >= 3. */
busca_crossover_point busca_crossover_curve(const double *x, const double *y, size_t n,
                                            const busca_crossover_def *def, int log_scale);

/* The crossover of one series with its bootstrap interval; `stream` seeds
 * the replicates with def->seed (e.g. busca_series_hash of its keys).
 * BUSCA_ERR_RANGE for fewer than 3 x values, BUSCA_ERR_INVALID for a log
 * axis asked with an x <= 0 or a bad def, BUSCA_ERR_NOMEM. */
busca_status busca_crossover_find(const busca_series *s, const busca_crossover_def *def,
                                  uint64_t stream, busca_crossover_result *out,
                                  busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
