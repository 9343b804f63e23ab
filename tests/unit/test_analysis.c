/* test_analysis.c - src/analysis: the table (columns by name, filters,
 * separators, errors), series (groups, means, medians, trials), statistics
 * (numpy's median and quantile, Student's t), crossovers (midpoint and the
 * authors' rule on synthetic curves with known answers, bootstrap intervals
 * that cover the truth) and line fits. One ctest entry per case. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "busca_crossover.h"
#include "busca_fit.h"
#include "busca_rng.h"
#include "busca_series.h"
#include "busca_stats.h"
#include "busca_table.h"

/* Helpers ---------------------------------------------------------------- */

static const double PI = 3.14159265358979323846;

static busca_table *table_of(const busca_column_spec *cols, size_t n, const busca_filter *f,
                             size_t nf) {
  busca_table_def def = {cols, n, f, nf, 0};
  busca_diag d;
  busca_table *t = busca_table_create(&def, &d);
  CHECK(t != NULL);
  return t;
}

static busca_status read_text(busca_table *t, const char *text, const char *name,
                              busca_diag *d) {
  return busca_table_read_memory(t, text, strlen(text), name, d);
}

static busca_filter filter(const char *text) {
  busca_filter f;
  busca_diag d;
  CHECK_OK(busca_filter_parse(text, NULL, &f, &d), &d);
  return f;
}

/* Values and filters ------------------------------------------------------ */

static void test_values(void) {
  double v = 0;
  CHECK(busca_value_parse("1e-3", &v) && v == 1e-3);
  CHECK(!busca_value_parse("", &v) && !busca_value_parse("1x", &v) && !busca_value_parse("ca", &v));
  CHECK(busca_value_parse_user("10^-1.9", &v));
  CHECK_NEAR(v, pow(10, -1.9), 1e-18);
  CHECK(!busca_value_parse_user("10^inf", &v) && !busca_value_parse_user("10^", &v));
  CHECK(busca_value_same("0.1", "0.10000000001") && !busca_value_same("0.1", "0.1000001"));
  CHECK(busca_value_same("ca", "ca") && !busca_value_same("ca", "sumo"));
  CHECK(busca_value_compare("2", "10") < 0);     /* numerically */
  CHECK(busca_value_compare("10", "ca") < 0);    /* numbers before text */
  CHECK(busca_value_compare("IDM", "Krauss") < 0);
  CHECK(busca_value_compare("0.3", "0.3000000000001") == 0);
}

