/* busca_stats.c - mean, median, quantiles, Student's t (see busca_stats.h).
 *
 * The incomplete beta function is the continued fraction of Numerical
 * Recipes (modified Lentz, relative accuracy ~1e-15); the t quantile is found
 * by bisection on the CDF, which is monotone, to the last bits. */
#include "busca_stats.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void busca_stats_mean_se(const double *y, size_t n, double *mean, double *se) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += y[i];
  double m = sum / (double)n, ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (y[i] - m) * (y[i] - m);
  *mean = m;
  *se = n > 1 ? sqrt(ss / (double)(n - 1) / (double)n) : NAN;
}

static int compare_double(const void *pa, const void *pb) {
  double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

void busca_stats_sort(double *v, size_t n) {
  /* insertion sort for the short arrays of trials, qsort beyond */
  if (n > 32) {
    qsort(v, n, sizeof *v, compare_double);
    return;
  }
  for (size_t i = 1; i < n; ++i) {
    double x = v[i];
    size_t j = i;
    for (; j > 0 && v[j - 1] > x; --j) v[j] = v[j - 1];
    v[j] = x;
  }
}

double busca_stats_median_sorted(const double *sorted, size_t n) {
  if (n % 2) return sorted[n / 2];
  return (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
}

double busca_stats_median(const double *y, size_t n, double *work) {
  if (work != y) memcpy(work, y, n * sizeof *y);
  busca_stats_sort(work, n);
  return busca_stats_median_sorted(work, n);
}

double busca_stats_quantile_sorted(const double *sorted, size_t n, double p) {
  double h = (double)(n - 1) * p;
  size_t lo = (size_t)floor(h);
  if (lo >= n - 1) return sorted[n - 1];
  double f = h - (double)lo;
  return sorted[lo] + f * (sorted[lo + 1] - sorted[lo]);
}

/* Continued fraction of I_x(a, b) (Numerical Recipes' betacf). */
static double beta_cf(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-16;
  double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1 / d;
    double del = d * c;
    h *= del;
    if (fabs(del - 1) < eps) break;
  }
  return h;
}

double busca_stats_beta_inc(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  double ln_bt = lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x);
  double bt = exp(ln_bt);
  if (x < (a + 1) / (a + b + 2)) return bt * beta_cf(a, b, x) / a;
  return 1 - bt * beta_cf(b, a, 1 - x) / b;
}

double busca_stats_t_cdf(double t, double df) {
  if (isnan(t)) return NAN;
  if (isinf(t)) return t > 0 ? 1 : 0;
  double tail = busca_stats_beta_inc(df / 2, 0.5, df / (df + t * t)) / 2; /* P(T > |t|) */
  return t > 0 ? 1 - tail : tail;
}

double busca_stats_t_quantile(double p, double df) {
  if (!(p > 0 && p < 1) || !(df > 0)) return NAN;
  if (p < 0.5) return -busca_stats_t_quantile(1 - p, df);
  if (p == 0.5) return 0;
  double lo = 0, hi = 1;
  while (busca_stats_t_cdf(hi, df) < p && hi < DBL_MAX / 4) {
    lo = hi;
    hi *= 2;
  }
  for (int i = 0; i < 200 && hi - lo > 4 * DBL_EPSILON * hi; ++i) {
    double mid = (lo + hi) / 2;
    if (busca_stats_t_cdf(mid, df) < p) lo = mid;
    else hi = mid;
  }
  return (lo + hi) / 2;
}
