/* cli_plot.c - `busca plot`: line plots (SVG, PDF, PNG) from busca's tidy
 * result CSV.
 *
 * Pipeline: read every input CSV whole (columns looked up by name in each
 * file's header), keep the rows that pass the --where filters, split them
 * into series by the --by columns, then per series either average the rows
 * that share an x value (the default: mean and standard error over trials)
 * or keep every row (--raw), sorted by x. Only then is anything written, so
 * a bad column or value never leaves an output behind; the figure and the
 * --table CSV are both written through a temporary file and a rename.
 * Legend entries read "ρ = 0.3, α = 10^{−2}" (cli_labels), or as --name and
 * --label say.
 * Invariants: a stored row has finite-or-infinite numeric x and y (empty
 * fields are missing values and skip the row); series are sorted by their
 * key values, numbers numerically before strings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_plot.h"
#include "cli.h"
#include "cli_labels.h"

static const char *const CMD = "plot";

enum { MAX_BY = 8, MAX_WHERE = 64, MAX_DASHED = 64, MAX_INPUTS = 64, MAX_LABELS = 64 };

/* Relative tolerances: grouping x values (the same grid value written by
 * the same program), and matching --where / --dashed values typed by a
 * user (a value rounded to six significant digits is off by up to 5e-6). */
#define GROUP_TOL 1e-9
#define MATCH_TOL 1e-5

typedef struct filter {
  const char *column; /* --where COLUMN=VALUE, or --dashed [COLUMN=]VALUE */
  char name[256];     /* storage of a column given before '=' (and a value) */
  const char *value;
  int numeric;        /* value parsed as a number */
  double num;
} filter;

/* --label COLUMN=VALUE=TEXT (which.column / which.value) and
 * --name COLUMN=TEXT (which.column only). */
typedef struct label_rule {
  filter which;
  const char *text;
  int used;
} label_rule;

typedef struct plot_opts {
  const char *inputs[MAX_INPUTS];
  int n_inputs;
  const char *x, *y, *out;
  const char *by[MAX_BY];
  int n_by;
  filter where[MAX_WHERE];
  int n_where;
  filter dashed[MAX_DASHED];
  int n_dashed;
  int raw, no_errors, table;
  label_rule labels[MAX_LABELS], names[MAX_BY];
  int n_labels, n_names;
  const char *format; /* --format, else from -o */
  busca_plot_def def;
} plot_opts;

typedef struct series_key {
  char *values[MAX_BY]; /* raw CSV text of each --by column */
} series_key;

typedef struct point {
  size_t series;
  double x, y;
  size_t order; /* input order, for a stable sort */
} point;

typedef struct dataset {
  series_key *keys;
  size_t n_series, cap_series;
  point *pts;
  size_t n_pts, cap_pts;
  size_t rows_read, rows_kept;
} dataset;

/* One aggregated series, ready to plot or print. */
typedef struct agg_series {
  double *x, *y, *err;
  size_t *count;
  size_t n;
  char *label;
  int dashed;
} agg_series;

static void usage(void) {
  printf(
      "usage: busca plot CSV [CSV...] -x COLUMN -y COLUMN [options] -o FILE.svg|.pdf|.png\n"
      "       busca plot CSV [CSV...] -x COLUMN -y COLUMN [options] --table [-o FILE.csv]\n"
      "\n"
      "Draws line plots from busca's result CSV (the files `busca run` and\n"
      "`busca sweep` write; several files are read as one table, columns found\n"
      "by name in each header). By default the rows of a series that share an x\n"
      "value (the trials of a sweep point) are averaged: the point is their mean\n"
      "and its error bar is the standard error of the mean, s / sqrt(n) with s\n"
      "the sample standard deviation (no bar when n = 1). Empty fields are\n"
      "missing values: a row with an empty x or y is skipped.\n"
      "\n"
      "data:\n"
      "  -x COLUMN          x values (numeric column)\n"
      "  -y COLUMN          y values (numeric column)\n"
      "  --by COLUMN        one series per distinct value; repeat for one series\n"
      "                     per combination (up to %d)\n"
      "  --where COL=VALUE  keep only rows with COL equal to VALUE; numbers match\n"
      "                     when within 1e-5 relative (six significant digits are\n"
      "                     enough) and may be written 10^E (--where alpha=10^-1.9);\n"
      "                     repeat: the same column again means either value,\n"
      "                     different columns must all match\n"
      "  --mean             average over trials, error bars = standard error\n"
      "                     (the default)\n"
      "  --raw              one point per row instead (no averaging, no bars)\n"
      "  --table            print the plotted points as CSV instead of drawing:\n"
      "                     the --by columns, X, Y (the mean), Y_se (its standard\n"
      "                     error, empty when n = 1 or --raw) and n (rows averaged)\n"
      "\n",
      MAX_BY);
  fputs(
      "figure:\n"
      "  -o FILE            output, written whole or not at all (\"-\" is stdout);\n"
      "                     the format follows the extension: .svg, .pdf or .png\n"
      "                     (the CSV with --table, default stdout)\n"
      "  --format F         svg, pdf or png, whatever the extension (default for\n"
      "                     \"-\": svg)\n"
      "  --width W, --height H\n"
      "                     size (default 720 x 480, at least 200 x 150): pixels\n"
      "                     of a PNG, CSS pixels (1/96 in) of an SVG, points of a PDF\n"
      "  --font-size S      base font size in the same units (default 13)\n"
      "  --title TEXT, --xlabel TEXT, --ylabel TEXT\n"
      "                     title and axis labels (default: a description of a\n"
      "                     known busca column, e.g. \"flow q (vehicles/cell/step)\",\n"
      "                     else the column name). Text may use _{sub} and ^{sup}:\n"
      "                     --ylabel \"T_{cap} (steps)\", --title \"f_{B} = 1\"\n"
      "  --logx, --logy     log10 axes with decades (points <= 0 are not drawn)\n"
      "  --xmin X, --xmax X, --ymin Y, --ymax Y\n"
      "                     axis limits (default: from the data)\n"
      "  --no-errors        hide the error bars\n"
      "  --no-markers       lines only; --no-grid: no grid lines\n"
      "  --dashed [COL=]VALUE  draw the series whose --by column COL (default: the\n"
      "                     first --by) equals VALUE dashed, e.g. a baseline;\n"
      "                     repeatable\n"
      "\n",
      stdout);
  fputs(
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
      "                     the part; repeatable\n"
      "\n"
      "exit status: 0 success, 1 the figure or table could not be written, 2 a\n"
      "bad command line or input (a missing file, an unknown column, a value\n"
      "that is not a number, no rows left).\n"
      "\n"
      "examples:\n"
      "  busca plot fd.csv -x density -y flow --by alpha --where bus_fraction=1 -o fd.pdf\n"
      "  busca plot sva.csv -x alpha -y speed --by density_requested --logx -o sva.png\n",
      stdout);
}

