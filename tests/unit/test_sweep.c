/* test_sweep.c - busca_sweep (order, resume, cancel, errors) and the
 * `busca sweep` command (cli_sweep_main). One ctest entry per case:
 * test_sweep <case>. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "busca_run.h"
#include "busca_sweep.h"
#include "cli_sweep.h"

#define CHECK(cond)                                                     \
  do {                                                                  \
    if (!(cond)) {                                                      \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      return 1;                                                         \
    }                                                                   \
  } while (0)

/* The test grid ---------------------------------------------------------- */

enum { POINTS = 6, TRIALS = 3 };

/* Point k: densities 0.05..0.55, bus fraction alternating 1 and 0.5,
 * a short run on a small ring; `bad_point` gets an invalid density. */
typedef struct grid {
  int64_t bad_point;
} grid;

static void fill_grid(const grid *g, int64_t point, busca_params *p) {
  p->road.cells = 120 + 40 * (int)(point % 3);
  p->road.density = 0.05 + 0.1 * (double)point;
  p->road.bus_fraction = point % 2 ? 0.5 : 1.0;
  p->road.alpha = 0.02;
  p->transient = 100;
  p->steps = 200;
  p->trials = TRIALS;
  p->seed = 7;
  if (g && point == g->bad_point) p->road.density = 1.5;
}

/* The fill_params callback of the plain grid (user is the collector). */
static busca_status fill(void *user, int64_t point, busca_params *p,
                         busca_diag *diag) {
  (void)user;
  (void)diag;
  fill_grid(NULL, point, p);
  return BUSCA_OK;
}

/* Results, serialised as text lines -------------------------------------- */

typedef struct collect {
  char *buf;
  size_t len, cap;
  int64_t count;          /* results received */
  int64_t cancel_after;   /* set *flag after this many results (0 = never) */
  int64_t fail_after;     /* return an error on result number this (0 = never) */
  int raise_signal;       /* cancel through raise(SIGINT) instead */
  volatile sig_atomic_t *flag;
  int64_t last_point;
  int32_t last_trial;
  int ordered;            /* 0 once a result came out of order */
} collect;

static void collect_init(collect *c) {
  memset(c, 0, sizeof *c);
  c->ordered = 1;
  c->last_point = -1;
  c->last_trial = -1;
}

static void append(collect *c, const char *s) {
  size_t n = strlen(s);
  if (c->len + n + 1 > c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 4096;
    while (cap < c->len + n + 1) cap *= 2;
    char *b = realloc(c->buf, cap);
    if (!b) abort();
    c->buf = b;
    c->cap = cap;
  }
  memcpy(c->buf + c->len, s, n + 1);
  c->len += n;
}

static void serialise(char *line, size_t size, int64_t point, int32_t trial,
                      const busca_params *p, const busca_observables *o) {
  snprintf(line, size,
           "%lld %d L=%d rho=%.17g fB=%.17g a=%.17g | n=%lld nb=%lld "
           "den=%.17g q=%.17g v=%.17g vb=%.17g vc=%.17g b=%lld wm=%.17g "
           "wmed=%.17g wq1=%.17g wq3=%.17g wmax=%lld sp=%lld sw=%lld fb=%lld "
           "tc=%lld hw=%lld hm=%.17g hcv=%.17g lc=%lld\n",
           (long long)point, (int)trial, p->road.cells, p->road.density,
           p->road.bus_fraction, p->road.alpha, (long long)o->vehicles,
           (long long)o->buses, o->density, o->flow, o->speed, o->speed_bus,
           o->speed_car, (long long)o->boarded, o->wait_mean, o->wait_median,
           o->wait_q1, o->wait_q3, (long long)o->wait_max, (long long)o->spawned,
           (long long)o->still_waiting, (long long)o->full_buses,
           (long long)o->t_cap, (long long)o->bus_headways, o->headway_mean,
           o->headway_cv, (long long)o->lane_changes);
}

static busca_status on_result(void *user, int64_t point, int32_t trial,
                              const busca_params *p,
                              const busca_observables *o, busca_diag *diag) {
  collect *c = user;
  char line[1024];
  if (c->fail_after && c->count + 1 == c->fail_after)
    return busca_diag_set(diag, BUSCA_ERR_IO, "disk full (test)");
  int64_t prev = c->last_point * TRIALS + c->last_trial;
  if (point * TRIALS + trial != prev + 1 && c->last_point >= 0) c->ordered = 0;
  c->last_point = point;
  c->last_trial = trial;
  serialise(line, sizeof line, point, trial, p, o);
  append(c, line);
  c->count++;
  if (c->cancel_after && c->count == c->cancel_after) {
    if (c->raise_signal) raise(SIGINT);
    else *c->flag = 1;
  }
  return BUSCA_OK;
}

static busca_sweep_def test_def(collect *c, int threads) {
  busca_sweep_def def = busca_sweep_def_default();
  def.points = POINTS;
  def.trials = TRIALS;
  def.threads = threads;
  def.fill_params = fill;
  def.on_result = on_result;
  def.user = c;
  return def;
}

