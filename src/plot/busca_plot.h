/* busca_plot.h - line plots as SVG, PDF or PNG (cairo, one code path).
 *
 * Takes plain series (x[], y[], optional error bars, a label and a style)
 * and a figure definition (axis labels, log axes, limits, title, legend
 * placement and title, size, format) and draws them: the paper's
 * fundamental diagrams, speed against alpha on a log10 axis, several series
 * with a legend, error bars, dashed reference curves. Where the series come
 * from (CSV, averaging over trials) is not this module's business.
 *
 * Invariants: a NaN coordinate (or one <= 0 on a log axis) is not drawn and
 * breaks the series' line there; the legend never covers a drawn point or
 * line unless asked to (see busca_plot_legend); text may carry the markup
 * "_{sub}" and "^{sup}" (a lone '_' is literal); output files appear whole
 * or not at all (busca_atomic). Sizes are in figure units: pixels of a PNG,
 * CSS pixels of an SVG, points of a PDF. */
#ifndef BUSCA_PLOT_H
#define BUSCA_PLOT_H

#include <stddef.h>
#include <stdint.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Output formats, told by name or by a path's extension. */
typedef enum busca_plot_format {
  BUSCA_PLOT_SVG = 0,
  BUSCA_PLOT_PDF = 1,
  BUSCA_PLOT_PNG = 2
} busca_plot_format;
#define BUSCA_PLOT_FORMAT_NAMES "svg, pdf, png"

/* "svg" | "pdf" | "png" (any case); 0 when it is none of them. */
int busca_plot_format_parse(const char *name, busca_plot_format *out);
/* The format of a path's extension (.svg, .pdf, .png, any case); 0 when
 * the path has none of them. */
int busca_plot_format_of_path(const char *path, busca_plot_format *out);
const char *busca_plot_format_name(busca_plot_format format);

/* Point markers; BUSCA_MARKER_AUTO picks the series' k-th shape. */
typedef enum busca_plot_marker {
  BUSCA_MARKER_AUTO = 0,
  BUSCA_MARKER_NONE,
  BUSCA_MARKER_CIRCLE,
  BUSCA_MARKER_SQUARE,
  BUSCA_MARKER_TRIANGLE,
  BUSCA_MARKER_DIAMOND,
  BUSCA_MARKER_TRIANGLE_DOWN
} busca_plot_marker;

/* A colour for busca_plot_series.color (0 there means "the k-th colour of
 * the palette"). */
#define BUSCA_PLOT_RGB(r, g, b) \
  (UINT32_C(0x1000000) | (uint32_t)(r) << 16 | (uint32_t)(g) << 8 | (uint32_t)(b))

/* One series: n points (x[i], y[i]); err, when non-NULL, holds the
 * half-lengths of vertical error bars (NaN or <= 0: none at that point).
 * Zero-initialised style fields mean the defaults of series k. */
typedef struct busca_plot_series {
  const char *label; /* legend text (markup allowed); NULL or "" keeps it out */
  size_t n;
  const double *x, *y;
  const double *err;
  int dashed;        /* dashed line (reference curves such as plain NaSch) */
  uint32_t color;    /* 0 = palette colour k, else BUSCA_PLOT_RGB(r, g, b) */
  int marker;        /* busca_plot_marker */
} busca_plot_series;

/* Legend placement. BEST puts it inside the plot area, in the first corner
 * (top right, top left, bottom right, bottom left) where it covers no point,
 * error bar or line, and outside (right of the plot) when every corner
 * would; the corners force it there (it may then cover data); OUTSIDE is
 * right of the plot area, BELOW under the x axis in rows. */
typedef enum busca_plot_legend {
  BUSCA_LEGEND_BEST = 0,
  BUSCA_LEGEND_TOP_RIGHT,
  BUSCA_LEGEND_TOP_LEFT,
  BUSCA_LEGEND_BOTTOM_RIGHT,
  BUSCA_LEGEND_BOTTOM_LEFT,
  BUSCA_LEGEND_OUTSIDE,
  BUSCA_LEGEND_BELOW,
  BUSCA_LEGEND_NONE
} busca_plot_legend;
#define BUSCA_PLOT_LEGEND_NAMES \
  "best, top-right, top-left, bottom-right, bottom-left, outside, below, none"

/* "best", "top-right", ... (see BUSCA_PLOT_LEGEND_NAMES); 0 if none. */
int busca_plot_legend_parse(const char *name, busca_plot_legend *out);

typedef struct busca_plot_def {
  const char *title, *x_label, *y_label; /* may be NULL; markup allowed */
  int width, height;                     /* figure units, >= 200 x 150 */
  int log_x, log_y;                      /* log10 axes */
  double x_min, x_max, y_min, y_max;     /* axis limits; NaN = from data */
  int lines, markers;                    /* draw lines / point markers */
  busca_plot_format format;
  busca_plot_legend legend;
  const char *legend_title;              /* NULL or "": none */
  double font_size;                      /* base size in figure units */
  int grid;                              /* light grid lines at the ticks */
} busca_plot_def;