/* Small helpers ------------------------------------------------------------ */

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

/* Whole-string number ("0.1", "1e-3", "inf"); 0 for empty or other text. */
static int parse_number(const char *s, double *out) {
  if (!*s) return 0;
  char *end;
  double v = strtod(s, &end);
  if (*end) return 0;
  *out = v;
  return 1;
}

/* A value typed by the user: a number, or 10^E. */
static int parse_user_number(const char *s, double *out) {
  if (!strncmp(s, "10^", 3)) {
    double e;
    if (!parse_number(s + 3, &e) || !isfinite(e)) return 0;
    *out = pow(10.0, e);
    return 1;
  }
  return parse_number(s, out);
}

static int close_to(double a, double b, double tol) {
  if (a == b) return 1;
  if (!isfinite(a) || !isfinite(b)) return 0;
  double scale = fmax(fabs(a), fabs(b));
  return fabs(a - b) <= tol * scale;
}

/* CSV text equals a user's value: numerically when both are numbers. */
static int value_matches(const char *field, const filter *f) {
  double v;
  if (f->numeric && parse_number(field, &v)) return close_to(v, f->num, MATCH_TOL);
  return !strcmp(field, f->value);
}

/* Two CSV texts name the same series value. */
static int same_value(const char *a, const char *b) {
  double u, v;
  if (parse_number(a, &u) && parse_number(b, &v)) return close_to(u, v, GROUP_TOL);
  return !strcmp(a, b);
}

/* Order of series values: numbers numerically, before other text. */
static int compare_values(const char *a, const char *b) {
  double u, v;
  int na = parse_number(a, &u), nb = parse_number(b, &v);
  if (na && nb) return close_to(u, v, GROUP_TOL) ? 0 : (u < v ? -1 : 1);
  if (na != nb) return na ? -1 : 1;
  return strcmp(a, b);
}

/* Command line ------------------------------------------------------------- */

static int parse_filter(const char *opt, const char *text, const char *default_column,
                        filter *f) {
  const char *eq = strchr(text, '=');
  if (!eq && !default_column) {
    cli_error(CMD, "bad value '%s' for %s: allowed is COLUMN=VALUE", text, opt);
    return 0;
  }
  f->column = default_column;
  f->value = text;
  if (eq) {
    if (eq == text) {
      cli_error(CMD, "bad value '%s' for %s: the column name before '=' is empty", text, opt);
      return 0;
    }
    size_t len = (size_t)(eq - text);
    if (len >= sizeof f->name) {
      cli_error(CMD, "bad value '%s' for %s: the column name is longer than %zu characters",
                text, opt, sizeof f->name - 1);
      return 0;
    }
    memcpy(f->name, text, len);
    f->name[len] = '\0';
    f->column = f->name;
    f->value = eq + 1;
  }
  f->numeric = parse_user_number(f->value, &f->num);
  return 1;
}

static int parse_limit(const char *opt, const char *text, double *out) {
  double v;
  if (!parse_number(text, &v) || !isfinite(v)) {
    cli_error(CMD, "bad value '%s' for %s: allowed is a finite number", text, opt);
    return 0;
  }
  *out = v;
  return 1;
}

static int parse_size(const char *opt, const char *text, int64_t min, int *out) {
  int64_t v;
  if (!cli_integer(CMD, opt, text, min, 20000, &v)) return 0;
  *out = (int)v;
  return 1;
}

static int parse_font_size(const char *text, double *out) {
  double v;
  if (!parse_number(text, &v) || !(v >= 4 && v <= 200)) {
    cli_error(CMD, "bad value '%s' for --font-size: allowed is a number in [4, 200]", text);
    return 0;
  }
  *out = v;
  return 1;
}

