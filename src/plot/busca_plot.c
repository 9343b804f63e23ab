/* busca_plot.c - line plots through cairo (see busca_plot.h).
 *
 * Layout: margins are measured from the text they hold (tick labels, axis
 * labels, title), then the legend takes its place: inside the plot area
 * (a corner), right of it (OUTSIDE) or under it (BELOW, entries in rows).
 * Data map through "u" units (the value, or its log10 on a log axis) to
 * figure units; the data are clipped to the plot area. Lines one unit wide
 * sit on half units, so that a PNG's frame and ticks are crisp. */
#include "busca_plot.h"

#include <math.h>
#include <string.h>
#include <strings.h>

#include "busca_figure_internal.h"

enum { MARKER_SHAPES = 5, PALETTE = 10 };

static const double PI = 3.14159265358979323846;

/* matplotlib's "tab10", the colours most readers know from line plots */
static const uint32_t palette[PALETTE] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                          0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

static const char *const legend_names[] = {"best",        "top-right",  "top-left",
                                           "bottom-right", "bottom-left", "outside",
                                           "below",       "none"};

int busca_plot_legend_parse(const char *name, busca_plot_legend *out) {
  for (size_t k = 0; name && k < sizeof legend_names / sizeof legend_names[0]; ++k)
    if (!strcasecmp(name, legend_names[k])) {
      *out = (busca_plot_legend)k;
      return 1;
    }
  return 0;
}

busca_plot_def busca_plot_def_default(void) {
  busca_plot_def def;
  memset(&def, 0, sizeof def);
  def.width = 720;
  def.height = 480;
  def.x_min = def.x_max = def.y_min = def.y_max = NAN;
  def.lines = 1;
  def.markers = 1;
  def.format = BUSCA_PLOT_SVG;
  def.legend = BUSCA_LEGEND_BEST;
  def.font_size = 13;
  def.grid = 1;
  return def;
}

/* Geometry ------------------------------------------------------------------ */

typedef struct axis {
  int log;
  double lo, hi; /* limits in u units */
  double p0, p1; /* figure units of lo and hi */
  figure_tick ticks[FIGURE_MAX_TICKS];
  int n_ticks;
} axis;

typedef struct box {
  double x0, y0, x1, y1;
} box;

typedef struct legend_layout {
  int entries;      /* labelled series */
  int columns, rows;
  double entry_w, row_h, title_h, pad, width, height;
  box where;
} legend_layout;

typedef struct plot {
  const busca_plot_def *def;
  const busca_plot_series *s;
  size_t count;
  cairo_t *cr;
  double fs_tick, fs_label, fs_title, fs_legend;
  box area; /* the plot area */
  axis ax, ay;
  legend_layout legend;
} plot;

static double to_u(int log_axis, double v) {
  if (!isfinite(v)) return NAN;
  if (log_axis) return v > 0 ? log10(v) : NAN;
  return v;
}

static double u_to_px(const axis *a, double u) {
  return a->p0 + (u - a->lo) / (a->hi - a->lo) * (a->p1 - a->p0);
}

static double to_px(const axis *a, double v) {
  double u = to_u(a->log, v);
  if (isnan(u)) return NAN;
  double p = u_to_px(a, u);
  return p > 1e6 ? 1e6 : p < -1e6 ? -1e6 : p;
}

static double snap(double p) { return floor(p) + 0.5; }

static void widen(double *lo, double *hi, double u) {
  if (isnan(u)) return;
  if (u < *lo) *lo = u;
  if (u > *hi) *hi = u;
}

/* Data extent in u units along x (which = 0) or y (with error bars). */
static void extent(const busca_plot_series *s, size_t count, int which, int log_axis,
                   double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (size_t k = 0; k < count; k++)
    for (size_t i = 0; i < s[k].n; i++) {
      if (which == 0) {
        widen(lo, hi, to_u(log_axis, s[k].x[i]));
        continue;
      }
      double y = s[k].y[i], e = s[k].err ? s[k].err[i] : NAN;
      widen(lo, hi, to_u(log_axis, y));
      if (isfinite(y) && e > 0) {
        widen(lo, hi, to_u(log_axis, y - e));
        widen(lo, hi, to_u(log_axis, y + e));
      }
    }
}

