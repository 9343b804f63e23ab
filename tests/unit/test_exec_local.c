/* test_exec_local.c - busca_exec_local (src/experiment/busca_exec_local.c)
 * on a toy grid: rows in realisation order for any number of jobs, start
 * and shards, the first failure in order, cancel, and PROCESS realisations
 * in worker processes (this program itself: `test_exec_local _serve`),
 * including a worker that dies. */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <errno.h>
#include <sys/wait.h>
#include <unistd.h>

#include "busca_exec.h"
#include "../check.h"

/* Toy grid: row r is "r,<pid-free text>"; every 3rd realisation is a PROCESS
 * one when `processes` is set; realisation `fail_at` fails, `die_at` makes
 * its worker exit. Costs differ 10x. */
typedef struct toy {
  int processes;
  int64_t fail_at, die_at;
} toy;

static toy the_toy = {0, -1, -1};

static busca_real_kind toy_kind(void *user, int64_t r) {
  const toy *t = user;
  return t->processes && r % 3 == 0 ? BUSCA_REAL_PROCESS : BUSCA_REAL_THREAD;
}

static double toy_cost(void *user, int64_t r) {
  (void)user;
  return r % 3 == 0 ? 10.0 : 1.0;
}

static busca_status toy_row(void *user, int64_t r, char **row, busca_diag *diag) {
  const toy *t = user;
  if (r == t->fail_at) return busca_diag_set(diag, BUSCA_ERR_STATE, "toy failure");
  if (r == t->die_at && getenv("BUSCA_WORK_DIR")) _exit(3); /* only in a worker */
  struct timespec ts = {0, (long)(r % 7) * 200000L};
  nanosleep(&ts, NULL);
  char buf[64];
  snprintf(buf, sizeof buf, "%lld,%lld", (long long)r, (long long)(r * r));
  *row = strdup(buf);
  return BUSCA_OK;
}

static busca_grid toy_grid(int64_t total) {
  busca_grid g = {total, &the_toy, toy_kind, toy_cost, toy_row};
  return g;
}

typedef struct sink {
  char *text;
  size_t len;
  int64_t last;
  int ordered;
} sink;

static busca_status collect(void *user, int64_t r, const char *row, busca_diag *diag) {
  (void)diag;
  sink *s = user;
  if (r <= s->last) s->ordered = 0;
  s->last = r;
  size_t n = strlen(row);
  s->text = realloc(s->text, s->len + n + 2);
  memcpy(s->text + s->len, row, n);
  s->text[s->len + n] = '\n';
  s->len += n + 1;
  s->text[s->len] = '\0';
  return BUSCA_OK;
}

/* 0 when this process has no child left (all reaped). */
static int waitpid_any_left(void) {
  return waitpid(-1, NULL, WNOHANG) == -1 && errno == ECHILD ? 0 : 1;
}

/* The workers read the toy's settings from the environment. */
static void export_toy(void) {
  char v[32];
  snprintf(v, sizeof v, "%lld", (long long)the_toy.fail_at);
  setenv("TOY_FAIL_AT", v, 1);
  snprintf(v, sizeof v, "%lld", (long long)the_toy.die_at);
  setenv("TOY_DIE_AT", v, 1);
}

static char self[4096];
static char *worker_argv[] = {self, "_serve", NULL};

static busca_status run(int64_t total, int jobs, int64_t start, int64_t shard, int64_t shards,
                        sink *s, busca_exec_summary *sum, busca_diag *d) {
  busca_grid g = toy_grid(total);
  busca_exec_def def = busca_exec_def_default();
  def.grid = &g;
  def.jobs = jobs;
  def.start = start;
  def.shard = shard;
  def.shards = shards;
  def.user = s;
  def.emit = collect;
  def.worker_argv = worker_argv;
  export_toy();
  memset(s, 0, sizeof *s);
  s->last = -1;
  s->ordered = 1;
  busca_diag_clear(d);
  return busca_exec_local(&def, sum, d);
}

static char *expected(int64_t total, int64_t from, int64_t shard, int64_t shards) {
  size_t cap = (size_t)total * 48 + 2, len = 0;
  char *t = malloc(cap);
  t[0] = '\0';
  for (int64_t i = from; shard + i * shards < total; ++i) {
    int64_t r = shard + i * shards;
    len += (size_t)snprintf(t + len, cap - len, "%lld,%lld\n", (long long)r, (long long)(r * r));
  }
  return t;
}