static int parse_legend(const char *text, busca_plot_def *def) {
  if (busca_plot_legend_parse(text, &def->legend)) return 1;
  cli_error(CMD, "bad value '%s' for --legend: allowed are %s", text, BUSCA_PLOT_LEGEND_NAMES);
  return 0;
}

/* --name COLUMN=TEXT or --label COLUMN=VALUE=TEXT (with_value). */
static int parse_label(const char *opt, const char *text, int with_value, label_rule *r) {
  const char *eq = strchr(text, '=');
  const char *eq2 = eq && with_value ? strchr(eq + 1, '=') : eq;
  if (!eq || !eq2 || eq == text) {
    cli_error(CMD, "bad value '%s' for %s: allowed is %s", text, opt,
              with_value ? "COLUMN=VALUE=TEXT" : "COLUMN=TEXT");
    return 0;
  }
  size_t len = (size_t)(eq2 - text);
  char spec[256];
  if (len >= sizeof spec) {
    cli_error(CMD, "bad value '%s' for %s: longer than %zu characters before the text", text,
              opt, sizeof spec - 1);
    return 0;
  }
  memcpy(spec, text, len);
  spec[len] = '\0';
  if (!with_value) {
    memcpy(r->which.name, spec, len + 1);
    r->which.column = r->which.name;
    r->which.value = "";
  } else if (!parse_filter(opt, spec, NULL, &r->which)) {
    return 0;
  } else {
    /* the value points into spec: keep it in the filter's own storage */
    size_t col = strlen(r->which.name);
    memcpy(r->which.name + col + 1, eq + 1, (size_t)(eq2 - eq - 1));
    r->which.name[col + 1 + (size_t)(eq2 - eq - 1)] = '\0';
    r->which.value = r->which.name + col + 1;
  }
  r->text = eq2 + 1;
  return 1;
}

/* Options that take a value; returns 1 handled, 0 not one of them, -1 error. */
static int parse_valued(int argc, char **argv, int *i, plot_opts *o) {
  static const char *const names[] = {"-x",       "-y",       "--by",     "--where",
                                      "--dashed", "--xlabel", "--ylabel", "--title",
                                      "--xmin",   "--xmax",   "--ymin",   "--ymax",
                                      "--width",  "--height", "-o",       "--output",
                                      "--format", "--legend", "--legend-title",
                                      "--label",  "--name",   "--font-size"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
    int bad = 0;
    const char *v = cli_option(CMD, argc, argv, i, names[k], &bad);
    if (bad) return -1;
    if (!v) continue;
    const char *n = names[k];
    if (!strcmp(n, "-x")) o->x = v;
    else if (!strcmp(n, "-y")) o->y = v;
    else if (!strcmp(n, "-o") || !strcmp(n, "--output")) o->out = v;
    else if (!strcmp(n, "--xlabel")) o->def.x_label = v;
    else if (!strcmp(n, "--ylabel")) o->def.y_label = v;
    else if (!strcmp(n, "--title")) o->def.title = v;
    else if (!strcmp(n, "--legend-title")) o->def.legend_title = v;
    else if (!strcmp(n, "--format")) o->format = v;
    else if (!strcmp(n, "--legend")) return parse_legend(v, &o->def) ? 1 : -1;
    else if (!strcmp(n, "--font-size")) return parse_font_size(v, &o->def.font_size) ? 1 : -1;
    else if (!strcmp(n, "--label") || !strcmp(n, "--name")) {
      int named = !strcmp(n, "--name");
      int *count = named ? &o->n_names : &o->n_labels;
      int cap = named ? MAX_BY : MAX_LABELS;
      if (*count == cap) {
        cli_error(CMD, "too many %s options: allowed are at most %d", n, cap);
        return -1;
      }
      label_rule *r = named ? &o->names[*count] : &o->labels[*count];
      if (!parse_label(n, v, !named, r)) return -1;
      ++*count;
    }
    else if (!strcmp(n, "--xmin")) return parse_limit(n, v, &o->def.x_min) ? 1 : -1;
    else if (!strcmp(n, "--xmax")) return parse_limit(n, v, &o->def.x_max) ? 1 : -1;
    else if (!strcmp(n, "--ymin")) return parse_limit(n, v, &o->def.y_min) ? 1 : -1;
    else if (!strcmp(n, "--ymax")) return parse_limit(n, v, &o->def.y_max) ? 1 : -1;
    else if (!strcmp(n, "--width")) return parse_size(n, v, 200, &o->def.width) ? 1 : -1;
    else if (!strcmp(n, "--height")) return parse_size(n, v, 150, &o->def.height) ? 1 : -1;
    else if (!strcmp(n, "--by")) {
      if (o->n_by == MAX_BY) {
        cli_error(CMD, "too many --by options: allowed are at most %d", MAX_BY);
        return -1;
      }
      o->by[o->n_by++] = v;
    } else if (!strcmp(n, "--where")) {
      if (o->n_where == MAX_WHERE) {
        cli_error(CMD, "too many --where options: allowed are at most %d", MAX_WHERE);
        return -1;
      }
      if (!parse_filter(n, v, NULL, &o->where[o->n_where++])) return -1;
    } else if (!strcmp(n, "--dashed")) {
      if (o->n_dashed == MAX_DASHED) {
        cli_error(CMD, "too many --dashed options: allowed are at most %d", MAX_DASHED);
        return -1;
      }
      /* the default column is fixed after parsing (--by may come later) */
      if (!parse_filter(n, v, "", &o->dashed[o->n_dashed++])) return -1;
    }
    return 1;
  }
  return 0;
}