/* Tests with a bad point bundle the collector and the grid in def.user. */
typedef struct both {
  collect c;
  grid g;
} both;

static busca_status fill_both(void *user, int64_t point, busca_params *p,
                              busca_diag *diag) {
  both *b = user;
  (void)diag;
  fill_grid(&b->g, point, p);
  return BUSCA_OK;
}

static busca_status result_both(void *user, int64_t point, int32_t trial,
                                const busca_params *p,
                                const busca_observables *o, busca_diag *diag) {
  both *b = user;
  return on_result(&b->c, point, trial, p, o, diag);
}

/* Runs the full grid on `threads` threads into c; returns the status. */
static busca_status run_all(collect *c, int threads, int64_t start,
                            busca_sweep_summary *sum, busca_diag *d) {
  busca_sweep_def def = test_def(c, threads);
  def.start = start;
  return busca_sweep_run(&def, sum, d);
}

/* Cases: library ---------------------------------------------------------- */

/* Identical results, in realisation order, for 1, 2 and 3 threads. */
static int case_threads(void) {
  collect ref;
  collect_init(&ref);
  busca_diag d;
  busca_sweep_summary sum;
  CHECK(run_all(&ref, 1, 0, &sum, &d) == BUSCA_OK);
  CHECK(ref.count == POINTS * TRIALS && ref.ordered);
  CHECK(sum.total == POINTS * TRIALS && sum.next == sum.total);
  CHECK(sum.delivered == sum.total && sum.threads == 1);
  for (int k = 2; k <= 3; k++) {
    for (int rep = 0; rep < 3; rep++) {
      collect c;
      collect_init(&c);
      CHECK(run_all(&c, k, 0, &sum, &d) == BUSCA_OK);
      CHECK(sum.threads == k);
      CHECK(c.ordered && c.count == ref.count);
      CHECK(c.len == ref.len && memcmp(c.buf, ref.buf, c.len) == 0);
      free(c.buf);
    }
  }
  free(ref.buf);
  return 0;
}

/* Each result equals a direct busca_run_realisation of the same point and
 * trial (the sweep adds nothing and loses nothing). */
static int case_direct(void) {
  collect c;
  collect_init(&c);
  busca_diag d;
  CHECK(run_all(&c, 2, 0, NULL, &d) == BUSCA_OK);
  collect direct;
  collect_init(&direct);
  for (int64_t k = 0; k < POINTS; k++) {
    for (int32_t t = 0; t < TRIALS; t++) {
      busca_params p = busca_params_default();
      busca_observables o;
      char line[1024];
      CHECK(fill(NULL, k, &p, &d) == BUSCA_OK);
      CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
      CHECK(busca_run_realisation(&p, t, NULL, NULL, 0, &o, &d) == BUSCA_OK);
      serialise(line, sizeof line, k, t, &p, &o);
      append(&direct, line);
    }
  }
  CHECK(c.len == direct.len && memcmp(c.buf, direct.buf, c.len) == 0);
  free(c.buf);
  free(direct.buf);
  return 0;
}

/* Lockstep: a grid with more trials than a block (single-lane points the
 * vector kernel covers, and points it does not) gives the same results
 * with blocks of trials (busca_run_trials) as one realisation at a time,
 * on 1, 2 and 3 threads and from a start inside a block. */
enum { LS_POINTS = 4, LS_TRIALS = 37 };

static busca_status fill_lockstep(void *user, int64_t point, busca_params *p,
                                  busca_diag *diag) {
  (void)user;
  (void)diag;
  p->road.cells = 150 + 30 * (int)point;
  p->road.density = 0.15 + 0.1 * (double)point;
  p->road.alpha = 0.03;
  if (point == 1) {
    p->road.capacity = 4;
    p->road.dwell = 2;
  } else if (point == 2) {
    p->road.lanes = 2;
    p->road.bus_fraction = 0.5;
  } else if (point == 3) {
    p->road.update = BUSCA_UPDATE_SEQUENTIAL;
  }
  p->transient = 40;
  p->steps = 120;
  p->trials = LS_TRIALS;
  p->seed = 5;
  return BUSCA_OK;
}

static busca_status result_lockstep(void *user, int64_t point, int32_t trial,
                                    const busca_params *p, const busca_observables *o,
                                    busca_diag *diag) {
  (void)diag;
  collect *c = user;
  char line[1024];
  int64_t r = point * LS_TRIALS + trial;
  if (r != c->count + c->last_point) c->ordered = 0; /* last_point: the start */
  serialise(line, sizeof line, point, trial, p, o);
  append(c, line);
  c->count++;
  return BUSCA_OK;
}

static busca_status run_lockstep(collect *c, int threads, int lockstep, int64_t start) {
  collect_init(c);
  c->last_point = start;
  busca_sweep_def def = busca_sweep_def_default();
  def.points = LS_POINTS;
  def.trials = LS_TRIALS;
  def.threads = threads;
  def.lockstep = lockstep;
  def.start = start;
  def.fill_params = fill_lockstep;
  def.on_result = result_lockstep;
  def.user = c;
  busca_diag d;
  busca_status st = busca_sweep_run(&def, NULL, &d);
  if (st != BUSCA_OK) fprintf(stderr, "  sweep: %s\n", d.message);
  return st;
}

