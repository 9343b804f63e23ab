/* test_plot.c - the figure module (src/plot): line plots in the three
 * formats, the PNG read back with cairo, an SVG's plain-text words, ticks,
 * legend placement, markup and errors. One ctest entry per case:
 * test_plot <case>. */
#define _POSIX_C_SOURCE 200809L

#include <cairo.h>
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../check.h"
#include "busca_figure_internal.h"
#include "busca_measure.h"
#include "busca_plot.h"

static char dir[64];

static const char *in_dir(const char *name) {
  static char path[256];
  snprintf(path, sizeof path, "%.60s/%.180s", dir, name);
  return path;
}

static void make_dir(void) {
  snprintf(dir, sizeof dir, "/tmp/busca-plot-XXXXXX");
  if (!mkdtemp(dir)) {
    fprintf(stderr, "mkdtemp failed\n");
    exit(2);
  }
}

/* Removes the directory and what is in it; returns the entries found. */
static int clean_dir(void) {
  DIR *dp = opendir(dir);
  int n = 0;
  struct dirent *e;
  while (dp && (e = readdir(dp)) != NULL) {
    if (e->d_name[0] == '.') continue;
    n++;
    unlink(in_dir(e->d_name));
  }
  if (dp) closedir(dp);
  rmdir(dir);
  return n;
}

/* A fundamental diagram: q vs rho for three alphas, one value missing. */
enum { N = 49 };
static double rho[N], q[3][N], err[N];

static void fill_data(void) {
  for (int i = 0; i < N; i++) {
    rho[i] = 0.02 * (i + 1);
    err[i] = i % 4 == 0 ? 0.01 : NAN;
    for (int k = 0; k < 3; k++) q[k][i] = fmin(5 * rho[i], 1 - rho[i]) / (k + 1);
  }
  q[1][10] = NAN;
}

static void plot_three(busca_plot_def *def, busca_plot_series s[3]) {
  fill_data();
  memset(s, 0, 3 * sizeof *s);
  const char *labels[3] = {"\xce\xb1 = 10^{\xe2\x88\x92" "3}", "f_{B} = 1, \xcf\x81 = 0.3",
                           "NaSch <&> \"x\""};
  for (int k = 0; k < 3; k++) {
    s[k].label = labels[k];
    s[k].n = N;
    s[k].x = rho;
    s[k].y = q[k];
  }
  s[0].err = err;
  s[2].dashed = 1;
  *def = busca_plot_def_default();
  def->title = "Fundamental diagram, f_{B} = 1";
  def->x_label = "density \xcf\x81";
  def->y_label = "flow q";
}

/* The three formats from one call, told apart by their first bytes. */
static void case_formats(void) {
  make_dir();
  busca_plot_def def;
  busca_plot_series s[3];
  plot_three(&def, s);
  busca_diag d;
  static const struct {
    busca_plot_format format;
    const char *name, *magic;
    size_t magic_len;
  } f[3] = {{BUSCA_PLOT_SVG, "fd.svg", "<?xml", 5},
            {BUSCA_PLOT_PDF, "fd.pdf", "%PDF-", 5},
            {BUSCA_PLOT_PNG, "fd.png", "\x89PNG\r\n\x1a\n", 8}};
  for (int k = 0; k < 3; ++k) {
    def.format = f[k].format;
    CHECK_OK(busca_plot_write(in_dir(f[k].name), &def, s, 3, &d), &d);
    size_t len = 0;
    char *buf = check_read_file(in_dir(f[k].name), &len);
    CHECK(buf && len > 1000);
    if (buf) CHECK(memcmp(buf, f[k].magic, f[k].magic_len) == 0);
    if (buf && k == 0) CHECK_HAS(buf, "<svg");
    free(buf);
  }
  CHECK_EQ(clean_dir(), 3); /* and no temporary file */
}

/* An SVG's text is glyph outlines: its words are repeated as plain text in
 * <title> and <desc>, escaped, markup made plain. */
