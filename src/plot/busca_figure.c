/* busca_figure.c - cairo surfaces, markup text and ticks for busca's
 * figures (see busca_figure_internal.h).
 *
 * Every format renders into memory first (SVG and PDF through cairo's
 * stream surfaces, PNG from an image surface at commit), so that a failed
 * figure leaves nothing and the file is written in one go through
 * busca_atomic. Fonts: cairo's toy text API with "DejaVu Sans" (Debian's
 * fonts-dejavu-core), metrics unhinted so that SVG, PDF and PNG lay out
 * alike. */
#define _POSIX_C_SOURCE 200809L

#include "busca_figure_internal.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "busca_atomic.h"

static const char *const FONT_FAMILY = "DejaVu Sans";
static const char *const MINUS = "\xe2\x88\x92"; /* U+2212 */

/* Formats ------------------------------------------------------------------ */

static const char *const format_names[3] = {"svg", "pdf", "png"};

int busca_plot_format_parse(const char *name, busca_plot_format *out) {
  for (int k = 0; name && k < 3; ++k)
    if (!strcasecmp(name, format_names[k])) {
      *out = (busca_plot_format)k;
      return 1;
    }
  return 0;
}

int busca_plot_format_of_path(const char *path, busca_plot_format *out) {
  const char *dot = path ? strrchr(path, '.') : NULL;
  const char *slash = path ? strrchr(path, '/') : NULL;
  if (!dot || (slash && dot < slash)) return 0;
  return busca_plot_format_parse(dot + 1, out);
}

const char *busca_plot_format_name(busca_plot_format format) {
  return (unsigned)format < 3 ? format_names[format] : "?";
}

void busca_plot_release(void) {
  cairo_debug_reset_static_data();
  FcFini();
}

/* Memory buffer ------------------------------------------------------------ */

typedef struct membuf {
  char *data;
  size_t len, cap;
  int failed;
} membuf;

static int membuf_add(membuf *b, const char *s, size_t n) {
  if (b->failed) return 0;
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n + 1) cap *= 2;
    char *d = realloc(b->data, cap);
    if (!d) {
      b->failed = 1;
      return 0;
    }
    b->data = d;
    b->cap = cap;
  }
  memcpy(b->data + b->len, s, n);
  b->len += n;
  b->data[b->len] = '\0';
  return 1;
}

static int membuf_puts(membuf *b, const char *s) { return membuf_add(b, s, strlen(s)); }

static cairo_status_t to_membuf(void *closure, const unsigned char *data, unsigned int length) {
  return membuf_add(closure, (const char *)data, length) ? CAIRO_STATUS_SUCCESS
                                                         : CAIRO_STATUS_NO_MEMORY;
}

/* The figure ---------------------------------------------------------------- */

struct busca_figure {
  char *path;
  busca_plot_format format;
  cairo_surface_t *surface;
  cairo_t *cr;
  membuf out;  /* the SVG / PDF stream, the PNG at commit */
  char *title; /* plain text */
  membuf desc; /* plain text lines */
};

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

static cairo_surface_t *make_surface(busca_figure *f, int width, int height) {
  switch (f->format) {
    case BUSCA_PLOT_SVG: {
      cairo_surface_t *s = cairo_svg_surface_create_for_stream(to_membuf, &f->out, width, height);
      cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
      cairo_svg_surface_set_document_unit(s, CAIRO_SVG_UNIT_PX);
      return s;
    }
    case BUSCA_PLOT_PDF:
      return cairo_pdf_surface_create_for_stream(to_membuf, &f->out, width, height);
    case BUSCA_PLOT_PNG:
    default:
      return cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  }
}