static int parse_flag(const char *arg, plot_opts *o) {
  if (!strcmp(arg, "--mean")) o->raw = 0;
  else if (!strcmp(arg, "--raw")) o->raw = 1;
  else if (!strcmp(arg, "--no-errors")) o->no_errors = 1;
  else if (!strcmp(arg, "--logx")) o->def.log_x = 1;
  else if (!strcmp(arg, "--logy")) o->def.log_y = 1;
  else if (!strcmp(arg, "--table")) o->table = 1;
  else if (!strcmp(arg, "--no-markers")) o->def.markers = 0;
  else if (!strcmp(arg, "--no-grid")) o->def.grid = 0;
  else return 0;
  return 1;
}

static int check_limits(const plot_opts *o) {
  const busca_plot_def *d = &o->def;
  if (d->x_min >= d->x_max) {
    cli_error(CMD, "bad axis limits: --xmin %g must be below --xmax %g", d->x_min, d->x_max);
    return 0;
  }
  if (d->y_min >= d->y_max) {
    cli_error(CMD, "bad axis limits: --ymin %g must be below --ymax %g", d->y_min, d->y_max);
    return 0;
  }
  if (d->log_x && (d->x_min <= 0 || d->x_max <= 0)) {
    cli_error(CMD, "bad axis limits: --logx needs positive --xmin/--xmax");
    return 0;
  }
  if (d->log_y && (d->y_min <= 0 || d->y_max <= 0)) {
    cli_error(CMD, "bad axis limits: --logy needs positive --ymin/--ymax");
    return 0;
  }
  return 1;
}

/* The figure's format: --format, else the extension of -o ("-": SVG). */
static int check_format(plot_opts *o) {
  if (o->format) {
    if (busca_plot_format_parse(o->format, &o->def.format)) return 1;
    cli_error(CMD, "bad value '%s' for --format: allowed are %s", o->format,
              BUSCA_PLOT_FORMAT_NAMES);
    return 0;
  }
  if (!strcmp(o->out, "-")) {
    o->def.format = BUSCA_PLOT_SVG;
    return 1;
  }
  if (busca_plot_format_of_path(o->out, &o->def.format)) return 1;
  cli_error(CMD, "cannot tell the figure format of '%s': allowed extensions are .svg, .pdf, "
            ".png (or give --format svg|pdf|png)", o->out);
  return 0;
}

static int is_by_column(const plot_opts *o, const char *column) {
  for (int b = 0; b < o->n_by; ++b)
    if (!strcmp(column, o->by[b])) return 1;
  return 0;
}

/* --label and --name name --by columns. */
static int check_label_columns(const plot_opts *o) {
  for (int k = 0; k < o->n_labels + o->n_names; ++k) {
    const label_rule *r = k < o->n_labels ? &o->labels[k] : &o->names[k - o->n_labels];
    if (is_by_column(o, r->which.column)) continue;
    cli_error(CMD, "bad value '%s' for %s: %s is not a --by column%s", r->which.column,
              k < o->n_labels ? "--label" : "--name", r->which.column,
              o->n_by ? "" : " (there is no --by)");
    return 0;
  }
  return 1;
}

static int check_opts(plot_opts *o) {
  if (o->n_inputs == 0) {
    cli_error(CMD, "no input: give a result CSV (see busca plot --help)");
    return 0;
  }
  if (!o->x || !o->y) {
    cli_error(CMD, "missing %s COLUMN: both -x and -y are required", o->x ? "-y" : "-x");
    return 0;
  }
  if (!o->out && !o->table) {
    cli_error(CMD, "no output file: give -o FILE.svg, FILE.pdf or FILE.png (or --table for CSV)");
    return 0;
  }
  if (!o->table && !check_format(o)) return 0;
  if (!check_label_columns(o)) return 0;
  if (o->n_dashed > 0 && o->n_by == 0) {
    cli_error(CMD, "--dashed '%s' needs --by: it picks series by their --by value",
              o->dashed[0].value);
    return 0;
  }
  for (int k = 0; k < o->n_dashed; ++k) {
    filter *f = &o->dashed[k];
    if (!*f->column) f->column = o->by[0];
    int found = 0;
    for (int b = 0; b < o->n_by; ++b) found |= !strcmp(f->column, o->by[b]);
    if (!found) {
      cli_error(CMD, "bad value '%s=%s' for --dashed: the column must be a --by column",
                f->column, f->value);
      return 0;
    }
  }
  return check_limits(o);
}