static void case_svg_words(void) {
  make_dir();
  busca_plot_def def;
  busca_plot_series s[3];
  plot_three(&def, s);
  busca_diag d;
  CHECK_OK(busca_plot_write(in_dir("fd.svg"), &def, s, 3, &d), &d);
  size_t len = 0;
  char *svg = check_read_file(in_dir("fd.svg"), &len);
  CHECK_HAS(svg, "<title>Fundamental diagram, f_B = 1</title>");
  CHECK_HAS(svg, "x: density \xcf\x81\n");
  CHECK_HAS(svg, "series: \xce\xb1 = 10^\xe2\x88\x92" "3\n");
  CHECK_HAS(svg, "series: f_B = 1, \xcf\x81 = 0.3\n");
  CHECK_HAS(svg, "series: NaSch &lt;&amp;&gt; \"x\"\n");
  CHECK_HAS(svg, "width=\"720px\" height=\"480px\"");
  /* the title and desc sit inside the root element */
  const char *root = svg ? strstr(svg, "<svg") : NULL;
  const char *title = svg ? strstr(svg, "<title>") : NULL;
  CHECK(root && title && title > root);
  free(svg);
  clean_dir();
}

static cairo_surface_t *read_png(const char *path) {
  cairo_surface_t *img = cairo_image_surface_create_from_png(path);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    return NULL;
  }
  return img;
}

/* Pixels of colour rgb (0xRRGGBB) in [x0, x1) x [y0, y1). */
static long count_rgb(cairo_surface_t *img, uint32_t rgb, int x0, int y0, int x1, int y1) {
  cairo_surface_flush(img);
  const unsigned char *data = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img);
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      uint32_t px = *(const uint32_t *)(const void *)(data + y * stride + 4 * x);
      n += (px & 0xffffff) == rgb;
    }
  return n;
}

/* Longest horizontal run of colour rgb in the region: the legend's border
 * (text antialiasing makes greys too, but never in long runs). */
static int longest_run(cairo_surface_t *img, uint32_t rgb, int x0, int y0, int x1, int y1) {
  cairo_surface_flush(img);
  const unsigned char *data = cairo_image_surface_get_data(img);
  int stride = cairo_image_surface_get_stride(img), best = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0, run = 0; x < x1; ++x) {
      uint32_t px = *(const uint32_t *)(const void *)(data + y * stride + 4 * x);
      run = (px & 0xffffff) == rgb ? run + 1 : 0;
      if (run > best) best = run;
    }
  return best;
}

/* A PNG has the requested size in pixels, and the series in their colours. */
static void case_png_size(void) {
  make_dir();
  busca_plot_def def;
  busca_plot_series s[3];
  plot_three(&def, s);
  def.format = BUSCA_PLOT_PNG;
  def.width = 640;
  def.height = 400;
  s[1].color = BUSCA_PLOT_RGB(0x12, 0x34, 0x56);
  busca_diag d;
  CHECK_OK(busca_plot_write(in_dir("fd.png"), &def, s, 3, &d), &d);
  cairo_surface_t *img = read_png(in_dir("fd.png"));
  CHECK(img != NULL);
  if (img) {
    CHECK_EQ(cairo_image_surface_get_width(img), 640);
    CHECK_EQ(cairo_image_surface_get_height(img), 400);
    CHECK(count_rgb(img, 0x1f77b4, 0, 0, 640, 400) > 100); /* series 0: palette 0 */
    CHECK(count_rgb(img, 0x123456, 0, 0, 640, 400) > 100); /* series 1: its own colour */
    CHECK(count_rgb(img, 0xff7f0e, 0, 0, 640, 400) == 0);  /* palette 1 unused */
    cairo_surface_destroy(img);
  }
  clean_dir();
}

/* "best" keeps the legend off the data: data only in the top right put it
 * top left; data in every corner put it outside, right of the plot. */