static void set_font_options(cairo_t *cr) {
  cairo_font_options_t *fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

busca_figure *busca_figure_create(const char *path, busca_plot_format format, int width,
                                  int height, busca_diag *diag) {
  if ((unsigned)format > BUSCA_PLOT_PNG) {
    busca_diag_set(diag, BUSCA_ERR_INVALID, "figure format %d: allowed are %s", (int)format,
                   BUSCA_PLOT_FORMAT_NAMES);
    return NULL;
  }
  if (width < 1 || height < 1 || width > 32767 || height > 32767) {
    busca_diag_set(diag, BUSCA_ERR_INVALID,
                   "figure size %dx%d for '%s': allowed is 1..32767 x 1..32767", width, height,
                   path);
    return NULL;
  }
  busca_figure *f = calloc(1, sizeof *f);
  if (!f || !(f->path = copy_string(path))) {
    free(f);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory drawing '%s'", path);
    return NULL;
  }
  f->format = format;
  f->surface = make_surface(f, width, height);
  f->cr = cairo_create(f->surface);
  if (cairo_status(f->cr) != CAIRO_STATUS_SUCCESS) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "cannot draw '%s' (%dx%d): %s", path, width, height,
                   cairo_status_to_string(cairo_status(f->cr)));
    busca_figure_abort(f);
    return NULL;
  }
  set_font_options(f->cr);
  cairo_set_source_rgb(f->cr, 1, 1, 1);
  cairo_paint(f->cr);
  return f;
}

cairo_t *busca_figure_cairo(busca_figure *f) { return f->cr; }

void busca_figure_set_title(busca_figure *f, const char *title) {
  if (!title || !*title) return;
  size_t n = strlen(title) + 1;
  char *t = malloc(n);
  if (!t) return;
  busca_figure_plain(title, t, n);
  free(f->title);
  f->title = t;
}

void busca_figure_add_desc(busca_figure *f, const char *label, const char *text) {
  if (!text || !*text) return;
  size_t n = strlen(text) + 1;
  char *t = malloc(n);
  if (!t) return;
  busca_figure_plain(text, t, n);
  if (label) {
    membuf_puts(&f->desc, label);
    membuf_puts(&f->desc, ": ");
  }
  membuf_puts(&f->desc, t);
  membuf_puts(&f->desc, "\n");
  free(t);
}

void busca_figure_abort(busca_figure *f) {
  if (!f) return;
  if (f->cr) cairo_destroy(f->cr);
  if (f->surface) cairo_surface_destroy(f->surface);
  free(f->out.data);
  free(f->desc.data);
  free(f->title);
  free(f->path);
  free(f);
}

static void put_escaped(FILE *fp, const char *s) {
  for (; *s; ++s) {
    switch (*s) {
      case '&': fputs("&amp;", fp); break;
      case '<': fputs("&lt;", fp); break;
      case '>': fputs("&gt;", fp); break;
      default: fputc(*s, fp);
    }
  }
}

/* The SVG with <title> and <desc> after the root's start tag. */
static void write_svg(FILE *fp, const busca_figure *f) {
  const char *data = f->out.data ? f->out.data : "";
  const char *root = strstr(data, "<svg");
  const char *end = root ? strchr(root, '>') : NULL;
  if (!end) {
    fputs(data, fp);
    return;
  }
  fwrite(data, 1, (size_t)(end + 1 - data), fp);
  if (f->title) {
    fputs("\n<title>", fp);
    put_escaped(fp, f->title);
    fputs("</title>", fp);
  }
  if (f->desc.len) {
    fputs("\n<desc>\n", fp);
    put_escaped(fp, f->desc.data);
    fputs("</desc>", fp);
  }
  fputs(end + 1, fp);
}

/* Finishes the surface into f->out; BUSCA_OK or an error naming cairo's. */
static busca_status render(busca_figure *f, busca_diag *diag) {
  cairo_status_t cs = cairo_status(f->cr);
  cairo_destroy(f->cr);
  f->cr = NULL;
  if (cs == CAIRO_STATUS_SUCCESS && f->format == BUSCA_PLOT_PDF && f->title)
    cairo_pdf_surface_set_metadata(f->surface, CAIRO_PDF_METADATA_TITLE, f->title);
  if (cs == CAIRO_STATUS_SUCCESS && f->format == BUSCA_PLOT_PDF)
    cairo_pdf_surface_set_metadata(f->surface, CAIRO_PDF_METADATA_CREATOR, "busca");
  if (cs == CAIRO_STATUS_SUCCESS && f->format == BUSCA_PLOT_PNG)
    cs = cairo_surface_write_to_png_stream(f->surface, to_membuf, &f->out);
  cairo_surface_finish(f->surface);
  if (cs == CAIRO_STATUS_SUCCESS) cs = cairo_surface_status(f->surface);
  if (cs == CAIRO_STATUS_SUCCESS && (f->out.failed || f->desc.failed))
    cs = CAIRO_STATUS_NO_MEMORY;
  if (cs == CAIRO_STATUS_SUCCESS) return BUSCA_OK;
  return busca_diag_set(diag, cs == CAIRO_STATUS_NO_MEMORY ? BUSCA_ERR_NOMEM : BUSCA_ERR_IO,
                        "cannot draw '%s': %s", f->path, cairo_status_to_string(cs));
}

