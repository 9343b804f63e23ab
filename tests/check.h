/* check.h - the checks of busca's C tests. Each test file is one program
 * that runs one case (argv[1]) and exits non-zero if `failures` grew; a
 * failed check prints "file:line: what" on stderr and the case goes on. */
#ifndef BUSCA_TEST_CHECK_H
#define BUSCA_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* A whole file in a NUL-terminated malloc'd buffer, its size in *len (may be
 * NULL); NULL if it cannot be opened. Aborts when out of memory. */
static inline char *check_read_file(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  char *buf = NULL;
  size_t cap = 0, n = 0;
  for (;;) {
    if (n + 4096 + 1 > cap) {
      cap = cap ? 2 * cap : 8192;
      char *b = (char *)realloc(buf, cap);
      if (!b) abort();
      buf = b;
    }
    size_t got = fread(buf + n, 1, 4096, fp);
    n += got;
    if (got == 0) break;
  }
  fclose(fp);
  buf[n] = 0;
  if (len) *len = n;
  return buf;
}

/* One case of a test program, and the program's main: `prog CASE` runs
 * one case, `prog all` every case with a line each, `prog --list` names
 * them. Exit 0 when no check failed, 1 when one did, 2 for an unknown
 * case or bad usage. */
typedef struct check_case {
  const char *name;
  void (*run)(void);
} check_case;

static inline int check_main(int argc, char **argv, const check_case *cases, size_t n) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s CASE | all | --list\n", argv[0]);
    return 2;
  }
  int all = strcmp(argv[1], "all") == 0, found = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!strcmp(argv[1], "--list")) {
      printf("%s\n", cases[i].name);
      found = 1;
      continue;
    }
    if (!all && strcmp(argv[1], cases[i].name) != 0) continue;
    found = 1;
    int before = failures;
    cases[i].run();
    if (all) printf("%-28s %s\n", cases[i].name, failures == before ? "ok" : "FAILED");
  }
  if (!found) {
    fprintf(stderr, "unknown case '%s'\n", argv[1]);
    return 2;
  }
  return failures ? 1 : 0;
}

#endif