static void case_legend_best(void) {
  make_dir();
  double x[3] = {8, 9, 10}, y[3] = {8, 9, 10}, x0[1] = {0}, y0[1] = {0};
  busca_plot_series s[2] = {{"data", 3, x, y, NULL, 0, 0, 0}, {"origin", 1, x0, y0, NULL, 0, 0, 0}};
  busca_plot_def def = busca_plot_def_default();
  def.format = BUSCA_PLOT_PNG;
  def.lines = 0;
  busca_diag d;
  CHECK_OK(busca_plot_write(in_dir("a.png"), &def, s, 2, &d), &d);
  cairo_surface_t *img = read_png(in_dir("a.png"));
  const uint32_t frame = 0xbfbfbf; /* the legend's border */
  CHECK(img != NULL);
  if (img) {
    CHECK(longest_run(img, frame, 0, 0, 360, 240) > 50);
    CHECK(longest_run(img, frame, 360, 0, 720, 480) < 10);
    CHECK(longest_run(img, frame, 0, 240, 720, 480) < 10);
    cairo_surface_destroy(img);
  }
  /* a diagonal line from corner to corner and its mirror: no free corner */
  double xs[2] = {0, 10}, up[2] = {0, 10}, down[2] = {10, 0};
  busca_plot_series cross[2] = {{"up", 2, xs, up, NULL, 0, 0, 0},
                                {"down", 2, xs, down, NULL, 0, 0, 0}};
  def.lines = 1;
  CHECK_OK(busca_plot_write(in_dir("b.png"), &def, cross, 2, &d), &d);
  img = read_png(in_dir("b.png"));
  CHECK(img != NULL);
  if (img) {
    /* the legend right of the plot: its border beyond the last series pixel */
    CHECK(longest_run(img, frame, 600, 0, 720, 480) > 50);
    CHECK(longest_run(img, frame, 0, 0, 600, 480) < 10);
    cairo_surface_destroy(img);
  }
  /* none: no legend at all */
  def.legend = BUSCA_LEGEND_NONE;
  CHECK_OK(busca_plot_write(in_dir("c.png"), &def, cross, 2, &d), &d);
  img = read_png(in_dir("c.png"));
  if (img) {
    CHECK(longest_run(img, frame, 0, 0, 720, 480) < 10);
    cairo_surface_destroy(img);
  }
  clean_dir();
}

static int has_tick(const figure_tick *t, int n, const char *label) {
  for (int k = 0; k < n; ++k)
    if (t[k].major && !strcmp(t[k].label, label)) return 1;
  return 0;
}

/* Linear ticks on 1-2-5 steps; log axes in decades with a Unicode minus,
 * minor ticks at 2..9; plain numbers when fewer than two decades show. */
static void case_ticks(void) {
  figure_tick t[FIGURE_MAX_TICKS];
  int n = busca_figure_ticks(0, 1, 0, 6, t);
  CHECK_EQ(n, 6);
  CHECK(has_tick(t, n, "0.0") && has_tick(t, n, "0.2") && has_tick(t, n, "1.0"));
  n = busca_figure_ticks(-30, 30, 0, 6, t);
  CHECK(has_tick(t, n, "\xe2\x88\x92" "20") && has_tick(t, n, "0") && has_tick(t, n, "20"));
  n = busca_figure_ticks(-3, -1, 1, 6, t);
  int majors = 0, minors = 0;
  for (int k = 0; k < n; ++k) t[k].major ? majors++ : minors++;
  CHECK_EQ(majors, 3);
  CHECK_EQ(minors, 16);
  CHECK(has_tick(t, n, "10^{\xe2\x88\x92" "3}") && has_tick(t, n, "10^{\xe2\x88\x92" "1}"));
  n = busca_figure_ticks(log10(0.01), log10(0.05), 1, 6, t);
  CHECK(has_tick(t, n, "0.01") && has_tick(t, n, "0.02") && has_tick(t, n, "0.05"));
  n = busca_figure_ticks(-20, 20, 1, 6, t); /* 41 decades: labels every 6th */
  majors = 0;
  for (int k = 0; k < n; ++k) majors += t[k].major;
  CHECK(majors >= 5 && majors <= 9);
  CHECK(n <= FIGURE_MAX_TICKS);
  char buf[32];
  busca_figure_number(-0.25, 0.05, buf, sizeof buf);
  CHECK_STR(buf, "\xe2\x88\x92" "0.25");
  busca_figure_number(1e-17, 0.1, buf, sizeof buf);
  CHECK_STR(buf, "0.0");
  CHECK_NEAR(busca_figure_nice_step(1, 6), 0.2, 1e-12);
  CHECK_NEAR(busca_figure_nice_step(3000, 6), 500, 1e-9);
}

