/* check.h - the checks of busca's C tests. Each test file is one program
 * that runs one case (argv[1]) and exits non-zero if `failures` grew; a
 * failed check prints "file:line: what" on stderr and the case goes on. */
#ifndef BUSCA_TEST_CHECK_H
#define BUSCA_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int failures;

#define CHECK(cond)                                                              \
  do {                                                                           \
    if (!(cond)) {                                                               \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);   \
      failures++;                                                                \
    }                                                                            \
  } while (0)

/* Integers (compared as long long). */
#define CHECK_EQ(a, b)                                                           \
  do {                                                                           \
    long long a_ = (long long)(a), b_ = (long long)(b);                          \
    if (a_ != b_) {                                                              \
      fprintf(stderr, "%s:%d: %s == %lld, expected %s == %lld\n", __FILE__,      \
              __LINE__, #a, a_, #b, b_);                                         \
      failures++;                                                                \
    }                                                                            \
  } while (0)

/* |a - b| <= tol; NaN never passes. */
#define CHECK_NEAR(a, b, tol)                                                    \
  do {                                                                           \
    double a_ = (a), b_ = (b);                                                   \
    if (!(fabs(a_ - b_) <= (tol))) {                                             \
      fprintf(stderr, "%s:%d: %s == %.10g, expected %.10g (tol %g)\n", __FILE__, \
              __LINE__, #a, a_, b_, (double)(tol));                              \
      failures++;                                                                \
    }                                                                            \
  } while (0)

/* Equal strings (NULL never passes). */
#define CHECK_STR(a, b)                                                          \
  do {                                                                           \
    const char *a_ = (a), *b_ = (b);                                             \
    if (!a_ || !b_ || strcmp(a_, b_) != 0) {                                     \
      fprintf(stderr, "%s:%d: '%s' != '%s'\n", __FILE__, __LINE__,               \
              a_ ? a_ : "(null)", b_ ? b_ : "(null)");                           \
      failures++;                                                                \
    }                                                                            \
  } while (0)

/* haystack contains needle. */
#define CHECK_HAS(haystack, needle)                                              \
  do {                                                                           \
    const char *h_ = (haystack), *n_ = (needle);                                 \
    if (!h_ || !strstr(h_, n_)) {                                                \
      fprintf(stderr, "%s:%d: '%s' does not contain '%s'\n", __FILE__, __LINE__, \
              h_ ? h_ : "(null)", n_);                                           \
      failures++;                                                                \
    }                                                                            \
  } while (0)

/* A busca call returns BUSCA_OK (the diag's message is printed otherwise). */
#define CHECK_OK(expr, diag)                                                     \
  do {                                                                           \
    busca_status st_ = (expr);                                                   \
    if (st_ != BUSCA_OK) {                                                       \
      fprintf(stderr, "%s:%d: %s: %s (%s)\n", __FILE__, __LINE__, #expr,         \
              busca_status_str(st_), (diag)->message);                           \
      failures++;                                                                \
    }                                                                            \
  } while (0)

#endif