static void test_filters(void) {
  busca_filter f = filter("alpha=10^-2");
  CHECK_STR(f.column, "alpha");
  CHECK(f.numeric);
  CHECK(busca_filter_matches(&f, "0.01") && busca_filter_matches(&f, "0.01000004"));
  CHECK(!busca_filter_matches(&f, "0.01001"));
  f = filter("model=ca");
  CHECK(!f.numeric && busca_filter_matches(&f, "ca") && !busca_filter_matches(&f, "sumo"));
  f = filter("note=a=b"); /* the first '=' splits */
  CHECK_STR(f.column, "note");
  CHECK_STR(f.value, "a=b");
  busca_diag d;
  CHECK_OK(busca_filter_parse("0.5", "bus_fraction", &f, &d), &d);
  CHECK_STR(f.column, "bus_fraction");
  CHECK(busca_filter_parse("alpha", NULL, &f, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "allowed is COLUMN=VALUE");
  CHECK(busca_filter_parse("=1", NULL, &f, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "column name before '=' is empty");
  char longname[300];
  memset(longname, 'c', 200);
  strcpy(longname + 200, "=1");
  CHECK(busca_filter_parse(longname, NULL, &f, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "longer than 127");
}

/* Table ------------------------------------------------------------------- */

static void test_table_columns(void) {
  /* two files with the columns in another order and an extra one; the
   * optional trial column is absent from the second */
  busca_column_spec cols[] = {{"alpha", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"speed", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"model", "--by", 0},
                              {"trial", "trial", BUSCA_COLUMN_OPTIONAL}};
  busca_table *t = table_of(cols, 4, NULL, 0);
  busca_diag d;
  CHECK_OK(read_text(t, "model,trial,alpha,speed\nca,0,0.01,1.5\nca,1,0.01,\nca,2,0.1,0.5\n",
                     "a.csv", &d),
           &d);
  CHECK_OK(read_text(t, "speed;extra;alpha;model\n0.4;x;0.1;sumo\n", "b.csv", &d), &d);
  CHECK_EQ(busca_table_rows(t), 3); /* the empty speed is skipped */
  CHECK_EQ(busca_table_rows_read(t), 4);
  CHECK_EQ(busca_table_columns(t), 4);
  CHECK_STR(busca_table_column_name(t, 1), "speed");
  CHECK_STR(busca_table_text(t, 0, 2), "ca");
  CHECK(busca_table_value(t, 1, 0) == 0.1);
  CHECK(isnan(busca_table_value(t, 0, 2))); /* text */
  CHECK_STR(busca_table_text(t, 2, 2), "sumo");
  CHECK_STR(busca_table_text(t, 2, 3), ""); /* absent column: empty */
  CHECK(isnan(busca_table_value(t, 2, 3)));
  CHECK_STR(busca_table_row_file(t, 2), "b.csv");
  CHECK_EQ(busca_table_row_line(t, 1), 4);
  busca_table_destroy(t);
}

static void test_table_filters(void) {
  busca_column_spec cols[] = {{"x", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"y", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED}};
  /* the same column twice: either value; another column: both; filter
   * columns need not be table columns */
  busca_filter f[] = {filter("alpha=0.01"), filter("alpha=10^-1"), filter("model=ca")};
  busca_table *t = table_of(cols, 2, f, 3);
  busca_diag d;
  CHECK_OK(read_text(t,
                     "model,alpha,x,y\n"
                     "ca,0.01,1,10\n"
                     "ca,0.1,2,20\n"
                     "ca,0.05,3,30\n"
                     "sumo,0.01,4,40\n"
                     "ca,0.0100000001,5,50\n",
                     "f.csv", &d),
           &d);
  CHECK_EQ(busca_table_rows(t), 3);
  CHECK(busca_table_value(t, 0, 0) == 1 && busca_table_value(t, 1, 0) == 2 &&
        busca_table_value(t, 2, 0) == 5);
  busca_table_destroy(t);

  /* a text value in x is fine on a row the filter drops */
  busca_filter g[] = {filter("model=ca")};
  t = table_of(cols, 2, g, 1);
  CHECK_OK(read_text(t, "model,x,y\nca,1,2\nsumo,fast,3\n", "g.csv", &d), &d);
  CHECK_EQ(busca_table_rows(t), 1);
  busca_table_destroy(t);
}

static void test_table_errors(void) {
  busca_column_spec cols[] = {{"x", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"y", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED}};
  busca_table *t = table_of(cols, 2, NULL, 0);
  busca_diag d;
  CHECK(read_text(t, "x,why\n1,2\n", "u.csv", &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "unknown column 'y' for -y in u.csv: allowed are x, why");
  CHECK_OK(read_text(t, "x,y\n1,2\n", "ok.csv", &d), &d);
  /* a bad row keeps none of its file's rows */
  CHECK(read_text(t, "x,y\n3,4\n5,fast\n", "n.csv", &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "n.csv:3: value 'fast' of column 'y' (-y) is not a number");
  /* a quoted value with line breaks: the message stays one line */
  CHECK(read_text(t, "x,y\n3,\"4\n5\r\n\"\n", "l.csv", &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(busca_table_message(t), "value '4 5  ' of column 'y'");
  CHECK(!strchr(busca_table_message(t), '\n') && !strchr(d.message, '\n'));
  CHECK(read_text(t, "x,y\n3,4\n5\n", "c.csv", &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "c.csv:3: 1 fields, the header has 2");
  CHECK(read_text(t, "", "e.csv", &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "e.csv: empty file");
  CHECK(read_text(t, "x,y\n\"open,1\n", "q.csv", &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "quoted field not closed");
  CHECK(busca_table_read(t, "no-such-dir/none.csv", &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "none.csv");
  CHECK_EQ(busca_table_rows(t), 1);
  CHECK_EQ(busca_table_rows_read(t), 1);
  CHECK(busca_table_value(t, 0, 1) == 2);
  /* the filter column must exist too */
  busca_filter f[] = {filter("alpha=1")};
  busca_table *u = table_of(cols, 2, f, 1);
  CHECK(read_text(u, "x,y\n1,2\n", "w.csv", &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "unknown column 'alpha' for --where in w.csv");
  busca_table_destroy(u);

  /* a header longer than the diag: the table keeps the whole message */
  char header[4096] = "";
  for (int i = 0; i < 100; ++i) {
    char c[32];
    snprintf(c, sizeof c, "%scolumn_%03d", i ? "," : "", i);
    strcat(header, c);
  }
  strcat(header, "\n");
  CHECK(read_text(t, header, "wide.csv", &d) == BUSCA_ERR_INVALID);
  CHECK(strlen(busca_table_message(t)) > sizeof d.message);
  CHECK_HAS(busca_table_message(t), "column_099");
  busca_table_destroy(t);
}

/* Series ------------------------------------------------------------------ */

static const char *const GROUPED =
    "model,density,alpha,trial,speed\n"
    "sumo,0.2,0.01,0,3\n"
    "ca,0.2,0.1,1,6\n"
    "ca,0.2,0.01,0,1\n"
    "ca,0.2,0.1,0,2\n"
    "ca,0.2,0.01,1,2\n"
    "ca,0.20000000001,0.01,2,6\n"
    "ca,0.1,0.01,0,5\n"
    "ca,0.1,0.0100000000001,1,7\n";

static busca_table *grouped_table(void) {
  busca_column_spec cols[] = {{"alpha", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"speed", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"model", "--by", 0},
                              {"density", "--by", 0},
                              {"trial", "trial", BUSCA_COLUMN_OPTIONAL}};
  busca_table *t = table_of(cols, 5, NULL, 0);
  busca_diag d;
  CHECK_OK(read_text(t, GROUPED, "g.csv", &d), &d);
  return t;
}

static void test_series_groups(void) {
  busca_table *t = grouped_table();
  size_t by[] = {2, 3};
  busca_series_def def = {.x = 0, .y = 1, .by = by, .n_by = 2, .trial = 4};
  busca_series_set set;
  busca_diag d;
  CHECK_OK(busca_series_build(t, &def, &set, &d), &d);
  CHECK_EQ(set.count, 3);
  /* ordered by key: ca before sumo, density 0.1 before 0.2 */
  CHECK_STR(set.series[0].keys[0], "ca");
  CHECK_STR(set.series[0].keys[1], "0.1");
  CHECK_STR(set.series[1].keys[1], "0.2");
  CHECK_STR(set.series[2].keys[0], "sumo");
  const busca_series *s = &set.series[1];
  CHECK_EQ(s->rows, 5);
  CHECK_EQ(s->n_points, 2);
  const busca_point *p = &s->points[0];
  CHECK(p->x == 0.01);
  CHECK_EQ(p->n, 3); /* 0.20000000001 is the same group */
  CHECK_NEAR(p->mean, 3, 1e-15);
  CHECK_NEAR(p->se, sqrt(7.0 / 3.0), 1e-15); /* s^2 = (4 + 1 + 9) / 2 */
  CHECK(p->median == 2);
  CHECK_STR(p->trial[0], "0");
  CHECK_STR(p->trial[2], "2");
  CHECK(s->points[1].median == 4); /* even count: mean of the middle two */
  CHECK_EQ(set.series[0].points[0].n, 2); /* x within 1e-9 relative */
  CHECK(isnan(set.series[2].points[0].se));
  CHECK(busca_series_hash(&set.series[0], 2) != busca_series_hash(&set.series[1], 2));
  busca_series_set_free(&set);

  /* raw: one point per row, sorted by x; no --by: one series */
  busca_series_def raw = {.x = 0, .y = 1, .trial = -1, .raw = 1};
  CHECK_OK(busca_series_build(t, &raw, &set, &d), &d);
  CHECK_EQ(set.count, 1);
  CHECK_EQ(set.series[0].n_points, 8);
  CHECK(set.series[0].points[7].x == 0.1);
  CHECK(set.series[0].points[0].trial == NULL);
  CHECK(isnan(set.series[0].points[0].se));
  busca_series_set_free(&set);
  busca_table_destroy(t);
}

/* Statistics --------------------------------------------------------------- */

static void test_stats(void) {
  double v[] = {5, 1, 4, 2, 3};
  double w[5];
  CHECK(busca_stats_median(v, 5, w) == 3);
  CHECK(busca_stats_median(v, 4, w) == 3); /* 5 1 4 2 -> (2 + 4) / 2 */
  double s[] = {1, 2, 3, 4};
  /* numpy.quantile([1, 2, 3, 4], [0, 0.1, 0.25, 0.5, 0.975, 1]) */
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 0), 1, 0);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 0.1), 1.3, 1e-15);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 0.25), 1.75, 1e-15);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 0.5), 2.5, 1e-15);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 0.975), 3.925, 1e-15);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 4, 1), 4, 0);
  CHECK_NEAR(busca_stats_quantile_sorted(s, 1, 0.3), 1, 0);
  /* Student t quantiles (tables; scipy.stats.t.ppf(0.975, df)) */
  CHECK_NEAR(busca_stats_t_quantile(0.975, 1), 12.706204736174698, 1e-9);
  CHECK_NEAR(busca_stats_t_quantile(0.975, 2), 4.302652729749464, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.975, 5), 2.570581835636314, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.975, 10), 2.228138851986274, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.975, 30), 2.042272456301238, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.995, 4), 4.604094871349993, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.025, 10), -2.228138851986274, 1e-10);
  CHECK_NEAR(busca_stats_t_quantile(0.975, 1e7), 1.959963984540054, 1e-6);
  CHECK_NEAR(busca_stats_t_cdf(0, 3), 0.5, 1e-15);
  CHECK_NEAR(busca_stats_t_cdf(1, 1), 0.75, 1e-14); /* Cauchy: 1/2 + atan(1)/pi */
  CHECK_NEAR(busca_stats_beta_inc(2, 3, 0.4), 0.5248, 1e-13);
  CHECK(isnan(busca_stats_t_quantile(1, 3)) && isnan(busca_stats_t_quantile(0.5, 0)));
}

