/* busca_spacetime_plot.c - space-time diagrams with axes, lane titles and a
 * colour key (see busca_plot.h).
 *
 * The lanes' images are binned into cairo image surfaces of exactly the
 * panels' size (magnified by whole pixels when small), so no format ever
 * scales or smooths them: an SVG or PDF embeds them pixel for pixel.
 * Binning visits each recorded (lane, cell, step) once; memory is the
 * panels' pixels plus one row of counts. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "busca_figure_internal.h"
#include "busca_measure.h"
#include "busca_plot.h"

/* Kinds in a block, in rising priority. */
enum { KIND_EMPTY, KIND_PASSENGER, KIND_CAR, KIND_BUS, KIND_FULL_BUS, KINDS };

static const uint32_t kind_rgb[KINDS] = {0xffffff, 0x1f5fd6, 0x000000, 0xe01e1e, 0xc51b8a};
static const double PI = 3.14159265358979323846;

static const char *const kind_name[KINDS] = {"empty", "waiting passenger", "car", "bus",
                                             "full bus"};
static const uint8_t kind_of_code[8] = {KIND_EMPTY, KIND_CAR,      KIND_BUS,   KIND_EMPTY,
                                        KIND_FULL_BUS, KIND_EMPTY, KIND_EMPTY, KIND_EMPTY};

int busca_plot_bin_parse(const char *name, busca_plot_bin *out) {
  if (name && !strcasecmp(name, "auto")) *out = BUSCA_BIN_AUTO;
  else if (name && !strcasecmp(name, "priority")) *out = BUSCA_BIN_PRIORITY;
  else if (name && !strcasecmp(name, "mean")) *out = BUSCA_BIN_MEAN;
  else return 0;
  return 1;
}

busca_plot_spacetime_def busca_plot_spacetime_def_default(void) {
  busca_plot_spacetime_def d;
  memset(&d, 0, sizeof d);
  d.format = BUSCA_PLOT_SVG;
  d.max_width = 1200;
  d.max_height = 900;
  d.bin = BUSCA_BIN_AUTO;
  d.passengers = 1;
  d.font_size = 13;
  d.step_seconds = 1.65;
  d.row_seconds = 1.65;
  d.cell_metres = 5.5;
  return d;
}

static int64_t rows_of(const busca_spacetime *st) {
  return st->recorded < st->steps ? st->recorded : st->steps;
}

static int64_t ceil_div(int64_t a, int64_t b) { return (a + b - 1) / b; }

void busca_plot_spacetime_layout(const busca_spacetime *st, const busca_plot_spacetime_def *def,
                                 int *cells_per_px, int *steps_per_px, int *zoom_x,
                                 int *zoom_y, busca_plot_bin *bin) {
  int64_t lanes = st->lanes > 0 ? st->lanes : 1, cells = st->cells > 0 ? st->cells : 1;
  int64_t rows = rows_of(st) > 0 ? rows_of(st) : 1;
  int64_t sx = def->cells_per_px, sy = def->steps_per_px, zx = 1, zy = 1;
  if (sx <= 0 && sy <= 0) {
    int64_t w = def->max_width > 0 ? def->max_width : 1200;
    int64_t h = def->max_height > 0 ? def->max_height : 900;
    sx = ceil_div(lanes * cells, w);
    sy = ceil_div(rows, h);
    /* magnify a small side, at most 8 times; a cell stays at most as wide
     * as a step is tall when both are magnified */
    if (sx == 1) zx = w / (lanes * cells);
    if (sy == 1) zy = h / rows;
    if (zx > 8) zx = 8;
    if (zy > 8) zy = 8;
    if (zx > 1 && zy > 1) zx = zy = zx < zy ? zx : zy;
  }
  if (sx <= 0) sx = 1;
  if (sy <= 0) sy = 1;
  *cells_per_px = (int)(sx < INT32_MAX ? sx : INT32_MAX);
  *steps_per_px = (int)(sy < INT32_MAX ? sy : INT32_MAX);
  /* a panel of at least 200 x 150 pixels, so that its axes can be read */
  int64_t bins_x = ceil_div(cells, sx), bins_y = ceil_div(rows, sy);
  if (bins_x * zx < 200) zx = ceil_div(200, bins_x);
  if (bins_y * zy < 150) zy = ceil_div(150, bins_y);
  *zoom_x = (int)(zx > 1 ? zx : 1);
  *zoom_y = (int)(zy > 1 ? zy : 1);
  *bin = def->bin != BUSCA_BIN_AUTO ? def->bin : sx * sy <= 8 ? BUSCA_BIN_PRIORITY : BUSCA_BIN_MEAN;
}

