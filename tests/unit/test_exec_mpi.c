/* test_exec_mpi.c - busca_exec_mpi under mpirun (tests/unit/mpi_cases.cmake
 * runs each case with -n 2 and -n 4 --oversubscribe).
 *
 * Grids built here: a toy grid whose realisations differ in cost by 10x and
 * more (so rows arrive out of order and the reorder buffer is exercised),
 * and a CA grid on busca_run_realisation whose rows must be byte for byte
 * those of a sequential loop on rank 0. Rank 0 checks; every rank exits 0
 * unless a check failed, so mpirun's exit status is the verdict. */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "busca_csv.h"
#include "busca_exec_mpi.h"
#include "busca_run.h"

/* Toy grid ----------------------------------------------------------------- */

typedef struct toy {
  int64_t fail_at; /* realisation that fails, or -1 */
  int slow;        /* a realisation busy-waits r % 7 * slow microseconds */
} toy;

static busca_real_kind toy_kind(void *user, int64_t r) {
  (void)user;
  (void)r;
  return BUSCA_REAL_THREAD;
}

static double toy_cost(void *user, int64_t r) {
  (void)user;
  return 1.0 + (double)(r % 7);
}

static void spin_us(long us) {
  struct timespec t0, t;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  do clock_gettime(CLOCK_MONOTONIC, &t);
  while ((t.tv_sec - t0.tv_sec) * 1000000L + (t.tv_nsec - t0.tv_nsec) / 1000 < us);
}

static void toy_text(int64_t r, char *buf, size_t size) {
  uint64_t h = (uint64_t)r * 0x9e3779b97f4a7c15ULL;
  h ^= h >> 29;
  snprintf(buf, size, "%lld,%llu,%s", (long long)r, (unsigned long long)h,
           r % 5 == 0 ? "a longer row, with some text in it to vary the message size" : "x");
}

static busca_status toy_row(void *user, int64_t r, char **row, busca_diag *diag) {
  toy *t = user;
  if (r == t->fail_at)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "realisation %lld: made to fail",
                          (long long)r);
  spin_us((r % 7) * t->slow);
  char buf[256];
  toy_text(r, buf, sizeof buf);
  *row = strdup(buf);
  return *row ? BUSCA_OK : BUSCA_ERR_NOMEM;
}

/* Checks that rows come in order and are the rows of the sequence. */
typedef struct sink {
  int64_t shard, shards, next_i; /* next sequence index expected */
  int64_t count;
  int64_t fail_emit_at; /* emit returns an error here, or -1 */
  int64_t cancel_after; /* sets *cancel after this many rows, or -1 */
  volatile sig_atomic_t *cancel;
  int progress_calls;
  int64_t last_done;
  int bad;
} sink;

static busca_status toy_emit(void *user, int64_t r, const char *row, busca_diag *diag) {
  sink *s = user;
  int64_t want = s->shard + s->next_i * s->shards;
  if (r != want) {
    fprintf(stderr, "emit: realisation %lld, expected %lld\n", (long long)r, (long long)want);
    s->bad++;
  }
  char buf[256];
  toy_text(r, buf, sizeof buf);
  if (strcmp(row, buf)) {
    fprintf(stderr, "emit: row of %lld is '%s', expected '%s'\n", (long long)r, row, buf);
    s->bad++;
  }
  if (r == s->fail_emit_at)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write out.csv: made to fail");
  s->next_i++;
  s->count++;
  if (s->cancel_after >= 0 && s->count >= s->cancel_after && s->cancel) *s->cancel = 1;
  return BUSCA_OK;
}

static void toy_progress(void *user, int64_t done, int64_t total, double done_cost,
                         double total_cost, double elapsed) {
  sink *s = user;
  (void)elapsed;
  if (done < s->last_done || done > total || done_cost > total_cost + 1e-9) s->bad++;
  s->last_done = done;
  s->progress_calls++;
}

static int rank(void) { return busca_exec_mpi_rank(); }

typedef struct toy_case {
  int64_t total, start, shard, shards, fail_at, fail_emit_at, cancel_after;
  int slow;
} toy_case;

/* Runs the toy grid; returns the status, fills sum and diag (rank 0). */
static busca_status run_toy(const toy_case *c, sink *s, busca_exec_summary *sum,
                            busca_diag *d) {
  static volatile sig_atomic_t cancel;
  cancel = 0;
  toy t = {c->fail_at, c->slow};
  busca_grid g = {c->total, &t, toy_kind, toy_cost, toy_row};
  memset(s, 0, sizeof *s);
  s->shard = c->shards > 1 ? c->shard : 0;
  s->shards = c->shards > 1 ? c->shards : 1;
  s->next_i = c->start;
  s->fail_emit_at = c->fail_emit_at;
  s->cancel_after = c->cancel_after;
  s->cancel = &cancel;
  busca_exec_def def;
  memset(&def, 0, sizeof def);
  def.grid = &g;
  def.start = c->start;
  def.shard = c->shard;
  def.shards = c->shards;
  def.user = s;
  def.emit = toy_emit;
  def.progress = toy_progress;
  def.progress_interval = 0.001;
  def.cancel = &cancel;
  busca_diag_clear(d);
  busca_status st = busca_exec_mpi_setup(BUSCA_OK, d);
  CHECK_EQ(st, BUSCA_OK);
  return busca_exec_mpi(&def, sum, d);
}