static int parse(int argc, char **argv, plot_opts *o) {
  for (int i = 1; i < argc; ++i) {
    const char *arg = argv[i];
    if (parse_flag(arg, o)) continue;
    int r = parse_valued(argc, argv, &i, o);
    if (r < 0) return 0;
    if (r > 0) continue;
    if (arg[0] == '-' && arg[1] != '\0') {
      cli_error(CMD, "unknown option '%s' (see busca plot --help)", arg);
      return 0;
    }
    if (o->n_inputs == MAX_INPUTS) {
      cli_error(CMD, "too many input files: allowed are at most %d", MAX_INPUTS);
      return 0;
    }
    o->inputs[o->n_inputs++] = arg;
  }
  return check_opts(o);
}

/* Reading ------------------------------------------------------------------ */

/* Column indices of one file, -1 where absent. */
typedef struct columns {
  int x, y;
  int by[MAX_BY];
  int where[MAX_WHERE];
} columns;

static int find_column(char **names, size_t n, const char *name) {
  for (size_t i = 0; i < n; ++i)
    if (!strcmp(names[i], name)) return (int)i;
  return -1;
}

/* "unknown column 'foo' for -y in a.csv: allowed are model, ... (n)" */
static void unknown_column(const char *name, const char *role, const char *file,
                           char **names, size_t n) {
  size_t len = 0;
  for (size_t i = 0; i < n; ++i) len += strlen(names[i]) + 2;
  char *list = malloc(len + 1);
  if (!list) {
    cli_error(CMD, "unknown column '%s' for %s in %s", name, role, file);
    return;
  }
  list[0] = '\0';
  for (size_t i = 0; i < n; ++i) {
    if (i) strcat(list, ", ");
    strcat(list, names[i]);
  }
  for (char *c = list; *c; ++c)
    if (*c == '\n' || *c == '\r') *c = ' ';
  cli_error(CMD, "unknown column '%s' for %s in %s: allowed are %s", name, role, file, list);
  free(list);
}

static int resolve_columns(const plot_opts *o, const char *file, char **names, size_t n,
                           columns *c) {
  const char *what[2] = {o->x, o->y};
  const char *role[2] = {"-x", "-y"};
  int *slot[2] = {&c->x, &c->y};
  for (int k = 0; k < 2; ++k) {
    *slot[k] = find_column(names, n, what[k]);
    if (*slot[k] < 0) return unknown_column(what[k], role[k], file, names, n), 0;
  }
  for (int k = 0; k < o->n_by; ++k) {
    c->by[k] = find_column(names, n, o->by[k]);
    if (c->by[k] < 0) return unknown_column(o->by[k], "--by", file, names, n), 0;
  }
  for (int k = 0; k < o->n_where; ++k) {
    c->where[k] = find_column(names, n, o->where[k].column);
    if (c->where[k] < 0)
      return unknown_column(o->where[k].column, "--where", file, names, n), 0;
  }
  return 1;
}

/* --where: for each column, any of its values; all columns. */
static int row_passes(const plot_opts *o, const columns *c, const busca_csv_reader *r) {
  for (int k = 0; k < o->n_where; ++k) {
    int any = 0, seen_before = 0;
    for (int j = 0; j < k; ++j) seen_before |= !strcmp(o->where[j].column, o->where[k].column);
    if (seen_before) continue; /* this column was checked with its first filter */
    for (int j = k; j < o->n_where; ++j) {
      if (strcmp(o->where[j].column, o->where[k].column)) continue;
      any |= value_matches(busca_csv_reader_field(r, (size_t)c->where[j]), &o->where[j]);
    }
    if (!any) return 0;
  }
  return 1;
}

static int series_of(dataset *d, const plot_opts *o, const columns *c,
                     const busca_csv_reader *r, size_t *out) {
  for (size_t s = 0; s < d->n_series; ++s) {
    int same = 1;
    for (int k = 0; k < o->n_by && same; ++k)
      same = same_value(d->keys[s].values[k], busca_csv_reader_field(r, (size_t)c->by[k]));
    if (same) return *out = s, 1;
  }
  if (d->n_series == d->cap_series) {
    size_t cap = d->cap_series ? 2 * d->cap_series : 16;
    series_key *k = realloc(d->keys, cap * sizeof *k);
    if (!k) return 0;
    d->keys = k;
    d->cap_series = cap;
  }
  series_key *key = &d->keys[d->n_series];
  memset(key, 0, sizeof *key);
  for (int k = 0; k < o->n_by; ++k) {
    key->values[k] = copy_string(busca_csv_reader_field(r, (size_t)c->by[k]));
    if (!key->values[k]) return 0;
  }
  *out = d->n_series++;
  return 1;
}

static int add_point(dataset *d, size_t series, double x, double y) {
  if (d->n_pts == d->cap_pts) {
    size_t cap = d->cap_pts ? 2 * d->cap_pts : 1024;
    point *p = realloc(d->pts, cap * sizeof *p);
    if (!p) return 0;
    d->pts = p;
    d->cap_pts = cap;
  }
  d->pts[d->n_pts] = (point){series, x, y, d->n_pts};
  d->n_pts++;
  return 1;
}

/* x or y of the current row: 1 number, 0 missing (empty), -1 error. */
static int numeric_field(const busca_csv_reader *r, int col, const char *name,
                         const char *role, double *out) {
  const char *s = busca_csv_reader_field(r, (size_t)col);
  if (!*s) return 0;
  if (parse_number(s, out)) return 1;
  cli_error(CMD, "%s:%d: value '%s' of column '%s' (%s) is not a number: %s needs a numeric column",
            busca_csv_reader_name(r), busca_csv_reader_line(r), s, name, role, role);
  return -1;
}

