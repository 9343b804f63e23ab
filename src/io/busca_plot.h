/* busca_plot.h - line plots as self-contained SVG files.
 *
 * Enough for the paper's figures: fundamental diagrams (q vs rho), speed vs
 * alpha on a log10 axis, several series with a legend, axes with ticks and
 * labels, optional error bars. Plain SVG 1.1 text, no fonts embedded, no
 * scripts; numbers printed in the C locale. A NaN coordinate (or one <= 0
 * on a log axis) is not drawn and breaks the series' line there. */
#ifndef BUSCA_PLOT_H
#define BUSCA_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One series: n points (x[i], y[i]); err, when non-NULL, holds the
 * half-lengths of vertical error bars (NaN or <= 0: none at that point). */
typedef struct busca_plot_series {
  const char *label; /* legend text; NULL or "" keeps it out of the legend */
  size_t n;
  const double *x, *y;
  const double *err;
  int dashed;        /* dashed line (reference curves such as plain NaSch) */
} busca_plot_series;

typedef struct busca_plot_def {
  const char *title, *x_label, *y_label; /* may be NULL */
  int width, height;                     /* pixels, >= 200 x 150 */
  int log_x, log_y;                      /* log10 axes */
  double x_min, x_max, y_min, y_max;     /* axis limits; NaN = from data */
  int lines, markers;                    /* draw lines / point markers */
} busca_plot_def;

/* 720 x 480, linear axes, limits from the data, lines and markers. */
busca_plot_def busca_plot_def_default(void);

/* Writes the SVG document to a stream. BUSCA_ERR_INVALID for a bad def or
 * series (NULL arrays with n > 0, limits min >= max), BUSCA_ERR_IO on a
 * stream error. */
busca_status busca_plot_svg_print(FILE *fp, const busca_plot_def *def,
                                  const busca_plot_series *series, size_t count,
                                  busca_diag *diag);

/* Writes the SVG to `path` atomically (temporary file + rename; "-" is
 * stdout). */
busca_status busca_plot_svg_write(const char *path, const busca_plot_def *def,
                                  const busca_plot_series *series, size_t count,
                                  busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