/* Markup: _{} and ^{} only with braces; plain text keeps the marks. */
static void case_markup(void) {
  char buf[64];
  busca_figure_plain("f_{B} = 10^{-2}", buf, sizeof buf);
  CHECK_STR(buf, "f_B = 10^-2");
  busca_figure_plain("density_requested", buf, sizeof buf);
  CHECK_STR(buf, "density_requested");
  busca_figure_plain("x^{unclosed", buf, sizeof buf);
  CHECK_STR(buf, "x^unclosed");
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 10, 10);
  cairo_t *cr = cairo_create(s);
  double plain = busca_figure_text_width(cr, "T_cap", 12, FONT_REGULAR);
  double sub = busca_figure_text_width(cr, "T_{cap}", 12, FONT_REGULAR);
  CHECK(plain > 0 && sub > 0 && sub < plain); /* the subscript is smaller, no '_' */
  CHECK(busca_figure_text_width(cr, "", 12, FONT_REGULAR) == 0);
  cairo_destroy(cr);
  cairo_surface_destroy(s);
}

static void case_names(void) {
  busca_plot_format f = BUSCA_PLOT_SVG;
  CHECK(busca_plot_format_of_path("a/b/fig.PDF", &f) && f == BUSCA_PLOT_PDF);
  CHECK(busca_plot_format_of_path("fig.png", &f) && f == BUSCA_PLOT_PNG);
  CHECK(busca_plot_format_of_path("fig.svg", &f) && f == BUSCA_PLOT_SVG);
  CHECK(!busca_plot_format_of_path("fig.jpg", &f));
  CHECK(!busca_plot_format_of_path("fig", &f));
  CHECK(!busca_plot_format_of_path("dir.png/fig", &f));
  CHECK(busca_plot_format_parse("Png", &f) && f == BUSCA_PLOT_PNG);
  CHECK(!busca_plot_format_parse("eps", &f));
  CHECK_STR(busca_plot_format_name(BUSCA_PLOT_PDF), "pdf");
  busca_plot_legend l;
  CHECK(busca_plot_legend_parse("top-left", &l) && l == BUSCA_LEGEND_TOP_LEFT);
  CHECK(busca_plot_legend_parse("below", &l) && l == BUSCA_LEGEND_BELOW);
  CHECK(busca_plot_legend_parse("none", &l) && l == BUSCA_LEGEND_NONE);
  CHECK(!busca_plot_legend_parse("middle", &l));
}

/* Degenerate input still gives a figure; bad definitions fail and write
 * nothing; a missing directory names the path. */
