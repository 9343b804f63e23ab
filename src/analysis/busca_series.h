/* busca_series.h - a table's rows grouped into series (x -> y values).
 *
 * The rows of a busca_table are split into groups by the text of their
 * --by columns (numbers equal within 1e-9 relative are one group; the
 * group's key is its first row's text), and each group into points by x
 * (values within 1e-9 relative of the smallest x of a point are one point).
 * A point holds the y values of its rows in input order, their trial labels
 * when there is a trial column, and their mean, standard error, median and
 * count. Groups are ordered by key (numbers numerically, before text, one
 * --by column after the other), points by x. With `raw`, every row is its
 * own point (sorted by x, input order on ties). Rows with x or y NaN (empty),
 * or with x outside the range when one is set, are left out. */
#ifndef BUSCA_SERIES_H
#define BUSCA_SERIES_H

#include <stddef.h>
#include <stdint.h>

#include "busca_status.h"
#include "busca_table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_series_def {
  size_t x, y;      /* table columns (numeric) */
  const size_t *by; /* group key columns */
  size_t n_by;
  long trial;       /* trial label column, or -1 */
  int raw;          /* one point per row */
  int x_range;      /* keep only rows with x_min <= x <= x_max (to 1e-9 relative) */
  double x_min, x_max;
} busca_series_def;

typedef struct busca_point {
  double x;
  size_t n;                 /* rows at this x */
  double mean, se, median;  /* se NaN when n == 1 */
  const double *y;          /* the n y values, input order */
  const char *const *trial; /* their trial labels (NULL without a trial column) */
  const size_t *rows;       /* their table rows */
} busca_point;

typedef struct busca_series {
  const char *const *keys; /* n_by key texts */
  const busca_point *points;
  size_t n_points;
  size_t rows; /* rows in the series */
  size_t index; /* order of first appearance in the table */
} busca_series;

typedef struct busca_series_set {
  size_t n_by;
  size_t count;
  busca_series *series;
  void *storage; /* internal */
} busca_series_set;

/* Groups the table's rows; BUSCA_ERR_NOMEM is the only failure. */
busca_status busca_series_build(const busca_table *t, const busca_series_def *def,
                                busca_series_set *out, busca_diag *diag);

void busca_series_set_free(busca_series_set *s);

/* A hash of a series' n_by key texts (FNV-1a), e.g. a random stream index
 * that depends on the group only. */
uint64_t busca_series_hash(const busca_series *s, size_t n_by);

#ifdef __cplusplus
}
#endif
#endif
