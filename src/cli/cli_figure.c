/* cli_figure.c - the figure options and legend entries of `busca plot`
 * (see cli_figure.h). */
#include "cli_figure.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_number.h"
#include "busca_table.h"
#include "cli.h"
#include "cli_labels.h"

/* --name COLUMN=TEXT (with_value 0) or --label COLUMN=VALUE=TEXT. */
static int parse_rule(const char *command, const char *opt, const char *text, int with_value,
                      cli_figure_rule *r) {
  const char *eq = strchr(text, '=');
  const char *eq2 = eq && with_value ? strchr(eq + 1, '=') : eq;
  if (!eq || !eq2 || eq == text) {
    cli_error(command, "bad value '%s' for %s: allowed is %s", text, opt,
              with_value ? "COLUMN=VALUE=TEXT" : "COLUMN=TEXT");
    return 0;
  }
  size_t col = (size_t)(eq - text), val = with_value ? (size_t)(eq2 - eq - 1) : 0;
  if (col >= sizeof r->column || val >= sizeof r->value) {
    cli_error(command, "bad value '%s' for %s: a column or value longer than %zu characters",
              text, opt, sizeof r->column - 1);
    return 0;
  }
  memset(r, 0, sizeof *r);
  memcpy(r->column, text, col);
  if (with_value) memcpy(r->value, eq + 1, val);
  r->text = eq2 + 1;
  return 1;
}

static int parse_font_size(const char *command, const char *text, double *out) {
  double v;
  if (!busca_number_parse(text, &v) || !(v >= 4 && v <= 200)) {
    cli_error(command, "bad value '%s' for --font-size: allowed is a number in [4, 200]", text);
    return 0;
  }
  *out = v;
  return 1;
}

static int add_rule(const char *command, const char *opt, const char *v, cli_figure_opts *f) {
  int named = !strcmp(opt, "--name");
  int *count = named ? &f->n_names : &f->n_labels;
  int cap = named ? CLI_FIGURE_MAX_NAMES : CLI_FIGURE_MAX_LABELS;
  if (*count == cap) {
    cli_error(command, "too many %s options: allowed are at most %d", opt, cap);
    return 0;
  }
  cli_figure_rule *r = named ? &f->names[*count] : &f->labels[*count];
  if (!parse_rule(command, opt, v, !named, r)) return 0;
  ++*count;
  return 1;
}

int cli_figure_option(const char *command, int argc, char **argv, int *i, cli_figure_opts *f,
                      busca_plot_def *def) {
  const char *arg = argv[*i];
  if (!strcmp(arg, "--no-markers")) return def->markers = 0, 1;
  if (!strcmp(arg, "--no-grid")) return def->grid = 0, 1;
  static const char *const names[] = {"--format", "--legend", "--legend-title",
                                      "--label",  "--name",   "--font-size"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
    int bad = 0;
    const char *v = cli_option(command, argc, argv, i, names[k], &bad);
    if (bad) return -1;
    if (!v) continue;
    const char *n = names[k];
    int ok = 1;
    if (!strcmp(n, "--format")) f->format = v;
    else if (!strcmp(n, "--legend-title")) def->legend_title = v;
    else if (!strcmp(n, "--font-size")) ok = parse_font_size(command, v, &def->font_size);
    else if (!strcmp(n, "--legend")) {
      ok = busca_plot_legend_parse(v, &def->legend);
      if (!ok)
        cli_error(command, "bad value '%s' for --legend: allowed are %s", v,
                  BUSCA_PLOT_LEGEND_NAMES);
    } else {
      ok = add_rule(command, n, v, f);
    }
    return ok ? 1 : -1;
  }
  return 0;
}

static int is_by(const char *column, const char *const *by, int n_by) {
  for (int b = 0; b < n_by; ++b)
    if (!strcmp(column, by[b])) return 1;
  return 0;
}

int cli_figure_check(const char *command, const cli_figure_opts *f, busca_plot_def *def,
                     const char *out, const char *const *by, int n_by) {
  if (f->format) {
    if (!busca_plot_format_parse(f->format, &def->format)) {
      cli_error(command, "bad value '%s' for --format: allowed are %s", f->format,
                BUSCA_PLOT_FORMAT_NAMES);
      return 0;
    }
  } else if (out && busca_atomic_is_direct(out) && !busca_plot_format_of_path(out, &def->format)) {
    def->format = BUSCA_PLOT_SVG; /* stdout, a device or FIFO of any name */
  } else if (out && !busca_plot_format_of_path(out, &def->format)) {
    cli_error(command,
              "cannot tell the figure format of '%s': allowed extensions are .svg, .pdf, .png "
              "(or give --format svg|pdf|png)",
              out);
    return 0;
  }
  for (int k = 0; k < f->n_labels + f->n_names; ++k) {
    int label = k < f->n_labels;
    const cli_figure_rule *r = label ? &f->labels[k] : &f->names[k - f->n_labels];
    if (is_by(r->column, by, n_by)) continue;
    cli_error(command, "bad value '%s' for %s: %s is not a --by column%s", r->column,
              label ? "--label" : "--name", r->column, n_by ? "" : " (there is no --by)");
    return 0;
  }
  return 1;
}