static void order_case(int processes) {
  the_toy.processes = processes;
  the_toy.fail_at = the_toy.die_at = -1;
  for (int jobs = 1; jobs <= 3; ++jobs) {
    sink s;
    busca_exec_summary sum;
    busca_diag d;
    CHECK(run(50, jobs, 0, 0, 1, &s, &sum, &d) == BUSCA_OK);
    char *want = expected(50, 0, 0, 1);
    CHECK(s.text && !strcmp(s.text, want));
    CHECK(s.ordered);
    CHECK_EQ(sum.next, 50);
    CHECK_EQ(sum.delivered, 50);
    free(want);
    free(s.text);
    /* start and shards */
    CHECK(run(50, jobs, 4, 2, 3, &s, &sum, &d) == BUSCA_OK);
    want = expected(50, 4, 2, 3);
    CHECK(s.text && !strcmp(s.text, want));
    CHECK_EQ(sum.total, busca_exec_sequence_length(50, 2, 3));
    free(want);
    free(s.text);
  }
}

static void test_order(void) { order_case(0); }
static void test_processes(void) { order_case(1); }

static void test_failure(void) {
  for (int processes = 0; processes <= 1; ++processes) {
    the_toy.processes = processes;
    the_toy.fail_at = 21; /* a PROCESS realisation when processes */
    the_toy.die_at = -1;
    sink s;
    busca_exec_summary sum;
    busca_diag d;
    CHECK(run(40, 2, 0, 0, 1, &s, &sum, &d) == BUSCA_ERR_STATE);
    CHECK_HAS(d.message, "realisation 21: toy failure");
    char *want = expected(21, 0, 0, 1);
    CHECK(s.text && !strcmp(s.text, want));
    CHECK_EQ(sum.next, 21);
    free(want);
    free(s.text);
  }
}

static void test_worker_death(void) {
  the_toy.processes = 1;
  the_toy.fail_at = -1;
  the_toy.die_at = 12;
  sink s;
  busca_exec_summary sum;
  busca_diag d;
  CHECK(run(30, 2, 0, 0, 1, &s, &sum, &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "realisation 12: its worker process");
  CHECK_HAS(d.message, "exited with status 3");
  CHECK_EQ(sum.next, 12);
  free(s.text);
  /* no worker left behind: every child reaped */
  CHECK(waitpid_any_left() == 0);
}

static volatile sig_atomic_t cancel_flag;
static int emitted_before_cancel;

static busca_status cancelling(void *user, int64_t r, const char *row, busca_diag *diag) {
  if (r == 9) cancel_flag = 1;
  emitted_before_cancel++;
  return collect(user, r, row, diag);
}

static void test_cancel(void) {
  the_toy.processes = 1;
  the_toy.fail_at = the_toy.die_at = -1;
  busca_grid g = toy_grid(2000);
  busca_exec_def def = busca_exec_def_default();
  def.grid = &g;
  def.jobs = 2;
  sink s;
  memset(&s, 0, sizeof s);
  s.last = -1;
  s.ordered = 1;
  def.user = &s;
  def.emit = cancelling;
  def.cancel = &cancel_flag;
  def.worker_argv = worker_argv;
  export_toy();
  busca_exec_summary sum;
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_exec_local(&def, &sum, &d) == BUSCA_ERR_INTERRUPTED);
  CHECK(waitpid_any_left() == 0);
  CHECK(sum.next >= 10 && sum.next < 2000);
  CHECK(s.ordered);
  char *want = expected(sum.next, 0, 0, 1);
  CHECK(s.text && !strcmp(s.text, want));
  free(want);
  free(s.text);
}

static const check_case cases[] = {
    {"order", test_order},
    {"processes", test_processes},
    {"failure", test_failure},
    {"worker_death", test_worker_death},
    {"cancel", test_cancel},
};

int main(int argc, char **argv) {
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) self[n] = '\0';
  if (argc == 2 && !strcmp(argv[1], "_serve")) {
    /* a worker: the same toy grid, the processes flavour; die_at 12 */
    the_toy.processes = 1;
    the_toy.die_at = getenv("TOY_DIE_AT") ? atoll(getenv("TOY_DIE_AT")) : -1;
    the_toy.fail_at = getenv("TOY_FAIL_AT") ? atoll(getenv("TOY_FAIL_AT")) : -1;
    busca_grid g = toy_grid(1 << 20);
    busca_diag d;
    return busca_exec_serve(&g, 0, 1, &d) == BUSCA_OK ? 0 : 1;
  }
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