static int case_lockstep(void) {
  collect ref;
  CHECK(run_lockstep(&ref, 1, 0, 0) == BUSCA_OK);
  CHECK(ref.ordered && ref.count == LS_POINTS * LS_TRIALS);
  for (int threads = 1; threads <= 3; threads++) {
    for (int lockstep = 0; lockstep <= 1; lockstep++) {
      collect c;
      CHECK(run_lockstep(&c, threads, lockstep, 0) == BUSCA_OK);
      CHECK(c.ordered && c.count == ref.count);
      CHECK(c.len == ref.len && memcmp(c.buf, ref.buf, c.len) == 0);
      free(c.buf);
    }
    /* from realisation 20 (trial 20 of point 0, inside a block) */
    collect c;
    CHECK(run_lockstep(&c, threads, 1, 20) == BUSCA_OK);
    CHECK(c.ordered && c.count == ref.count - 20);
    const char *tail = ref.buf;
    for (int k = 0; k < 20; k++) tail = strchr(tail, '\n') + 1;
    CHECK(c.len == ref.len - (size_t)(tail - ref.buf) && memcmp(c.buf, tail, c.len) == 0);
    free(c.buf);
  }
  free(ref.buf);
  return 0;
}

/* Interrupt after k results, resume from the summary's `next`: the two
 * parts concatenated equal an uninterrupted run, for several k and threads. */
static int case_resume(void) {
  collect ref;
  collect_init(&ref);
  busca_diag d;
  CHECK(run_all(&ref, 1, 0, NULL, &d) == BUSCA_OK);
  const int64_t stops[] = {1, 4, 9, POINTS * TRIALS - 1};
  for (size_t s = 0; s < sizeof stops / sizeof stops[0]; s++) {
    for (int threads = 1; threads <= 3; threads++) {
      volatile sig_atomic_t flag = 0;
      collect c;
      collect_init(&c);
      c.cancel_after = stops[s];
      c.flag = &flag;
      busca_sweep_def def = test_def(&c, threads);
      def.cancel = &flag;
      busca_sweep_summary sum;
      busca_status st = busca_sweep_run(&def, &sum, &d);
      CHECK(st == BUSCA_ERR_INTERRUPTED || (st == BUSCA_OK && sum.next == sum.total));
      CHECK(sum.next == c.count && c.count >= stops[s]);
      CHECK(c.len <= ref.len && memcmp(c.buf, ref.buf, c.len) == 0);
      c.cancel_after = 0;
      flag = 0;
      def.start = sum.next;
      CHECK(busca_sweep_run(&def, &sum, &d) == BUSCA_OK);
      CHECK(sum.next == sum.total && c.count == ref.count);
      CHECK(c.len == ref.len && memcmp(c.buf, ref.buf, c.len) == 0);
      free(c.buf);
    }
  }
  free(ref.buf);
  return 0;
}

static volatile sig_atomic_t sigint_flag = 0;
static void on_sigint(int sig) {
  (void)sig;
  sigint_flag = 1;
}

/* A cancelled sweep delivers a consistent prefix and says so; a flag set
 * before the start delivers nothing; SIGINT through a handler works. */
static int case_cancel(void) {
  collect ref;
  collect_init(&ref);
  busca_diag d;
  CHECK(run_all(&ref, 1, 0, NULL, &d) == BUSCA_OK);

  volatile sig_atomic_t flag = 1;
  collect c;
  collect_init(&c);
  busca_sweep_def def = test_def(&c, 2);
  def.cancel = &flag;
  busca_sweep_summary sum;
  CHECK(busca_sweep_run(&def, &sum, &d) == BUSCA_ERR_INTERRUPTED);
  CHECK(d.status == BUSCA_ERR_INTERRUPTED && strstr(d.message, "interrupted"));
  CHECK(c.count == 0 && sum.next == 0 && sum.delivered == 0);

  signal(SIGINT, on_sigint);
  collect_init(&c);
  c.cancel_after = 5;
  c.raise_signal = 1;
  def = test_def(&c, 3);
  def.cancel = &sigint_flag;
  busca_status st = busca_sweep_run(&def, &sum, &d);
  signal(SIGINT, SIG_DFL);
  CHECK(sigint_flag == 1);
  CHECK(st == BUSCA_ERR_INTERRUPTED || st == BUSCA_OK);
  CHECK(c.ordered && c.count == sum.next && c.count >= 5);
  CHECK(st == BUSCA_OK || sum.next < sum.total);
  CHECK(memcmp(c.buf, ref.buf, c.len) == 0);
  free(c.buf);
  free(ref.buf);
  return 0;
}

/* A bad point stops the sweep: everything before it is delivered, the
 * status is the resolve error and the message names point and trial. */