/* A series' key equals a --label value: as --where matches. */
static int value_matches(const char *field, const char *value) {
  busca_filter f;
  if (busca_filter_parse(value, "-", &f, NULL) != BUSCA_OK) return !strcmp(field, value);
  return busca_filter_matches(&f, field);
}

/* One --by column's part of an entry: its --label, else "symbol = value"
 * (the --name, the column's symbol or its name; an empty name leaves the
 * value alone); nothing for a missing value. */
static void label_part(cli_figure_opts *f, const char *column, const char *value, char *buf,
                       size_t size) {
  buf[0] = '\0';
  for (int j = 0; j < f->n_labels; ++j) {
    cli_figure_rule *r = &f->labels[j];
    if (strcmp(r->column, column) || !value_matches(value, r->value)) continue;
    r->used = 1;
    snprintf(buf, size, "%s", r->text);
    return;
  }
  if (!*value) return;
  const char *name = cli_label_symbol(column);
  for (int j = 0; j < f->n_names; ++j)
    if (!strcmp(f->names[j].column, column)) name = f->names[j].text;
  if (!name) name = column;
  char v[256];
  cli_label_value(column, value, v, sizeof v);
  if (*name)
    snprintf(buf, size, "%s = %s", name, v);
  else
    snprintf(buf, size, "%s", v);
}

char *cli_figure_label(cli_figure_opts *f, const char *const *by, const char *const *values,
                       int n_by) {
  char buf[1024], part[512];
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < n_by && used < sizeof buf; ++k) {
    label_part(f, by[k], values[k], part, sizeof part);
    if (!*part) continue;
    used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s", used ? ", " : "", part);
  }
  size_t n = strlen(buf) + 1;
  char *label = malloc(n);
  if (label) memcpy(label, buf, n);
  return label;
}

int cli_figure_labels_used(const char *command, const cli_figure_opts *f) {
  for (int j = 0; j < f->n_labels; ++j) {
    const cli_figure_rule *r = &f->labels[j];
    if (r->used) continue;
    cli_error(command, "bad value '%s=%s=%s' for --label: no series has %s=%s", r->column,
              r->value, r->text, r->column, r->value);
    return 0;
  }
  return 1;
}

const char *cli_figure_axis_label(const char *column) {
  const char *axis = cli_label_axis(column);
  return axis ? axis : column;
}

void cli_figure_usage(void) {
  fputs(
      "\n"
      "figure (the format follows the extension of -o: .svg, .pdf or .png):\n"
      "  --format F         svg, pdf or png, whatever the extension (default for\n"
      "                     -o -: svg)\n"
      "  --width W, --height H  size (default 720 x 480): pixels of a PNG, CSS\n"
      "                     pixels (1/96 in) of an SVG, points of a PDF\n"
      "  --font-size S      base font size in the same units (default 13)\n"
      "  --xlabel, --ylabel  default: a description of a known busca column, e.g.\n"
      "                     \"flow q (vehicles/cell/step)\", else the column name;\n"
      "                     text may use _{sub} and ^{sup}: --ylabel \"T_{cap} (steps)\"\n"
      "  --no-markers       lines only; --no-grid: no grid lines\n"
      "\n"
      "legend (one entry per series, its --by values joined by commas):\n"
      "  --legend WHERE     best (default: inside, in a corner where it covers no\n"
      "                     data, else outside), top-right, top-left, bottom-right,\n"
      "                     bottom-left, outside (right of the plot), below (under\n"
      "                     it, in rows), none\n"
      "  --legend-title TEXT  a heading over the entries\n"
      "  --name COLUMN=TEXT   how a --by column is named in the entries: known\n"
      "                     columns have a symbol (density_requested -> \xcf\x81, alpha\n"
      "                     -> \xce\xb1, bus_fraction -> f_{B}; model and car_following show\n"
      "                     the value alone), others their name; an empty TEXT\n"
      "                     shows the value alone\n"
      "  --label COLUMN=VALUE=TEXT  the text of one value's part of the entries,\n"
      "                     e.g. --label density_requested=0.3=\"\xcf\x81 = 0.3 (dense)\" or\n"
      "                     --label car_following=IDM=\"SUMO IDM\"; empty TEXT drops\n"
      "                     the part; repeatable\n",
      stdout);
}
