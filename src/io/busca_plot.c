/* busca_plot.c - SVG line plots (see busca_plot.h).
 *
 * Layout: a plot area framed by the axes, the legend to its right (so it
 * never hides data), the title above. Data are mapped through "u" units
 * (the value, or its log10 on a log axis) to pixels; everything drawn from
 * the data sits in a group clipped to the plot area. Each series is one
 * <g class="series"> holding its polylines, error bars and markers. */
#include "busca_plot.h"

#include <math.h>
#include <string.h>

#include "busca_atomic.h"

enum { MARKER_SHAPES = 5, PALETTE = 10 };

static const char *const palette[PALETTE] = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

typedef struct axis {
  int log;
  double lo, hi;   /* limits in u units */
  double p0, p1;   /* pixels of lo and hi */
} axis;

typedef struct layout {
  double left, right, top, bottom; /* plot area in pixels */
  double legend_x;
} layout;

busca_plot_def busca_plot_def_default(void) {
  busca_plot_def def;
  memset(&def, 0, sizeof def);
  def.width = 720;
  def.height = 480;
  def.x_min = def.x_max = def.y_min = def.y_max = NAN;
  def.lines = 1;
  def.markers = 1;
  return def;
}

/* Value -> u units; NaN when it cannot be drawn on this axis. */
static double to_u(int log_axis, double v) {
  if (!isfinite(v)) return NAN;
  if (log_axis) return v > 0 ? log10(v) : NAN;
  return v;
}

static double to_px(const axis *ax, double v) {
  double u = to_u(ax->log, v);
  if (isnan(u)) return NAN;
  double p = ax->p0 + (u - ax->lo) / (ax->hi - ax->lo) * (ax->p1 - ax->p0);
  if (p > 1e5) p = 1e5; /* far outside: clipped anyway, keep numbers short */
  if (p < -1e5) p = -1e5;
  return p;
}

/* Text ------------------------------------------------------------------- */

static void put_escaped(FILE *fp, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
      case '&': fputs("&amp;", fp); break;
      case '<': fputs("&lt;", fp); break;
      case '>': fputs("&gt;", fp); break;
      case '"': fputs("&quot;", fp); break;
      default: fputc(*s, fp);
    }
  }
}

static void put_text(FILE *fp, double x, double y, const char *anchor,
                     const char *extra, const char *s) {
  fprintf(fp, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\"%s>", x, y, anchor,
          extra ? extra : "");
  put_escaped(fp, s);
  fputs("</text>\n", fp);
}

/* Ranges ----------------------------------------------------------------- */

static void widen(double *lo, double *hi, double u) {
  if (isnan(u)) return;
  if (u < *lo) *lo = u;
  if (u > *hi) *hi = u;
}

/* Data extent in u units along x (which = 0) or y (with error bars). */
static void extent(const busca_plot_series *s, size_t count, int which,
                   int log_axis, double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (size_t k = 0; k < count; k++) {
    for (size_t i = 0; i < s[k].n; i++) {
      if (which == 0) {
        widen(lo, hi, to_u(log_axis, s[k].x[i]));
        continue;
      }
      double y = s[k].y[i];
      double e = s[k].err ? s[k].err[i] : NAN;
      widen(lo, hi, to_u(log_axis, y));
      if (isfinite(y) && e > 0) {
        widen(lo, hi, to_u(log_axis, y - e));
        widen(lo, hi, to_u(log_axis, y + e));
      }
    }
  }
}

/* A 1-2-5 step giving about six ticks over `span`. */
static double nice_step(double span) {
  double raw = span / 6.0;
  double mag = pow(10.0, floor(log10(raw)));
  double norm = raw / mag;
  double step = norm < 1.5 ? 1 : norm < 3.5 ? 2 : norm < 7.5 ? 5 : 10;
  return step * mag;
}

/* Limits of one axis: the user's (NaN = from the data), linear ones
 * extended to whole ticks, log ones to whole decades. */
