/* busca_stats.h - the small statistics busca's analysis needs: mean and
 * standard error, median and quantiles (numpy's default definitions), and
 * Student's t distribution (for confidence intervals of fits).
 * Pure functions of their arguments; no allocation unless stated. */
#ifndef BUSCA_STATS_H
#define BUSCA_STATS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Mean of y[0..n) (n >= 1) and its standard error s / sqrt(n), s the sample
 * standard deviation (two passes); *se is NaN when n == 1. */
void busca_stats_mean_se(const double *y, size_t n, double *mean, double *se);

/* Sorts v[0..n) ascending in place (NaN-free input). */
void busca_stats_sort(double *v, size_t n);

/* Median of sorted[0..n) (n >= 1): the middle value, or the mean of the two
 * middle values (numpy.median). */
double busca_stats_median_sorted(const double *sorted, size_t n);

/* Median of y[0..n), using work[0..n) as scratch (may equal y: then y is
 * sorted). */
double busca_stats_median(const double *y, size_t n, double *work);

/* Quantile p in [0, 1] of sorted[0..n) (n >= 1), linear interpolation
 * between order statistics (numpy.quantile's default, Hyndman-Fan type 7). */
double busca_stats_quantile_sorted(const double *sorted, size_t n, double p);

/* Regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1]. */
double busca_stats_beta_inc(double a, double b, double x);

/* Student's t distribution with df > 0 degrees of freedom: P(T <= t), and
 * the quantile q with P(T <= q) = p, p in (0, 1). */
double busca_stats_t_cdf(double t, double df);
double busca_stats_t_quantile(double p, double df);

#ifdef __cplusplus
}
#endif
#endif
