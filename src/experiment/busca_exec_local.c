/* busca_exec_local.c - the local executor of busca_exec.h: threads, and
 * worker processes for PROCESS realisations.
 *
 * Invariants (under `lock`):
 * - `next` is the next sequence index a thread may take; indices are taken
 *   in order, one by one, and only while next < emitted + window, so slot
 *   i % window is free when i is taken.
 * - `emitted` is the next index to hand to emit; only the calling thread
 *   emits, in order.
 * - `fail` is the lowest failed index (INT64_MAX when none): nothing at or
 *   past it is emitted; `stop` (a failure, a failed emit, cancel) makes the
 *   threads take nothing new; realisations in flight finish.
 * Each thread owns at most one worker process: `busca _worker ...` (the
 * def's worker_argv) with its stdin and stdout on pipes, a work directory of
 * its own (BUSCA_WORK_DIR, created and removed here), SIGINT and SIGTERM
 * ignored (the parent decides when to stop: the worker ends when its stdin
 * closes, also when the parent dies). Protocol: the parent writes "r\n";
 * the worker answers "R <len>\n<row>\n" or "E <status> <len>\n<message>\n".
 * A worker that dies is an error naming the realisation; every worker is
 * reaped and its directory removed before busca_exec_local returns. */
#define _GNU_SOURCE

#include "busca_exec.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "busca_experiment.h"

extern char **environ;

enum { WINDOW_PER_JOB = 1024, MAX_JOBS = 1024 };
#define POLL_SECONDS 0.1

busca_exec_def busca_exec_def_default(void) {
  busca_exec_def d;
  memset(&d, 0, sizeof d);
  d.shard = 0;
  d.shards = 1;
  d.jobs = 0;
  d.progress_interval = 0.25;
  return d;
}

int64_t busca_exec_sequence_length(int64_t total, int64_t shard, int64_t shards) {
  if (shards < 1 || shard < 0 || shard >= shards || total <= shard) return 0;
  return (total - shard + shards - 1) / shards;
}

static double now_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* Worker processes ---------------------------------------------------------- */

typedef struct worker {
  pid_t pid; /* 0: none */
  FILE *to, *from;
  char dir[PATH_MAX];
} worker;