static void axis_limits(axis *ax, double user_lo, double user_hi, double dlo,
                        double dhi) {
  double ulo = to_u(ax->log, user_lo), uhi = to_u(ax->log, user_hi);
  double lo = isnan(ulo) ? dlo : ulo, hi = isnan(uhi) ? dhi : uhi;
  if (!(lo <= hi)) { /* no data: a unit range */
    lo = 0;
    hi = 1;
  }
  if (hi - lo < 1e-12 * (fabs(lo) + 1)) {
    double pad = ax->log ? 0.5 : (lo == 0 ? 1 : 0.1 * fabs(lo));
    if (isnan(ulo)) lo -= pad;
    if (isnan(uhi)) hi += pad;
  }
  if (ax->log) {
    if (isnan(ulo)) lo = floor(lo);
    if (isnan(uhi)) hi = ceil(hi);
  } else {
    double step = nice_step(hi - lo);
    if (isnan(ulo)) lo = floor(lo / step + 1e-9) * step;
    if (isnan(uhi)) hi = ceil(hi / step - 1e-9) * step;
  }
  if (!(hi > lo)) hi = lo + 1;
  ax->lo = lo;
  ax->hi = hi;
}

/* Ticks ------------------------------------------------------------------ */

static void linear_label(double v, double step, char *buf, size_t size) {
  int decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  if (fabs(v) < step * 1e-9) v = 0;
  snprintf(buf, size, "%.*f", decimals, v);
}

/* A tick at pixel `px` on the x axis (horizontal = 1) or the y axis. */
static void tick(FILE *fp, const layout *lay, double px, int horizontal,
                 int major) {
  double len = major ? 6 : 3;
  if (horizontal)
    fprintf(fp, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", px,
            lay->bottom, px, lay->bottom + len);
  else
    fprintf(fp, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n",
            lay->left - len, px, lay->left, px);
}

static void grid_line(FILE *fp, const layout *lay, double px, int horizontal) {
  if (horizontal)
    fprintf(fp, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", px,
            lay->top, px, lay->bottom);
  else
    fprintf(fp, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n",
            lay->left, px, lay->right, px);
}

static double u_to_px(const axis *ax, double u) {
  return ax->p0 + (u - ax->lo) / (ax->hi - ax->lo) * (ax->p1 - ax->p0);
}

/* Label position of a tick on the x axis (horizontal) or the y axis. */
static void tick_label(FILE *fp, const layout *lay, double px, int horizontal,
                       const char *mantissa, const char *exponent) {
  if (horizontal)
    fprintf(fp, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">", px,
            lay->bottom + 20);
  else
    fprintf(fp, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">",
            lay->left - 9, px + 4);
  put_escaped(fp, mantissa);
  if (exponent) {
    fputs("<tspan dy=\"-0.5em\" font-size=\"75%\">", fp);
    put_escaped(fp, exponent);
    fputs("</tspan>", fp);
  }
  fputs("</text>\n", fp);
}

enum { PASS_GRID = 0, PASS_TICKS = 1, PASS_LABELS = 2 };