/* Crossovers -------------------------------------------------------------- */

/* A synthetic sweep: for each x of a log grid, `trials` rows of
 * y = lo + (hi - lo) / (1 + exp((log10 x - u_star) / width)) + N(0, noise),
 * written as CSV text with a trial column. */
static char *logistic_csv(double u_from, double u_to, int k, double u_star, double width,
                          double hi, double lo, double noise, int trials, uint64_t seed) {
  size_t cap = (size_t)(k * trials + 2) * 96;
  char *text = malloc(cap);
  size_t used = (size_t)snprintf(text, cap, "group,x,trial,y\n");
  busca_rng rng;
  busca_rng_seed(&rng, seed, 0);
  for (int i = 0; i < k; ++i) {
    double u = u_from + (u_to - u_from) * i / (k - 1);
    for (int j = 0; j < trials; ++j) {
      double mean = width > 0 ? lo + (hi - lo) / (1 + exp((u - u_star) / width))
                              : (u < u_star ? hi : lo);
      /* Box-Muller */
      double a = busca_rng_uniform(&rng), b = busca_rng_uniform(&rng);
      double z = sqrt(-2 * log(1 - a)) * cos(2 * PI * b);
      used += (size_t)snprintf(text + used, cap - used, "g,%.17g,%d,%.17g\n", pow(10, u), j,
                               mean + noise * z);
    }
  }
  return text;
}