busca_status busca_figure_commit(busca_figure *f, busca_diag *diag) {
  busca_status st = render(f, diag);
  busca_atomic *a = st == BUSCA_OK ? busca_atomic_open(f->path, diag) : NULL;
  if (st == BUSCA_OK && !a) st = diag ? diag->status : BUSCA_ERR_IO;
  if (a) {
    FILE *fp = busca_atomic_file(a);
    if (f->format == BUSCA_PLOT_SVG)
      write_svg(fp, f);
    else
      fwrite(f->out.data, 1, f->out.len, fp);
    st = busca_atomic_commit(a, diag);
  }
  busca_figure_abort(f);
  return st;
}

/* Text ---------------------------------------------------------------------- */

/* Markup segments: [start, end) of text at level -1 (sub), 0, +1 (sup). */
typedef struct segment {
  const char *start, *end;
  int level;
} segment;

/* The next segment from *p; 0 at the end of the text. */
static int next_segment(const char **p, segment *seg) {
  const char *s = *p;
  if (!*s) return 0;
  if ((s[0] == '_' || s[0] == '^') && s[1] == '{') {
    const char *q = s + 2;
    int depth = 1;
    while (*q && depth > 0) {
      if (*q == '{') depth++;
      if (*q == '}') depth--;
      if (depth > 0) q++;
    }
    seg->start = s + 2;
    seg->end = q;
    seg->level = s[0] == '_' ? -1 : 1;
    *p = *q ? q + 1 : q;
    return 1;
  }
  const char *q = s;
  while (*q && !((q[0] == '_' || q[0] == '^') && q[1] == '{')) q++;
  seg->start = s;
  seg->end = q;
  seg->level = 0;
  *p = q;
  return 1;
}

