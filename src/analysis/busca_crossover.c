/* busca_crossover.c - midpoint and authors' crossover rules, bootstrap
 * (see busca_crossover.h).
 *
 * The rules work on u = log10 x or u = x and the curve's values only; the
 * bootstrap rebuilds the curve from resampled trials and calls the same
 * rule, so an interval always describes the estimator that gave x*. */
#include "busca_crossover.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "busca_rng.h"
#include "busca_stats.h"

const char *busca_crossover_status_str(busca_crossover_status st) {
  switch (st) {
#define BUSCA_CROSSOVER_CASE(name, text) \
  case name:                             \
    return text;
    BUSCA_CROSSOVER_STATUS_LIST(BUSCA_CROSSOVER_CASE)
#undef BUSCA_CROSSOVER_CASE
  }
  return "?";
}

const char *busca_crossover_rule_str(busca_crossover_rule rule) {
  return rule == BUSCA_CROSSOVER_AUTHORS ? "authors" : "midpoint";
}

busca_crossover_def busca_crossover_def_default(void) {
  busca_crossover_def d;
  memset(&d, 0, sizeof d);
  d.rule = BUSCA_CROSSOVER_MIDPOINT;
  d.scale = BUSCA_SCALE_AUTO;
  d.min_change = 0.05;
  d.min_change_relative = 1;
  d.steep_fraction = 0.25;
  d.plateau_points = 3;
  d.threshold = 0.06;
  d.boot = 1000;
  d.seed = 1;
  d.level = 0.95;
  return d;
}

/* (max - min) / mean of the steps of v[0..n), n >= 2. */
static double unevenness(const double *v, size_t n, int log_axis) {
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    double d = log_axis ? log10(v[i + 1]) - log10(v[i]) : v[i + 1] - v[i];
    lo = fmin(lo, d);
    hi = fmax(hi, d);
    sum += d;
  }
  return (hi - lo) / (sum / (double)(n - 1));
}

int busca_crossover_log_spaced(const double *x, size_t n) {
  if (n < 3) return 0;
  for (size_t i = 0; i < n; ++i)
    if (!(x[i] > 0) || !isfinite(x[i])) return 0;
  return unevenness(x, n, 1) < unevenness(x, n, 0);
}

static busca_crossover_point none(busca_crossover_status st) {
  busca_crossover_point p = {st, NAN, NAN, NAN, NAN};
  return p;
}

/* Median of m[lo..hi] (at most 64 values; plateau_points is capped). */
static double window_median(const double *m, size_t lo, size_t hi) {
  double w[64];
  size_t n = 0;
  for (size_t i = lo; i <= hi && n < 64; ++i) w[n++] = m[i];
  return busca_stats_median(w, n, w);
}

/* The transition [*a, *b] around the steepest step, and its direction (+1
 * up, -1 down); 0 when the curve is flat. */
static double transition(const double *m, size_t n, double fraction, size_t *a, size_t *b) {
  size_t j = 0;
  double steep = 0;
  for (size_t i = 0; i + 1 < n; ++i)
    if (fabs(m[i + 1] - m[i]) > steep) steep = fabs(m[i + 1] - m[i]), j = i;
  if (!(steep > 0)) return 0;
  double dir = m[j + 1] > m[j] ? 1 : -1, least = fraction * steep;
  *a = j;
  *b = j + 1;
  for (;;) { /* one step, or two across a noisy one, in the direction */
    if (*a >= 1 && dir * (m[*a] - m[*a - 1]) >= least) *a -= 1;
    else if (*a >= 2 && dir * (m[*a] - m[*a - 2]) >= least) *a -= 2;
    else break;
  }
  for (;;) {
    if (*b + 1 < n && dir * (m[*b + 1] - m[*b]) >= least) *b += 1;
    else if (*b + 2 < n && dir * (m[*b + 2] - m[*b]) >= least) *b += 2;
    else break;
  }
  return dir;
}

/* Where m crosses `level` going in direction dir inside [a, b]; NaN if not. */
static double crossing(const double *x, const double *m, size_t a, size_t b, double dir,
                       double level, int log_scale) {
  for (size_t i = a; i < b; ++i) {
    double lo = dir * (m[i] - level), hi = dir * (m[i + 1] - level);
    if (lo <= 0 && hi >= 0 && hi > lo) {
      double t = -lo / (hi - lo);
      double u0 = log_scale ? log10(x[i]) : x[i], u1 = log_scale ? log10(x[i + 1]) : x[i + 1];
      double u = u0 + t * (u1 - u0);
      return log_scale ? pow(10.0, u) : u;
    }
  }
  return NAN;
}

