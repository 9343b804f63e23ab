/* cli_analyze.c - `busca analyze crossover` and `busca analyze fit`: the
 * paper's derived numbers (alpha*, rho*, T_cap vs c, log10 alpha* vs rho)
 * from result CSVs, one output row per --by group.
 *
 * Pipeline: the inputs are read into one table (src/analysis; columns by
 * name per file, --where filters, empty x or y skipped), grouped by --by;
 * every group is analysed before anything is written, so an error leaves
 * no output behind; the CSV is written through busca_atomic. Groups are
 * ordered by key (numbers numerically, before text). Measured numbers are
 * written with at most 10 significant digits, counts as integers, missing
 * values empty. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_crossover.h"
#include "busca_csv.h"
#include "busca_fit.h"
#include "busca_series.h"
#include "cli.h"
#include "cli_table.h"

static const char *const CMD = "analyze";

typedef enum analyze_kind { ANALYZE_CROSSOVER, ANALYZE_FIT } analyze_kind;

typedef struct analyze_opts {
  analyze_kind kind;
  cli_table_opts data; /* inputs, --by, --where, --separator */
  const char *x, *y, *out;
  const char *trial; /* trial column: "trial" unless --trial-column */
  int trial_given;
  busca_crossover_def cross;
  int log10_x, log10_y, means;
  double level;
  int x_range;
  double x_min, x_max; /* --xmin, --xmax */
} analyze_opts;

