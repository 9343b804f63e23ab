/* busca_figure_internal.h - the drawing layer shared by busca's figures
 * (line plots, space-time diagrams): one cairo surface per figure, the same
 * code for SVG, PDF and PNG; text with a small markup; axis ticks.
 *
 * Units: one figure unit is one pixel of a PNG, one CSS pixel (1/96 in) of
 * an SVG and one point of a PDF. A figure is written through busca_atomic:
 * the destination appears whole at busca_figure_commit or not at all. An
 * SVG is kept in memory until commit, which puts a <title> and a <desc>
 * (the figure's words as plain text: cairo draws text as glyph outlines)
 * after the root element's start tag.
 *
 * Text markup: "_{...}" is a subscript and "^{...}" a superscript; every
 * other character (a lone '_' or '^' too) is itself, so column names such as
 * density_requested print as they are. Text is UTF-8. */
#ifndef BUSCA_FIGURE_INTERNAL_H
#define BUSCA_FIGURE_INTERNAL_H

#include <cairo.h>
#include <stddef.h>
#include <stdint.h>

#include "busca_plot.h"
#include "busca_status.h"

typedef struct busca_figure busca_figure;

/* A blank (white) figure of width x height units in the given format;
 * NULL with diag on failure. Nothing is created at `path` before commit. */
busca_figure *busca_figure_create(const char *path, busca_plot_format format, int width,
                                  int height, busca_diag *diag);
cairo_t *busca_figure_cairo(busca_figure *f);

/* Words to repeat as plain text in an SVG's <title> / <desc> and a PDF's
 * title (markup made plain: "f_{B}" -> "f_B"). Copied. */
void busca_figure_set_title(busca_figure *f, const char *title);
void busca_figure_add_desc(busca_figure *f, const char *label, const char *text);

/* Renders and writes the file (atomically); frees f. */
busca_status busca_figure_commit(busca_figure *f, busca_diag *diag);
/* Frees f; nothing is written. NULL is a no-op. */
void busca_figure_abort(busca_figure *f);

/* Text ---------------------------------------------------------------------- */

typedef enum figure_font { FONT_REGULAR = 0, FONT_BOLD = 1 } figure_font;

/* Width of `text` (with markup) at `size` units. */
double busca_figure_text_width(cairo_t *cr, const char *text, double size, figure_font font);

/* Draws text with markup. (x, y) is the anchor point: ax = 0 left, 0.5
 * centre, 1 right; ay = 0 for the baseline, 0.5 for the middle of the
 * capitals, 1 for their top. `angle` in radians (counter-clockwise rotation
 * of the text about the anchor, e.g. pi/2 for a y-axis label). */
void busca_figure_text(cairo_t *cr, double x, double y, double ax, double ay, double angle,
                       const char *text, double size, figure_font font);

/* Plain text of a markup string into buf ("f_{B}" -> "f_B"). */
void busca_figure_plain(const char *text, char *buf, size_t size);

/* Ticks ---------------------------------------------------------------------- */

enum { FIGURE_MAX_TICKS = 64 };

typedef struct figure_tick {
  double value;    /* on the axis (u units: log10 of the value on a log axis) */
  int major;       /* labelled */
  char label[32];  /* with markup ("10^{-2}"), empty for minor ticks */
} figure_tick;

/* A 1-2-5 step giving about `target` intervals over span (> 0). */
double busca_figure_nice_step(double span, double target);

/* Ticks over [lo, hi] (u units): a linear axis gets 1-2-5 steps, a log axis
 * decades (with minor ticks at 2..9, and labelled 2 and 5 when fewer than
 * two decades show). Returns the count (at most FIGURE_MAX_TICKS). */
int busca_figure_ticks(double lo, double hi, int log_axis, double target, figure_tick *out);

/* Shortest label of value v on a linear axis with this step ("0.25",
 * "-1" with a Unicode minus). */
void busca_figure_number(double v, double step, char *buf, size_t size);

/* Colours ------------------------------------------------------------------- */

void busca_figure_rgb(cairo_t *cr, uint32_t rgb); /* 0xRRGGBB */

#endif