static int case_error(void) {
  collect ref;
  collect_init(&ref);
  busca_diag d;
  CHECK(run_all(&ref, 1, 0, NULL, &d) == BUSCA_OK);
  for (int threads = 1; threads <= 3; threads++) {
    both b;
    collect_init(&b.c);
    b.g.bad_point = 3;
    busca_sweep_def def = test_def(&b.c, threads);
    def.user = &b;
    def.fill_params = fill_both;
    def.on_result = result_both;
    busca_sweep_summary sum;
    busca_diag_clear(&d);
    busca_status st = busca_sweep_run(&def, &sum, &d);
    CHECK(st != BUSCA_OK && st != BUSCA_ERR_INTERRUPTED);
    CHECK(d.status == st);
    CHECK(strstr(d.message, "point 3 trial 0") != NULL);
    CHECK(strstr(d.message, "density") != NULL);
    CHECK(sum.next == 3 * TRIALS && b.c.count == 3 * TRIALS && b.c.ordered);
    CHECK(memcmp(b.c.buf, ref.buf, b.c.len) == 0);
    free(b.c.buf);
  }
  free(ref.buf);
  return 0;
}

/* An error from on_result (say, a full disk) stops the sweep with it. */
static int case_result_error(void) {
  for (int threads = 1; threads <= 3; threads++) {
    collect c;
    collect_init(&c);
    c.fail_after = 4;
    busca_diag d;
    busca_sweep_summary sum;
    CHECK(run_all(&c, threads, 0, &sum, &d) == BUSCA_ERR_IO);
    CHECK(strstr(d.message, "disk full") != NULL);
    CHECK(c.count == 3 && sum.next == 3);
    free(c.buf);
  }
  return 0;
}

typedef struct progress_log {
  collect c;
  int calls;
  int64_t last_done, total;
  int monotone;
  double last_elapsed;
} progress_log;

static void on_progress(void *user, int64_t done, int64_t total, double elapsed) {
  progress_log *p = user;
  if (done < p->last_done || elapsed < p->last_elapsed) p->monotone = 0;
  p->calls++;
  p->last_done = done;
  p->total = total;
  p->last_elapsed = elapsed;
}

static busca_status result_progress(void *user, int64_t point, int32_t trial,
                                    const busca_params *p,
                                    const busca_observables *o, busca_diag *d) {
  progress_log *log = user;
  return on_result(&log->c, point, trial, p, o, d);
}

/* Progress is reported on the calling thread, monotone, ending at total;
 * a start past 0 counts the skipped realisations as done. */
static int case_progress(void) {
  progress_log log;
  memset(&log, 0, sizeof log);
  collect_init(&log.c);
  log.monotone = 1;
  busca_sweep_def def = test_def(&log.c, 2);
  def.user = &log;
  def.on_result = result_progress;
  def.on_progress = on_progress;
  def.progress_interval = 0;
  def.start = 5;
  busca_diag d;
  busca_sweep_summary sum;
  CHECK(busca_sweep_run(&def, &sum, &d) == BUSCA_OK);
  CHECK(log.calls >= 1 && log.monotone);
  CHECK(log.last_done == POINTS * TRIALS && log.total == POINTS * TRIALS);
  CHECK(log.c.count == POINTS * TRIALS - 5 && sum.delivered == log.c.count);
  CHECK(log.c.ordered && log.c.last_point == POINTS - 1);
  free(log.c.buf);
  return 0;
}

/* Edge cases of the definition: start at the end, more threads than work,
 * invalid definitions. */
static int case_limits(void) {
  collect c;
  collect_init(&c);
  busca_diag d;
  busca_sweep_summary sum;
  CHECK(run_all(&c, 2, POINTS * TRIALS, &sum, &d) == BUSCA_OK);
  CHECK(c.count == 0 && sum.next == POINTS * TRIALS && sum.delivered == 0);

  busca_sweep_def def = test_def(&c, 16);
  def.start = POINTS * TRIALS - 2;
  CHECK(busca_sweep_run(&def, &sum, &d) == BUSCA_OK);
  CHECK(c.count == 2 && sum.threads == 2);

  def = test_def(&c, 0);
  def.start = POINTS * TRIALS + 1;
  CHECK(busca_sweep_run(&def, NULL, &d) == BUSCA_ERR_RANGE);
  CHECK(strstr(d.message, "start") != NULL);
  def = test_def(&c, -1);
  CHECK(busca_sweep_run(&def, NULL, &d) == BUSCA_ERR_RANGE);
  def = test_def(&c, 1);
  def.points = 0;
  CHECK(busca_sweep_run(&def, NULL, &d) == BUSCA_ERR_RANGE);
  def = test_def(&c, 1);
  def.on_result = NULL;
  CHECK(busca_sweep_run(&def, NULL, &d) == BUSCA_ERR_INVALID);
  CHECK(busca_sweep_online_cpus() >= 1);
  free(c.buf);
  return 0;
}


/* Cases: the command ------------------------------------------------------ */

static char tmpdir[64];