static void usage(void) {
  printf(
      "usage: busca analyze crossover CSV [CSV...] -x COLUMN -y COLUMN [options] [-o FILE]\n"
      "       busca analyze fit CSV [CSV...] -x COLUMN -y COLUMN [options] [-o FILE]\n"
      "\n"
      "Derived numbers from result CSVs (busca's, SUMO's via xml2csv.py, any CSV with\n"
      "the named columns; several files are read as one table). One CSV row per\n"
      "--by group, to -o FILE or stdout.\n"
      "\n"
      "crossover: x* where y(x) drops (or jumps) between two plateaus, e.g. alpha*\n"
      "(-x alpha -y speed --by density_requested) or rho* (-x density -y speed\n"
      "--by alpha), in the units of x, with a bootstrap interval over trials.\n"
      "  --rule midpoint   (default) on the mean of y per x: the steepest step\n"
      "                    between neighbouring x, grown over the neighbouring steps\n"
      "                    that go the same way by at least 1/4 of it (or by that\n"
      "                    over two steps); the plateaus are the medians of the 3\n"
      "                    means ending at the first x and starting at the last x of\n"
      "                    that transition; x* is where the means cross halfway\n"
      "                    between the plateaus, interpolated in log10 x on a\n"
      "                    log-spaced axis. No x* (status) when the plateaus differ\n"
      "                    by less than --min-change (small_change), or the\n"
      "                    transition touches the first or last x (at_start, at_end)\n"
      "  --rule authors    Dailisan & Lim's procedure: on the MEDIAN of y per x, the\n"
      "                    x of the largest |numpy.gradient| (central differences,\n"
      "                    one-sided at the ends, per grid step) if it exceeds\n"
      "                    --threshold, else none (below_threshold); x* is a grid\n"
      "                    value (their grid: geomspace(1e-4, 1, 49))\n"
      "  --min-change D    midpoint: least |after - before|, absolute, or a fraction\n"
      "                    of the larger plateau when written with %% (default 5%%)\n"
      "  --threshold D     authors: least |gradient| per grid step (default 0.06)\n"
      "  --x-scale auto|log|linear\n"
      "                    interpolation axis (auto: log when every x > 0 and the\n"
      "                    steps of log10 x are more even than those of x)\n"
      "  --boot N          bootstrap replicates (default 1000; 0: no interval): each\n"
      "                    resamples the trials of every x with replacement and\n"
      "                    applies the rule again; when every x has the same trial\n"
      "                    labels once each, whole trials are drawn (the same draw\n"
      "                    at every x: busca's trial k shares its random stream over\n"
      "                    a sweep), otherwise each x on its own\n"
      "  --seed S          seed of the replicates (default 1); the result is the same\n"
      "                    for a given seed\n"
      "  --trial-column C  the trial label column (default: trial, if present)\n"
      "  --level P         interval coverage (default 0.95: the 2.5 %% and 97.5 %%\n"
      "                    quantiles of the replicates that found an x*)\n"
      "  columns: the --by keys, x, y, x_star, x_star_lo, x_star_hi, trials (fewest\n"
      "  rows at one x), points (x values), rule, status, plateau_before,\n"
      "  plateau_after, change (after - before; authors: the largest gradient),\n"
      "  scale, boot, boot_found, resample (trials or rows)\n"
      "\n"
      "fit: the least-squares line y = intercept + slope x per group, with standard\n"
      "errors and Student-t intervals, e.g. T_cap vs c (-x capacity -y t_cap) or\n"
      "log10 alpha* vs rho from a crossover output (-x density_requested -y x_star\n"
      "--log10-y; the paper's \"alpha* ~ exp(rho + c)\": ln alpha* = ln(10) times it).\n"
      "  --log10-x, --log10-y  fit log10 of x or y (values must be > 0)\n"
      "  --means           fit the mean of y at each distinct x instead of every row\n"
      "                    (the logarithm is taken of the mean)\n"
      "  --level P         interval coverage (default 0.95)\n"
      "  columns: the --by keys, x, y (names, log10(...) when taken), n, slope,\n"
      "  slope_se, slope_lo, slope_hi, intercept, intercept_se, intercept_lo,\n"
      "  intercept_hi, r2, s (residual standard deviation), level, data (rows or\n"
      "  means)\n"
      "\n"
      "common options:\n"
      "  -x COLUMN, -y COLUMN  numeric columns; a row with either empty is skipped\n"
      "  --xmin X, --xmax X use only rows with X_MIN <= x <= X_MAX (10^E allowed)\n");
  cli_table_print_help();
  printf(
      "  -o FILE            output CSV (default stdout); written whole or not at all\n"
      "\n"
      "examples:\n"
      "  busca analyze crossover sva.csv -x alpha -y speed --by density_requested\n"
      "  busca analyze crossover sva.csv -x alpha -y speed --by density_requested \\\n"
      "     --rule authors --where density_requested=0.4\n"
      "  busca analyze crossover fd.csv -x density -y speed --by alpha --where bus_fraction=1\n"
      "  busca analyze fit cap.csv -x capacity -y t_cap --by alpha --by density_requested\n"
      "  busca analyze crossover crit.csv -x alpha -y speed --by bus_fraction \\\n"
      "     --by density_requested -o star.csv\n"
      "  busca analyze fit star.csv -x density_requested -y x_star --log10-y \\\n"
      "     --by bus_fraction --xmin 0.12 --xmax 0.56\n"
      "\n"
      "Exit status: 0 success, 1 an input that cannot be read or does not hold what is\n"
      "needed (a value that is not a number, no rows left, too few points) or an\n"
      "output that cannot be written, 2 a bad command line (unknown option, bad\n"
      "value, a column the inputs do not have), 128 + N when stopped by signal N.\n");
}

/* Command line ------------------------------------------------------------- */

static int parse_fraction(const char *opt, const char *text, double *out) {
  double v;
  if (!busca_value_parse(text, &v) || !(v > 0 && v < 1)) {
    cli_error(CMD, "bad value '%s' for %s: allowed is a number between 0 and 1", text, opt);
    return 0;
  }
  *out = v;
  return 1;
}

static int parse_nonnegative(const char *opt, const char *text, double *out) {
  double v;
  if (!busca_value_parse(text, &v) || !(v >= 0) || !isfinite(v)) {
    cli_error(CMD, "bad value '%s' for %s: allowed is a finite number >= 0", text, opt);
    return 0;
  }
  *out = v;
  return 1;
}

