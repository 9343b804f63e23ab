/* busca_fit.c - least-squares line with intervals (see busca_fit.h).
 * Centred sums (two passes) so that x values far from zero, such as
 * capacities in the hundreds, lose no precision. */
#include "busca_fit.h"

#include <math.h>
#include <string.h>

#include "busca_stats.h"

busca_status busca_fit_line(const double *x, const double *y, size_t n, double level,
                            busca_fit_result *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  out->n = n;
  if (!(level > 0 && level < 1))
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "level %g: allowed is 0 < level < 1", level);
  if (n < 3)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "%zu point%s: a line with errors needs at least 3", n,
                          n == 1 ? "" : "s");
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= (double)n;
  my /= (double)n;
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0))
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "every x is %g: a line needs at least two different x values", x[0]);
  double b = sxy / sxx, a = my - b * mx, ssr = 0;
  for (size_t i = 0; i < n; ++i) {
    double e = y[i] - a - b * x[i];
    ssr += e * e;
  }
  double df = (double)(n - 2);
  out->slope = b;
  out->intercept = a;
  out->s = sqrt(ssr / df);
  out->slope_se = out->s / sqrt(sxx);
  out->intercept_se = out->s * sqrt(1 / (double)n + mx * mx / sxx);
  out->t = busca_stats_t_quantile((1 + level) / 2, df);
  out->slope_lo = b - out->t * out->slope_se;
  out->slope_hi = b + out->t * out->slope_se;
  out->intercept_lo = a - out->t * out->intercept_se;
  out->intercept_hi = a + out->t * out->intercept_se;
  out->r2 = syy > 0 ? 1 - ssr / syy : NAN;
  return BUSCA_OK;
}
