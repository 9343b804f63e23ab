/* cli_plot.c - `busca plot`: line plots (SVG, PDF, PNG) from busca's tidy
 * result CSV; how they are drawn is cli_figure's.
 *
 * Pipeline: read every input CSV whole (columns looked up by name in each
 * file's header), keep the rows that pass the --where filters, split them
 * into series by the --by columns, then per series either average the rows
 * that share an x value (the default: mean and standard error over trials)
 * or keep every row (--raw), sorted by x. Only then is anything written, so
 * a bad column or value never leaves an output behind; the SVG and the
 * --table CSV are both written through a temporary file and a rename.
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
#include "cli_figure.h"

static const char *const CMD = "plot";

enum { MAX_BY = 8, MAX_WHERE = 64, MAX_DASHED = 64, MAX_INPUTS = 64 };

/* Relative tolerances: grouping x values (the same grid value written by
 * the same program), and matching --where / --dashed values typed by a
 * user (a value rounded to six significant digits is off by up to 5e-6). */
#define GROUP_TOL 1e-9
#define MATCH_TOL 1e-5

typedef struct filter {
  const char *column; /* --where COLUMN=VALUE, or --dashed [COLUMN=]VALUE */
  char name[128];     /* storage of a column given before '=' */
  const char *value;
  int numeric;        /* value parsed as a number */
  double num;
} filter;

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
  busca_plot_def def;
  cli_figure_opts fig;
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
      "  -x COLUMN          x values (numeric column)\n"
      "  -y COLUMN          y values (numeric column)\n"
      "  --by COLUMN        one series per distinct value (legend: see below);\n"
      "                     repeat for one series per combination (up to %d)\n"
      "  --where COL=VALUE  keep only rows with COL equal to VALUE; numbers match\n"
      "                     when within 1e-5 relative (six significant digits are\n"
      "                     enough) and may be written 10^E (--where alpha=10^-1.9);\n"
      "                     repeat: the same column again means either value,\n"
      "                     different columns must all match\n"
      "  --mean             average over trials, error bars = standard error\n"
      "                     (the default)\n"
      "  --raw              one point per row instead (no averaging, no bars)\n"
      "  --no-errors        hide the error bars\n"
      "  --dashed [COL=]VALUE  draw the series whose --by column COL (default: the\n"
      "                     first --by) equals VALUE dashed, e.g. a baseline;\n"
      "                     repeatable\n"
      "  --logx, --logy     log10 axes (points <= 0 are not drawn)\n"
      "  --xlabel TEXT, --ylabel TEXT, --title TEXT\n"
      "                     axis labels and title\n"
      "  --xmin X, --xmax X, --ymin Y, --ymax Y\n"
      "                     axis limits (default: from the data)\n"
      "  --width W, --height H\n"
      "                     size (default 720 x 480; at least 200 x 150)\n"
      "  --table            print the plotted points as CSV instead of drawing:\n"
      "                     the --by columns, X, Y (the mean), Y_se (its standard\n"
      "                     error, empty when n = 1 or --raw) and n (rows averaged)\n"
      "  -o FILE            output (a figure; the CSV with --table, default stdout);\n"
      "                     written whole or not at all, \"-\" is stdout\n"
      "\n"
      "examples:\n"
      "  busca plot fd.csv -x density -y flow --by alpha --where bus_fraction=1 -o fd.pdf\n"
      "  busca plot sva.csv -x alpha -y speed --by density_requested --logx -o sva.png\n",
      MAX_BY);
  cli_figure_usage();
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

/* Options that take a value; returns 1 handled, 0 not one of them, -1 error. */
static int parse_valued(int argc, char **argv, int *i, plot_opts *o) {
  int fig = cli_figure_option(CMD, argc, argv, i, &o->fig, &o->def);
  if (fig) return fig;
  static const char *const names[] = {"-x",       "-y",       "--by",     "--where",
                                      "--dashed", "--xlabel", "--ylabel", "--title",
                                      "--xmin",   "--xmax",   "--ymin",   "--ymax",
                                      "--width",  "--height", "-o",       "--output"};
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
  if (!cli_figure_check(CMD, &o->fig, &o->def, o->table ? NULL : o->out, o->by, o->n_by))
    return 0;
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

/* --label values match as --where values do. */
static int label_matches(const char *field, const char *value) {
  filter f;
  memset(&f, 0, sizeof f);
  f.value = value;
  f.numeric = parse_user_number(value, &f.num);
  return value_matches(field, &f);
}

static char *series_label(plot_opts *o, const series_key *key) {
  return cli_figure_label(&o->fig, o->by, key->values, o->n_by, label_matches);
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
static agg_series *aggregate(plot_opts *o, dataset *d, size_t **order) {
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

static int write_svg(const plot_opts *o, const agg_series *a, size_t n) {
  if (!cli_figure_labels_used(CMD, &o->fig)) return -1;
  busca_plot_series *s = calloc(n ? n : 1, sizeof *s);
  if (!s) {
    cli_error(CMD, "out of memory");
    return 0;
  }
  for (size_t k = 0; k < n; ++k) {
    s[k].label = o->n_by ? a[k].label : NULL;
    s[k].n = a[k].n;
    s[k].x = a[k].x;
    s[k].y = a[k].y;
    s[k].err = o->raw || o->no_errors ? NULL : a[k].err;
    s[k].dashed = a[k].dashed;
  }
  busca_plot_def def = o->def;
  if (!def.x_label) def.x_label = cli_figure_axis_label(o->x);
  if (!def.y_label) def.y_label = cli_figure_axis_label(o->y);
  busca_diag diag;
  busca_status st = busca_plot_write(o->out, &def, s, n, &diag);
  free(s);
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  return 1;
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
  if (a && o.table) rc = write_table(&o, &d, a, order) ? 0 : 1;
  if (a && !o.table) {
    int w = write_svg(&o, a, d.n_series); /* 1 written, 0 failed, -1 a bad --label */
    rc = w > 0 ? 0 : w < 0 ? 2 : 1;
  }
  agg_free(a, d.n_series);
  free(order);
  dataset_free(&d);
  return rc;
}