static int parse_bound(const char *opt, const char *text, double *out, analyze_opts *o) {
  double v;
  if (!busca_value_parse_user(text, &v) || isnan(v)) {
    cli_error(CMD, "bad value '%s' for %s: allowed is a number (or 10^E)", text, opt);
    return 0;
  }
  *out = v;
  o->x_range = 1;
  return 1;
}

/* "0.05" (absolute) or "5%" (of the larger plateau). */
static int parse_min_change(const char *text, busca_crossover_def *def) {
  char buf[64];
  size_t n = strlen(text);
  int relative = n > 0 && text[n - 1] == '%';
  if (n >= sizeof buf) n = sizeof buf - 1;
  memcpy(buf, text, n);
  buf[relative ? n - 1 : n] = '\0';
  double v;
  if (!busca_value_parse(buf, &v) || !(v >= 0) || !isfinite(v) || (relative && v > 100)) {
    cli_error(CMD, "bad value '%s' for --min-change: allowed is a number >= 0 (absolute) or "
                   "a percentage such as 5%%", text);
    return 0;
  }
  def->min_change = relative ? v / 100 : v;
  def->min_change_relative = relative;
  return 1;
}

static int parse_choice(const char *opt, const char *v, const char *const *names, int n,
                        const char *allowed, int *out) {
  for (int k = 0; k < n; ++k)
    if (!strcmp(v, names[k])) return *out = k, 1;
  cli_error(CMD, "bad value '%s' for %s: allowed are %s", v, opt, allowed);
  return 0;
}

static int parse_crossover_option(const char *n, const char *v, analyze_opts *o) {
  busca_crossover_def *c = &o->cross;
  int k;
  int64_t i;
  if (!strcmp(n, "--rule")) {
    static const char *const rules[] = {"midpoint", "authors"};
    if (!parse_choice(n, v, rules, 2, "midpoint, authors", &k)) return 0;
    c->rule = k ? BUSCA_CROSSOVER_AUTHORS : BUSCA_CROSSOVER_MIDPOINT;
  } else if (!strcmp(n, "--x-scale")) {
    static const char *const scales[] = {"auto", "linear", "log"};
    if (!parse_choice(n, v, scales, 3, "auto, linear, log", &k)) return 0;
    c->scale = (busca_scale)k;
  } else if (!strcmp(n, "--boot")) {
    if (!cli_integer(CMD, n, v, 0, 1000000, &i)) return 0;
    c->boot = (int)i;
  } else if (!strcmp(n, "--seed")) {
    if (!cli_integer(CMD, n, v, 0, INT64_MAX, &i)) return 0;
    c->seed = (uint64_t)i;
  } else if (!strcmp(n, "--min-change")) {
    return parse_min_change(v, c);
  } else if (!strcmp(n, "--threshold")) {
    return parse_nonnegative(n, v, &c->threshold);
  } else if (!strcmp(n, "--trial-column")) {
    o->trial = v;
    o->trial_given = 1;
  }
  return 1;
}

/* Options that take a value; 1 handled, 0 not one of them, -1 error. */
static int parse_valued(int argc, char **argv, int *i, analyze_opts *o) {
  static const char *const common[] = {"-x", "-y", "-o", "--output", "--level", "--xmin",
                                       "--xmax"};
  static const char *const crossover[] = {"--rule",       "--x-scale",   "--boot",
                                          "--seed",       "--min-change", "--threshold",
                                          "--trial-column"};
  int shared = cli_table_option(CMD, argc, argv, i, &o->data);
  if (shared) return shared;
  int bad = 0;
  for (size_t k = 0; k < sizeof common / sizeof common[0]; ++k) {
    const char *v = cli_option(CMD, argc, argv, i, common[k], &bad);
    if (bad) return -1;
    if (!v) continue;
    if (!strcmp(common[k], "-x")) o->x = v;
    else if (!strcmp(common[k], "-y")) o->y = v;
    else if (!strcmp(common[k], "--level")) return parse_fraction(common[k], v, &o->level) ? 1 : -1;
    else if (!strcmp(common[k], "--xmin")) return parse_bound(common[k], v, &o->x_min, o) ? 1 : -1;
    else if (!strcmp(common[k], "--xmax")) return parse_bound(common[k], v, &o->x_max, o) ? 1 : -1;
    else o->out = v;
    return 1;
  }
  for (size_t k = 0; o->kind == ANALYZE_CROSSOVER && k < sizeof crossover / sizeof crossover[0];
       ++k) {
    const char *v = cli_option(CMD, argc, argv, i, crossover[k], &bad);
    if (bad) return -1;
    if (v) return parse_crossover_option(crossover[k], v, o) ? 1 : -1;
  }
  return 0;
}