static busca_status crossover_of(const char *csv, const busca_crossover_def *def,
                                 busca_crossover_result *r, busca_diag *d) {
  busca_column_spec cols[] = {{"x", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"y", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"trial", "trial", BUSCA_COLUMN_OPTIONAL}};
  busca_table *t = table_of(cols, 3, NULL, 0);
  CHECK_OK(read_text(t, csv, "synthetic.csv", d), d);
  busca_series_def sdef = {.x = 0, .y = 1, .trial = 2};
  busca_series_set set;
  CHECK_OK(busca_series_build(t, &sdef, &set, d), d);
  busca_status st = busca_crossover_find(&set.series[0], def, 7, r, d);
  busca_series_set_free(&set);
  busca_table_destroy(t);
  return st;
}

static void test_crossover_logistic(void) {
  /* a drop from 1.13 to 0.474 centred at 10^-2.0 on the 1/12-decade grid,
   * with noise: x* within 0.03 decade, a paired bootstrap around it */
  char *csv = logistic_csv(-4, 0, 49, -2.0, 0.05, 1.13, 0.474, 0.02, 20, 11);
  busca_crossover_def def = busca_crossover_def_default();
  def.boot = 400;
  busca_crossover_result r;
  busca_diag d;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  CHECK(r.estimate.status == BUSCA_CROSSOVER_FOUND);
  CHECK(r.log_scale);
  CHECK_NEAR(log10(r.estimate.x_star), -2.0, 0.03);
  CHECK_NEAR(r.estimate.before, 1.13, 0.02);
  CHECK_NEAR(r.estimate.after, 0.474, 0.02);
  CHECK_EQ(r.points, 49);
  CHECK_EQ(r.trials, 20);
  CHECK(r.paired);
  CHECK_EQ(r.boot, 400);
  CHECK(r.boot_found >= 390);
  CHECK(r.x_lo <= r.estimate.x_star && r.estimate.x_star <= r.x_hi);
  CHECK(log10(r.x_hi) - log10(r.x_lo) < 0.05);
  /* the same seed gives the same interval; another seed another one */
  busca_crossover_result again;
  CHECK_OK(crossover_of(csv, &def, &again, &d), &d);
  CHECK(again.x_lo == r.x_lo && again.x_hi == r.x_hi);
  def.seed = 2;
  CHECK_OK(crossover_of(csv, &def, &again, &d), &d);
  CHECK(again.x_lo != r.x_lo || again.x_hi != r.x_hi);
  CHECK(again.estimate.x_star == r.estimate.x_star);
  free(csv);

  /* a rising step (speed vs density at rho*): linear axis, direction up */
  const char *up = "x,y\n0.1,0.47\n0.2,0.48\n0.3,0.47\n0.4,1.1\n0.5,1.0\n0.6,0.9\n";
  def = busca_crossover_def_default();
  def.boot = 0;
  CHECK_OK(crossover_of(up, &def, &r, &d), &d);
  CHECK(r.estimate.status == BUSCA_CROSSOVER_FOUND);
  CHECK(!r.log_scale);
  CHECK_NEAR(r.estimate.before, 0.47, 1e-12); /* median of 0.47 0.48 0.47 */
  CHECK_NEAR(r.estimate.after, 1.0, 1e-12);   /* median of 1.1 1.0 0.9 */
  CHECK_NEAR(r.estimate.x_star, 0.3 + 0.1 * (0.735 - 0.47) / (1.1 - 0.47), 1e-12);
  CHECK(isnan(r.x_lo) && r.boot == 0);
}