/* Binning ------------------------------------------------------------------- */

typedef struct binner {
  const busca_spacetime *st;
  const busca_plot_spacetime_def *def;
  int sx, sy, zx, zy; /* bin size, magnification */
  busca_plot_bin bin; /* resolved */
  int bins_x, bins_y; /* bins per panel */
  int seen[KINDS];    /* kinds that occur */
  uint32_t *counts;   /* bins_x * KINDS, one bin row of one lane */
} binner;

static uint32_t mix(const uint32_t *count) {
  double r = 0, g = 0, b = 0, n = 0;
  for (int k = 0; k < KINDS; ++k) {
    double c = count[k];
    r += c * (kind_rgb[k] >> 16 & 0xff);
    g += c * (kind_rgb[k] >> 8 & 0xff);
    b += c * (kind_rgb[k] & 0xff);
    n += c;
  }
  if (n <= 0) return kind_rgb[KIND_EMPTY];
  return (uint32_t)lround(r / n) << 16 | (uint32_t)lround(g / n) << 8 | (uint32_t)lround(b / n);
}

static uint32_t bin_colour(const binner *b, const uint32_t *count) {
  if (b->bin == BUSCA_BIN_MEAN) return mix(count);
  for (int k = KINDS - 1; k > 0; --k)
    if (count[k]) return kind_rgb[k];
  return kind_rgb[KIND_EMPTY];
}

/* Counts the kinds in bin row `by` of lane `lane`. */
static void count_row(binner *b, int lane, int by) {
  const busca_spacetime *st = b->st;
  int64_t cells = st->cells, lanes = st->lanes, rows = rows_of(st);
  int64_t r0 = (int64_t)by * b->sy, r1 = r0 + b->sy;
  if (r1 > rows) r1 = rows;
  memset(b->counts, 0, (size_t)b->bins_x * KINDS * sizeof *b->counts);
  int overlay = lane == 0 && b->def->passengers;
  for (int64_t r = r0; r < r1; ++r) {
    const uint8_t *road = st->road + (r * lanes + lane) * cells;
    const uint8_t *side = st->sidewalk + r * cells;
    for (int64_t c = 0; c < cells; ++c) {
      int k = kind_of_code[road[c] & 7];
      if (overlay && k == KIND_EMPTY && side[c] == BUSCA_ST_PASSENGER) k = KIND_PASSENGER;
      b->counts[(c / b->sx) * KINDS + k]++;
    }
  }
}

/* The lane's panel as an image surface of bins x magnification pixels;
 * NULL on failure. */
static cairo_surface_t *panel_image(binner *b, int lane) {
  int w = b->bins_x * b->zx, h = b->bins_y * b->zy;
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    return NULL;
  }
  cairo_surface_flush(img);
  unsigned char *data = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  for (int by = 0; by < b->bins_y; ++by) {
    count_row(b, lane, by);
    uint32_t *line = (uint32_t *)(void *)(data + (size_t)by * (size_t)b->zy * (size_t)stride);
    for (int bx = 0; bx < b->bins_x; ++bx) {
      const uint32_t *count = b->counts + (size_t)bx * KINDS;
      for (int k = 0; k < KINDS; ++k) b->seen[k] |= count[k] > 0;
      uint32_t rgb = bin_colour(b, count);
      for (int z = 0; z < b->zx; ++z) line[bx * b->zx + z] = 0xff000000u | rgb;
    }
    for (int z = 1; z < b->zy; ++z)
      memcpy(data + ((size_t)by * (size_t)b->zy + (size_t)z) * (size_t)stride, line,
             (size_t)w * 4);
  }
  cairo_surface_mark_dirty(img);
  return img;
}