static void select_font(cairo_t *cr, double size, figure_font font) {
  cairo_select_font_face(cr, FONT_FAMILY, CAIRO_FONT_SLANT_NORMAL,
                         font == FONT_BOLD ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

static double segment_size(const segment *seg, double size) {
  return seg->level ? 0.72 * size : size;
}

static double segment_rise(const segment *seg, double size) {
  return seg->level > 0 ? -0.42 * size : seg->level < 0 ? 0.22 * size : 0;
}

/* Calls draw (or only measures when draw is 0) each segment; returns the width. */
static double walk_text(cairo_t *cr, const char *text, double size, figure_font font, int draw,
                        double x, double y) {
  char buf[512];
  segment seg;
  const char *p = text;
  double w = 0;
  while (next_segment(&p, &seg)) {
    size_t n = (size_t)(seg.end - seg.start);
    if (n >= sizeof buf) n = sizeof buf - 1;
    memcpy(buf, seg.start, n);
    buf[n] = '\0';
    double sz = segment_size(&seg, size);
    select_font(cr, sz, font);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, buf, &ext);
    if (draw) {
      cairo_move_to(cr, x + w, y + segment_rise(&seg, size));
      cairo_show_text(cr, buf);
    }
    w += ext.x_advance;
  }
  return w;
}

double busca_figure_text_width(cairo_t *cr, const char *text, double size, figure_font font) {
  if (!text || !*text) return 0;
  return walk_text(cr, text, size, font, 0, 0, 0);
}

void busca_figure_text(cairo_t *cr, double x, double y, double ax, double ay, double angle,
                       const char *text, double size, figure_font font) {
  if (!text || !*text) return;
  double w = busca_figure_text_width(cr, text, size, font);
  const double cap = 0.73 * size; /* DejaVu Sans capital height */
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (angle != 0) cairo_rotate(cr, -angle);
  walk_text(cr, text, size, font, 1, -ax * w, ay * cap);
  cairo_restore(cr);
}

void busca_figure_plain(const char *text, char *buf, size_t size) {
  size_t used = 0;
  segment seg;
  const char *p = text;
  if (size == 0) return;
  buf[0] = '\0';
  while (next_segment(&p, &seg)) {
    const char *mark = seg.level > 0 ? "^" : seg.level < 0 ? "_" : "";
    int n = snprintf(buf + used, size - used, "%s%.*s", mark, (int)(seg.end - seg.start),
                     seg.start);
    if (n < 0 || (size_t)n >= size - used) break;
    used += (size_t)n;
  }
}

/* Ticks ---------------------------------------------------------------------- */

double busca_figure_nice_step(double span, double target) {
  if (!(span > 0) || !isfinite(span)) return 1;
  double raw = span / (target > 1 ? target : 1);
  double mag = pow(10.0, floor(log10(raw)));
  double norm = raw / mag;
  double step = norm < 1.5 ? 1 : norm < 3.5 ? 2 : norm < 7.5 ? 5 : 10;
  return step * mag;
}

void busca_figure_number(double v, double step, char *buf, size_t size) {
  int decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  if (decimals > 12) decimals = 12;
  if (fabs(v) < fabs(step) * 1e-9) v = 0;
  char tmp[64];
  snprintf(tmp, sizeof tmp, "%.*f", decimals, fabs(v));
  snprintf(buf, size, "%s%s", v < 0 ? MINUS : "", tmp);
}

/* "10^{-2}" with a Unicode minus. */
static void decade_label(double e, char *buf, size_t size) {
  snprintf(buf, size, "10^{%s%.0f}", e < 0 ? MINUS : "", fabs(e));
}

static int add_tick(figure_tick *out, int n, double value, int major, const char *label) {
  if (n >= FIGURE_MAX_TICKS) return n;
  out[n].value = value;
  out[n].major = major;
  snprintf(out[n].label, sizeof out[n].label, "%s", label ? label : "");
  return n + 1;
}

static int linear_ticks(double lo, double hi, double target, figure_tick *out) {
  double step = busca_figure_nice_step(hi - lo, target);
  int n = 0;
  char buf[32];
  for (double k = ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step && n < FIGURE_MAX_TICKS;
       k++) {
    busca_figure_number(k * step, step, buf, sizeof buf);
    n = add_tick(out, n, k * step, 1, buf);
  }
  return n;
}

static int log_ticks(double lo, double hi, figure_tick *out) {
  int n = 0;
  char buf[32];
  double first = ceil(lo - 1e-9), last = floor(hi + 1e-9);
  double decades = last - first + 1;
  double every = decades > 8 ? ceil(decades / 8) : 1;
  int few = decades < 2; /* label 2 and 5 as well */
  for (double e = floor(lo); e <= hi + 1e-9; e++) {
    if (e >= lo - 1e-9 && fmod(e - first, every) == 0) {
      if (few)
        busca_figure_number(pow(10.0, e), pow(10.0, e), buf, sizeof buf);
      else
        decade_label(e, buf, sizeof buf);
      n = add_tick(out, n, e, 1, buf);
    } else if (e >= lo - 1e-9) {
      n = add_tick(out, n, e, 0, NULL);
    }
    if (hi - lo > 6) continue;
    for (int m = 2; m <= 9; m++) {
      double u = e + log10((double)m);
      if (u <= lo - 1e-9 || u >= hi + 1e-9) continue;
      int labelled = few && (m == 2 || m == 5);
      if (labelled) {
        double v = (double)m * pow(10.0, e);
        busca_figure_number(v, pow(10.0, e), buf, sizeof buf);
      }
      n = add_tick(out, n, u, labelled, labelled ? buf : NULL);
    }
  }
  return n;
}

int busca_figure_ticks(double lo, double hi, int log_axis, double target, figure_tick *out) {
  if (!(hi > lo)) return 0;
  return log_axis ? log_ticks(lo, hi, out) : linear_ticks(lo, hi, target, out);
}

void busca_figure_rgb(cairo_t *cr, uint32_t rgb) {
  cairo_set_source_rgb(cr, (double)(rgb >> 16 & 0xff) / 255.0, (double)(rgb >> 8 & 0xff) / 255.0,
                       (double)(rgb & 0xff) / 255.0);
}