/* Grid lines, ticks or tick labels of one axis, as `pass` says. */
static void axis_ticks(FILE *fp, const layout *lay, const axis *ax,
                       int horizontal, int pass) {
  char buf[64];
  if (!ax->log) {
    double step = nice_step(ax->hi - ax->lo);
    for (double k = ceil(ax->lo / step - 1e-9); k * step <= ax->hi + 1e-9 * step; k++) {
      double px = u_to_px(ax, k * step);
      if (pass == PASS_GRID) {
        grid_line(fp, lay, px, horizontal);
      } else if (pass == PASS_TICKS) {
        tick(fp, lay, px, horizontal, 1);
      } else {
        linear_label(k * step, step, buf, sizeof buf);
        tick_label(fp, lay, px, horizontal, buf, NULL);
      }
    }
    return;
  }
  double decades = ax->hi - ax->lo;
  double every = decades > 8 ? ceil(decades / 8) : 1;
  for (double e = floor(ax->lo); e <= ax->hi + 1e-9; e++) {
    int major = fmod(e, every) == 0 && e >= ax->lo - 1e-9;
    if (major) {
      double px = u_to_px(ax, e);
      if (pass == PASS_GRID) {
        grid_line(fp, lay, px, horizontal);
      } else if (pass == PASS_TICKS) {
        tick(fp, lay, px, horizontal, 1);
      } else {
        snprintf(buf, sizeof buf, "%.0f", e);
        tick_label(fp, lay, px, horizontal, "10", buf);
      }
    }
    if (pass != PASS_TICKS || decades > 4) continue;
    for (int m = 2; m <= 9; m++) {
      double u = e + log10((double)m);
      if (u > ax->lo && u < ax->hi) tick(fp, lay, u_to_px(ax, u), horizontal, 0);
    }
  }
}

/* Series ----------------------------------------------------------------- */

static void marker(FILE *fp, int shape, double x, double y) {
  const double r = 3.2;
  switch (shape) {
    case 0: fprintf(fp, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.1f\"/>\n", x, y, r); break;
    case 1:
      fprintf(fp, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.1f\" height=\"%.1f\"/>\n",
              x - r, y - r, 2 * r, 2 * r);
      break;
    case 2:
      fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"/>\n", x, y - 1.2 * r,
              x + 1.1 * r, y + 0.8 * r, x - 1.1 * r, y + 0.8 * r);
      break;
    case 3:
      fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"/>\n", x,
              y - 1.3 * r, x + 1.3 * r, y, x, y + 1.3 * r, x - 1.3 * r, y);
      break;
    default:
      fprintf(fp, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"/>\n", x, y + 1.2 * r,
              x + 1.1 * r, y - 0.8 * r, x - 1.1 * r, y - 0.8 * r);
  }
}

/* The series' line as polylines, broken at points that cannot be drawn. */
static void series_lines(FILE *fp, const busca_plot_series *s, const axis *ax,
                         const axis *ay) {
  int open = 0;
  for (size_t i = 0; i <= s->n; i++) {
    double x = i < s->n ? to_px(ax, s->x[i]) : NAN;
    double y = i < s->n ? to_px(ay, s->y[i]) : NAN;
    if (isnan(x) || isnan(y)) {
      if (open) fputs("\"/>\n", fp);
      open = 0;
      continue;
    }
    fprintf(fp, open ? " %.2f,%.2f" : "<polyline points=\"%.2f,%.2f", x, y);
    open = 1;
  }
}

static void series_errors(FILE *fp, const busca_plot_series *s, const axis *ax,
                          const axis *ay) {
  for (size_t i = 0; i < s->n; i++) {
    double e = s->err[i];
    if (!(e > 0)) continue;
    double x = to_px(ax, s->x[i]);
    double y0 = to_px(ay, s->y[i] - e), y1 = to_px(ay, s->y[i] + e);
    if (isnan(x) || isnan(y1)) continue;
    if (isnan(y0)) y0 = ay->p0; /* below a log axis: to its bottom */
    fprintf(fp, "<path d=\"M%.2f %.2fV%.2fM%.2f %.2fH%.2fM%.2f %.2fH%.2f\"/>\n",
            x, y0, y1, x - 3, y0, x + 3, x - 3, y1, x + 3);
  }
}