/* Layout -------------------------------------------------------------------- */

typedef struct st_layout {
  double fs_tick, fs_label, fs_title, fs_key;
  double left, top, panel_w, panel_h, gap, key_y;
  double minutes_x; /* the baseline of the minutes axis label */
  int width, height;
} st_layout;

static const double TICK = 5;

static void bin_note(const binner *b, char *buf, size_t size);

/* Widest line under the panels: the key with every kind, or the bin note. */
static double key_width(cairo_t *cr, const binner *b, double fs) {
  double w = 0, sw = 0.9 * fs;
  for (int k = KIND_PASSENGER; k < KINDS; ++k)
    w += sw + fs + busca_figure_text_width(cr, kind_name[k], fs, FONT_REGULAR) + 1.2 * fs;
  char note[200];
  bin_note(b, note, sizeof note);
  double n = busca_figure_text_width(cr, note, fs, FONT_REGULAR);
  return n > w ? n : w;
}

static void make_layout(cairo_t *cr, const busca_plot_spacetime_def *def, const binner *b,
                        int lanes, int64_t first, int64_t last, st_layout *l) {
  double F = def->font_size;
  l->fs_label = F;
  l->fs_tick = 0.85 * F;
  l->fs_title = 1.1 * F;
  l->fs_key = 0.85 * F;
  l->panel_w = b->bins_x * b->zx;
  l->panel_h = b->bins_y * b->zy;
  l->gap = 3.6 * F; /* room for the km labels of two panels */
  char buf[32];
  busca_figure_number((double)last, 1, buf, sizeof buf);
  double steps_w = busca_figure_text_width(cr, buf, l->fs_tick, FONT_REGULAR);
  busca_figure_number((double)first, 1, buf, sizeof buf);
  double w0 = busca_figure_text_width(cr, buf, l->fs_tick, FONT_REGULAR);
  if (w0 > steps_w) steps_w = w0;
  double minutes_w = busca_figure_text_width(cr, "000.0", l->fs_tick, FONT_REGULAR);
  l->left = 0.6 * F + 1.35 * F + steps_w + TICK + 0.45 * l->fs_tick;
  double right = 0.6 * F + 1.35 * F + minutes_w + TICK + 0.45 * l->fs_tick;
  double title = def->title && *def->title ? 2.0 * l->fs_title : 0.5 * F;
  /* above a panel: lane title, km label, km tick labels, ticks */
  l->top = title + 1.5 * F + 1.4 * F + 1.1 * l->fs_tick + TICK + 0.45 * l->fs_tick;
  double below = TICK + 0.45 * l->fs_tick + 1.1 * l->fs_tick + 1.45 * F;
  l->key_y = l->top + l->panel_h + below + 0.9 * F;
  double bottom = below + 0.9 * F + 2 * 1.6 * l->fs_key + 0.6 * F;
  double w = l->left + lanes * l->panel_w + (lanes - 1) * l->gap + right;
  l->minutes_x = w - 0.6 * F;
  double key = l->left + key_width(cr, b, l->fs_key) + 0.6 * F;
  double head = busca_figure_text_width(cr, def->title, l->fs_title, FONT_BOLD) + 1.2 * F;
  l->width = (int)ceil(w > key ? (w > head ? w : head) : (key > head ? key : head));
  l->height = (int)ceil(l->top + l->panel_h + bottom);
  l->left = floor(l->left);
  l->top = floor(l->top);
}

/* Axes ---------------------------------------------------------------------- */