static void test_crossover_step(void) {
  /* a sharp step between two grid points, no noise: x* is the log10
   * midpoint of the two (the level is half way between them) */
  double x[8], y[8];
  for (int i = 0; i < 8; ++i) {
    x[i] = pow(10, -3 + 0.25 * i);
    y[i] = i < 4 ? 2.0 : 1.0;
  }
  busca_crossover_def def = busca_crossover_def_default();
  CHECK(busca_crossover_log_spaced(x, 8));
  busca_crossover_point p = busca_crossover_curve(x, y, 8, &def, 1);
  CHECK(p.status == BUSCA_CROSSOVER_FOUND);
  CHECK_NEAR(log10(p.x_star), -3 + 0.25 * 3.5, 1e-12);
  CHECK_NEAR(p.change, -1, 1e-15);
  /* the same on a linear axis: the arithmetic midpoint */
  p = busca_crossover_curve(x, y, 8, &def, 0);
  CHECK_NEAR(p.x_star, (x[3] + x[4]) / 2, 1e-15);
  /* a transition spread over several steps: the region grows over them,
   * the plateaus stay the flat parts */
  double z[] = {2, 2, 2, 1.9, 1.6, 1.3, 1.1, 1, 1, 1};
  double xl[10];
  for (int i = 0; i < 10; ++i) xl[i] = i;
  p = busca_crossover_curve(xl, z, 10, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_FOUND);
  CHECK(p.before == 2 && p.after == 1);
  CHECK_NEAR(p.x_star, 4 + (1.6 - 1.5) / (1.6 - 1.3), 1e-12);
  /* a step at the first or last grid step: a plateau is not seen */
  double e[] = {2, 1, 1, 1, 1};
  p = busca_crossover_curve(xl, e, 5, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_AT_START && isnan(p.x_star));
  double f[] = {2, 2, 2, 2, 1};
  p = busca_crossover_curve(xl, f, 5, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_AT_END);
}

static void test_crossover_none(void) {
  /* flat and noisy (a density above the crossover): the largest step is
   * noise, its plateaus differ by far less than 5 % */
  char *csv = logistic_csv(-3, -1, 41, -2, 0.05, 0.7, 0.7, 0.003, 10, 5);
  busca_crossover_def def = busca_crossover_def_default();
  def.boot = 100;
  busca_crossover_result r;
  busca_diag d;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  CHECK(r.estimate.status == BUSCA_CROSSOVER_SMALL_CHANGE);
  CHECK(isnan(r.estimate.x_star) && isnan(r.x_lo) && isnan(r.x_hi));
  CHECK(fabs(r.estimate.change) < 0.035);
  CHECK_EQ(r.boot_found, 0);
  /* an absolute threshold below the noise finds "a crossover" */
  def.min_change_relative = 0;
  def.min_change = 0;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  CHECK(r.estimate.status != BUSCA_CROSSOVER_SMALL_CHANGE);
  /* the authors' rule: no gradient above 0.06 */
  def = busca_crossover_def_default();
  def.rule = BUSCA_CROSSOVER_AUTHORS;
  def.boot = 50;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  CHECK(r.estimate.status == BUSCA_CROSSOVER_BELOW_THRESHOLD);
  CHECK(isnan(r.estimate.x_star) && fabs(r.estimate.change) <= 0.06);
  free(csv);
  /* exactly flat */
  double x[] = {1, 2, 3, 4}, y[] = {1, 1, 1, 1};
  def = busca_crossover_def_default();
  CHECK(busca_crossover_curve(x, y, 4, &def, 0).status == BUSCA_CROSSOVER_SMALL_CHANGE);
}