static void series_draw(FILE *fp, const busca_plot_def *def,
                        const busca_plot_series *s, size_t k, const axis *ax,
                        const axis *ay) {
  const char *color = palette[k % PALETTE];
  fprintf(fp, "<g class=\"series\" id=\"series-%zu\" stroke=\"%s\" fill=\"%s\">\n",
          k, color, color);
  if (s->label && *s->label) {
    fputs("<title>", fp);
    put_escaped(fp, s->label);
    fputs("</title>\n", fp);
  }
  if (def->lines || s->dashed) {
    fprintf(fp, "<g fill=\"none\" stroke-width=\"1.5\"%s>\n",
            s->dashed ? " stroke-dasharray=\"6 4\"" : "");
    series_lines(fp, s, ax, ay);
    fputs("</g>\n", fp);
  }
  if (s->err) {
    fputs("<g fill=\"none\" stroke-width=\"1\">\n", fp);
    series_errors(fp, s, ax, ay);
    fputs("</g>\n", fp);
  }
  if (def->markers && !s->dashed) {
    fputs("<g stroke=\"none\">\n", fp);
    for (size_t i = 0; i < s->n; i++) {
      double x = to_px(ax, s->x[i]), y = to_px(ay, s->y[i]);
      if (!isnan(x) && !isnan(y)) marker(fp, (int)(k % MARKER_SHAPES), x, y);
    }
    fputs("</g>\n", fp);
  }
  fputs("</g>\n", fp);
}

/* Legend ----------------------------------------------------------------- */

static size_t legend_chars(const busca_plot_series *s, size_t count) {
  size_t longest = 0;
  for (size_t k = 0; k < count; k++) {
    size_t n = s[k].label ? strlen(s[k].label) : 0;
    if (n > longest) longest = n;
  }
  return longest;
}

static void legend(FILE *fp, const busca_plot_def *def, const layout *lay,
                   const busca_plot_series *s, size_t count) {
  double y = lay->top + 10;
  fputs("<g class=\"legend\">\n", fp);
  for (size_t k = 0; k < count; k++) {
    if (!s[k].label || !*s[k].label) continue;
    const char *color = palette[k % PALETTE];
    double x = lay->legend_x;
    fprintf(fp, "<g class=\"legend-entry\" stroke=\"%s\" fill=\"%s\">\n", color, color);
    if (def->lines || s[k].dashed)
      fprintf(fp, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke-width=\"1.5\"%s/>\n",
              x, y, x + 24, y, s[k].dashed ? " stroke-dasharray=\"6 4\"" : "");
    if (def->markers && !s[k].dashed) marker(fp, (int)(k % MARKER_SHAPES), x + 12, y);
    fputs("</g>\n", fp);
    put_text(fp, x + 30, y + 4, "start", NULL, s[k].label);
    y += 18;
  }
  fputs("</g>\n", fp);
}

/* Document --------------------------------------------------------------- */

static busca_status check(const busca_plot_def *def, const busca_plot_series *s,
                          size_t count, busca_diag *diag) {
  if (!def) return busca_diag_set(diag, BUSCA_ERR_INVALID, "plot: no definition");
  if (def->width < 200 || def->height < 150 || def->width > 100000 ||
      def->height > 100000)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "plot size %dx%d: allowed is 200..100000 x 150..100000 pixels",
                          def->width, def->height);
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

static layout make_layout(const busca_plot_def *def, const busca_plot_series *s,
                          size_t count) {
  layout lay;
  size_t chars = legend_chars(s, count);
  double legend_w = chars ? 46 + 7.0 * (double)chars : 16;
  lay.left = 72;
  lay.top = def->title && *def->title ? 36 : 16;
  lay.bottom = def->height - 52;
  lay.right = def->width - legend_w;
  if (lay.right < lay.left + 80) lay.right = lay.left + 80;
  lay.legend_x = lay.right + 14;
  return lay;
}

static void frame_and_labels(FILE *fp, const busca_plot_def *def, const layout *lay) {
  fprintf(fp, "<rect class=\"frame\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
              "height=\"%.2f\" fill=\"none\" stroke=\"black\"/>\n",
          lay->left, lay->top, lay->right - lay->left, lay->bottom - lay->top);
  double cx = 0.5 * (lay->left + lay->right), cy = 0.5 * (lay->top + lay->bottom);
  if (def->title && *def->title)
    put_text(fp, cx, 22, "middle", " font-size=\"14\"", def->title);
  if (def->x_label && *def->x_label) put_text(fp, cx, lay->bottom + 42, "middle", NULL, def->x_label);
  if (def->y_label && *def->y_label) {
    char rot[96];
    snprintf(rot, sizeof rot, " transform=\"rotate(-90 %.2f %.2f)\"", 20.0, cy);
    put_text(fp, 20, cy, "middle", rot, def->y_label);
  }
}

