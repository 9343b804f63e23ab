/* busca_fit.h - the least-squares line y = a + b x, with standard errors
 * and Student-t confidence intervals: T_cap vs c, log10 alpha* vs rho.
 *
 * With n points, Sxx = sum (x - mean x)^2, b = Sxy / Sxx, a = mean y -
 * b mean x; the residual variance s^2 = sum (y - a - b x)^2 / (n - 2);
 * se(b) = s / sqrt(Sxx), se(a) = s sqrt(1/n + mean(x)^2 / Sxx); the
 * intervals are estimate +- t se with t the (1 + level) / 2 quantile of
 * Student's t with n - 2 degrees of freedom; r^2 = 1 - SSR / SST (NaN when
 * every y is equal). Points are weighted equally. */
#ifndef BUSCA_FIT_H
#define BUSCA_FIT_H

#include <stddef.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_fit_result {
  size_t n;
  double slope, slope_se, slope_lo, slope_hi;
  double intercept, intercept_se, intercept_lo, intercept_hi;
  double r2;
  double s;   /* residual standard deviation */
  double t;   /* the t quantile used */
} busca_fit_result;

/* Fits x[0..n), y[0..n) (finite). BUSCA_ERR_RANGE for n < 3 (no degrees of
 * freedom left for the errors) or all x equal; BUSCA_ERR_INVALID for a level
 * outside (0, 1). */
busca_status busca_fit_line(const double *x, const double *y, size_t n, double level,
                            busca_fit_result *out, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