static void test_crossover_authors(void) {
  busca_crossover_def def = busca_crossover_def_default();
  def.rule = BUSCA_CROSSOVER_AUTHORS;
  double x[] = {1, 2, 3, 4, 5, 6};
  /* numpy.gradient([1.0, 1.0, 0.9, 0.5, 0.45, 0.45]) =
   * [0, -0.05, -0.25, -0.225, -0.025, 0]: the largest is at index 2 */
  double m[] = {1.0, 1.0, 0.9, 0.5, 0.45, 0.45};
  busca_crossover_point p = busca_crossover_curve(x, m, 6, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_FOUND && p.x_star == 3);
  CHECK_NEAR(p.change, -0.25, 1e-15);
  CHECK(isnan(p.before) && isnan(p.after));
  /* one-sided ends: m[1] - m[0] at the first point, not halved */
  double e[] = {1.0, 0.5, 0.45, 0.44, 0.44, 0.44}; /* [-0.5, -0.275, ...] */
  p = busca_crossover_curve(x, e, 6, &def, 0);
  CHECK(p.x_star == 1);
  CHECK_NEAR(p.change, -0.5, 1e-15);
  double l[] = {0.44, 0.44, 0.44, 0.44, 0.45, 0.95}; /* last: 0.5 */
  p = busca_crossover_curve(x, l, 6, &def, 0);
  CHECK(p.x_star == 6);
  CHECK_NEAR(p.change, 0.5, 1e-15);
  /* the threshold: strictly above 0.06 per grid step (0.14 / 2 = 0.07 is;
   * 0.12 / 2 = 0.06 is not); ties: the first */
  double t1[] = {1, 1, 1, 0.86, 0.86, 0.86};
  p = busca_crossover_curve(x, t1, 6, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_FOUND && p.x_star == 3);
  double t2[] = {1, 1, 1, 0.875, 0.875, 0.875}; /* gradient -0.0625 */
  p = busca_crossover_curve(x, t2, 6, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_FOUND);
  double t3[] = {1, 1, 1, 0.9, 0.9, 0.9}; /* -0.05 */
  p = busca_crossover_curve(x, t3, 6, &def, 0);
  CHECK(p.status == BUSCA_CROSSOVER_BELOW_THRESHOLD && isnan(p.x_star));
  CHECK_NEAR(p.change, -0.05, 1e-15);
  def.threshold = 0.04;
  CHECK(busca_crossover_curve(x, t3, 6, &def, 0).x_star == 3);

  /* on trials: the median, not the mean (one outlier trial at x = 4) */
  const char *csv = "x,trial,y\n"
                    "1,0,1\n1,1,1\n1,2,1\n"
                    "2,0,1\n2,1,1\n2,2,1\n"
                    "3,0,1\n3,1,1\n3,2,1\n"
                    "4,0,0.5\n4,1,1\n4,2,1\n"
                    "5,0,1\n5,1,0.5\n5,2,0.5\n"
                    "6,0,0.5\n6,1,0.5\n6,2,0.5\n";
  def = busca_crossover_def_default();
  def.rule = BUSCA_CROSSOVER_AUTHORS;
  def.boot = 0;
  busca_crossover_result r;
  busca_diag d;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  /* medians 1 1 1 1 0.5 0.5: gradient -0.25 at x = 4 and x = 5: the first */
  CHECK(r.estimate.x_star == 4);
}

/* The bootstrap interval covers the true x* about as often as it says: 200
 * synthetic sweeps of 12 trials (noise comparable to the one of busca's
 * speeds near the crossover), 95 % intervals. */
static void test_crossover_coverage(void) {
  busca_crossover_def def = busca_crossover_def_default();
  def.boot = 200;
  int covered = 0, runs = 200;
  double width = 0;
  for (int k = 0; k < runs; ++k) {
    /* the truth between grid points, so that interpolation is exercised */
    char *csv = logistic_csv(-3, -1, 25, -1.96, 0.12, 1.2, 0.5, 0.08, 12, 1000 + (uint64_t)k);
    busca_crossover_result r;
    busca_diag d;
    CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
    free(csv);
    if (r.estimate.status != BUSCA_CROSSOVER_FOUND) continue;
    covered += log10(r.x_lo) <= -1.96 && -1.96 <= log10(r.x_hi);
    width += log10(r.x_hi) - log10(r.x_lo);
  }
  printf("coverage %d / %d, mean width %.3f decades\n", covered, runs, width / runs);
  CHECK(covered >= 180 && covered <= 199); /* 95 %: 190 expected, sd about 3 */
}