busca_status busca_plot_svg_print(FILE *fp, const busca_plot_def *def,
                                  const busca_plot_series *s, size_t count,
                                  busca_diag *diag) {
  busca_status st = check(def, s, count, diag);
  if (st != BUSCA_OK) return st;
  layout lay = make_layout(def, s, count);
  axis ax = {def->log_x, 0, 1, lay.left, lay.right};
  axis ay = {def->log_y, 0, 1, lay.bottom, lay.top};
  double lo, hi;
  extent(s, count, 0, ax.log, &lo, &hi);
  axis_limits(&ax, def->x_min, def->x_max, lo, hi);
  extent(s, count, 1, ay.log, &lo, &hi);
  axis_limits(&ay, def->y_min, def->y_max, lo, hi);

  fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
              "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" "
              "height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" "
              "font-size=\"12\">\n",
          def->width, def->height, def->width, def->height);
  if (def->title && *def->title) {
    fputs("<title>", fp);
    put_escaped(fp, def->title);
    fputs("</title>\n", fp);
  }
  fputs("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n", fp);
  fprintf(fp, "<defs><clipPath id=\"plot-area\"><rect x=\"%.2f\" y=\"%.2f\" "
              "width=\"%.2f\" height=\"%.2f\"/></clipPath></defs>\n",
          lay.left, lay.top, lay.right - lay.left, lay.bottom - lay.top);
  fputs("<g class=\"grid\" stroke=\"#e4e4e4\" stroke-width=\"1\">\n", fp);
  axis_ticks(fp, &lay, &ax, 1, PASS_GRID);
  axis_ticks(fp, &lay, &ay, 0, PASS_GRID);
  fputs("</g>\n<g class=\"data\" clip-path=\"url(#plot-area)\">\n", fp);
  for (size_t k = 0; k < count; k++) series_draw(fp, def, &s[k], k, &ax, &ay);
  fputs("</g>\n<g class=\"ticks\" stroke=\"black\">\n", fp);
  axis_ticks(fp, &lay, &ax, 1, PASS_TICKS);
  axis_ticks(fp, &lay, &ay, 0, PASS_TICKS);
  fputs("</g>\n<g class=\"tick-labels\">\n", fp);
  axis_ticks(fp, &lay, &ax, 1, PASS_LABELS);
  axis_ticks(fp, &lay, &ay, 0, PASS_LABELS);
  fputs("</g>\n", fp);
  frame_and_labels(fp, def, &lay);
  legend(fp, def, &lay, s, count);
  fputs("</svg>\n", fp);
  if (ferror(fp)) return busca_diag_set(diag, BUSCA_ERR_IO, "plot: write error");
  return BUSCA_OK;
}

busca_status busca_plot_svg_write(const char *path, const busca_plot_def *def,
                                  const busca_plot_series *s, size_t count,
                                  busca_diag *diag) {
  busca_status st = check(def, s, count, diag);
  if (st != BUSCA_OK) return st;
  busca_atomic *a = busca_atomic_open(path, diag);
  if (!a) return diag ? diag->status : BUSCA_ERR_IO;
  st = busca_plot_svg_print(busca_atomic_file(a), def, s, count, diag);
  if (st != BUSCA_OK) {
    int e = busca_atomic_errno(a);
    busca_atomic_abort(a);
    if (st == BUSCA_ERR_IO && e)
      st = busca_diag_set(diag, st, "cannot write '%s': %s", path, strerror(e));
    return st;
  }
  return busca_atomic_commit(a, diag);
}
