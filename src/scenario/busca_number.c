/* busca_number.c - decimals, powers of ten and fractions (busca_number.h). */
#include "busca_number.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A decimal at s (no leading space: strtod would skip it; no hex, inf or
 * nan); *end after it. 0 when there is none. */
static int decimal(const char *s, const char **end, double *out) {
  const char *p = s;
  if (*p == '+' || *p == '-') p++;
  if (!isdigit((unsigned char)*p) && !(*p == '.' && isdigit((unsigned char)p[1]))) return 0;
  if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) return 0;
  char *e;
  errno = 0;
  double x = strtod(s, &e);
  if (e == s || errno == ERANGE || !isfinite(x)) return 0;
  *end = e;
  *out = x;
  return 1;
}

/* A decimal or 10^E at s. */
static int term(const char *s, const char **end, double *out) {
  const char *p = s;
  int neg = 0;
  if (*p == '+' || *p == '-') neg = *p++ == '-';
  if (!strncmp(p, "10^", 3)) {
    double e;
    if (!decimal(p + 3, end, &e)) return 0;
    double x = pow(10.0, e);
    if (!isfinite(x)) return 0;
    *out = neg ? -x : x;
    return 1;
  }
  return decimal(s, end, out);
}

int busca_number_parse(const char *text, double *out) {
  if (!text) return 0;
  const char *p = text;
  while (*p == ' ' || *p == '\t') p++;
  double x;
  if (!term(p, &p, &x)) return 0;
  if (*p == '/') {
    double d;
    if (!term(p + 1, &p, &d) || d == 0) return 0;
    x /= d;
  }
  while (*p == ' ' || *p == '\t') p++;
  if (*p || !isfinite(x)) return 0;
  *out = x;
  return 1;
}