/* busca-like data: each trial platoons (0.474) above its own threshold in
 * log10 x, drawn around -1.96, and is free (1.13, slowly falling) below it,
 * the same trial at every x (common random numbers): the mean curve is a
 * staircase, the paired bootstrap covers the truth (the median threshold,
 * where half the trials platoon) at about the stated level. */
static char *threshold_csv(int k, int trials, double spread, uint64_t seed) {
  size_t cap = (size_t)(k * trials + 2) * 64;
  char *text = malloc(cap);
  size_t used = (size_t)snprintf(text, cap, "x,trial,y\n");
  busca_rng rng;
  busca_rng_seed(&rng, seed, 0);
  double thr[100];
  for (int j = 0; j < trials; ++j) {
    double a = busca_rng_uniform(&rng), b = busca_rng_uniform(&rng);
    thr[j] = -1.96 + spread * sqrt(-2 * log(1 - a)) * cos(2 * PI * b);
  }
  for (int i = 0; i < k; ++i) {
    double u = -3 + 2.0 * i / (k - 1);
    for (int j = 0; j < trials; ++j) {
      double y = u > thr[j] ? 0.474 : 1.13 - 0.05 * (u + 3);
      y += 0.005 * (busca_rng_uniform(&rng) - 0.5);
      used += (size_t)snprintf(text + used, cap - used, "%.17g,%d,%.17g\n", pow(10, u), j, y);
    }
  }
  return text;
}

static void test_crossover_coverage_paired(void) {
  busca_crossover_def def = busca_crossover_def_default();
  def.boot = 200;
  int covered = 0, found = 0, runs = 150;
  for (int k = 0; k < runs; ++k) {
    char *csv = threshold_csv(25, 30, 0.05, 500 + (uint64_t)k);
    busca_crossover_result r;
    busca_diag d;
    CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
    free(csv);
    CHECK(r.paired);
    if (r.estimate.status != BUSCA_CROSSOVER_FOUND) continue;
    found++;
    covered += log10(r.x_lo) <= -1.96 && -1.96 <= log10(r.x_hi);
  }
  printf("paired coverage %d / %d\n", covered, found);
  CHECK(found == runs);
  CHECK(covered >= 128 && covered <= 149); /* 142 expected at 95 % */
}

static void test_crossover_pairing(void) {
  /* trials differ between x values: each x is resampled on its own */
  const char *csv = "x,trial,y\n"
                    "1,0,2\n1,1,2.1\n"
                    "2,0,2\n2,1,2.1\n"
                    "3,0,2\n3,2,2.1\n"
                    "4,0,1\n4,1,1.1\n"
                    "5,0,1\n5,1,1.1\n"
                    "6,0,1\n6,1,1.1\n";
  busca_crossover_def def = busca_crossover_def_default();
  def.boot = 50;
  busca_crossover_result r;
  busca_diag d;
  CHECK_OK(crossover_of(csv, &def, &r, &d), &d);
  CHECK(!r.paired);
  CHECK(r.estimate.status == BUSCA_CROSSOVER_FOUND);
  CHECK(r.boot_found == 50);
  /* no trial column at all */
  const char *plain = "x,y\n1,2\n1,2.1\n2,2\n2,2.1\n3,2\n4,1\n5,1\n6,1\n";
  CHECK_OK(crossover_of(plain, &def, &r, &d), &d);
  CHECK(!r.paired);
  CHECK_EQ(r.trials, 1);
}