static int parse_flag(const char *arg, analyze_opts *o) {
  if (o->kind != ANALYZE_FIT) return 0;
  if (!strcmp(arg, "--log10-x")) o->log10_x = 1;
  else if (!strcmp(arg, "--log10-y")) o->log10_y = 1;
  else if (!strcmp(arg, "--means")) o->means = 1;
  else return 0;
  return 1;
}

static int parse(int argc, char **argv, analyze_opts *o) {
  const char *sub = o->kind == ANALYZE_FIT ? "fit" : "crossover";
  for (int i = 2; i < argc; ++i) {
    const char *arg = argv[i];
    if (parse_flag(arg, o)) continue;
    int r = parse_valued(argc, argv, &i, o);
    if (r < 0) return 0;
    if (r > 0) continue;
    if (arg[0] == '-' && arg[1] != '\0') {
      const char *hint = cli_suggest_flag(CMD, arg);
      cli_error(CMD, "unknown option '%s' for %s%s%s%s (see busca analyze --help)", arg, sub,
                hint ? ": did you mean " : "", hint ? hint : "", hint ? "?" : "");
      return 0;
    }
    if (!cli_table_input(CMD, arg, &o->data)) return 0;
  }
  if (!cli_table_check_xy(CMD, &o->data, o->x, o->y)) return 0;
  if (o->x_range && !(o->x_min <= o->x_max)) {
    cli_error(CMD, "bad x range: --xmin %g must not be above --xmax %g", o->x_min, o->x_max);
    return 0;
  }
  o->cross.level = o->level;
  return 1;
}

/* Output ------------------------------------------------------------------- */

/* A measured value: at most 10 significant digits, no trailing zeros, -0 as
 * 0, NaN as an empty field. */
static void put_measured(FILE *fp, double v) {
  if (isnan(v)) return;
  if (v == 0) v = 0; /* -0 */
  fprintf(fp, "%.10g", v);
}

/* "density_requested=0.4, model=ca: " for messages; "" without --by. */
static void group_name(const analyze_opts *o, const busca_series *s, char *buf, size_t size) {
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < o->data.n_by && used < size; ++k)
    used += (size_t)snprintf(buf + used, size - used, "%s%s=%s", k ? ", " : "", o->data.by[k],
                             s->keys[k]);
  if (o->data.n_by && used < size) snprintf(buf + used, size - used, ": ");
}

/* Crossover ---------------------------------------------------------------- */

static void crossover_header(FILE *fp, const analyze_opts *o) {
  cli_table_put_by_names(fp, &o->data);
  fputs("x,y,x_star,x_star_lo,x_star_hi,trials,points,rule,status,plateau_before,"
        "plateau_after,change,scale,boot,boot_found,resample\n", fp);
}

static void crossover_row(FILE *fp, const analyze_opts *o, const busca_series *s,
                          const busca_crossover_result *r) {
  cli_table_put_keys(fp, &o->data, s);
  busca_csv_put_text(fp, o->x);
  fputc(',', fp);
  busca_csv_put_text(fp, o->y);
  fputc(',', fp);
  double v[] = {r->estimate.x_star, r->x_lo, r->x_hi};
  for (int k = 0; k < 3; ++k) {
    put_measured(fp, v[k]);
    fputc(',', fp);
  }
  fprintf(fp, "%zu,%zu,%s,%s,", r->trials, r->points, busca_crossover_rule_str(o->cross.rule),
          busca_crossover_status_str(r->estimate.status));
  double w[] = {r->estimate.before, r->estimate.after, r->estimate.change};
  for (int k = 0; k < 3; ++k) {
    put_measured(fp, w[k]);
    fputc(',', fp);
  }
  fprintf(fp, "%s,%d,%d,%s\n", r->log_scale ? "log" : "linear", r->boot, r->boot_found,
          r->boot == 0 ? "" : r->paired ? "trials" : "rows");
}