/* Ticks of an axis in some unit, at positions (value / per_px) pixels; a
 * value v of the unit is at pixel (v * unit_to_base - base0) / base_per_px. */
typedef struct unit_axis {
  double base0, base_per_px; /* base units (cells, steps) per image pixel */
  double unit;               /* base units per displayed unit (1, 1000/5.5, 60/1.65) */
  double extent;             /* pixels */
  double spacing;            /* about this many pixels between ticks */
} unit_axis;

static int unit_ticks(const unit_axis *a, figure_tick *t) {
  double lo = a->base0 / a->unit, hi = (a->base0 + a->extent * a->base_per_px) / a->unit;
  double target = a->extent / a->spacing;
  return busca_figure_ticks(lo, hi, 0, target < 2 ? 2 : target > 10 ? 10 : target, t);
}

static double unit_px(const unit_axis *a, double v) {
  return (v * a->unit - a->base0) / a->base_per_px;
}

static double snap(double p) { return floor(p) + 0.5; }

/* Ticks and labels along a horizontal (x0 .. x0 + extent at y, pointing
 * up when dir < 0) or vertical (y0 .. y0 + extent at x, pointing left when
 * dir < 0) edge. */
static void edge_ticks(cairo_t *cr, const unit_axis *a, int horizontal, double x, double y,
                       int dir, double fs) {
  figure_tick t[FIGURE_MAX_TICKS];
  int n = unit_ticks(a, t);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  double gap = TICK + 0.45 * fs;
  for (int k = 0; k < n; ++k) {
    double p = unit_px(a, t[k].value);
    if (p < -0.01 || p > a->extent + 0.01) continue;
    if (horizontal) {
      cairo_move_to(cr, snap(x + p), y);
      cairo_line_to(cr, snap(x + p), y + dir * TICK);
      busca_figure_text(cr, x + p, y + dir * gap, 0.5, dir > 0 ? 1 : 0, 0, t[k].label, fs,
                        FONT_REGULAR);
    } else {
      cairo_move_to(cr, x, snap(y + p));
      cairo_line_to(cr, x + dir * TICK, snap(y + p));
      busca_figure_text(cr, x + dir * gap, y + p, dir > 0 ? 0 : 1, 0.5, 0, t[k].label, fs,
                        FONT_REGULAR);
    }
  }
  cairo_stroke(cr);
}

static void draw_panel_axes(cairo_t *cr, const busca_plot_spacetime_def *def, const binner *b,
                            const st_layout *l, double x0, int lane, int last_lane) {
  double px = (double)b->sx / b->zx, py = (double)b->sy / b->zy;
  double first = (double)b->st->first_step;
  double hs = 6 * l->fs_tick, vs = 3.5 * l->fs_tick; /* tick spacing across, down */
  unit_axis cells = {0, px, 1, l->panel_w, hs};
  unit_axis km = {0, px, 1000.0 / def->cell_metres, l->panel_w, hs};
  unit_axis steps = {first, py, def->step_seconds / def->row_seconds, l->panel_h, vs};
  unit_axis minutes = {first, py, 60.0 / def->row_seconds, l->panel_h, vs};
  double y0 = l->top, y1 = l->top + l->panel_h, x1 = x0 + l->panel_w;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0 - 0.5, y0 - 0.5, l->panel_w + 1, l->panel_h + 1);
  cairo_stroke(cr);
  edge_ticks(cr, &cells, 1, x0, y1 + 0.5, 1, l->fs_tick);
  edge_ticks(cr, &km, 1, x0, y0 - 0.5, -1, l->fs_tick);
  double cx = x0 + 0.5 * l->panel_w;
  double below = y1 + TICK + 0.45 * l->fs_tick + 1.1 * l->fs_tick + 0.45 * l->fs_label;
  busca_figure_text(cr, cx, below, 0.5, 1, 0, "position (cells)", l->fs_label, FONT_REGULAR);
  double above = y0 - TICK - 0.45 * l->fs_tick - 1.1 * l->fs_tick - 0.45 * l->fs_label;
  busca_figure_text(cr, cx, above, 0.5, 0, 0, "position (km)", l->fs_label, FONT_REGULAR);
  char title[64];
  snprintf(title, sizeof title, lane == 0 ? "lane %d (beside the sidewalk)" : "lane %d",
           lane + 1);
  busca_figure_text(cr, cx, above - 1.5 * l->fs_label, 0.5, 0, 0, title, l->fs_label, FONT_BOLD);
  if (lane == 0) {
    edge_ticks(cr, &steps, 0, x0 - 0.5, y0, -1, l->fs_tick);
    busca_figure_text(cr, 0.6 * def->font_size, y0 + 0.5 * l->panel_h, 0.5, 1, PI / 2,
                      "time (steps)", l->fs_label, FONT_REGULAR);
  }
  if (last_lane) {
    edge_ticks(cr, &minutes, 0, x1 + 0.5, y0, 1, l->fs_tick);
    busca_figure_text(cr, l->minutes_x, y0 + 0.5 * l->panel_h, 0.5, 0, PI / 2,
                      "time (min)", l->fs_label, FONT_REGULAR);
  }
}