static void test_crossover_errors(void) {
  busca_crossover_def def = busca_crossover_def_default();
  busca_crossover_result r;
  busca_diag d;
  CHECK(crossover_of("x,y\n1,2\n2,1\n", &def, &r, &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "2 x values: a crossover needs at least 3");
  def.scale = BUSCA_SCALE_LOG;
  CHECK(crossover_of("x,y\n0,2\n1,2\n2,1\n3,1\n", &def, &r, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "a log axis needs every x > 0");
  def = busca_crossover_def_default();
  def.level = 1;
  CHECK(crossover_of("x,y\n1,2\n2,2\n3,1\n4,1\n", &def, &r, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "0 < level < 1");
  /* auto scale with a zero: linear */
  def = busca_crossover_def_default();
  def.boot = 0;
  CHECK_OK(crossover_of("x,y\n0,2\n1,2\n2,2\n3,1\n4,1\n5,1\n", &def, &r, &d), &d);
  CHECK(!r.log_scale);
  CHECK_NEAR(r.estimate.x_star, 2.5, 1e-15);
}

/* Fits -------------------------------------------------------------------- */

static void test_fit_line(void) {
  /* exact line: zero errors, r^2 = 1 */
  double x[] = {10, 20, 30, 40, 50, 60, 70, 80};
  double y[8];
  for (int i = 0; i < 8; ++i) y[i] = -258 + 66.5 * x[i];
  busca_fit_result f;
  busca_diag d;
  CHECK_OK(busca_fit_line(x, y, 8, 0.95, &f, &d), &d);
  CHECK_NEAR(f.slope, 66.5, 1e-12);
  CHECK_NEAR(f.intercept, -258, 1e-10);
  CHECK_NEAR(f.r2, 1, 1e-15);
  CHECK(f.slope_se < 1e-12 && f.n == 8);
  /* a textbook case: x = 1..5, y = 2, 4, 5, 4, 5: b = 0.6, a = 2.2,
   * SSR = 2.4, s^2 = 0.8, se(b) = sqrt(0.8 / 10), se(a) = sqrt(0.8 (1/5 +
   * 9/10)), r^2 = 3.6 / 6 = 0.6, t(0.975, 3) = 3.182446305284263 */
  double x2[] = {1, 2, 3, 4, 5}, y2[] = {2, 4, 5, 4, 5};
  CHECK_OK(busca_fit_line(x2, y2, 5, 0.95, &f, &d), &d);
  CHECK_NEAR(f.slope, 0.6, 1e-15);
  CHECK_NEAR(f.intercept, 2.2, 1e-14);
  CHECK_NEAR(f.r2, 0.6, 1e-15);
  CHECK_NEAR(f.s, sqrt(0.8), 1e-15);
  CHECK_NEAR(f.slope_se, sqrt(0.08), 1e-15);
  CHECK_NEAR(f.intercept_se, sqrt(0.8 * 1.1), 1e-14);
  CHECK_NEAR(f.t, 3.182446305284263, 1e-10);
  CHECK_NEAR(f.slope_lo, 0.6 - 3.182446305284263 * sqrt(0.08), 1e-10);
  CHECK_NEAR(f.intercept_hi, 2.2 + 3.182446305284263 * sqrt(0.88), 1e-9);
  /* noisy data from a known line: the 95 % slope interval covers it about
   * 95 % of the time */
  busca_rng rng;
  busca_rng_seed(&rng, 3, 0);
  int covered = 0;
  for (int k = 0; k < 400; ++k) {
    double xs[12], ys[12];
    for (int i = 0; i < 12; ++i) {
      double a = busca_rng_uniform(&rng), b = busca_rng_uniform(&rng);
      xs[i] = 0.04 * (i + 3);
      ys[i] = -3.7 + 4.25 * xs[i] + 0.1 * sqrt(-2 * log(1 - a)) * cos(2 * PI * b);
    }
    CHECK_OK(busca_fit_line(xs, ys, 12, 0.95, &f, &d), &d);
    covered += f.slope_lo <= 4.25 && 4.25 <= f.slope_hi;
  }
  CHECK(covered >= 368 && covered <= 395); /* 380 expected, sd about 4.4 */
}

static void test_fit_errors(void) {
  double x[] = {1, 1, 1}, y[] = {1, 2, 3};
  busca_fit_result f;
  busca_diag d;
  CHECK(busca_fit_line(x, y, 2, 0.95, &f, &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "2 points: a line with errors needs at least 3");
  CHECK(busca_fit_line(x, y, 3, 0.95, &f, &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "every x is 1");
  double x2[] = {1, 2, 3};
  CHECK(busca_fit_line(x2, y, 3, 1.5, &f, &d) == BUSCA_ERR_INVALID);
  double flat[] = {2, 2, 2};
  CHECK_OK(busca_fit_line(x2, flat, 3, 0.9, &f, &d), &d);
  CHECK(f.slope == 0 && isnan(f.r2));
}

static const check_case cases[] = {
    {"values", test_values},
    {"filters", test_filters},
    {"table_columns", test_table_columns},
    {"table_filters", test_table_filters},
    {"table_errors", test_table_errors},
    {"series_groups", test_series_groups},
    {"stats", test_stats},
    {"crossover_logistic", test_crossover_logistic},
    {"crossover_step", test_crossover_step},
    {"crossover_none", test_crossover_none},
    {"crossover_authors", test_crossover_authors},
    {"crossover_coverage", test_crossover_coverage},
    {"crossover_coverage_paired", test_crossover_coverage_paired},
    {"crossover_pairing", test_crossover_pairing},
    {"crossover_errors", test_crossover_errors},
    {"fit_line", test_fit_line},
    {"fit_errors", test_fit_errors},
};

int main(int argc, char **argv) {
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