static busca_crossover_point midpoint(const double *x, const double *m, size_t n,
                                      const busca_crossover_def *def, int log_scale) {
  size_t a = 0, b = 0;
  double dir = transition(m, n, def->steep_fraction, &a, &b);
  if (dir == 0) return none(BUSCA_CROSSOVER_SMALL_CHANGE);
  int points = def->plateau_points < 1 ? 1 : def->plateau_points;
  size_t w = (size_t)(points > 64 ? 64 : points);
  busca_crossover_point p = none(BUSCA_CROSSOVER_FOUND);
  p.before = window_median(m, a + 1 >= w ? a + 1 - w : 0, a);
  p.after = window_median(m, b, b + w - 1 < n ? b + w - 1 : n - 1);
  p.change = p.after - p.before;
  double need = def->min_change;
  if (def->min_change_relative) need *= fmax(fabs(p.before), fabs(p.after));
  if (!(fabs(p.change) >= need) || p.change == 0) p.status = BUSCA_CROSSOVER_SMALL_CHANGE;
  else if (a == 0) p.status = BUSCA_CROSSOVER_AT_START;
  else if (b == n - 1) p.status = BUSCA_CROSSOVER_AT_END;
  else if ((p.change > 0) != (dir > 0)) p.status = BUSCA_CROSSOVER_NOT_CROSSED;
  if (p.status != BUSCA_CROSSOVER_FOUND) return p;
  p.x_star = crossing(x, m, a, b, dir, (p.before + p.after) / 2, log_scale);
  if (isnan(p.x_star)) p.status = BUSCA_CROSSOVER_NOT_CROSSED;
  return p;
}

static busca_crossover_point authors(const double *x, const double *m, size_t n,
                                     const busca_crossover_def *def) {
  size_t best = 0;
  double g_best = 0;
  for (size_t i = 0; i < n; ++i) {
    double g = i == 0       ? m[1] - m[0]
               : i == n - 1 ? m[n - 1] - m[n - 2]
                            : (m[i + 1] - m[i - 1]) / 2;
    if (fabs(g) > fabs(g_best)) g_best = g, best = i;
  }
  busca_crossover_point p = none(BUSCA_CROSSOVER_BELOW_THRESHOLD);
  p.change = g_best;
  if (fabs(g_best) > def->threshold) {
    p.status = BUSCA_CROSSOVER_FOUND;
    p.x_star = x[best];
  }
  return p;
}

busca_crossover_point busca_crossover_curve(const double *x, const double *y, size_t n,
                                            const busca_crossover_def *def, int log_scale) {
  if (def->rule == BUSCA_CROSSOVER_AUTHORS) return authors(x, y, n, def);
  return midpoint(x, y, n, def, log_scale);
}

/* Bootstrap ----------------------------------------------------------------- */

typedef struct boot_data {
  size_t k;           /* x values */
  const busca_point *points;
  int paired;
  size_t n;           /* paired: trials */
  double *matrix;     /* paired: y of trial j at x i, at i * n + j */
  double *x, *curve, *vals;
  double *found;      /* u of each replicate's x* */
} boot_data;

static int compare_labels(const void *pa, const void *pb) {
  return strcmp(*(const char *const *)pa, *(const char *const *)pb);
}

/* Fills the trial matrix when every x has the same labels once each. */
static int pair_trials(boot_data *b) {
  const busca_point *p = b->points;
  if (!p[0].trial) return 1;
  size_t n = p[0].n;
  for (size_t i = 0; i < b->k; ++i)
    if (p[i].n != n || !p[i].trial) return 1;
  const char **labels = malloc(n * sizeof *labels);
  b->matrix = malloc(b->k * n * sizeof *b->matrix);
  if (!labels || !b->matrix) {
    free(labels);
    return 0;
  }
  for (size_t j = 0; j < n; ++j) labels[j] = p[0].trial[j];
  qsort(labels, n, sizeof *labels, compare_labels);
  int paired = 1;
  for (size_t j = 1; j < n && paired; ++j) paired = strcmp(labels[j - 1], labels[j]) != 0;
  for (size_t i = 0; i < b->k && paired; ++i) {
    for (size_t j = 0; j < n; ++j) b->matrix[i * n + j] = NAN;
    for (size_t r = 0; r < n && paired; ++r) {
      const char **hit = bsearch(&p[i].trial[r], labels, n, sizeof *labels, compare_labels);
      size_t col = hit ? (size_t)(hit - labels) : 0;
      paired = hit && isnan(b->matrix[i * n + col]);
      if (paired) b->matrix[i * n + col] = p[i].y[r];
    }
  }
  free(labels);
  b->paired = paired;
  b->n = n;
  return 1;
}

static double statistic(const busca_crossover_def *def, double *v, size_t n) {
  if (def->rule == BUSCA_CROSSOVER_AUTHORS) return busca_stats_median(v, n, v);
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += v[i];
  return sum / (double)n;
}

static size_t draw(busca_rng *rng, size_t n) {
  size_t i = (size_t)(busca_rng_uniform(rng) * (double)n);
  return i < n ? i : n - 1;
}