/* One data row: filter, then store (x, y) in its series. 0 on error. */
static int take_row(dataset *d, const plot_opts *o, const columns *c, busca_csv_reader *r,
                    size_t n_fields) {
  if (busca_csv_reader_field_count(r) != n_fields) {
    cli_error(CMD, "%s:%d: %zu fields, the header has %zu", busca_csv_reader_name(r),
              busca_csv_reader_line(r), busca_csv_reader_field_count(r), n_fields);
    return 0;
  }
  d->rows_read++;
  if (!row_passes(o, c, r)) return 1;
  double x = 0, y = 0;
  int hx = numeric_field(r, c->x, o->x, "-x", &x);
  int hy = numeric_field(r, c->y, o->y, "-y", &y);
  if (hx < 0 || hy < 0) return 0;
  if (!hx || !hy) return 1; /* a missing value */
  size_t s;
  if (!series_of(d, o, c, r, &s) || !add_point(d, s, x, y)) {
    cli_error(CMD, "out of memory reading %s", busca_csv_reader_name(r));
    return 0;
  }
  d->rows_kept++;
  return 1;
}

static void free_names(char **names, size_t n) {
  for (size_t i = 0; i < n; ++i) free(names[i]);
  free(names);
}

/* The header record as owned strings. */
static char **read_header(busca_csv_reader *r, const char *file, size_t *n) {
  int eof = 0;
  busca_diag diag;
  if (busca_csv_reader_next(r, &eof, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return NULL;
  }
  if (eof) {
    cli_error(CMD, "%s: empty file: expected a header line (a busca result CSV)", file);
    return NULL;
  }
  *n = busca_csv_reader_field_count(r);
  char **names = calloc(*n, sizeof *names);
  for (size_t i = 0; names && i < *n; ++i) {
    names[i] = copy_string(busca_csv_reader_field(r, i));
    if (!names[i]) return free_names(names, i), NULL;
  }
  if (!names) cli_error(CMD, "out of memory reading %s", file);
  return names;
}

static int read_file(dataset *d, const plot_opts *o, const char *file) {
  busca_diag diag;
  busca_csv_reader *r = busca_csv_reader_open(file, &diag);
  if (!r) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  size_t n_fields = 0;
  char **names = read_header(r, file, &n_fields);
  columns c;
  int ok = names && resolve_columns(o, file, names, n_fields, &c);
  while (ok) {
    int eof = 0;
    if (busca_csv_reader_next(r, &eof, &diag) != BUSCA_OK) {
      cli_error(CMD, "%s", diag.message);
      ok = 0;
    } else if (eof) {
      break;
    } else {
      ok = take_row(d, o, &c, r, n_fields);
    }
  }
  if (names) free_names(names, n_fields);
  busca_csv_reader_close(r);
  return ok;
}

static void dataset_free(dataset *d) {
  for (size_t s = 0; s < d->n_series; ++s)
    for (int k = 0; k < MAX_BY; ++k) free(d->keys[s].values[k]);
  free(d->keys);
  free(d->pts);
}

/* "no rows left after the filters" with what was asked. */
static void report_empty(const plot_opts *o, const dataset *d) {
  char filters[512] = "";
  size_t used = 0;
  for (int k = 0; k < o->n_where && used < sizeof filters; ++k)
    used += (size_t)snprintf(filters + used, sizeof filters - used, " --where %s=%s",
                             o->where[k].column, o->where[k].value);
  if (d->rows_read == 0)
    cli_error(CMD, "no data rows in the input: nothing to plot");
  else if (o->n_where > 0)
    cli_error(CMD, "no rows left after%s (%zu rows read; missing x/y values skipped)",
              filters, d->rows_read);
  else
    cli_error(CMD, "no rows with both '%s' and '%s' present (%zu rows read)", o->x, o->y,
              d->rows_read);
}

/* Aggregation -------------------------------------------------------------- */

static const plot_opts *sort_opts; /* context of the qsort comparators */
static const dataset *sort_data;

static int compare_keys(size_t a, size_t b) {
  for (int k = 0; k < sort_opts->n_by; ++k) {
    int c = compare_values(sort_data->keys[a].values[k], sort_data->keys[b].values[k]);
    if (c) return c;
  }
  return 0;
}

static int compare_series_index(const void *pa, const void *pb) {
  return compare_keys(*(const size_t *)pa, *(const size_t *)pb);
}

static int compare_points(const void *pa, const void *pb) {
  const point *a = pa, *b = pb;
  if (a->series != b->series) return a->series < b->series ? -1 : 1;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  return a->order < b->order ? -1 : a->order > b->order;
}

static char *series_label(const plot_opts *o, const series_key *key) {
  char buf[1024];
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < o->n_by && used < sizeof buf; ++k) {
    double v;
    const char *s = key->values[k];
    if (parse_number(s, &v))
      used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s=%.6g", k ? ", " : "",
                               o->by[k], v);
    else
      used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s=%s", k ? ", " : "",
                               o->by[k], s);
  }
  return copy_string(buf);
}