/* Limits of one axis: the user's (NaN = from the data, with a margin of 4 %
 * of the range on each side, in u units). */
static void axis_limits(axis *a, double user_lo, double user_hi, double dlo, double dhi) {
  double ulo = to_u(a->log, user_lo), uhi = to_u(a->log, user_hi);
  double lo = isnan(ulo) ? dlo : ulo, hi = isnan(uhi) ? dhi : uhi;
  if (!(lo <= hi)) { /* no data: a unit range */
    lo = 0;
    hi = 1;
  }
  if (hi - lo < 1e-12 * (fabs(lo) + 1)) {
    double pad = a->log ? 0.5 : (lo == 0 ? 1 : 0.1 * fabs(lo));
    if (isnan(ulo)) lo -= pad;
    if (isnan(uhi)) hi += pad;
  }
  double margin = 0.04 * (hi - lo); /* so that markers at the ends show whole */
  if (isnan(ulo)) lo -= margin;
  if (isnan(uhi)) hi += margin;
  if (!(hi > lo)) hi = lo + 1;
  a->lo = lo;
  a->hi = hi;
  a->n_ticks = busca_figure_ticks(lo, hi, a->log, 6, a->ticks);
}

/* Widest major tick label of an axis. */
static double widest_label(plot *p, const axis *a) {
  double w = 0;
  for (int k = 0; k < a->n_ticks; ++k)
    if (a->ticks[k].major) {
      double t = busca_figure_text_width(p->cr, a->ticks[k].label, p->fs_tick, FONT_REGULAR);
      if (t > w) w = t;
    }
  return w;
}

/* Legend size ----------------------------------------------------------------- */

static const double SAMPLE_W = 28, SAMPLE_GAP = 7;

static int has_label(const busca_plot_series *s) { return s->label && *s->label; }

/* Entries, their widest width and the box for `columns` columns. */
static void legend_measure(plot *p, int columns) {
  legend_layout *l = &p->legend;
  l->entries = 0;
  l->entry_w = 0;
  for (size_t k = 0; k < p->count; ++k) {
    if (!has_label(&p->s[k])) continue;
    l->entries++;
    double w = busca_figure_text_width(p->cr, p->s[k].label, p->fs_legend, FONT_REGULAR);
    if (w > l->entry_w) l->entry_w = w;
  }
  l->entry_w += SAMPLE_W + SAMPLE_GAP;
  l->row_h = 1.5 * p->fs_legend;
  l->pad = 0.6 * p->fs_legend;
  const char *title = p->def->legend_title;
  double tw = title && *title ? busca_figure_text_width(p->cr, title, p->fs_legend, FONT_BOLD) : 0;
  l->title_h = tw > 0 ? l->row_h : 0;
  if (columns < 1) columns = 1;
  if (columns > l->entries) columns = l->entries > 0 ? l->entries : 1;
  l->columns = columns;
  l->rows = (l->entries + columns - 1) / columns;
  double col_gap = 1.2 * p->fs_legend;
  l->width = 2 * l->pad + columns * l->entry_w + (columns - 1) * col_gap;
  if (tw + 2 * l->pad > l->width) l->width = tw + 2 * l->pad;
  l->height = 2 * l->pad + l->title_h + l->rows * l->row_h;
}

/* Margins and the plot area ----------------------------------------------------- */