static int run_crossover(const analyze_opts *o, const busca_series_set *set, FILE *fp) {
  busca_crossover_result *res = calloc(set->count ? set->count : 1, sizeof *res);
  if (!res) {
    cli_error(CMD, "out of memory");
    return 0;
  }
  for (size_t k = 0; k < set->count; ++k) {
    const busca_series *s = &set->series[k];
    busca_diag d;
    if (busca_crossover_find(s, &o->cross, busca_series_hash(s, set->n_by), &res[k], &d) !=
        BUSCA_OK) {
      char g[512];
      group_name(o, s, g, sizeof g);
      cli_error(CMD, "%s%s vs %s: %s", g, o->y, o->x, d.message);
      free(res);
      return 0;
    }
  }
  crossover_header(fp, o);
  for (size_t k = 0; k < set->count; ++k) crossover_row(fp, o, &set->series[k], &res[k]);
  free(res);
  return 1;
}

/* Fit ---------------------------------------------------------------------- */

typedef struct fit_group {
  double *x, *y;
  size_t n;
  busca_fit_result fit;
} fit_group;

/* log10 of a value that must be > 0; 0 after reporting. */
static int take_log(const analyze_opts *o, const busca_table *t, const busca_series *s,
                    const char *name, const busca_point *p, size_t row, int is_mean, double *v) {
  if (*v > 0 && isfinite(*v)) {
    *v = log10(*v);
    return 1;
  }
  char g[512];
  group_name(o, s, g, sizeof g);
  if (is_mean)
    cli_error(CMD, "%smean %s %.10g at %s = %.10g: --log10 needs values > 0", g, name, *v,
              o->x, p->x);
  else
    cli_error(CMD, "%s:%d: %s %.10g: --log10 needs values > 0", busca_table_row_file(t, row),
              busca_table_row_line(t, row), name, *v);
  return 0;
}

static int fit_points(const analyze_opts *o, const busca_table *t, const busca_series *s,
                      fit_group *g) {
  size_t n = o->means ? s->n_points : s->rows;
  g->x = malloc((n ? n : 1) * sizeof *g->x);
  g->y = malloc((n ? n : 1) * sizeof *g->y);
  if (!g->x || !g->y) {
    cli_error(CMD, "out of memory");
    return 0;
  }
  g->n = 0;
  for (size_t i = 0; i < s->n_points; ++i) {
    const busca_point *p = &s->points[i];
    for (size_t j = 0; j < (o->means ? 1 : p->n); ++j) {
      double x = p->x, y = o->means ? p->mean : p->y[j];
      if (!o->means) x = busca_table_value(t, p->rows[j], 0);
      size_t row = p->rows[j];
      if (o->log10_x && !take_log(o, t, s, o->x, p, row, 0, &x)) return 0;
      if (o->log10_y && !take_log(o, t, s, o->y, p, row, o->means, &y)) return 0;
      g->x[g->n] = x;
      g->y[g->n] = y;
      g->n++;
    }
  }
  return 1;
}

static void fit_header(FILE *fp, const analyze_opts *o) {
  cli_table_put_by_names(fp, &o->data);
  fputs("x,y,n,slope,slope_se,slope_lo,slope_hi,intercept,intercept_se,intercept_lo,"
        "intercept_hi,r2,s,level,data\n", fp);
}

static void put_name(FILE *fp, const char *name, int log) {
  char buf[512];
  snprintf(buf, sizeof buf, log ? "log10(%s)" : "%s", name);
  busca_csv_put_text(fp, buf);
}