static void case_order(void) {
  toy_case c = {300, 0, 0, 1, -1, -1, -1, 300};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  busca_status st = run_toy(&c, &s, &sum, &d);
  CHECK_EQ(st, BUSCA_OK);
  if (rank() != 0) return;
  CHECK_EQ(s.bad, 0);
  CHECK_EQ(s.count, 300);
  CHECK_EQ(sum.total, 300);
  CHECK_EQ(sum.next, 300);
  CHECK_EQ(sum.delivered, 300);
  CHECK(s.progress_calls > 0);
  CHECK_EQ(s.last_done, 300);
  printf("order: %lld rows in order on %d ranks in %.3f s\n", (long long)s.count, sum.jobs,
         sum.elapsed);
}

static void case_shard(void) {
  toy_case c = {101, 4, 2, 3, -1, -1, -1, 50}; /* shard 2 of 3: r = 2, 5, ...; from index 4 */
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  busca_status st = run_toy(&c, &s, &sum, &d);
  CHECK_EQ(st, BUSCA_OK);
  if (rank() != 0) return;
  CHECK_EQ(s.bad, 0);
  CHECK_EQ(sum.total, 33); /* 2, 5, ..., 98 */
  CHECK_EQ(sum.next, 33);
  CHECK_EQ(sum.delivered, 29);
  CHECK_EQ(s.count, 29);
}

static void case_empty(void) {
  toy_case c = {0, 0, 0, 1, -1, -1, -1, 0};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  CHECK_EQ(run_toy(&c, &s, &sum, &d), BUSCA_OK);
  if (rank() != 0) return;
  CHECK_EQ(s.count, 0);
  CHECK_EQ(sum.total, 0);
}

/* a sequence shorter than the ranks */
static void case_few(void) {
  toy_case c = {3, 0, 0, 1, -1, -1, -1, 100};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  CHECK_EQ(run_toy(&c, &s, &sum, &d), BUSCA_OK);
  if (rank() != 0) return;
  CHECK_EQ(s.bad, 0);
  CHECK_EQ(s.count, 3);
}

static void case_error(void) {
  toy_case c = {200, 0, 0, 1, 77, -1, -1, 100};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  busca_status st = run_toy(&c, &s, &sum, &d);
  if (rank() != 0) {
    CHECK_EQ(st, BUSCA_OK); /* rank 0 reports */
    return;
  }
  CHECK_EQ(st, BUSCA_ERR_RANGE);
  CHECK_EQ(s.bad, 0);
  CHECK_EQ(s.count, 77); /* the whole prefix before the failure */
  CHECK_EQ(sum.next, 77);
  CHECK(strstr(d.message, "realisation 77: made to fail") != NULL);
  CHECK(strstr(d.message, "rank ") == d.message);
  CHECK(strchr(d.message, '\n') == NULL);
  printf("error: '%s'\n", d.message);
}

static void case_emit_error(void) {
  toy_case c = {200, 0, 0, 1, -1, 50, -1, 100};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  busca_status st = run_toy(&c, &s, &sum, &d);
  if (rank() != 0) {
    CHECK_EQ(st, BUSCA_OK);
    return;
  }
  CHECK_EQ(st, BUSCA_ERR_IO);
  CHECK_EQ(s.count, 50);
  CHECK_EQ(sum.next, 50);
  CHECK(strstr(d.message, "cannot write out.csv") != NULL);
}

static void case_cancel(void) {
  toy_case c = {100000, 0, 0, 1, -1, -1, 40, 200};
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  busca_status st = run_toy(&c, &s, &sum, &d);
  if (rank() != 0) {
    CHECK_EQ(st, BUSCA_OK);
    return;
  }
  CHECK_EQ(st, BUSCA_ERR_INTERRUPTED);
  CHECK_EQ(s.bad, 0);
  CHECK(s.count >= 40 && s.count < 100);
  CHECK_EQ(sum.next, s.count);
  printf("cancel: stopped after %lld rows\n", (long long)s.count);
}

static void case_setup(void) {
  /* the last rank fails its set-up: every rank learns it, rank 0 names it */
  int size = 1;
  const char *e = getenv("OMPI_COMM_WORLD_SIZE");
  if (e) size = atoi(e);
  busca_diag d;
  busca_diag_clear(&d);
  busca_status mine = BUSCA_OK;
  if (rank() == size - 1 && size > 1)
    mine = busca_diag_set(&d, BUSCA_ERR_IO, "cannot read 'x.xml': No such file or directory");
  busca_status st = busca_exec_mpi_setup(mine, &d);
  if (size == 1) {
    CHECK_EQ(st, BUSCA_OK);
    return;
  }
  CHECK_EQ(st, BUSCA_ERR_IO);
  if (rank() == 0) {
    char want[128];
    snprintf(want, sizeof want, "rank %d: cannot read 'x.xml'", size - 1);
    CHECK(strstr(d.message, want) == d.message);
    printf("setup: '%s'\n", d.message);
  } else {
    CHECK_EQ(d.message[0], 0);
  }
}