static void worker_close(worker *w, int *status) {
  if (status) *status = 0;
  if (!w->pid) return;
  if (w->to) fclose(w->to);
  w->to = NULL;
  if (w->from) fclose(w->from);
  w->from = NULL;
  int st = 0;
  while (waitpid(w->pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (status) *status = st;
  w->pid = 0;
  busca_experiment_remove_dir(w->dir);
  w->dir[0] = '\0';
}

static busca_status worker_start(worker *w, char *const *argv, busca_diag *diag) {
  memset(w, 0, sizeof *w);
  const char *tmp = getenv("TMPDIR");
  snprintf(w->dir, sizeof w->dir, "%s/busca-worker.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(w->dir)) {
    busca_status st = busca_diag_set(diag, BUSCA_ERR_IO,
                                     "cannot create a temporary directory '%s': %s", w->dir,
                                     strerror(errno));
    w->dir[0] = '\0';
    return st;
  }
  size_t n_env = 0;
  while (environ && environ[n_env]) n_env++;
  char **envp = calloc(n_env + 2, sizeof *envp);
  char *dir_var = malloc(strlen(w->dir) + 16);
  int in[2] = {-1, -1}, out[2] = {-1, -1};
  if (!envp || !dir_var || pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0) {
    busca_status st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot start a worker process: %s",
                                     strerror(errno ? errno : ENOMEM));
    free(envp);
    free(dir_var);
    for (int k = 0; k < 2; ++k) {
      if (in[k] >= 0) close(in[k]);
      if (out[k] >= 0) close(out[k]);
    }
    rmdir(w->dir);
    w->dir[0] = '\0';
    return st;
  }
  size_t e = 0;
  for (size_t k = 0; k < n_env; ++k)
    if (strncmp(environ[k], "BUSCA_WORK_DIR=", 15)) envp[e++] = environ[k];
  sprintf(dir_var, "BUSCA_WORK_DIR=%s", w->dir);
  envp[e++] = dir_var;
  envp[e] = NULL;
  pid_t pid = fork();
  if (pid == 0) {
    /* child: stdin and stdout on the pipes; the parent decides when to stop */
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    signal(SIGPIPE, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    pthread_sigmask(SIG_SETMASK, &none, NULL);
    if (dup2(in[0], 0) < 0 || dup2(out[1], 1) < 0) _exit(127);
    execve(argv[0], argv, envp);
    _exit(127);
  }
  int err = errno;
  close(in[0]);
  close(out[1]);
  free(envp);
  free(dir_var);
  if (pid < 0) {
    close(in[1]);
    close(out[0]);
    rmdir(w->dir);
    w->dir[0] = '\0';
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot start a worker process: %s",
                          strerror(err));
  }
  w->pid = pid;
  w->to = fdopen(in[1], "w");
  w->from = fdopen(out[0], "r");
  if (!w->to || !w->from) {
    if (!w->to) close(in[1]);
    if (!w->from) close(out[0]);
    worker_close(w, NULL);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  return BUSCA_OK;
}

/* The worker died (or broke the protocol) during realisation r. */
static busca_status worker_died(worker *w, int64_t r, busca_diag *diag) {
  pid_t pid = w->pid;
  int status;
  if (w->to) fclose(w->to);
  w->to = NULL;
  kill(pid, SIGKILL); /* no-op when it is gone already */
  worker_close(w, &status);
  char how[64];
  if (WIFSIGNALED(status)) snprintf(how, sizeof how, "was killed by signal %d", WTERMSIG(status));
  else snprintf(how, sizeof how, "exited with status %d", WEXITSTATUS(status));
  return busca_diag_set(diag, BUSCA_ERR_IO,
                        "realisation %lld: its worker process %d %s (run the same command "
                        "again to resume)",
                        (long long)r, (int)pid, how);
}

static busca_status worker_run(worker *w, char *const *argv, int64_t r, char **row,
                               busca_diag *diag) {
  *row = NULL;
  if (!w->pid) {
    if (!argv || !argv[0])
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "realisation %lld needs a worker process, and none was given",
                            (long long)r);
    busca_status st = worker_start(w, argv, diag);
    if (st != BUSCA_OK) return st;
  }
  if (fprintf(w->to, "%lld\n", (long long)r) < 0 || fflush(w->to) != 0)
    return worker_died(w, r, diag);
  char head[64];
  if (!fgets(head, sizeof head, w->from)) return worker_died(w, r, diag);
  int status = 0;
  size_t len = 0;
  int is_row = head[0] == 'R';
  if (is_row ? sscanf(head, "R %zu", &len) != 1 : sscanf(head, "E %d %zu", &status, &len) != 2)
    return worker_died(w, r, diag);
  char *buf = malloc(len + 2);
  if (!buf) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  if (fread(buf, 1, len + 1, w->from) != len + 1 || buf[len] != '\n') {
    free(buf);
    return worker_died(w, r, diag);
  }
  buf[len] = '\0';
  if (is_row) {
    *row = buf;
    return BUSCA_OK;
  }
  busca_status st = busca_diag_set(diag, status ? (busca_status)status : BUSCA_ERR_IO, "%s", buf);
  free(buf);
  return st;
}

busca_status busca_exec_serve(const busca_grid *grid, int in_fd, int out_fd, busca_diag *diag) {
  FILE *in = fdopen(in_fd, "r");
  FILE *out = fdopen(out_fd, "w");
  if (!in || !out) {
    if (in) fclose(in);
    if (out) fclose(out);
    return busca_diag_set(diag, BUSCA_ERR_IO, "worker: cannot open its pipes: %s",
                          strerror(errno));
  }
  char line[64];
  busca_status result = BUSCA_OK;
  while (fgets(line, sizeof line, in)) {
    char *end;
    long long r = strtoll(line, &end, 10);
    char *row = NULL;
    busca_diag d;
    busca_diag_clear(&d);
    busca_status st;
    if (end == line || *end != '\n' || r < 0 || r >= grid->total)
      st = busca_diag_set(&d, BUSCA_ERR_INVALID, "worker: bad request '%.20s'", line);
    else
      st = grid->row(grid->user, (int64_t)r, &row, &d);
    int w;
    if (st == BUSCA_OK) {
      w = fprintf(out, "R %zu\n%s\n", strlen(row), row);
    } else {
      const char *msg = d.message[0] ? d.message : busca_status_str(st);
      w = fprintf(out, "E %d %zu\n%s\n", (int)st, strlen(msg), msg);
    }
    free(row);
    if (w < 0 || fflush(out) != 0) {
      result = busca_diag_set(diag, BUSCA_ERR_IO, "worker: cannot answer: %s", strerror(errno));
      break;
    }
  }
  fclose(in);
  fclose(out);
  return result;
}

/* The executor ---------------------------------------------------------------- */

typedef struct slot {
  char *row;
  int ready;
} slot;

typedef struct exec {
  const busca_exec_def *def;
  const busca_grid *grid;
  int64_t end; /* sequence length */
  pthread_mutex_t lock;
  pthread_cond_t worker_cv, main_cv;
  slot *slots;
  int64_t window;
  int64_t next, emitted;
  int stop, running;
  int64_t fail;
  busca_status fail_status;
  busca_diag fail_diag;
} exec;

static int64_t seq_to_r(const exec *x, int64_t i) {
  return x->def->shard + i * (x->def->shards > 0 ? x->def->shards : 1);
}

static void *thread_main(void *arg) {
  exec *x = arg;
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, NULL);
  worker w;
  memset(&w, 0, sizeof w);
  pthread_mutex_lock(&x->lock);
  for (;;) {
    while (!x->stop && x->next < x->end && x->next >= x->emitted + x->window)
      pthread_cond_wait(&x->worker_cv, &x->lock);
    if (x->stop || x->next >= x->end) break;
    int64_t i = x->next++;
    pthread_mutex_unlock(&x->lock);
    int64_t r = seq_to_r(x, i);
    char *row = NULL;
    busca_diag d;
    busca_diag_clear(&d);
    busca_real_kind kind = x->grid->kind ? x->grid->kind(x->grid->user, r) : BUSCA_REAL_THREAD;
    busca_status st = kind == BUSCA_REAL_PROCESS
                          ? worker_run(&w, x->def->worker_argv, r, &row, &d)
                          : x->grid->row(x->grid->user, r, &row, &d);
    pthread_mutex_lock(&x->lock);
    if (st == BUSCA_OK) {
      x->slots[i % x->window].row = row;
      x->slots[i % x->window].ready = 1;
    } else {
      free(row);
      if (i < x->fail) {
        x->fail = i;
        x->fail_status = st;
        if (!strncmp(d.message, "realisation ", 12)) x->fail_diag = d;
        else
          busca_diag_set(&x->fail_diag, st, "realisation %lld: %.480s", (long long)r,
                         d.message[0] ? d.message : busca_status_str(st));
      }
      x->stop = 1;
      pthread_cond_broadcast(&x->worker_cv);
    }
    pthread_cond_signal(&x->main_cv);
  }
  x->running--;
  pthread_cond_signal(&x->main_cv);
  pthread_mutex_unlock(&x->lock);
  worker_close(&w, NULL);
  return NULL;
}