/* Key ----------------------------------------------------------------------- */

/* "1 pixel = 5 cells x 4 steps; ..." */
static void bin_note(const binner *b, char *buf, size_t size) {
  const char *times = "\xc3\x97";
  char rows[64];
  int timesteps = fabs(b->def->row_seconds - b->def->step_seconds) > 1e-9;
  if (timesteps)
    snprintf(rows, sizeof rows, "%d timestep%s of %g s", b->sy, b->sy > 1 ? "s" : "",
             b->def->row_seconds);
  else
    snprintf(rows, sizeof rows, "%d step%s", b->sy, b->sy > 1 ? "s" : "");
  char pixels[32];
  if (b->zx * b->zy > 1)
    snprintf(pixels, sizeof pixels, "%d %s %d pixels", b->zx, times, b->zy);
  else
    snprintf(pixels, sizeof pixels, "1 pixel");
  const char *rule = b->sx * b->sy == 1               ? ""
                     : b->bin == BUSCA_BIN_MEAN ? ", the mean colour of its cells"
                                                : ", coloured by the first of bus, car, "
                                                  "passenger in it";
  snprintf(buf, size, "%d cell%s %s %s = %s%s", b->sx, b->sx > 1 ? "s" : "", times, rows, pixels,
           rule);
}

static void draw_key(cairo_t *cr, const binner *b, const st_layout *l) {
  int kinds[KINDS], n = 0;
  static const int order[KINDS - 1] = {KIND_CAR, KIND_BUS, KIND_FULL_BUS, KIND_PASSENGER};
  for (int k = 0; k < KINDS - 1; ++k)
    if (b->seen[order[k]]) kinds[n++] = order[k];
  double fs = l->fs_key, sw = 0.9 * fs, x = l->left, y = l->key_y;
  for (int k = 0; k < n; ++k) {
    cairo_rectangle(cr, snap(x), snap(y - sw), floor(sw), floor(sw));
    busca_figure_rgb(cr, kind_rgb[kinds[k]]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    busca_figure_text(cr, x + sw + 0.5 * fs, y - 0.5 * sw, 0, 0.5, 0, kind_name[kinds[k]], fs,
                      FONT_REGULAR);
    x += sw + fs + busca_figure_text_width(cr, kind_name[kinds[k]], fs, FONT_REGULAR) + 1.2 * fs;
  }
  char note[200];
  bin_note(b, note, sizeof note);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  busca_figure_text(cr, l->left, y + 1.6 * fs - 0.5 * sw, 0, 0.5, 0, note, fs, FONT_REGULAR);
}

/* The figure ------------------------------------------------------------------ */

static busca_status check(const char *path, const busca_spacetime *st,
                          const busca_plot_spacetime_def *def, busca_diag *diag) {
  if (!st || st->cells < 1 || st->lanes < 1 || st->lanes > BUSCA_MAX_LANES || rows_of(st) < 1)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "space-time diagram '%s' is empty: allowed is at least one recorded "
                          "step",
                          path);
  if (!def || !(def->font_size >= 4 && def->font_size <= 200) || !(def->step_seconds > 0) ||
      !(def->cell_metres > 0) || !(def->row_seconds > 0) || def->cells_per_px < 0 || def->steps_per_px < 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "space-time diagram '%s': bad definition",
                          path);
  return BUSCA_OK;
}