static void place_area(plot *p) {
  const busca_plot_def *d = p->def;
  double W = d->width, H = d->height, tick = 5, gap = 0.45 * p->fs_tick;
  double left = 0.6 * p->fs_label + tick + gap + widest_label(p, &p->ay);
  if (d->y_label && *d->y_label) left += 1.35 * p->fs_label;
  double bottom = 0.6 * p->fs_label + tick + gap + 1.1 * p->fs_tick;
  if (d->x_label && *d->x_label) bottom += 1.45 * p->fs_label;
  double top = d->title && *d->title ? 2.2 * p->fs_title : 0.9 * p->fs_tick;
  double right = 0.5 * widest_label(p, &p->ax) + 0.6 * p->fs_tick;
  if (right < 12) right = 12;
  legend_layout *l = &p->legend;
  if (d->legend == BUSCA_LEGEND_OUTSIDE && l->entries) {
    double avail = H - top - bottom - 2 * l->pad - l->title_h;
    int rows = (int)floor(avail / l->row_h);
    if (rows < 1) rows = 1;
    legend_measure(p, (l->entries + rows - 1) / rows);
    right = l->width + 1.2 * p->fs_legend;
  } else if (d->legend == BUSCA_LEGEND_BELOW && l->entries) {
    double avail = W - left - right;
    double col = l->entry_w + 1.2 * p->fs_legend;
    int columns = (int)floor((avail - 2 * l->pad + 1.2 * p->fs_legend) / col);
    legend_measure(p, columns);
    bottom += l->height + 0.5 * p->fs_legend;
  }
  if (W - left - right < 80) right = W - left - 80;
  if (H - top - bottom < 60) bottom = H - top - 60;
  p->area = (box){floor(left), floor(top), floor(W - right), floor(H - bottom)};
  p->ax.p0 = p->area.x0;
  p->ax.p1 = p->area.x1;
  p->ay.p0 = p->area.y1;
  p->ay.p1 = p->area.y0;
}

/* Legend placement ---------------------------------------------------------------- */

static int inside(const box *b, double x, double y) {
  return x >= b->x0 && x <= b->x1 && y >= b->y0 && y <= b->y1;
}

/* Points, error bars and line samples (every 2 units) of the data that fall in b. */
static long covered(const plot *p, const box *b) {
  long hits = 0;
  for (size_t k = 0; k < p->count; ++k) {
    const busca_plot_series *s = &p->s[k];
    double px = NAN, py = NAN;
    for (size_t i = 0; i < s->n; ++i) {
      double x = to_px(&p->ax, s->x[i]), y = to_px(&p->ay, s->y[i]);
      if (isnan(x) || isnan(y)) {
        px = py = NAN;
        continue;
      }
      hits += inside(b, x, y);
      double e = s->err ? s->err[i] : NAN;
      if (e > 0) {
        double y0 = to_px(&p->ay, s->y[i] - e), y1 = to_px(&p->ay, s->y[i] + e);
        if (isnan(y0)) y0 = p->area.y1;
        for (double t = 0; t <= 1; t += 0.125) hits += inside(b, x, y0 + t * (y1 - y0));
      }
      if ((p->def->lines || s->dashed) && !isnan(px)) {
        double len = hypot(x - px, y - py);
        int n = (int)fmin(ceil(len / 2), 4000);
        for (int j = 1; j < n; ++j)
          hits += inside(b, px + (x - px) * j / n, py + (y - py) * j / n);
      }
      px = x;
      py = y;
    }
  }
  return hits;
}

static box corner_box(const plot *p, busca_plot_legend where) {
  const legend_layout *l = &p->legend;
  double m = 0.5 * p->fs_legend;
  double x0 = (where == BUSCA_LEGEND_TOP_LEFT || where == BUSCA_LEGEND_BOTTOM_LEFT)
                  ? p->area.x0 + m
                  : p->area.x1 - m - l->width;
  double y0 = (where == BUSCA_LEGEND_TOP_LEFT || where == BUSCA_LEGEND_TOP_RIGHT)
                  ? p->area.y0 + m
                  : p->area.y1 - m - l->height;
  return (box){x0, y0, x0 + l->width, y0 + l->height};
}