static void fit_row(FILE *fp, const analyze_opts *o, const busca_series *s,
                    const busca_fit_result *f) {
  cli_table_put_keys(fp, &o->data, s);
  put_name(fp, o->x, o->log10_x);
  fputc(',', fp);
  put_name(fp, o->y, o->log10_y);
  fprintf(fp, ",%zu,", f->n);
  double v[] = {f->slope,        f->slope_se,     f->slope_lo, f->slope_hi,
                f->intercept,    f->intercept_se, f->intercept_lo,
                f->intercept_hi, f->r2,           f->s};
  for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) {
    put_measured(fp, v[k]);
    fputc(',', fp);
  }
  cli_table_put_exact(fp, o->level);
  fprintf(fp, ",%s\n", o->means ? "means" : "rows");
}

static int run_fit(const analyze_opts *o, const busca_table *t, const busca_series_set *set,
                   FILE *fp) {
  fit_group *g = calloc(set->count ? set->count : 1, sizeof *g);
  int ok = g != NULL;
  if (!ok) cli_error(CMD, "out of memory");
  for (size_t k = 0; ok && k < set->count; ++k) {
    const busca_series *s = &set->series[k];
    ok = fit_points(o, t, s, &g[k]);
    busca_diag d;
    if (ok && busca_fit_line(g[k].x, g[k].y, g[k].n, o->level, &g[k].fit, &d) != BUSCA_OK) {
      char name[512];
      group_name(o, s, name, sizeof name);
      cli_error(CMD, "%s%s vs %s: %s", name, o->y, o->x, d.message);
      ok = 0;
    }
  }
  if (ok) {
    fit_header(fp, o);
    for (size_t k = 0; k < set->count; ++k) fit_row(fp, o, &set->series[k], &g[k].fit);
  }
  for (size_t k = 0; g && k < set->count; ++k) {
    free(g[k].x);
    free(g[k].y);
  }
  free(g);
  return ok;
}

/* Main --------------------------------------------------------------------- */

static int analyze(const analyze_opts *o, const busca_table *t, const busca_series_set *set) {
  busca_diag d;
  busca_atomic *out = busca_atomic_open(o->out ? o->out : "-", &d);
  if (!out) {
    cli_error(CMD, "%s", d.message);
    return 0;
  }
  FILE *fp = busca_atomic_file(out);
  int ok = o->kind == ANALYZE_CROSSOVER ? run_crossover(o, set, fp) : run_fit(o, t, set, fp);
  if (!ok) {
    busca_atomic_abort(out);
    return 0;
  }
  if (busca_atomic_commit(out, &d) != BUSCA_OK) {
    cli_error(CMD, "%s", d.message);
    return 0;
  }
  return 1;
}

int cli_analyze_main(int argc, char **argv) {
  for (int i = 1; i < argc; ++i)
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage();
      return 0;
    }
  analyze_opts o;
  memset(&o, 0, sizeof o);
  o.cross = busca_crossover_def_default();
  o.level = 0.95;
  o.trial = "trial";
  o.x_min = -INFINITY;
  o.x_max = INFINITY;
  if (argc < 2) {
    cli_error(CMD, "missing what to do: allowed are crossover, fit (see busca analyze --help)");
    return 2;
  }
  if (!strcmp(argv[1], "crossover")) o.kind = ANALYZE_CROSSOVER;
  else if (!strcmp(argv[1], "fit")) o.kind = ANALYZE_FIT;
  else {
    cli_error(CMD, "unknown analysis '%s': allowed are crossover, fit", argv[1]);
    return 2;
  }
  if (!parse(argc, argv, &o)) return 2;
  int rc = 1;
  busca_table *t = NULL;
  busca_series_set set;
  cli_series_request req = {.x = o.x,
                            .y = o.y,
                            .trial = o.trial,
                            .trial_required = o.trial_given,
                            .x_range = o.x_range,
                            .x_min = o.x_min,
                            .x_max = o.x_max};
  if (!cli_table_series(CMD, &o.data, &req, &t, &set, &rc)) return rc;
  rc = analyze(&o, t, &set) ? 0 : 1;
  busca_series_set_free(&set);
  busca_table_destroy(t);
  return rc;
}