/* 720 x 480, SVG, linear axes, limits from the data, lines and markers,
 * legend "best", font size 13, grid on. */
busca_plot_def busca_plot_def_default(void);

/* Draws the series and writes the figure to `path` in def->format ("-" is
 * stdout), atomically. BUSCA_ERR_INVALID for a bad def or series (NULL
 * arrays with n > 0, limits min >= max, a log axis with limits <= 0),
 * BUSCA_ERR_IO when the file cannot be written (the message names it). */
busca_status busca_plot_write(const char *path, const busca_plot_def *def,
                              const busca_plot_series *series, size_t count,
                              busca_diag *diag);

/* Space-time diagrams ----------------------------------------------------------
 *
 * A busca_spacetime buffer (busca_measure.h) as a figure: one panel per
 * lane, left to right from lane 1 (beside the sidewalk); position along the
 * ring across (cells below, km above), time down (steps left, minutes
 * right); a colour key under the panels. Cars black, buses red, full buses
 * (BUSCA_ST_FULL_BUS, where the data know loads) magenta, waiting
 * passengers (on lane 1's panel, where its cell is empty) blue, empty
 * white.
 *
 * Binning: one image pixel covers a block of cells_per_px cells x
 * steps_per_px steps of one lane. PRIORITY colours it by the most important
 * thing in the block (full bus > bus > car > passenger > empty), so that no
 * bus is lost; MEAN by the mean colour of the block's cells, an occupancy
 * shading (a block a fifth full of cars is light grey), which keeps jams
 * and platoons readable when a pixel holds many cells (PRIORITY turns a
 * dense lane black there). AUTO is PRIORITY up to 8 cell-steps per pixel
 * and MEAN above. Bin size auto (both 0): the smallest whole factors that
 * fit all panels into max_width x max_height pixels; a side smaller than
 * that is magnified by the whole factor (at most 8) that keeps it inside
 * (the same factor for both when both are small). Whatever the bin size, a
 * panel is magnified by whole factors to at least 200 x 150 pixels.
 * The key names the rule and factors used, and the kinds that occur. Only
 * the recorded rows are drawn. */

typedef enum busca_plot_bin {
  BUSCA_BIN_AUTO = 0,
  BUSCA_BIN_PRIORITY = 1,
  BUSCA_BIN_MEAN = 2
} busca_plot_bin;
#define BUSCA_PLOT_BIN_NAMES "auto, priority, mean"
/* "auto" | "priority" | "mean"; 0 if none. */
int busca_plot_bin_parse(const char *name, busca_plot_bin *out);

typedef struct busca_spacetime busca_spacetime;

typedef struct busca_plot_spacetime_def {
  busca_plot_format format;
  const char *title;                /* may be NULL; markup allowed */
  int cells_per_px, steps_per_px;   /* bin size; both 0 = auto */
  int max_width, max_height;        /* the panels' pixels in auto mode */
  busca_plot_bin bin;
  int passengers;                   /* overlay waiting passengers on lane 1 */
  double font_size;
  double step_seconds, cell_metres; /* a CA step and cell, for the min and km axes */
  double row_seconds;               /* time between the buffer's rows (a step) */
} busca_plot_spacetime_def;

/* SVG, auto binning into 1200 x 900, AUTO rule, passengers on, font size
 * 13, 1.65 s per step and per row, 5.5 m per cell. */
busca_plot_spacetime_def busca_plot_spacetime_def_default(void);

/* The bin factors, the magnification (pixels per bin across and down) and
 * the rule (AUTO resolved) the figure of st will use. */
void busca_plot_spacetime_layout(const busca_spacetime *st, const busca_plot_spacetime_def *def,
                                 int *cells_per_px, int *steps_per_px, int *zoom_x,
                                 int *zoom_y, busca_plot_bin *bin);

/* Draws st and writes the figure to path ("-" = stdout) atomically.
 * BUSCA_ERR_INVALID for an empty buffer (no recorded row) or a figure over
 * 32767 pixels a side (bin more coarsely), BUSCA_ERR_IO when it cannot be
 * written. */
busca_status busca_plot_spacetime_write(const char *path, const busca_spacetime *st,
                                        const busca_plot_spacetime_def *def, busca_diag *diag);

/* Frees the caches that cairo and fontconfig keep for the whole process
 * (fonts, patterns), so that a leak checker sees none. Call once before
 * exit, when no figure is being drawn; harmless when none was. */
void busca_plot_release(void);

#ifdef __cplusplus
}
#endif
#endif