/* Lays out the area and the legend box for def->legend (BEST resolved). */
static void layout(plot *p) {
  busca_plot_def d = *p->def;
  legend_measure(p, 1);
  if (p->legend.entries == 0) d.legend = BUSCA_LEGEND_NONE;
  const busca_plot_def *orig = p->def;
  p->def = &d;
  place_area(p);
  if (d.legend == BUSCA_LEGEND_BEST) {
    static const busca_plot_legend corners[4] = {BUSCA_LEGEND_TOP_RIGHT, BUSCA_LEGEND_TOP_LEFT,
                                                 BUSCA_LEGEND_BOTTOM_RIGHT,
                                                 BUSCA_LEGEND_BOTTOM_LEFT};
    int fits = p->legend.width < 0.6 * (p->area.x1 - p->area.x0) &&
               p->legend.height < 0.8 * (p->area.y1 - p->area.y0);
    d.legend = BUSCA_LEGEND_OUTSIDE;
    for (int k = 0; fits && k < 4; ++k) {
      box b = corner_box(p, corners[k]);
      if (covered(p, &b) == 0) {
        d.legend = corners[k];
        break;
      }
    }
    if (d.legend == BUSCA_LEGEND_OUTSIDE) place_area(p);
  }
  legend_layout *l = &p->legend;
  if (d.legend == BUSCA_LEGEND_OUTSIDE) {
    double x0 = p->area.x1 + 1.0 * p->fs_legend;
    l->where = (box){x0, p->area.y0, x0 + l->width, p->area.y0 + l->height};
  } else if (d.legend == BUSCA_LEGEND_BELOW) {
    double cx = 0.5 * (p->area.x0 + p->area.x1);
    double y1 = d.height - 0.4 * p->fs_legend;
    l->where = (box){cx - 0.5 * l->width, y1 - l->height, cx + 0.5 * l->width, y1};
  } else if (d.legend != BUSCA_LEGEND_NONE) {
    l->where = corner_box(p, d.legend);
  } else {
    l->entries = 0;
  }
  p->def = orig;
}

/* Drawing ------------------------------------------------------------------------ */

static uint32_t series_color(const busca_plot_series *s, size_t k) {
  return s->color ? (s->color & 0xffffff) : palette[k % PALETTE];
}

static int series_marker(const plot *p, const busca_plot_series *s, size_t k) {
  if (s->marker == BUSCA_MARKER_AUTO)
    return p->def->markers && !s->dashed ? BUSCA_MARKER_CIRCLE + (int)(k % MARKER_SHAPES)
                                         : BUSCA_MARKER_NONE;
  return s->marker;
}

static void marker_path(cairo_t *cr, int shape, double x, double y, double r) {
  switch (shape) {
    case BUSCA_MARKER_CIRCLE:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * PI);
      break;
    case BUSCA_MARKER_SQUARE:
      cairo_rectangle(cr, x - 0.9 * r, y - 0.9 * r, 1.8 * r, 1.8 * r);
      break;
    case BUSCA_MARKER_TRIANGLE:
      cairo_move_to(cr, x, y - 1.25 * r);
      cairo_line_to(cr, x + 1.1 * r, y + 0.75 * r);
      cairo_line_to(cr, x - 1.1 * r, y + 0.75 * r);
      cairo_close_path(cr);
      break;
    case BUSCA_MARKER_DIAMOND:
      cairo_move_to(cr, x, y - 1.3 * r);
      cairo_line_to(cr, x + 1.05 * r, y);
      cairo_line_to(cr, x, y + 1.3 * r);
      cairo_line_to(cr, x - 1.05 * r, y);
      cairo_close_path(cr);
      break;
    case BUSCA_MARKER_TRIANGLE_DOWN:
      cairo_move_to(cr, x, y + 1.25 * r);
      cairo_line_to(cr, x + 1.1 * r, y - 0.75 * r);
      cairo_line_to(cr, x - 1.1 * r, y - 0.75 * r);
      cairo_close_path(cr);
      break;
    default:
      break;
  }
}