static void case_edges(void) {
  make_dir();
  busca_plot_def def = busca_plot_def_default();
  busca_diag d;
  CHECK_OK(busca_plot_write(in_dir("empty.svg"), &def, NULL, 0, &d), &d);
  double x[1] = {0.5}, y[1] = {0.25}, nan1[1] = {NAN}, zero[1] = {0};
  busca_plot_series one = {"one point", 1, x, y, NULL, 0, 0, 0};
  CHECK_OK(busca_plot_write(in_dir("one.svg"), &def, &one, 1, &d), &d);
  busca_plot_series none = {"all NaN", 1, x, nan1, NULL, 0, 0, 0};
  CHECK_OK(busca_plot_write(in_dir("nan.svg"), &def, &none, 1, &d), &d);
  def.log_x = def.log_y = 1;
  busca_plot_series nonpos = {"zero", 1, zero, zero, NULL, 0, 0, 0};
  CHECK_OK(busca_plot_write(in_dir("log.svg"), &def, &nonpos, 1, &d), &d);
  CHECK_EQ(clean_dir(), 4);

  make_dir();
  def = busca_plot_def_default();
  busca_plot_series broken = {"broken", 3, NULL, y, NULL, 0, 0, 0};
  CHECK(busca_plot_write(in_dir("x.svg"), &def, &broken, 1, &d) == BUSCA_ERR_INVALID);
  def.width = 10;
  CHECK(busca_plot_write(in_dir("x.svg"), &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "plot size");
  def = busca_plot_def_default();
  def.x_min = 1;
  def.x_max = 0;
  CHECK(busca_plot_write(in_dir("x.svg"), &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  def = busca_plot_def_default();
  def.log_y = 1;
  def.y_min = 0;
  CHECK(busca_plot_write(in_dir("x.svg"), &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  def = busca_plot_def_default();
  def.legend = (busca_plot_legend)99;
  CHECK(busca_plot_write(in_dir("x.svg"), &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  def = busca_plot_def_default();
  CHECK(busca_plot_write(in_dir("no-such-dir/x.png"), &def, &one, 1, &d) != BUSCA_OK);
  CHECK_HAS(d.message, "no-such-dir");
  CHECK_EQ(clean_dir(), 0);
}

/* Every legend placement and the markers draw without error, in each format. */
static void case_placements(void) {
  make_dir();
  busca_plot_def def;
  busca_plot_series s[3];
  plot_three(&def, s);
  s[1].marker = BUSCA_MARKER_NONE;
  s[2].marker = BUSCA_MARKER_TRIANGLE_DOWN;
  def.legend_title = "model";
  busca_diag d;
  for (int l = BUSCA_LEGEND_BEST; l <= BUSCA_LEGEND_NONE; ++l)
    for (int f = BUSCA_PLOT_SVG; f <= BUSCA_PLOT_PNG; ++f) {
      char name[32];
      def.legend = (busca_plot_legend)l;
      def.format = (busca_plot_format)f;
      snprintf(name, sizeof name, "l%d.%s", l, busca_plot_format_name(def.format));
      CHECK_OK(busca_plot_write(in_dir(name), &def, s, 3, &d), &d);
    }
  CHECK_EQ(clean_dir(), 3 * (BUSCA_LEGEND_NONE + 1));
}

/* Space-time diagrams ---------------------------------------------------------- */

static busca_spacetime *buffer(int cells, int lanes, int64_t rows) {
  busca_diag d;
  busca_spacetime *st = busca_spacetime_create(cells, lanes, 0, rows, &d);
  if (st) st->recorded = rows;
  return st;
}

/* Auto binning fits a 5120-cell, 2-lane, 3000-step run into 1200 x 900
 * (9 cells x 4 steps per pixel, mean colours); small runs are magnified;
 * explicit factors and rules are kept. */
static void case_spacetime_layout(void) {
  busca_plot_spacetime_def def = busca_plot_spacetime_def_default();
  busca_spacetime st = {5120, 2, 0, 3000, 3000, NULL, NULL};
  int sx, sy, z, zy;
  busca_plot_bin bin;
  busca_plot_spacetime_layout(&st, &def, &sx, &sy, &z, &zy, &bin);
  CHECK_EQ(sx, 9);
  CHECK_EQ(sy, 4);
  CHECK_EQ(z, 1);
  CHECK_EQ(zy, 1);
  CHECK(bin == BUSCA_BIN_MEAN);
  st = (busca_spacetime){500, 1, 0, 3000, 3000, NULL, NULL}; /* the paper's ring: 2 px a cell */
  busca_plot_spacetime_layout(&st, &def, &sx, &sy, &z, &zy, &bin);
  CHECK(sx == 1 && sy == 4 && z == 2 && zy == 1 && bin == BUSCA_BIN_PRIORITY);
  st = (busca_spacetime){500, 2, 0, 61, 61, NULL, NULL}; /* flat: time magnified only */
  busca_plot_spacetime_layout(&st, &def, &sx, &sy, &z, &zy, &bin);
  CHECK(sx == 1 && sy == 1 && z == 1 && zy == 8);
  st = (busca_spacetime){100, 2, 0, 60, 40, NULL, NULL}; /* 40 rows recorded */
  busca_plot_spacetime_layout(&st, &def, &sx, &sy, &z, &zy, &bin);
  CHECK(sx == 1 && sy == 1 && z == 6 && zy == 6 && bin == BUSCA_BIN_PRIORITY);
  def.cells_per_px = 4;
  def.steps_per_px = 2;
  def.bin = BUSCA_BIN_PRIORITY;
  st = (busca_spacetime){5120, 2, 0, 3000, 3000, NULL, NULL};
  busca_plot_spacetime_layout(&st, &def, &sx, &sy, &z, &zy, &bin);
  CHECK(sx == 4 && sy == 2 && z == 1 && zy == 1 && bin == BUSCA_BIN_PRIORITY);
  busca_plot_bin b;
  CHECK(busca_plot_bin_parse("mean", &b) && b == BUSCA_BIN_MEAN);
  CHECK(busca_plot_bin_parse("AUTO", &b) && b == BUSCA_BIN_AUTO);
  CHECK(!busca_plot_bin_parse("max", &b));
}

/* The figure in three formats; priority binning keeps a lone bus among
 * cars, mean binning mixes colours; the key names the kinds that occur. */
static void case_spacetime_figure(void) {
  make_dir();
  busca_spacetime *st = buffer(40, 2, 20);
  CHECK(st != NULL);
  if (!st) return;
  size_t row = 2 * 40;
  for (size_t r = 0; r < 20; ++r)
    for (size_t c = 0; c < 4; ++c) st->road[r * row + c] = BUSCA_ST_CAR; /* lane 1, cells 0..3 */
  st->road[5 * row + 2] = BUSCA_ST_BUS;
  st->road[7 * row + 40 + 10] = BUSCA_ST_FULL_BUS; /* lane 2 */
  st->sidewalk[3 * 40 + 20] = BUSCA_ST_PASSENGER;
  busca_plot_spacetime_def def = busca_plot_spacetime_def_default();
  busca_diag d;
  static const char *const names[3] = {"st.svg", "st.pdf", "st.png"};
  for (int f = 0; f < 3; ++f) {
    def.format = (busca_plot_format)f;
    def.title = "test f_{B} = 1";
    CHECK_OK(busca_plot_spacetime_write(in_dir(names[f]), st, &def, &d), &d);
  }
  size_t len = 0;
  char *svg = check_read_file(in_dir("st.svg"), &len);
  CHECK_HAS(svg, "<title>test f_B = 1</title>");
  CHECK_HAS(svg, "key: waiting passenger\n");
  CHECK_HAS(svg, "key: full bus\n");
  CHECK_HAS(svg, "bins: 1 cell \xc3\x97 1 step = 8 \xc3\x97 8 pixels\n");
  free(svg);
  def.cells_per_px = 4; /* a block of cells, FCD rows of 0.55 s */
  def.steps_per_px = 3;
  def.row_seconds = 0.55;
  def.bin = BUSCA_BIN_PRIORITY;
  def.format = BUSCA_PLOT_SVG;
  CHECK_OK(busca_plot_spacetime_write(in_dir("st.svg"), st, &def, &d), &d);
  svg = check_read_file(in_dir("st.svg"), &len);
  /* 10 x 7 bins: magnified to a panel of at least 200 x 150 pixels */
  CHECK_HAS(svg, "bins: 4 cells \xc3\x97 3 timesteps of 0.55 s = 20 \xc3\x97 22 pixels, coloured "
                 "by the first of bus, car, passenger in it\n");
  def.row_seconds = 1.65;
  def.bin = BUSCA_BIN_AUTO;
  def.cells_per_px = def.steps_per_px = 0;
  free(svg);
  cairo_surface_t *img = read_png(in_dir("st.png"));
  CHECK(img != NULL);
  if (img) {
    int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
    CHECK(count_rgb(img, 0xe01e1e, 0, 0, w, h) >= 64); /* the bus: 8 x 8 pixels */
    cairo_surface_destroy(img);
  }
  /* 4 cells x 20 steps per pixel: the bus wins its block; in mean mode the
   * block of cars and one bus is a dark red-black mix, and no pure red */
  def.format = BUSCA_PLOT_PNG;
  def.cells_per_px = 4;
  def.steps_per_px = 20;
  def.bin = BUSCA_BIN_PRIORITY;
  CHECK_OK(busca_plot_spacetime_write(in_dir("p.png"), st, &def, &d), &d);
  def.bin = BUSCA_BIN_MEAN;
  CHECK_OK(busca_plot_spacetime_write(in_dir("m.png"), st, &def, &d), &d);
  cairo_surface_t *p = read_png(in_dir("p.png")), *m = read_png(in_dir("m.png"));
  CHECK(p && m);
  if (p && m) {
    int wp = cairo_image_surface_get_width(p), hp = cairo_image_surface_get_height(p);
    int wm = cairo_image_surface_get_width(m), hm = cairo_image_surface_get_height(m);
    long red_p = count_rgb(p, 0xe01e1e, 0, 0, wp, hp), red_m = count_rgb(m, 0xe01e1e, 0, 0, wm, hm);
    CHECK(red_p >= 1);
    CHECK(red_m < red_p); /* only the key's swatch stays pure red */
    /* 79 cars and one bus in the block: mean (0.0125 x red) = (3, 0, 0) */
    CHECK(count_rgb(m, 0x030000, 0, 0, wm, hm) >= 1);
  }
  if (p) cairo_surface_destroy(p);
  if (m) cairo_surface_destroy(m);
  busca_spacetime_destroy(st);
  CHECK_EQ(clean_dir(), 5);
}

/* An empty buffer or a figure too large is an error, and writes nothing. */
static void case_spacetime_errors(void) {
  make_dir();
  busca_plot_spacetime_def def = busca_plot_spacetime_def_default();
  busca_diag d;
  busca_spacetime *st = buffer(10, 1, 3);
  st->recorded = 0;
  CHECK(busca_plot_spacetime_write(in_dir("e.png"), st, &def, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "empty");
  busca_spacetime_destroy(st);
  st = buffer(40000, 1, 2);
  def.cells_per_px = def.steps_per_px = 1;
  CHECK(busca_plot_spacetime_write(in_dir("big.png"), st, &def, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "bin more cells or steps per pixel");
  busca_spacetime_destroy(st);
  CHECK_EQ(clean_dir(), 0);
}

static const check_case cases[] = {
    {"formats", case_formats},       {"svg_words", case_svg_words},
    {"png_size", case_png_size},     {"legend_best", case_legend_best},
    {"ticks", case_ticks},           {"markup", case_markup},
    {"names", case_names},           {"edges", case_edges},
    {"placements", case_placements}, {"spacetime_layout", case_spacetime_layout},
    {"spacetime_figure", case_spacetime_figure}, {"spacetime_errors", case_spacetime_errors},
};

int main(int argc, char **argv) {
  int rc = check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
  busca_plot_release();
  return rc;
}
