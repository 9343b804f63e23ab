/* cli_plot.c - `busca plot`: line plots (SVG, PDF, PNG) from busca's tidy
 * result CSV; how they are drawn is cli_figure's.
 *
 * Pipeline: read every input CSV into one table (src/analysis: columns
 * looked up by name in each file's header, rows filtered by --where, empty
 * x or y skipped), group it into series by the --by columns, each series
 * either averaged per x value (the default: mean and standard error over
 * trials) or one point per row (--raw), sorted by x. Only then is anything
 * written, so a bad column or value never leaves an output behind; the
 * figure and the --table CSV are both written through a temporary file and a
 * rename. Series are sorted by their key values, numbers numerically before
 * strings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_plot.h"
#include "busca_series.h"
#include "cli.h"
#include "cli_figure.h"
#include "cli_table.h"

static const char *const CMD = "plot";

enum { MAX_BY = CLI_MAX_BY, MAX_DASHED = 64 };

typedef struct plot_opts {
  cli_table_opts data; /* inputs, --by, --where, --separator */
  const char *x, *y, *out;
  busca_filter dashed[MAX_DASHED]; /* --dashed [COLUMN=]VALUE */
  int n_dashed;
  int raw, no_errors, table;
  busca_plot_def def;
  cli_figure_opts fig;
} plot_opts;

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
      "  --separator S      field separator of the inputs: auto (default: ',' or ';',\n"
      "                     whichever comes first on each header line; SUMO's\n"
      "                     xml2csv.py writes ';'), one character, or tab\n"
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
      "                     written whole or not at all, \"-\" is stdout\n",
      MAX_BY);
  cli_figure_usage();
  printf(
      "\n"
      "examples:\n"
      "  busca plot fd.csv -x density -y flow --by alpha --where bus_fraction=1 -o fd.pdf\n"
      "  busca plot sva.csv -x alpha -y speed --by density_requested --logx -o sva.png\n"
      "\n"
      "Exit status: 0 success, 1 an input that cannot be read or does not hold what\n"
      "is needed (a value that is not a number, no rows left after the filters) or\n"
      "an output that cannot be written, 2 a bad command line (unknown option, bad\n"
      "value, a column the inputs do not have), 128 + N when stopped by signal N.\n");
}

/* Command line ------------------------------------------------------------- */