static void set_dash(cairo_t *cr, int dashed) {
  static const double dash[2] = {6, 4};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
}

static void series_line(plot *p, const busca_plot_series *s) {
  cairo_t *cr = p->cr;
  int open = 0;
  for (size_t i = 0; i < s->n; ++i) {
    double x = to_px(&p->ax, s->x[i]), y = to_px(&p->ay, s->y[i]);
    if (isnan(x) || isnan(y)) {
      open = 0;
      continue;
    }
    if (open)
      cairo_line_to(cr, x, y);
    else
      cairo_move_to(cr, x, y);
    open = 1;
  }
  cairo_set_line_width(cr, 1.6);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  set_dash(cr, s->dashed);
  cairo_stroke(cr);
  set_dash(cr, 0);
}

static void series_errors(plot *p, const busca_plot_series *s) {
  cairo_t *cr = p->cr;
  const double cap = 3;
  for (size_t i = 0; i < s->n; ++i) {
    double e = s->err[i];
    if (!(e > 0)) continue;
    double x = to_px(&p->ax, s->x[i]);
    double y0 = to_px(&p->ay, s->y[i] - e), y1 = to_px(&p->ay, s->y[i] + e);
    if (isnan(x) || isnan(y1)) continue;
    if (isnan(y0)) y0 = p->area.y1 + 1; /* below a log axis: to its bottom */
    cairo_move_to(cr, x, y0);
    cairo_line_to(cr, x, y1);
    cairo_move_to(cr, x - cap, y0);
    cairo_line_to(cr, x + cap, y0);
    cairo_move_to(cr, x - cap, y1);
    cairo_line_to(cr, x + cap, y1);
  }
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
}

static void series_markers(plot *p, const busca_plot_series *s, int shape) {
  for (size_t i = 0; i < s->n; ++i) {
    double x = to_px(&p->ax, s->x[i]), y = to_px(&p->ay, s->y[i]);
    if (!isnan(x) && !isnan(y)) marker_path(p->cr, shape, x, y, 3.4);
  }
  cairo_fill(p->cr);
}

static void draw_series(plot *p) {
  cairo_t *cr = p->cr;
  cairo_save(cr);
  cairo_rectangle(cr, p->area.x0, p->area.y0, p->area.x1 - p->area.x0, p->area.y1 - p->area.y0);
  cairo_clip(cr);
  for (size_t k = 0; k < p->count; ++k) {
    const busca_plot_series *s = &p->s[k];
    busca_figure_rgb(cr, series_color(s, k));
    if (p->def->lines || s->dashed) series_line(p, s);
    if (s->err) series_errors(p, s);
    int shape = series_marker(p, s, k);
    if (shape != BUSCA_MARKER_NONE) series_markers(p, s, shape);
  }
  cairo_restore(cr);
}

/* Grid lines (pass 0) or outward ticks (pass 1) of one axis. */
static void axis_lines(plot *p, const axis *a, int horizontal, int pass) {
  cairo_t *cr = p->cr;
  for (int k = 0; k < a->n_ticks; ++k) {
    const figure_tick *t = &a->ticks[k];
    double at = snap(u_to_px(a, t->value));
    if (pass == 0 && !t->major) continue;
    double len = t->major ? 5 : 3;
    if (horizontal) {
      cairo_move_to(cr, at, pass ? p->area.y1 : p->area.y0);
      cairo_line_to(cr, at, pass ? p->area.y1 + len : p->area.y1);
    } else {
      cairo_move_to(cr, pass ? p->area.x0 - len : p->area.x0, at);
      cairo_line_to(cr, pass ? p->area.x0 : p->area.x1, at);
    }
  }
  cairo_stroke(cr);
}

