/* cli_spacetime.c - the space-time options of busca run, sumo and fcd (see
 * cli_spacetime.h): a figure through busca_plot, or the exact raw PNG
 * through busca_png. */
#include "cli_spacetime.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_png.h"
#include "cli.h"

void cli_spacetime_init(cli_spacetime *s) {
  memset(s, 0, sizeof *s);
  s->def = busca_plot_spacetime_def_default();
}

/* "auto", "raw", "C" or "CxS" with whole C, S in [1, 10^6]. */
static int parse_scale(const char *command, const char *text, cli_spacetime *s) {
  s->raw = 0;
  s->def.cells_per_px = s->def.steps_per_px = 0;
  if (!strcmp(text, "auto")) return 1;
  if (!strcmp(text, "raw")) {
    s->raw = 1;
    return 1;
  }
  char *end;
  long c = strtol(text, &end, 10), t = c;
  if (end != text && (*end == 'x' || *end == 'X')) {
    const char *rest = end + 1;
    t = strtol(rest, &end, 10);
    if (end == rest) t = 0;
  }
  if (end == text || *end || c < 1 || t < 1 || c > 1000000 || t > 1000000) {
    cli_error(command,
              "bad value '%s' for --spacetime-scale: allowed are auto, raw, C or CxS (whole "
              "cells and steps per pixel, 1..1000000; e.g. 4x2)",
              text);
    return 0;
  }
  s->def.cells_per_px = (int)c;
  s->def.steps_per_px = (int)t;
  return 1;
}

int cli_spacetime_option(const char *command, int argc, char **argv, int *i, cli_spacetime *s) {
  int bad = 0;
  const char *v = cli_option(command, argc, argv, i, "--spacetime", &bad);
  if (bad) return -1;
  if (v) {
    s->path = v;
    return 1;
  }
  v = cli_option(command, argc, argv, i, "--spacetime-scale", &bad);
  if (bad) return -1;
  if (v) return parse_scale(command, v, s) ? 1 : -1;
  v = cli_option(command, argc, argv, i, "--spacetime-bin", &bad);
  if (bad) return -1;
  if (v) {
    if (busca_plot_bin_parse(v, &s->def.bin)) return 1;
    cli_error(command, "bad value '%s' for --spacetime-bin: allowed are %s", v,
              BUSCA_PLOT_BIN_NAMES);
    return -1;
  }
  return 0;
}

int cli_spacetime_takes_value(const char *arg) {
  return !strcmp(arg, "--spacetime") || !strcmp(arg, "--spacetime-scale") ||
         !strcmp(arg, "--spacetime-bin");
}

int cli_spacetime_check(const char *command, cli_spacetime *s) {
  if (!s->path) return 1;
  if (busca_atomic_is_direct(s->path) && !busca_plot_format_of_path(s->path, &s->def.format)) {
    s->def.format = BUSCA_PLOT_PNG; /* stdout, a device or FIFO of any name */
    return 1;
  }
  if (!busca_plot_format_of_path(s->path, &s->def.format)) {
    cli_error(command,
              "cannot tell the format of --spacetime '%s': allowed extensions are .png, .svg, "
              ".pdf",
              s->path);
    return 0;
  }
  if (s->raw && s->def.format != BUSCA_PLOT_PNG) {
    cli_error(command, "--spacetime-scale raw writes a PNG: '%s' is not a .png", s->path);
    return 0;
  }
  return 1;
}

void cli_spacetime_usage(const char *what) {
  printf("  --spacetime FILE       space-time diagram of %s: FILE.png, .svg or .pdf,\n"
         "                         lanes side by side, position across (cells, km), time\n"
         "                         down (steps, min), cars black, buses red, full buses\n"
         "                         magenta, waiting passengers blue, with a colour key\n"
         "  --spacetime-scale S    cells x steps per pixel: auto (default: fit the\n"
         "                         panels into 1200 x 900, magnify small ones), C or CxS\n"
         "                         (e.g. 4x2), or raw: the exact image, one pixel per\n"
         "                         cell and step, no axes (PNG only)\n"
         "  --spacetime-bin B      what a pixel of several cells and steps shows:\n"
         "                         priority (the first of full bus, bus, car, passenger\n"
         "                         in it), mean (the mean colour of its cells: occupancy\n"
         "                         shading, readable on long rings) or auto (default:\n"
         "                         priority up to 8 cells x steps per pixel, else mean)\n",
         what);
}

busca_status cli_spacetime_write(const cli_spacetime *s, const busca_spacetime *st,
                                 const char *title, int passengers, busca_diag *diag) {
  if (s->raw) {
    busca_png_opts o = busca_png_opts_default();
    o.passengers = passengers;
    return busca_png_write_spacetime(s->path, st, &o, diag);
  }
  busca_plot_spacetime_def def = s->def;
  def.title = title;
  def.passengers = passengers;
  return busca_plot_spacetime_write(s->path, st, &def, diag);
}

void cli_spacetime_title(const char *prefix, const busca_road_def *r, char *buf, size_t size) {
  int n = snprintf(buf, size,
                   "%s: L = %d, N = %d, \xcf\x81 = %g, f_{B} = %g, \xce\xb1 = %g", prefix,
                   r->cells, r->lanes, r->density, r->bus_fraction, r->alpha);
  size_t used = n > 0 && (size_t)n < size ? (size_t)n : size - 1;
  if (r->capacity > 0 && used < size)
    used += (size_t)snprintf(buf + used, size - used, ", c = %d", r->capacity);
  if (r->stop_spacing > 1 && used < size)
    used += (size_t)snprintf(buf + used, size - used, ", d = %d", r->stop_spacing);
  if (r->dwell > 1 && used < size)
    snprintf(buf + used, size - used, ", T_{wait} = %d", r->dwell);
}