static int parse_limit(const char *opt, const char *text, double *out) {
  double v;
  if (!busca_value_parse(text, &v) || !isfinite(v)) {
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
  static const char *const names[] = {"-x",       "-y",       "--dashed", "--xlabel",
                                      "--ylabel", "--title",  "--xmin",   "--xmax",
                                      "--ymin",   "--ymax",   "--width",  "--height",
                                      "-o",       "--output"};
  int shared = cli_table_option(CMD, argc, argv, i, &o->data);
  if (shared) return shared;
  int fig = cli_figure_option(CMD, argc, argv, i, &o->fig, &o->def);
  if (fig) return fig;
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
    else if (!strcmp(n, "--dashed")) {
      if (o->n_dashed == MAX_DASHED) {
        cli_error(CMD, "too many --dashed options: allowed are at most %d", MAX_DASHED);
        return -1;
      }
      /* the default column is fixed after parsing (--by may come later) */
      if (!cli_table_filter(CMD, n, v, "", &o->dashed[o->n_dashed++])) return -1;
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
  const cli_table_opts *data = &o->data;
  if (!cli_table_check_xy(CMD, data, o->x, o->y)) return 0;
  if (!o->out && !o->table) {
    cli_error(CMD, "no output file: give -o FILE.svg, FILE.pdf or FILE.png (or --table for CSV)");
    return 0;
  }
  if (!cli_figure_check(CMD, &o->fig, &o->def, o->table ? NULL : o->out, data->by, data->n_by))
    return 0;
  if (o->n_dashed > 0 && data->n_by == 0) {
    cli_error(CMD, "--dashed '%s' needs --by: it picks series by their --by value",
              o->dashed[0].value);
    return 0;
  }
  for (int k = 0; k < o->n_dashed; ++k) {
    busca_filter *f = &o->dashed[k];
    if (!*f->column) snprintf(f->column, sizeof f->column, "%s", data->by[0]);
    int found = 0;
    for (int b = 0; b < data->n_by; ++b) found |= !strcmp(f->column, data->by[b]);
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
      cli_unknown_option(CMD, arg);
      return 0;
    }
    if (!cli_table_input(CMD, arg, &o->data)) return 0;
  }
  return check_opts(o);
}

/* Reading and aggregation (src/analysis) --------------------------------- */

static char *series_label(plot_opts *o, const busca_series *se) {
  return cli_figure_label(&o->fig, o->data.by, se->keys, o->data.n_by);
}

static int series_dashed(const plot_opts *o, const busca_series *se) {
  for (int j = 0; j < o->n_dashed; ++j)
    for (int k = 0; k < o->data.n_by; ++k)
      if (!strcmp(o->dashed[j].column, o->data.by[k]) &&
          busca_filter_matches(&o->dashed[j], se->keys[k]))
        return 1;
  return 0;
}

/* One series' points as arrays. */
static int aggregate_one(const busca_series *se, agg_series *out) {
  size_t n = se->n_points;
  out->x = malloc((n ? n : 1) * sizeof *out->x);
  out->y = malloc((n ? n : 1) * sizeof *out->y);
  out->err = malloc((n ? n : 1) * sizeof *out->err);
  out->count = malloc((n ? n : 1) * sizeof *out->count);
  if (!out->x || !out->y || !out->err || !out->count) return 0;
  for (size_t i = 0; i < n; ++i) {
    const busca_point *p = &se->points[i];
    out->x[i] = p->x;
    out->y[i] = p->mean;
    out->err[i] = p->se;
    out->count[i] = p->n;
  }
  out->n = n;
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

/* The series of the set, in its (key) order. */
static agg_series *aggregate(plot_opts *o, const busca_series_set *set) {
  agg_series *a = calloc(set->count ? set->count : 1, sizeof *a);
  int ok = a != NULL;
  for (size_t k = 0; ok && k < set->count; ++k) {
    ok = aggregate_one(&set->series[k], &a[k]);
    a[k].label = ok ? series_label(o, &set->series[k]) : NULL;
    a[k].dashed = series_dashed(o, &set->series[k]);
    ok = ok && a[k].label;
  }
  if (!ok) {
    cli_error(CMD, "out of memory");
    agg_free(a, set->count);
    return NULL;
  }
  return a;
}

/* --dashed values must name a series (catches typos). */
static int check_dashed_used(const plot_opts *o, const busca_series_set *set) {
  for (int j = 0; j < o->n_dashed; ++j) {
    int used = 0;
    int col = 0;
    for (int k = 0; k < o->data.n_by; ++k)
      if (!strcmp(o->dashed[j].column, o->data.by[k])) col = k;
    for (size_t s = 0; s < set->count && !used; ++s)
      used = busca_filter_matches(&o->dashed[j], set->series[s].keys[col]);
    if (!used) {
      cli_error(CMD, "bad value '%s' for --dashed: no series has %s=%s", o->dashed[j].value,
                o->dashed[j].column, o->dashed[j].value);
      return 0;
    }
  }
  return 1;
}

/* Output ------------------------------------------------------------------- */

static void print_table(FILE *fp, const plot_opts *o, const busca_series_set *set,
                        const agg_series *a) {
  cli_table_put_by_names(fp, &o->data);
  busca_csv_put_text(fp, o->x);
  fputc(',', fp);
  busca_csv_put_text(fp, o->y);
  fputc(',', fp);
  busca_csv_put_text(fp, o->y);
  fputs("_se,n\n", fp);
  for (size_t s = 0; s < set->count; ++s) {
    for (size_t i = 0; i < a[s].n; ++i) {
      cli_table_put_keys(fp, &o->data, &set->series[s]);
      cli_table_put_exact(fp, a[s].x[i]);
      fputc(',', fp);
      cli_table_put_exact(fp, a[s].y[i]);
      fputc(',', fp);
      cli_table_put_exact(fp, a[s].err[i]);
      fprintf(fp, ",%zu\n", a[s].count[i]);
    }
  }
}

static int write_table(const plot_opts *o, const busca_series_set *set, const agg_series *a) {
  busca_diag diag;
  busca_atomic *out = busca_atomic_open(o->out ? o->out : "-", &diag);
  if (!out) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  print_table(busca_atomic_file(out), o, set, a);
  if (busca_atomic_commit(out, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  return 1;
}

/* 1 written, 0 failed, -1 a --label that matches no series. */
static int write_svg(const plot_opts *o, const agg_series *a, size_t n) {
  if (!cli_figure_labels_used(CMD, &o->fig)) return -1;
  busca_plot_series *s = calloc(n ? n : 1, sizeof *s);
  if (!s) {
    cli_error(CMD, "out of memory");
    return 0;
  }
  for (size_t k = 0; k < n; ++k) {
    s[k].label = o->data.n_by ? a[k].label : NULL;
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
  int rc = 1;
  busca_table *t = NULL;
  busca_series_set set;
  cli_series_request req = {.x = o.x, .y = o.y, .raw = o.raw};
  int ok = cli_table_series(CMD, &o.data, &req, &t, &set, &rc);
  if (ok && !check_dashed_used(&o, &set)) rc = 2, ok = 0;
  agg_series *a = ok ? aggregate(&o, &set) : NULL;
  if (a && o.table) rc = write_table(&o, &set, a) ? 0 : 1;
  if (a && !o.table) {
    int w = write_svg(&o, a, set.count);
    rc = w > 0 ? 0 : w < 0 ? 2 : 1;
  }
  agg_free(a, set.count);
  busca_series_set_free(&set);
  busca_table_destroy(t);
  return rc;
}