static void tick_labels(plot *p) {
  cairo_t *cr = p->cr;
  double gap = 0.45 * p->fs_tick;
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (int k = 0; k < p->ax.n_ticks; ++k)
    if (p->ax.ticks[k].major)
      busca_figure_text(cr, u_to_px(&p->ax, p->ax.ticks[k].value), p->area.y1 + 5 + gap, 0.5, 1,
                        0, p->ax.ticks[k].label, p->fs_tick, FONT_REGULAR);
  for (int k = 0; k < p->ay.n_ticks; ++k)
    if (p->ay.ticks[k].major)
      busca_figure_text(cr, p->area.x0 - 5 - gap, u_to_px(&p->ay, p->ay.ticks[k].value), 1, 0.5,
                        0, p->ay.ticks[k].label, p->fs_tick, FONT_REGULAR);
}

static void frame_and_labels(plot *p) {
  cairo_t *cr = p->cr;
  const busca_plot_def *d = p->def;
  if (d->grid) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_set_line_width(cr, 1);
    axis_lines(p, &p->ax, 1, 0);
    axis_lines(p, &p->ay, 0, 0);
  }
  draw_series(p);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, snap(p->area.x0), snap(p->area.y0), floor(p->area.x1) - floor(p->area.x0),
                  floor(p->area.y1) - floor(p->area.y0));
  cairo_stroke(cr);
  axis_lines(p, &p->ax, 1, 1);
  axis_lines(p, &p->ay, 0, 1);
  tick_labels(p);
  double cx = 0.5 * (p->area.x0 + p->area.x1), cy = 0.5 * (p->area.y0 + p->area.y1);
  double below = p->area.y1 + 5 + 0.45 * p->fs_tick + 1.1 * p->fs_tick + 0.5 * p->fs_label;
  busca_figure_text(cr, cx, below, 0.5, 1, 0, d->x_label, p->fs_label, FONT_REGULAR);
  double left = p->area.x0 - 5 - 0.45 * p->fs_tick - widest_label(p, &p->ay) - 0.5 * p->fs_label;
  busca_figure_text(cr, left, cy, 0.5, 0, PI / 2, d->y_label, p->fs_label, FONT_REGULAR);
  busca_figure_text(cr, 0.5 * (p->area.x0 + p->area.x1), 1.45 * p->fs_title, 0.5, 0, 0, d->title,
                    p->fs_title, FONT_BOLD);
}

static void legend_sample(plot *p, const busca_plot_series *s, size_t k, double x, double y) {
  cairo_t *cr = p->cr;
  busca_figure_rgb(cr, series_color(s, k));
  if (p->def->lines || s->dashed) {
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + SAMPLE_W, y);
    cairo_set_line_width(cr, 1.6);
    set_dash(cr, s->dashed);
    cairo_stroke(cr);
    set_dash(cr, 0);
  }
  int shape = series_marker(p, s, k);
  if (shape != BUSCA_MARKER_NONE) {
    marker_path(cr, shape, x + 0.5 * SAMPLE_W, y, 3.4);
    cairo_fill(cr);
  }
}

static void draw_legend(plot *p) {
  const legend_layout *l = &p->legend;
  if (l->entries == 0) return;
  cairo_t *cr = p->cr;
  const box *b = &l->where;
  cairo_rectangle(cr, snap(b->x0), snap(b->y0), floor(b->x1 - b->x0), floor(b->y1 - b->y0));
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  double y = b->y0 + l->pad;
  if (l->title_h > 0) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    busca_figure_text(cr, b->x0 + l->pad, y + 0.5 * l->row_h, 0, 0.5, 0, p->def->legend_title,
                      p->fs_legend, FONT_BOLD);
    y += l->title_h;
  }
  double col_gap = 1.2 * p->fs_legend;
  int e = 0;
  for (size_t k = 0; k < p->count; ++k) {
    const busca_plot_series *s = &p->s[k];
    if (!has_label(s)) continue;
    int col = e / l->rows, row = e % l->rows;
    if (p->def->legend == BUSCA_LEGEND_BELOW) col = e % l->columns, row = e / l->columns;
    double x = b->x0 + l->pad + col * (l->entry_w + col_gap);
    double ym = y + (row + 0.5) * l->row_h;
    legend_sample(p, s, k, x, ym);
    cairo_set_source_rgb(cr, 0, 0, 0);
    busca_figure_text(cr, x + SAMPLE_W + SAMPLE_GAP, ym, 0, 0.5, 0, s->label, p->fs_legend,
                      FONT_REGULAR);
    e++;
  }
}