static void timed_wait(exec *x, double seconds) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  long ns = t.tv_nsec + (long)(seconds * 1e9);
  t.tv_sec += ns / 1000000000L;
  t.tv_nsec = ns % 1000000000L;
  pthread_cond_timedwait(&x->main_cv, &x->lock, &t);
}

busca_status busca_exec_local(const busca_exec_def *def, busca_exec_summary *summary,
                              busca_diag *diag) {
  double t0 = now_seconds();
  exec x;
  memset(&x, 0, sizeof x);
  x.def = def;
  x.grid = def->grid;
  int64_t shards = def->shards > 0 ? def->shards : 1;
  x.end = busca_exec_sequence_length(def->grid ? def->grid->total : 0, def->shard, shards);
  busca_exec_summary sum = {x.end, def->start, 0, 0, 0};
  if (!def->grid || !def->emit || def->start < 0 || def->start > x.end) {
    if (summary) *summary = sum;
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "busca_exec_local: no grid or emit, or start %lld outside [0, %lld]",
                          (long long)def->start, (long long)x.end);
  }
  int64_t todo = x.end - def->start;
  int jobs = def->jobs > 0 ? def->jobs : (int)sysconf(_SC_NPROCESSORS_ONLN);
  if (jobs < 1) jobs = 1;
  if (jobs > MAX_JOBS) jobs = MAX_JOBS;
  if ((int64_t)jobs > todo) jobs = todo > 0 ? (int)todo : 1;
  sum.jobs = jobs;
  double total_cost = 0;
  for (int64_t i = def->start; i < x.end; ++i)
    total_cost += def->grid->cost ? def->grid->cost(def->grid->user, seq_to_r(&x, i)) : 1.0;
  x.window = (int64_t)WINDOW_PER_JOB * jobs;
  x.slots = calloc((size_t)x.window, sizeof *x.slots);
  pthread_t *threads = calloc((size_t)jobs, sizeof *threads);
  if (!x.slots || !threads) {
    free(x.slots);
    free(threads);
    if (summary) *summary = sum;
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  pthread_mutex_init(&x.lock, NULL);
  pthread_cond_init(&x.worker_cv, NULL);
  pthread_cond_init(&x.main_cv, NULL);
  x.next = x.emitted = def->start;
  x.fail = INT64_MAX;
  busca_status emit_status = BUSCA_OK;
  busca_diag emit_diag;
  busca_diag_clear(&emit_diag);
  int started = 0;
  pthread_mutex_lock(&x.lock);
  for (; started < jobs && todo > 0; ++started) {
    if (pthread_create(&threads[started], NULL, thread_main, &x) != 0) break;
    x.running++;
  }
  if (todo > 0 && started == 0) {
    x.stop = 1;
    x.fail = def->start;
    x.fail_status = busca_diag_set(&x.fail_diag, BUSCA_ERR_NOMEM, "cannot start a thread");
  }
  double done_cost = 0, last_progress = 0;
  double interval = def->progress_interval > 0 ? def->progress_interval : 0.25;
  int cancelled = 0;
  for (;;) {
    while (x.emitted < x.end && x.emitted < x.fail && x.slots[x.emitted % x.window].ready &&
           emit_status == BUSCA_OK) {
      slot *s = &x.slots[x.emitted % x.window];
      char *row = s->row;
      s->row = NULL;
      s->ready = 0;
      int64_t i = x.emitted;
      pthread_mutex_unlock(&x.lock);
      int64_t r = seq_to_r(&x, i);
      emit_status = def->emit(def->user, r, row, &emit_diag);
      free(row);
      done_cost += def->grid->cost ? def->grid->cost(def->grid->user, r) : 1.0;
      pthread_mutex_lock(&x.lock);
      if (emit_status != BUSCA_OK) {
        x.stop = 1;
        pthread_cond_broadcast(&x.worker_cv);
        break;
      }
      x.emitted++;
      pthread_cond_broadcast(&x.worker_cv);
    }
    if (!cancelled && def->cancel && *def->cancel) {
      cancelled = 1;
      x.stop = 1;
      pthread_cond_broadcast(&x.worker_cv);
    }
    double now = now_seconds();
    if (def->progress && now - last_progress >= interval) {
      last_progress = now;
      pthread_mutex_unlock(&x.lock);
      def->progress(def->user, x.emitted, x.end, done_cost, total_cost, now - t0);
      pthread_mutex_lock(&x.lock);
    }
    int more_ready = x.emitted < x.end && x.emitted < x.fail &&
                     x.slots[x.emitted % x.window].ready && emit_status == BUSCA_OK;
    if (x.emitted >= x.end || emit_status != BUSCA_OK) break;
    if (x.running == 0 && !more_ready) break;
    if (!more_ready) timed_wait(&x, POLL_SECONDS);
  }
  x.stop = 1;
  pthread_cond_broadcast(&x.worker_cv);
  pthread_mutex_unlock(&x.lock);
  for (int k = 0; k < started; ++k) pthread_join(threads[k], NULL);
  for (int64_t k = 0; k < x.window; ++k) free(x.slots[k].row);
  free(x.slots);
  free(threads);
  pthread_cond_destroy(&x.worker_cv);
  pthread_cond_destroy(&x.main_cv);
  pthread_mutex_destroy(&x.lock);
  sum.next = x.emitted;
  sum.delivered = x.emitted - def->start;
  sum.elapsed = now_seconds() - t0;
  if (def->progress)
    def->progress(def->user, x.emitted, x.end, done_cost, total_cost, sum.elapsed);
  if (summary) *summary = sum;
  if (emit_status != BUSCA_OK) {
    if (diag) *diag = emit_diag;
    return emit_status;
  }
  if (x.fail != INT64_MAX && x.emitted >= x.fail) {
    if (diag) *diag = x.fail_diag;
    return x.fail_status;
  }
  if (x.emitted < x.end) {
    if (x.fail != INT64_MAX) { /* failed, and interrupted before reaching it */
      if (diag) *diag = x.fail_diag;
      return cancelled ? BUSCA_ERR_INTERRUPTED : x.fail_status;
    }
    return busca_diag_set(diag, BUSCA_ERR_INTERRUPTED, "interrupted after %lld of %lld",
                          (long long)x.emitted, (long long)x.end);
  }
  return BUSCA_OK;
}