static int series_dashed(const plot_opts *o, const series_key *key) {
  for (int j = 0; j < o->n_dashed; ++j)
    for (int k = 0; k < o->n_by; ++k)
      if (!strcmp(o->dashed[j].column, o->by[k]) && value_matches(key->values[k], &o->dashed[j]))
        return 1;
  return 0;
}

/* Mean and standard error of y over pts[0..n), which share x. */
static void mean_se(const point *pts, size_t n, double *mean, double *se) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += pts[i].y;
  double m = sum / (double)n, ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (pts[i].y - m) * (pts[i].y - m);
  *mean = m;
  *se = n > 1 ? sqrt(ss / (double)(n - 1) / (double)n) : NAN;
}

/* Fills one series from its sorted points pts[0..n). */
static int aggregate_one(const plot_opts *o, const point *pts, size_t n, agg_series *out) {
  out->x = malloc(n * sizeof *out->x);
  out->y = malloc(n * sizeof *out->y);
  out->err = malloc(n * sizeof *out->err);
  out->count = malloc(n * sizeof *out->count);
  if (!out->x || !out->y || !out->err || !out->count) return 0;
  size_t m = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    if (!o->raw)
      while (j < n && close_to(pts[j].x, pts[i].x, GROUP_TOL)) ++j;
    out->x[m] = pts[i].x;
    if (o->raw) {
      out->y[m] = pts[i].y;
      out->err[m] = NAN;
    } else {
      mean_se(pts + i, j - i, &out->y[m], &out->err[m]);
    }
    out->count[m] = j - i;
    ++m;
    i = j;
  }
  out->n = m;
  return 1;
}

static void agg_free(agg_series *a, size_t n) {
  for (size_t s = 0; a && s < n; ++s) {
    free(a[s].x);
    free(a[s].y);
    free(a[s].err);
    free(a[s].count);
    free(a[s].label);
  }
  free(a);
}

/* Series in key order; *order[k] is the dataset series of output k. */
static agg_series *aggregate(const plot_opts *o, dataset *d, size_t **order) {
  sort_opts = o;
  sort_data = d;
  qsort(d->pts, d->n_pts, sizeof *d->pts, compare_points);
  size_t *idx = malloc(d->n_series * sizeof *idx);
  size_t *start = calloc(d->n_series + 1, sizeof *start);
  agg_series *a = calloc(d->n_series, sizeof *a);
  int ok = idx && start && a;
  for (size_t s = 0; ok && s < d->n_series; ++s) idx[s] = s;
  if (ok) qsort(idx, d->n_series, sizeof *idx, compare_series_index);
  for (size_t i = 0; ok && i < d->n_pts; ++i) start[d->pts[i].series + 1]++;
  for (size_t s = 0; ok && s < d->n_series; ++s) start[s + 1] += start[s];
  for (size_t k = 0; ok && k < d->n_series; ++k) {
    size_t s = idx[k];
    ok = aggregate_one(o, d->pts + start[s], start[s + 1] - start[s], &a[k]);
    a[k].label = ok ? series_label(o, &d->keys[s]) : NULL;
    a[k].dashed = series_dashed(o, &d->keys[s]);
    ok = ok && a[k].label;
  }
  free(start);
  if (!ok) {
    cli_error(CMD, "out of memory");
    agg_free(a, d->n_series);
    free(idx);
    return NULL;
  }
  *order = idx;
  return a;
}

/* --dashed values must name a series (catches typos). */
static int check_dashed_used(const plot_opts *o, const dataset *d) {
  for (int j = 0; j < o->n_dashed; ++j) {
    int used = 0;
    int col = 0;
    for (int k = 0; k < o->n_by; ++k)
      if (!strcmp(o->dashed[j].column, o->by[k])) col = k;
    for (size_t s = 0; s < d->n_series && !used; ++s)
      used = value_matches(d->keys[s].values[col], &o->dashed[j]);
    if (!used) {
      cli_error(CMD, "bad value '%s' for --dashed: no series has %s=%s", o->dashed[j].value,
                o->dashed[j].column, o->dashed[j].value);
      return 0;
    }
  }
  return 1;
}

/* Output ------------------------------------------------------------------- */


static void put_double(FILE *fp, double v) {
  char buf[BUSCA_CSV_DOUBLE_MAX];
  if (isnan(v)) return; /* a missing value: empty field */
  busca_csv_format_double(v, buf);
  fputs(buf, fp);
}

static void print_table(FILE *fp, const plot_opts *o, const dataset *d, const agg_series *a,
                        const size_t *order) {
  for (int k = 0; k < o->n_by; ++k) {
    busca_csv_put_text(fp, o->by[k]);
    fputc(',', fp);
  }
  busca_csv_put_text(fp, o->x);
  fputc(',', fp);
  busca_csv_put_text(fp, o->y);
  fputc(',', fp);
  busca_csv_put_text(fp, o->y);
  fputs("_se,n\n", fp);
  for (size_t s = 0; s < d->n_series; ++s) {
    for (size_t i = 0; i < a[s].n; ++i) {
      for (int k = 0; k < o->n_by; ++k) {
        busca_csv_put_text(fp, d->keys[order[s]].values[k]);
        fputc(',', fp);
      }
      put_double(fp, a[s].x[i]);
      fputc(',', fp);
      put_double(fp, a[s].y[i]);
      fputc(',', fp);
      put_double(fp, a[s].err[i]);
      fprintf(fp, ",%zu\n", a[s].count[i]);
    }
  }
}