/* Checks and the entry point ------------------------------------------------------ */

static busca_status check(const busca_plot_def *def, const busca_plot_series *s, size_t count,
                          busca_diag *diag) {
  if (!def) return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot: no definition");
  if (def->width < 200 || def->height < 150 || def->width > 20000 || def->height > 20000)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "plot size %dx%d: allowed is 200..20000 x 150..20000", def->width,
                          def->height);
  if (!(def->font_size >= 4 && def->font_size <= 200))
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot font size %g: allowed is 4..200",
                          def->font_size);
  if ((unsigned)def->legend > BUSCA_LEGEND_NONE)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot legend %d: allowed are %s",
                          (int)def->legend, BUSCA_PLOT_LEGEND_NAMES);
  if (count > 0 && !s) return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot: no series array");
  for (size_t k = 0; k < count; k++)
    if (s[k].n > 0 && (!s[k].x || !s[k].y))
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "plot series %zu: %zu points but no x or y values", k, s[k].n);
  if (def->x_min >= def->x_max || def->y_min >= def->y_max)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot limits: minimum must be below maximum");
  if ((def->log_x && (def->x_min <= 0 || def->x_max <= 0)) ||
      (def->log_y && (def->y_min <= 0 || def->y_max <= 0)))
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot limits: a log axis needs positive limits");
  return BUSCA_OK;
}

static void describe(busca_figure *f, const busca_plot_def *def, const busca_plot_series *s,
                     size_t count) {
  busca_figure_set_title(f, def->title);
  busca_figure_add_desc(f, "x", def->x_label);
  busca_figure_add_desc(f, "y", def->y_label);
  busca_figure_add_desc(f, "legend", def->legend_title);
  for (size_t k = 0; k < count; ++k) busca_figure_add_desc(f, "series", s[k].label);
}

busca_status busca_plot_write(const char *path, const busca_plot_def *def,
                              const busca_plot_series *s, size_t count, busca_diag *diag) {
  busca_status st = check(def, s, count, diag);
  if (st != BUSCA_OK) return st;
  busca_figure *f = busca_figure_create(path, def->format, def->width, def->height, diag);
  if (!f) return diag ? diag->status : BUSCA_ERR_NOMEM;
  plot p;
  memset(&p, 0, sizeof p);
  p.def = def;
  p.s = s;
  p.count = count;
  p.cr = busca_figure_cairo(f);
  p.fs_label = def->font_size;
  p.fs_tick = 0.85 * def->font_size;
  p.fs_legend = 0.85 * def->font_size;
  p.fs_title = 1.1 * def->font_size;
  p.ax.log = def->log_x;
  p.ay.log = def->log_y;
  double lo, hi;
  extent(s, count, 0, p.ax.log, &lo, &hi);
  axis_limits(&p.ax, def->x_min, def->x_max, lo, hi);
  extent(s, count, 1, p.ay.log, &lo, &hi);
  axis_limits(&p.ay, def->y_min, def->y_max, lo, hi);
  layout(&p);
  busca_plot_def d = *def;
  if (d.legend == BUSCA_LEGEND_BEST) d.legend = BUSCA_LEGEND_TOP_RIGHT; /* rows, not columns */
  p.def = &d;
  frame_and_labels(&p);
  draw_legend(&p);
  describe(f, def, s, count);
  return busca_figure_commit(f, diag);
}