static int make_tmpdir(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/busca-sweep-XXXXXX");
  return mkdtemp(tmpdir) != NULL;
}

static void tmp_path(char *buf, size_t size, const char *name) {
  snprintf(buf, size, "%s/%s", tmpdir, name);
}

static void remove_tmpdir(void) {
  const char *names[] = {"s.xml", "s2.xml", "big.xml", "bad.xml", "ref.csv", "out.csv",
                         "out.csv.partial", "err.txt", "stdout.txt", "big.csv",
                         "big.csv.partial", "ref-big.csv"};
  char p[256];
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    tmp_path(p, sizeof p, names[k]);
    unlink(p);
  }
  rmdir(tmpdir);
}

static int write_file(const char *path, const char *data, size_t len) {
  FILE *fp = fopen(path, "wb");
  if (!fp) return 0;
  size_t n = fwrite(data, 1, len, fp);
  return fclose(fp) == 0 && n == len;
}

/* Whole file into a NUL-terminated buffer (NULL if missing). */
static char *read_file(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  char *buf = NULL;
  size_t cap = 0, n = 0;
  for (;;) {
    if (n + 4096 + 1 > cap) {
      cap = cap ? 2 * cap : 8192;
      char *b = realloc(buf, cap);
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

static int exists(const char *path) { return access(path, F_OK) == 0; }

static size_t count_lines(const char *s) {
  size_t n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

/* A tiny scenario: 2 x 2 points, 2 trials, short runs. */
static const char *const small_xml =
    "<?xml version=\"1.0\"?>\n"
    "<busca-scenario name=\"test\" seed=\"3\" trials=\"2\">\n"
    "  <!-- test grid -->\n"
    "  <param key=\"cells\" value=\"150\"/>\n"
    "  <param key=\"transient\" value=\"60\"/>\n"
    "  <param key=\"steps\" value=\"120\"/>\n"
    "  <sweep key=\"bus_fraction\" values=\"0.5 1\"/>\n"
    "  <sweep key=\"density\" values=\"0.1 0.35\"/>\n"
    "</busca-scenario>\n";

/* Runs cli_sweep_main with fd 1 and 2 sent to files in tmpdir. */
static int run_cli(int argc, char **argv) {
  char out[256], err[256];
  tmp_path(out, sizeof out, "stdout.txt");
  tmp_path(err, sizeof err, "err.txt");
  fflush(stdout);
  fflush(stderr);
  int saved_out = dup(1), saved_err = dup(2);
  int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(fo, 1);
  dup2(fe, 2);
  close(fo);
  close(fe);
  int rc = cli_sweep_main(argc, argv);
  fflush(stdout);
  fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  return rc;
}

static char *captured(const char *name) {
  char p[256];
  tmp_path(p, sizeof p, name);
  return read_file(p, NULL);
}

/* Writes the small scenario and runs it into `csv` on `threads` threads. */
static int sweep_small(const char *csv_name, const char *threads) {
  char xml[256], csv[256];
  tmp_path(xml, sizeof xml, "s.xml");
  tmp_path(csv, sizeof csv, csv_name);
  if (!exists(xml) && !write_file(xml, small_xml, strlen(small_xml))) return -1;
  char *argv[] = {"sweep", xml, "-o", csv, "--threads", (char *)threads, "--quiet", NULL};
  return run_cli(7, argv);
}

/* -o FILE gives the complete table (header + one row per realisation), no
 * .partial left, and the same bytes as stdout and as any thread count. */
static int case_cli_output(void) {
  CHECK(make_tmpdir());
  char ref[256], partial[256];
  tmp_path(ref, sizeof ref, "ref.csv");
  tmp_path(partial, sizeof partial, "ref.csv.partial");
  CHECK(sweep_small("ref.csv", "1") == 0);
  CHECK(exists(ref) && !exists(partial));
  size_t len;
  char *a = read_file(ref, &len);
  CHECK(a && count_lines(a) == 1 + 2 * 2 * 2);
  CHECK(strncmp(a, "model,", 6) == 0 && strstr(a, "\nca,nasch,1.65,3,1,") != NULL);
  char *err = captured("err.txt");
  CHECK(err && err[0] == 0); /* --quiet and not a terminal: nothing */
  free(err);
  const char *threads[] = {"2", "3", "0"};
  for (size_t k = 0; k < 3; k++) {
    CHECK(sweep_small("out.csv", threads[k]) == 0);
    char out[256];
    tmp_path(out, sizeof out, "out.csv");
    size_t n;
    char *b = read_file(out, &n);
    CHECK(b && n == len && memcmp(a, b, n) == 0);
    free(b);
  }
  char xml[256];
  tmp_path(xml, sizeof xml, "s.xml");
  char *argv[] = {"sweep", "--quiet", xml, NULL};
  CHECK(run_cli(3, argv) == 0);
  char *so = captured("stdout.txt");
  CHECK(so && strcmp(so, a) == 0);
  free(so);
  /* without --quiet a one-line summary goes to stderr */
  char out[256];
  tmp_path(out, sizeof out, "out.csv");
  char *argv2[] = {"sweep", xml, "-o", out, NULL};
  CHECK(run_cli(4, argv2) == 0);
  err = captured("err.txt");
  CHECK(err && count_lines(err) == 1 && strncmp(err, "busca sweep: ", 13) == 0);
  free(err);
  free(a);
  remove_tmpdir();
  return 0;
}

/* An interrupted FILE.partial (complete rows, then a cut-off line) resumes
 * to the identical file, automatically and with --resume; a cut-off header
 * starts afresh; a .partial of another scenario is replaced, or refused
 * with --resume. */
static int case_cli_resume(void) {
  CHECK(make_tmpdir());
  char ref[256], out[256], partial[256], xml[256];
  tmp_path(ref, sizeof ref, "ref.csv");
  tmp_path(out, sizeof out, "out.csv");
  tmp_path(partial, sizeof partial, "out.csv.partial");
  tmp_path(xml, sizeof xml, "s.xml");
  CHECK(sweep_small("ref.csv", "2") == 0);
  size_t len;
  char *a = read_file(ref, &len);
  CHECK(a);
  const char *line2 = strchr(a, '\n') + 1;       /* first data row */
  const char *line5 = line2;
  for (int k = 0; k < 3; k++) line5 = strchr(line5, '\n') + 1;
  size_t cuts[] = {(size_t)(line5 - a) + 17, (size_t)(line5 - a), (size_t)(line2 - a),
                   (size_t)(line2 - a) - 1, 10, 0, len - 1};
  for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
    for (int explicit_resume = 0; explicit_resume <= 1; explicit_resume++) {
      CHECK(write_file(partial, a, cuts[c]));
      char *argv[] = {"sweep", xml, "-o", out, "--quiet", "-j", "3", "--resume", NULL};
      CHECK(run_cli(explicit_resume ? 8 : 7, argv) == 0);
      CHECK(!exists(partial));
      size_t n;
      char *b = read_file(out, &n);
      CHECK(b && n == len && memcmp(a, b, n) == 0);
      free(b);
      unlink(out);
    }
  }
  /* resuming prints where it resumes from (without --quiet) */
  CHECK(write_file(partial, a, (size_t)(line5 - a)));
  char *argv_v[] = {"sweep", xml, "-o", out, NULL};
  CHECK(run_cli(4, argv_v) == 0);
  char *err = captured("err.txt");
  CHECK(err && strstr(err, "resuming") && strstr(err, "after 3 of 8"));
  free(err);

  /* rows of another scenario (seed 4 instead of 3) */
  char other[256];
  tmp_path(other, sizeof other, "s2.xml");
  char *xml2 = strdup(small_xml);
  *strstr(xml2, "seed=\"3\"") = 0;
  char buf[2048];
  snprintf(buf, sizeof buf, "%sseed=\"4\"%s", xml2, strstr(small_xml, "seed=\"3\"") + 8);
  free(xml2);
  CHECK(write_file(other, buf, strlen(buf)));
  char *argv_o[] = {"sweep", other, "-o", out, "--quiet", NULL};
  CHECK(run_cli(5, argv_o) == 0);
  char *b = read_file(out, NULL);
  CHECK(b && strcmp(a, b) != 0);
  /* its rows as a partial of the first scenario: refused with --resume ... */
  CHECK(write_file(partial, b, strlen(b) / 2));
  free(b);
  char *argv_r[] = {"sweep", xml, "-o", out, "--quiet", "--resume", NULL};
  CHECK(run_cli(6, argv_r) == 1);
  err = captured("err.txt");
  CHECK(err && count_lines(err) == 1 && strstr(err, "cannot resume") && strstr(err, "seed"));
  free(err);
  CHECK(exists(partial));
  /* ... and replaced, with a warning, without it */
  char *argv_a[] = {"sweep", xml, "-o", out, NULL};
  CHECK(run_cli(4, argv_a) == 0);
  err = captured("err.txt");
  CHECK(err && strstr(err, "warning") && strstr(err, "starting afresh"));
  free(err);
  size_t n;
  b = read_file(out, &n);
  CHECK(b && n == len && memcmp(a, b, n) == 0);
  free(b);
  free(a);
  remove_tmpdir();
  return 0;
}

/* SIGINT during a run: exit 128 + SIGINT, FILE.partial kept with whole rows
 * and a message on how to resume; running again completes the same file. */
static const char *const big_xml =
    "<busca-scenario seed=\"5\" trials=\"40\">\n"
    "  <param key=\"cells\" value=\"1000\"/>\n"
    "  <param key=\"transient\" value=\"500\"/>\n"
    "  <param key=\"steps\" value=\"1500\"/>\n"
    "  <sweep key=\"density\" values=\"0.2 0.3\"/>\n"
    "</busca-scenario>\n";

static volatile sig_atomic_t late_signals = 0;
static void count_signal(int sig) {
  (void)sig;
  late_signals++;
}

typedef struct watcher {
  char path[256];
  atomic_int done;
} watcher;

/* Sends SIGINT to the process once the partial file holds 3 lines. */
static void *watch(void *arg) {
  watcher *w = arg;
  struct timespec ms = {0, 1000000};
  while (!atomic_load(&w->done)) {
    char *s = read_file(w->path, NULL);
    size_t lines = s ? count_lines(s) : 0;
    free(s);
    if (lines >= 3) {
      kill(getpid(), SIGINT);
      return NULL;
    }
    nanosleep(&ms, NULL);
  }
  return NULL;
}

static int case_cli_interrupt(void) {
  CHECK(make_tmpdir());
  char xml[256], ref[256], out[256], partial[256];
  tmp_path(xml, sizeof xml, "big.xml");
  tmp_path(ref, sizeof ref, "ref-big.csv");
  tmp_path(out, sizeof out, "big.csv");
  tmp_path(partial, sizeof partial, "big.csv.partial");
  CHECK(write_file(xml, big_xml, strlen(big_xml)));
  char *argv_ref[] = {"sweep", xml, "-o", ref, "--quiet", NULL};
  CHECK(run_cli(5, argv_ref) == 0);
  size_t len;
  char *a = read_file(ref, &len);
  CHECK(a && count_lines(a) == 81);

  signal(SIGINT, count_signal); /* a signal arriving after the run is harmless */
  watcher w;
  snprintf(w.path, sizeof w.path, "%s", partial);
  atomic_init(&w.done, 0);
  pthread_t tid;
  CHECK(pthread_create(&tid, NULL, watch, &w) == 0);
  char *argv[] = {"sweep", xml, "-o", out, "-j", "1", NULL};
  int rc = run_cli(6, argv);
  atomic_store(&w.done, 1);
  pthread_join(tid, NULL);
  CHECK(rc == 128 + SIGINT);
  CHECK(!exists(out) && exists(partial));
  char *err = captured("err.txt");
  CHECK(err && strstr(err, "busca sweep: interrupted after") && strstr(err, "resume"));
  CHECK(count_lines(err) == 1);
  free(err);
  size_t n;
  char *p = read_file(partial, &n);
  CHECK(p && n < len && memcmp(p, a, n) == 0 && p[n - 1] == '\n');
  free(p);
  char *argv2[] = {"sweep", xml, "-o", out, "-j", "2", "--quiet", NULL};
  CHECK(run_cli(7, argv2) == 0);
  char *b = read_file(out, &n);
  CHECK(b && n == len && memcmp(a, b, n) == 0 && !exists(partial));
  free(b);
  free(a);
  signal(SIGINT, SIG_DFL);
  remove_tmpdir();
  return 0;
}

/* Checks that a failed run gives `rc` and one "busca sweep: " line
 * containing `needle`. */
static int expect_error(int argc, char **argv, int rc, const char *needle) {
  int got = run_cli(argc, argv);
  char *err = captured("err.txt");
  int ok = got == rc && err && count_lines(err) == 1 &&
           strncmp(err, "busca sweep: ", 13) == 0 && strstr(err, needle);
  if (!ok) fprintf(stderr, "rc %d (want %d), stderr: %s\n", got, rc, err ? err : "(none)");
  free(err);
  return ok;
}

/* A missing or bad scenario fails with one line; nothing is written. */
static int case_cli_bad_path(void) {
  CHECK(make_tmpdir());
  char xml[256], out[256], partial[256];
  tmp_path(out, sizeof out, "out.csv");
  tmp_path(partial, sizeof partial, "out.csv.partial");
  char *argv[] = {"sweep", "/nonexistent/scenario.xml", "-o", out, NULL};
  CHECK(expect_error(4, argv, 2, "/nonexistent/scenario.xml"));
  CHECK(!exists(out) && !exists(partial));

  tmp_path(xml, sizeof xml, "bad.xml");
  const char *bad = "<busca-scenario trials=\"2\">\n  <param key=\"density\" value=\"1.5\"/>\n"
                    "</busca-scenario>\n";
  CHECK(write_file(xml, bad, strlen(bad)));
  char *argv2[] = {"sweep", xml, "-o", out, NULL};
  CHECK(expect_error(4, argv2, 2, ":2:"));
  CHECK(!exists(out) && !exists(partial));

  /* valid values, an impossible combination at one point */
  bad = "<busca-scenario>\n  <param key=\"lanes\" value=\"2\"/>\n"
        "  <sweep key=\"bus_fraction\" values=\"0.25 0.75\"/>\n</busca-scenario>\n";
  CHECK(write_file(xml, bad, strlen(bad)));
  CHECK(expect_error(4, argv2, 2, "point 1 (bus_fraction=0.75)"));
  CHECK(!exists(out) && !exists(partial));

  bad = "<busca-scenario>\n  <sweep key=\"trials\" values=\"1 2\"/>\n</busca-scenario>\n";
  CHECK(write_file(xml, bad, strlen(bad)));
  CHECK(expect_error(4, argv2, 2, "trials cannot be swept"));

  char dir_out[256];
  tmp_path(dir_out, sizeof dir_out, "no-such-dir/out.csv");
  CHECK(write_file(xml, small_xml, strlen(small_xml)));
  char *argv3[] = {"sweep", xml, "-o", dir_out, NULL};
  CHECK(expect_error(4, argv3, 1, "cannot create"));
  remove_tmpdir();
  return 0;
}

/* Bad command lines: exit 2 and one line naming the problem. */
static int case_cli_bad_args(void) {
  CHECK(make_tmpdir());
  char *a1[] = {"sweep", NULL};
  CHECK(expect_error(1, a1, 2, "missing SCENARIO"));
  char *a2[] = {"sweep", "x.xml", "--frobnicate", NULL};
  CHECK(expect_error(3, a2, 2, "unknown option '--frobnicate'"));
  char *a3[] = {"sweep", "x.xml", "--threads", "many", NULL};
  CHECK(expect_error(4, a3, 2, "bad value 'many' for --threads"));
  char *a4[] = {"sweep", "x.xml", "--resume", NULL};
  CHECK(expect_error(3, a4, 2, "--resume needs -o"));
  char *a5[] = {"sweep", "x.xml", "-o", NULL};
  CHECK(expect_error(3, a5, 2, "needs a value"));
  char *a6[] = {"sweep", "x.xml", "y.xml", NULL};
  CHECK(expect_error(3, a6, 2, "unexpected argument 'y.xml'"));
  char *a7[] = {"sweep", "x.xml", "--threads=-3", NULL};
  CHECK(expect_error(3, a7, 2, "--threads"));
  remove_tmpdir();
  return 0;
}

/* --help: usage with every option and the scenario format, exit 0. */
static int case_cli_help(void) {
  CHECK(make_tmpdir());
  char *argv[] = {"sweep", "--help", NULL};
  CHECK(run_cli(2, argv) == 0);
  char *out = captured("stdout.txt");
  CHECK(out && strncmp(out, "usage: busca sweep SCENARIO", 27) == 0);
  const char *needles[] = {"--threads", "--output", "--resume", "--quiet", "--help",
                           "<busca-scenario", "<sweep", "<param", "log10-from",
                           "bus_fraction", "partial"};
  for (size_t k = 0; k < sizeof needles / sizeof needles[0]; k++)
    CHECK(strstr(out, needles[k]) != NULL);
  free(out);
  char *err = captured("err.txt");
  CHECK(err && err[0] == 0);
  free(err);
  remove_tmpdir();
  return 0;
}

/* Every scenario file in the directory given on the command line parses
 * and passes the point checks (busca sweep --dry-run). */
static const char *case_arg = NULL;

static int case_scenarios(void) {
  CHECK(case_arg != NULL);
  CHECK(make_tmpdir());
  DIR *dp = opendir(case_arg);
  CHECK(dp != NULL);
  int files = 0;
  struct dirent *e;
  while ((e = readdir(dp)) != NULL) {
    size_t n = strlen(e->d_name);
    if (n < 5 || strcmp(e->d_name + n - 4, ".xml")) continue;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", case_arg, e->d_name);
    char *argv[] = {"sweep", "--dry-run", path, NULL};
    int rc = run_cli(3, argv);
    char *out = captured("stdout.txt");
    if (rc != 0) {
      char *err = captured("err.txt");
      fprintf(stderr, "%s: %s", e->d_name, err ? err : "?\n");
      free(err);
    }
    CHECK(rc == 0 && out && strstr(out, "realisations"));
    free(out);
    files++;
  }
  closedir(dp);
  CHECK(files >= 1);
  remove_tmpdir();
  return 0;
}

/* Driver ------------------------------------------------------------------ */

typedef struct test_case {
  const char *name;
  int (*fn)(void);
} test_case;

static const test_case cases[] = {
    {"threads", case_threads},
    {"direct", case_direct},
    {"lockstep", case_lockstep},
    {"resume", case_resume},
    {"cancel", case_cancel},
    {"error", case_error},
    {"result_error", case_result_error},
    {"progress", case_progress},
    {"limits", case_limits},
    {"cli_output", case_cli_output},
    {"cli_resume", case_cli_resume},
    {"cli_interrupt", case_cli_interrupt},
    {"cli_bad_path", case_cli_bad_path},
    {"cli_bad_args", case_cli_bad_args},
    {"cli_help", case_cli_help},
    {"scenarios", case_scenarios}, /* test_sweep scenarios DIR */
};

int main(int argc, char **argv) {
  size_t n = sizeof cases / sizeof cases[0];
  if (argc != 2 && argc != 3) {
    fprintf(stderr, "usage: test_sweep CASE [ARG]\ncases:");
    for (size_t i = 0; i < n; i++) fprintf(stderr, " %s", cases[i].name);
    fprintf(stderr, "\n");
    return 2;
  }
  if (argc == 3) case_arg = argv[2];
  for (size_t i = 0; i < n; i++)
    if (strcmp(argv[1], cases[i].name) == 0) return cases[i].fn();
  fprintf(stderr, "test_sweep: no case '%s'\n", argv[1]);
  return 2;
}