busca_status busca_plot_spacetime_write(const char *path, const busca_spacetime *st,
                                        const busca_plot_spacetime_def *def, busca_diag *diag) {
  busca_status status = check(path, st, def, diag);
  if (status != BUSCA_OK) return status;
  binner b;
  memset(&b, 0, sizeof b);
  b.st = st;
  b.def = def;
  busca_plot_spacetime_layout(st, def, &b.sx, &b.sy, &b.zx, &b.zy, &b.bin);
  b.bins_x = (int)ceil_div(st->cells, b.sx);
  b.bins_y = (int)ceil_div(rows_of(st), b.sy);
  int64_t side = (int64_t)b.bins_x * b.zx * st->lanes, tall = (int64_t)b.bins_y * b.zy;
  if (side > 30000 || tall > 30000)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "space-time diagram '%s' would be %lld x %lld pixels: allowed is at "
                          "most 30000 a side (bin more cells or steps per pixel)",
                          path, (long long)side, (long long)tall);
  /* measure the text on a scratch surface, then draw for real */
  cairo_surface_t *scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t *m = cairo_create(scratch);
  st_layout l;
  double per_step = def->row_seconds / def->step_seconds;
  int64_t first = (int64_t)floor((double)st->first_step * per_step);
  int64_t last = (int64_t)ceil((double)(st->first_step + rows_of(st)) * per_step);
  make_layout(m, def, &b, st->lanes, first, last, &l);
  cairo_destroy(m);
  cairo_surface_destroy(scratch);
  busca_figure *f = busca_figure_create(path, def->format, l.width, l.height, diag);
  if (!f) return diag ? diag->status : BUSCA_ERR_NOMEM;
  cairo_t *cr = busca_figure_cairo(f);
  b.counts = malloc((size_t)b.bins_x * KINDS * sizeof *b.counts);
  if (!b.counts) {
    busca_figure_abort(f);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory drawing '%s'", path);
  }
  for (int lane = 0; lane < st->lanes; ++lane) {
    double x0 = l.left + lane * (l.panel_w + l.gap);
    cairo_surface_t *img = panel_image(&b, lane);
    if (!img) {
      free(b.counts);
      busca_figure_abort(f);
      return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory drawing '%s'", path);
    }
    cairo_set_source_surface(cr, img, x0, l.top);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_surface_destroy(img);
    draw_panel_axes(cr, def, &b, &l, x0, lane, lane == st->lanes - 1);
  }
  free(b.counts);
  if (def->title && *def->title) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    busca_figure_text(cr, 0.5 * l.width, 1.35 * l.fs_title, 0.5, 0, 0, def->title, l.fs_title,
                      FONT_BOLD);
  }
  draw_key(cr, &b, &l);
  char note[200];
  bin_note(&b, note, sizeof note);
  busca_figure_set_title(f, def->title);
  busca_figure_add_desc(f, "x", "position along the ring (cells; km)");
  busca_figure_add_desc(f, "y", "time (steps; min), flowing down");
  for (int k = KIND_PASSENGER; k < KINDS; ++k)
    if (b.seen[k]) busca_figure_add_desc(f, "key", kind_name[k]);
  busca_figure_add_desc(f, "bins", note);
  return busca_figure_commit(f, diag);
}