/* CA grid -------------------------------------------------------------- */

typedef struct ca {
  busca_params p[3]; /* points: densities */
  int32_t trials;
} ca;

static busca_real_kind ca_kind(void *user, int64_t r) {
  (void)user;
  (void)r;
  return BUSCA_REAL_THREAD;
}

static busca_status ca_row(void *user, int64_t r, char **row, busca_diag *diag) {
  ca *g = user;
  int64_t point = r / g->trials;
  int32_t trial = (int32_t)(r % g->trials);
  busca_observables obs;
  busca_status st = busca_run_realisation(&g->p[point], trial, NULL, NULL, 0, &obs, diag);
  if (st != BUSCA_OK) return st;
  busca_csv_row cr = {"ca", "nasch", 1.65, point, trial, &g->p[point], &obs};
  size_t n = busca_csv_row_format(&cr, NULL, 0);
  *row = malloc(n + 1);
  if (!*row) return BUSCA_ERR_NOMEM;
  busca_csv_row_format(&cr, *row, n + 1);
  return BUSCA_OK;
}

typedef struct ca_sink {
  char **rows;
  int64_t n;
} ca_sink;

static busca_status ca_emit(void *user, int64_t r, const char *row, busca_diag *diag) {
  ca_sink *s = user;
  (void)diag;
  if (r != s->n) failures++;
  s->rows = realloc(s->rows, (size_t)(s->n + 1) * sizeof *s->rows);
  s->rows[s->n++] = strdup(row);
  return BUSCA_OK;
}

static void case_ca(void) {
  ca g;
  const char *dens[3] = {"0.1", "0.3", "0.6"};
  g.trials = 4;
  for (int k = 0; k < 3; k++) {
    g.p[k] = busca_params_default();
    busca_params_set(&g.p[k], "cells", "200", NULL);
    busca_params_set(&g.p[k], "transient", "200", NULL);
    busca_params_set(&g.p[k], "steps", "300", NULL);
    busca_params_set(&g.p[k], "density", dens[k], NULL);
    busca_params_set(&g.p[k], "trials", "4", NULL);
    CHECK_EQ(busca_params_resolve(&g.p[k], NULL), BUSCA_OK);
  }
  busca_grid grid = {12, &g, ca_kind, NULL, ca_row};
  ca_sink s = {NULL, 0};
  busca_exec_def def;
  memset(&def, 0, sizeof def);
  def.grid = &grid;
  def.shards = 1;
  def.user = &s;
  def.emit = ca_emit;
  busca_diag d;
  busca_diag_clear(&d);
  CHECK_EQ(busca_exec_mpi_setup(BUSCA_OK, &d), BUSCA_OK);
  busca_exec_summary sum;
  CHECK_EQ(busca_exec_mpi(&def, &sum, &d), BUSCA_OK);
  if (rank() == 0) {
    CHECK_EQ(s.n, 12);
    for (int64_t r = 0; r < s.n; r++) {
      char *want = NULL;
      CHECK_EQ(ca_row(&g, r, &want, &d), BUSCA_OK);
      if (want && strcmp(want, s.rows[r])) {
        fprintf(stderr, "row %lld differs:\n %s\n %s\n", (long long)r, s.rows[r], want);
        failures++;
      }
      free(want);
    }
  }
  for (int64_t r = 0; r < s.n; r++) free(s.rows[r]);
  free(s.rows);
}

static void case_launched(void) {
  /* started by mpirun: OpenMPI's environment says so */
  CHECK(busca_exec_mpi_launched());
  const char *e = getenv("OMPI_COMM_WORLD_RANK");
  CHECK(e != NULL);
  if (e) CHECK_EQ(busca_exec_mpi_rank(), atoi(e));
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_exec_mpi CASE\n");
    return 2;
  }
  const char *c = argv[1];
  if (!strcmp(c, "order")) case_order();
  else if (!strcmp(c, "shard")) case_shard();
  else if (!strcmp(c, "empty")) case_empty();
  else if (!strcmp(c, "few")) case_few();
  else if (!strcmp(c, "error")) case_error();
  else if (!strcmp(c, "emit_error")) case_emit_error();
  else if (!strcmp(c, "cancel")) case_cancel();
  else if (!strcmp(c, "setup")) case_setup();
  else if (!strcmp(c, "ca")) case_ca();
  else if (!strcmp(c, "launched")) case_launched();
  else {
    fprintf(stderr, "unknown case '%s'\n", c);
    return 2;
  }
  if (failures) fprintf(stderr, "rank %d: %d check(s) failed\n", rank(), failures);
  return failures ? 1 : 0;
}