static int write_table(const plot_opts *o, const dataset *d, const agg_series *a,
                       const size_t *order) {
  busca_diag diag;
  busca_atomic *out = busca_atomic_open(o->out ? o->out : "-", &diag);
  if (!out) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  print_table(busca_atomic_file(out), o, d, a, order);
  if (busca_atomic_commit(out, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  return 1;
}

/* Figure --------------------------------------------------------------------- */

/* One --by column's part of a legend entry: its --label, else "symbol =
 * value" (the --name, the column's symbol or its name; an empty name leaves
 * the value alone); nothing for a missing value. */
static void label_part(plot_opts *o, int k, const char *value, char *buf, size_t size) {
  const char *column = o->by[k];
  buf[0] = '\0';
  for (int j = 0; j < o->n_labels; ++j) {
    label_rule *r = &o->labels[j];
    if (strcmp(r->which.column, column) || !value_matches(value, &r->which)) continue;
    r->used = 1;
    snprintf(buf, size, "%s", r->text);
    return;
  }
  if (!*value) return;
  const char *name = cli_label_symbol(column);
  for (int j = 0; j < o->n_names; ++j)
    if (!strcmp(o->names[j].which.column, column)) name = o->names[j].text;
  if (!name) name = column;
  char v[256];
  cli_label_value(column, value, v, sizeof v);
  if (*name)
    snprintf(buf, size, "%s = %s", name, v);
  else
    snprintf(buf, size, "%s", v);
}

/* The legend entry of a series: its parts joined by ", ". */
static char *legend_label(plot_opts *o, const series_key *key) {
  char buf[1024], part[512];
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < o->n_by && used < sizeof buf; ++k) {
    label_part(o, k, key->values[k], part, sizeof part);
    if (!*part) continue;
    used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s", used ? ", " : "", part);
  }
  return copy_string(buf);
}

/* --label values must name a series (catches typos). */
static int check_labels_used(const plot_opts *o) {
  for (int j = 0; j < o->n_labels; ++j) {
    const filter *f = &o->labels[j].which;
    if (o->labels[j].used) continue;
    cli_error(CMD, "bad value '%s=%s=%s' for --label: no series has %s=%s", f->column, f->value,
              o->labels[j].text, f->column, f->value);
    return 0;
  }
  return 1;
}

/* Draws the series; 0 done, 1 the file could not be written, 2 a --label
 * that matches no series. */
static int write_figure(plot_opts *o, const dataset *d, const agg_series *a,
                        const size_t *order) {
  size_t n = d->n_series;
  busca_plot_series *s = calloc(n ? n : 1, sizeof *s);
  char **labels = calloc(n ? n : 1, sizeof *labels);
  int rc = 1;
  if (!s || !labels) {
    cli_error(CMD, "out of memory");
    goto done;
  }
  for (size_t k = 0; k < n; ++k) {
    if (o->n_by && !(labels[k] = legend_label(o, &d->keys[order[k]]))) {
      cli_error(CMD, "out of memory");
      goto done;
    }
    s[k].label = labels[k];
    s[k].n = a[k].n;
    s[k].x = a[k].x;
    s[k].y = a[k].y;
    s[k].err = o->raw || o->no_errors ? NULL : a[k].err;
    s[k].dashed = a[k].dashed;
  }
  if (!check_labels_used(o)) {
    rc = 2;
    goto done;
  }
  busca_plot_def def = o->def;
  if (!def.x_label) def.x_label = cli_label_axis(o->x) ? cli_label_axis(o->x) : o->x;
  if (!def.y_label) def.y_label = cli_label_axis(o->y) ? cli_label_axis(o->y) : o->y;
  busca_diag diag;
  if (busca_plot_write(o->out, &def, s, n, &diag) != BUSCA_OK)
    cli_error(CMD, "%s", diag.message);
  else
    rc = 0;
done:
  for (size_t k = 0; labels && k < n; ++k) free(labels[k]);
  free(labels);
  free(s);
  return rc;
}

int cli_plot_main(int argc, char **argv) {
  for (int i = 1; i < argc; ++i)
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage();
      return 0;
    }
  plot_opts o;
  memset(&o, 0, sizeof o);
  o.def = busca_plot_def_default();
  if (!parse(argc, argv, &o)) return 2;
  dataset d;
  memset(&d, 0, sizeof d);
  int ok = 1;
  for (int k = 0; ok && k < o.n_inputs; ++k) ok = read_file(&d, &o, o.inputs[k]);
  if (ok && d.rows_kept == 0) {
    report_empty(&o, &d);
    ok = 0;
  }
  ok = ok && check_dashed_used(&o, &d);
  size_t *order = NULL;
  agg_series *a = ok ? aggregate(&o, &d, &order) : NULL;
  int rc = 2;
  if (a) rc = o.table ? (write_table(&o, &d, a, order) ? 0 : 1) : write_figure(&o, &d, a, order);
  agg_free(a, d.n_series);
  free(order);
  dataset_free(&d);
  return rc;
}