/* One replicate's curve into b->curve. */
static void resample(boot_data *b, const busca_crossover_def *def, busca_rng *rng,
                     size_t *pick) {
  if (b->paired) {
    for (size_t j = 0; j < b->n; ++j) pick[j] = draw(rng, b->n);
    for (size_t i = 0; i < b->k; ++i) {
      for (size_t j = 0; j < b->n; ++j) b->vals[j] = b->matrix[i * b->n + pick[j]];
      b->curve[i] = statistic(def, b->vals, b->n);
    }
    return;
  }
  for (size_t i = 0; i < b->k; ++i) {
    const busca_point *p = &b->points[i];
    for (size_t j = 0; j < p->n; ++j) b->vals[j] = p->y[draw(rng, p->n)];
    b->curve[i] = statistic(def, b->vals, p->n);
  }
}

static int bootstrap(boot_data *b, const busca_crossover_def *def, uint64_t stream,
                     busca_crossover_result *out) {
  size_t most = 0;
  for (size_t i = 0; i < b->k; ++i) most = b->points[i].n > most ? b->points[i].n : most;
  size_t *pick = malloc(most * sizeof *pick);
  b->vals = malloc(most * sizeof *b->vals);
  b->found = malloc((size_t)def->boot * sizeof *b->found);
  if (!pick || !b->vals || !b->found || !pair_trials(b)) {
    free(pick);
    return 0;
  }
  busca_rng rng;
  busca_rng_seed(&rng, def->seed, stream);
  size_t found = 0;
  for (int r = 0; r < def->boot; ++r) {
    resample(b, def, &rng, pick);
    busca_crossover_point p = busca_crossover_curve(b->x, b->curve, b->k, def, out->log_scale);
    if (p.status == BUSCA_CROSSOVER_FOUND)
      b->found[found++] = out->log_scale ? log10(p.x_star) : p.x_star;
  }
  free(pick);
  out->boot = def->boot;
  out->boot_found = (int)found;
  out->paired = b->paired;
  if (found > 0 && out->estimate.status == BUSCA_CROSSOVER_FOUND) {
    busca_stats_sort(b->found, found);
    double lo = busca_stats_quantile_sorted(b->found, found, (1 - def->level) / 2);
    double hi = busca_stats_quantile_sorted(b->found, found, (1 + def->level) / 2);
    out->x_lo = out->log_scale ? pow(10.0, lo) : lo;
    out->x_hi = out->log_scale ? pow(10.0, hi) : hi;
  }
  return 1;
}

static busca_status check_def(const busca_crossover_def *def, busca_diag *diag) {
  if (!(def->level > 0 && def->level < 1))
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "level %g: allowed is 0 < level < 1",
                          def->level);
  if (def->boot < 0 || !(def->min_change >= 0) || !(def->threshold >= 0) ||
      !(def->steep_fraction > 0 && def->steep_fraction <= 1) || def->plateau_points < 1 ||
      def->plateau_points > 64)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "bad crossover settings: boot >= 0, min_change >= 0, threshold >= 0, "
                          "0 < steep_fraction <= 1, 1 <= plateau_points <= 64 are allowed");
  return BUSCA_OK;
}

busca_status busca_crossover_find(const busca_series *s, const busca_crossover_def *def,
                                  uint64_t stream, busca_crossover_result *out,
                                  busca_diag *diag) {
  memset(out, 0, sizeof *out);
  out->x_lo = out->x_hi = NAN;
  out->estimate = none(BUSCA_CROSSOVER_SMALL_CHANGE);
  busca_status st = check_def(def, diag);
  if (st != BUSCA_OK) return st;
  size_t k = s->n_points;
  out->points = k;
  if (k < 3)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "%zu x value%s: a crossover needs at least 3", k, k == 1 ? "" : "s");
  boot_data b;
  memset(&b, 0, sizeof b);
  b.k = k;
  b.points = s->points;
  b.x = malloc(k * sizeof *b.x);
  b.curve = malloc(k * sizeof *b.curve);
  int ok = b.x && b.curve;
  out->trials = ok ? s->points[0].n : 0;
  for (size_t i = 0; ok && i < k; ++i) {
    b.x[i] = s->points[i].x;
    b.curve[i] = def->rule == BUSCA_CROSSOVER_AUTHORS ? s->points[i].median : s->points[i].mean;
    if (s->points[i].n < out->trials) out->trials = s->points[i].n;
  }
  if (ok) {
    out->log_scale = def->scale == BUSCA_SCALE_LOG ||
                     (def->scale == BUSCA_SCALE_AUTO && busca_crossover_log_spaced(b.x, k));
    if (out->log_scale && !(b.x[0] > 0)) {
      st = busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "x value %g: a log axis needs every x > 0", b.x[0]);
    } else {
      out->estimate = busca_crossover_curve(b.x, b.curve, k, def, out->log_scale);
      if (def->boot > 0) ok = bootstrap(&b, def, stream, out);
    }
  }
  free(b.x);
  free(b.curve);
  free(b.matrix);
  free(b.vals);
  free(b.found);
  if (!ok) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  return st;
}
