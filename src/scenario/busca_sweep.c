/* busca_sweep.c - realisations on worker threads, results in index order.
 *
 * Invariants (all under `lock` unless noted):
 * - `claim` (atomic) is the next realisation index a worker may take; a
 *   worker takes a block [i, e) of one point's trials by advancing it from
 *   i to e (compare-and-swap), so each index is taken by exactly one worker.
 * - `delivered` is the next index to hand to on_result; every index below it
 *   has been delivered, in order, by the calling thread only.
 * - A worker computes a block [i, e) only while e <= delivered + window, so
 *   the slots j % window of its indices are free; it posts the results
 *   there and sets `ready`.
 * - `fail_index` is the lowest failed index (INT64_MAX when none); nothing
 *   at or past it is delivered. `stop` (cancel or a failed on_result) makes
 *   workers abandon realisations they have not started.
 * - Only the calling thread reads the cancel flag (after each delivery and
 *   at least every POLL_SECONDS) and turns it into `stop`.
 * Each block allocates (inside busca_run_trials); the sweep allocates only
 * its slots and threads, once. */
#define _POSIX_C_SOURCE 200809L

#include "busca_sweep.h"

#include <pthread.h>
#include <stdio.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "busca_run.h"

enum { WINDOW_PER_THREAD = 8, BLOCK = BUSCA_BATCH_WIDTH };
#define POLL_SECONDS 0.1 /* cancel flag polling while waiting */

typedef struct slot {
  busca_params params;
  busca_observables obs;
  int ready;
} slot;

typedef struct sweep {
  const busca_sweep_def *def;
  int64_t end;
  atomic_llong claim;
  pthread_mutex_t lock;
  pthread_mutex_t fill_lock; /* fill_params is called one at a time */
  pthread_cond_t worker_cv;  /* a slot was freed, or stop */
  pthread_cond_t main_cv;    /* a result is ready, a failure, a worker left */
  slot *slots;
  int64_t window;
  int64_t delivered;
  int stop;
  int running;
  int64_t fail_index;
  busca_status fail_status;
  busca_diag fail_diag;
  struct timespec t0;
} sweep;

busca_sweep_def busca_sweep_def_default(void) {
  busca_sweep_def def;
  memset(&def, 0, sizeof def);
  def.trials = 1;
  def.lockstep = 1;
  def.progress_interval = 0.25;
  return def;
}

int busca_sweep_online_cpus(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  if (n < 1) return 1;
  if (n > 1024) return 1024;
  return (int)n;
}

static double seconds_since(const struct timespec *t0) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static int cancelled(const sweep *s) {
  return s->def->cancel && *s->def->cancel;
}

/* Records a failure at index i if it is the first in realisation order. */
static void record_failure(sweep *s, int64_t i, busca_status st,
                           const busca_diag *d) {
  if (i >= s->fail_index) return;
  s->fail_index = i;
  s->fail_status = st;
  s->fail_diag = *d;
  pthread_cond_broadcast(&s->worker_cv);
  pthread_cond_signal(&s->main_cv);
}

/* The end of the block that starts at realisation i: the next multiple of
 * BLOCK trials of i's point, the point's last trial or the sweep's end. */
static int64_t block_end(const sweep *s, int64_t i) {
  if (!s->def->lockstep) return i + 1;
  int64_t trials = s->def->trials, first = i - i % trials;
  int64_t e = first + (i % trials / BLOCK + 1) * BLOCK;
  if (e > first + trials) e = first + trials;
  return e < s->end ? e : s->end;
}

/* Takes the next block [*i, *e); 0 when none is left. */
static int claim_block(sweep *s, int64_t *i, int64_t *e) {
  long long c = atomic_load(&s->claim);
  do {
    if (c >= s->end) return 0;
    *e = block_end(s, (int64_t)c);
  } while (!atomic_compare_exchange_weak(&s->claim, &c, (long long)*e));
  *i = (int64_t)c;
  return 1;
}

/* Names realisation i in a failure's message. */
static void name_failure(const sweep *s, int64_t i, busca_status st, busca_diag *d) {
  char msg[sizeof d->message];
  memcpy(msg, d->message, sizeof msg);
  if (d->status == BUSCA_OK) {
    d->status = st;
    snprintf(msg, sizeof msg, "%s", busca_status_str(st));
  }
  snprintf(d->message, sizeof d->message, "point %lld trial %d: %.*s",
           (long long)(i / s->def->trials), (int)(i % s->def->trials), 400, msg);
}

/* Parameters and observables of the block [i, e) of one point, outside
 * any lock; *done results are valid (all on success, those before the
 * failing realisation i + *done otherwise). */
static busca_status compute(sweep *s, int64_t i, int64_t e, slot *out, int32_t *done,
                            busca_diag *d) {
  const busca_sweep_def *def = s->def;
  int64_t point = i / def->trials;
  int32_t trial = (int32_t)(i % def->trials), count = (int32_t)(e - i);
  *done = 0;
  busca_params p = busca_params_default();
  pthread_mutex_lock(&s->fill_lock);
  busca_status st = def->fill_params(def->user, point, &p, d);
  pthread_mutex_unlock(&s->fill_lock);
  if (st == BUSCA_OK) st = busca_params_resolve(&p, d);
  busca_observables obs[BLOCK];
  if (st == BUSCA_OK) st = busca_run_trials(&p, trial, count, NULL, NULL, 0, obs, done, d);
  for (int32_t k = 0; k < *done; ++k) {
    out[k].params = p;
    out[k].obs = obs[k];
  }
  if (st != BUSCA_OK) name_failure(s, i + *done, st, d);
  return st;
}

/* Waits until the block [i, e) may be computed; 0 if it must be abandoned. */
static int wait_for_slot(sweep *s, int64_t i, int64_t e) {
  pthread_mutex_lock(&s->lock);
  while (!s->stop && i < s->fail_index && e > s->delivered + s->window)
    pthread_cond_wait(&s->worker_cv, &s->lock);
  int go = !s->stop && i < s->fail_index;
  pthread_mutex_unlock(&s->lock);
  return go;
}

/* Posts the `done` results of the block at i, then its failure if any. */
static void post(sweep *s, int64_t i, const slot *res, int32_t done, busca_status st,
                 const busca_diag *d) {
  pthread_mutex_lock(&s->lock);
  for (int32_t k = 0; k < done; ++k) {
    slot *dst = &s->slots[(i + k) % s->window];
    *dst = res[k];
    dst->ready = 1;
  }
  if (done > 0) pthread_cond_signal(&s->main_cv);
  if (st != BUSCA_OK) record_failure(s, i + done, st, d);
  pthread_mutex_unlock(&s->lock);
}

static void *worker(void *arg) {
  sweep *s = arg;
  slot res[BLOCK];
  busca_diag d;
  int64_t i, e;
  while (claim_block(s, &i, &e) && wait_for_slot(s, i, e)) {
    busca_diag_clear(&d);
    memset(res, 0, sizeof res);
    int32_t done = 0;
    busca_status st = compute(s, i, e, res, &done, &d);
    post(s, i, res, done, st, &d);
    if (st != BUSCA_OK) break;
  }
  pthread_mutex_lock(&s->lock);
  s->running--;
  pthread_cond_signal(&s->main_cv);
  pthread_mutex_unlock(&s->lock);
  return NULL;
}

/* Hands every ready result of the prefix to on_result (lock held on entry
 * and exit, released around the callback). */
static void deliver_ready(sweep *s) {
  const busca_sweep_def *def = s->def;
  while (s->delivered < s->end && s->delivered < s->fail_index) {
    slot *sl = &s->slots[s->delivered % s->window];
    if (!sl->ready) return;
    int64_t i = s->delivered;
    busca_diag d;
    busca_diag_clear(&d);
    pthread_mutex_unlock(&s->lock);
    busca_status st = def->on_result(def->user, i / def->trials,
                                     (int32_t)(i % def->trials), &sl->params,
                                     &sl->obs, &d);
    pthread_mutex_lock(&s->lock);
    if (st != BUSCA_OK) {
      if (d.status == BUSCA_OK) busca_diag_set(&d, st, "%s", busca_status_str(st));
      record_failure(s, i, st, &d);
      s->stop = 1;
      return;
    }
    sl->ready = 0;
    s->delivered++;
    if (cancelled(s)) s->stop = 1; /* checked between realisations */
    pthread_cond_broadcast(&s->worker_cv);
  }
}

static void timed_wait(sweep *s, double seconds) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  long long ns = (long long)(seconds * 1e9);
  t.tv_sec += (time_t)(ns / 1000000000LL);
  t.tv_nsec += (long)(ns % 1000000000LL);
  if (t.tv_nsec >= 1000000000L) {
    t.tv_sec += 1;
    t.tv_nsec -= 1000000000L;
  }
  pthread_cond_timedwait(&s->main_cv, &s->lock, &t);
}

static void progress(sweep *s, double *last, int force) {
  const busca_sweep_def *def = s->def;
  if (!def->on_progress) return;
  double now = seconds_since(&s->t0);
  if (!force && now - *last < def->progress_interval) return;
  *last = now;
  int64_t done = s->delivered;
  pthread_mutex_unlock(&s->lock);
  def->on_progress(def->user, done, s->end, now);
  pthread_mutex_lock(&s->lock);
}

/* The calling thread's loop: deliver, report progress, watch the cancel
 * flag, until no worker is left and nothing more can be delivered. */
static void main_loop(sweep *s) {
  double last = -1e9;
  double wait = s->def->progress_interval;
  if (!(wait > 0) || wait > POLL_SECONDS) wait = POLL_SECONDS;
  pthread_mutex_lock(&s->lock);
  for (;;) {
    deliver_ready(s);
    if (!s->stop && (cancelled(s) || s->delivered == s->fail_index)) {
      s->stop = 1;
      pthread_cond_broadcast(&s->worker_cv);
    }
    if (s->running == 0) break;
    progress(s, &last, 0);
    timed_wait(s, wait);
  }
  progress(s, &last, 1);
  pthread_mutex_unlock(&s->lock);
}

static busca_status check_def(const busca_sweep_def *def, busca_diag *diag) {
  if (!def->fill_params || !def->on_result)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "sweep needs fill_params and on_result callbacks");
  if (def->points < 1 || def->trials < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "sweep of %lld points x %d trials: both must be >= 1",
                          (long long)def->points, (int)def->trials);
  if (def->points > INT64_MAX / def->trials)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "sweep too large: %lld points x %d trials",
                          (long long)def->points, (int)def->trials);
  int64_t total = def->points * def->trials;
  if (def->start < 0 || def->start > total)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad start %lld: allowed is 0..%lld realisations",
                          (long long)def->start, (long long)total);
  if (def->threads < 0)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad thread count %d: allowed is 0 (all CPUs) or more",
                          def->threads);
  return BUSCA_OK;
}

static int thread_count(const busca_sweep_def *def, int64_t todo) {
  int k = def->threads > 0 ? def->threads : busca_sweep_online_cpus();
  if ((int64_t)k > todo) k = (int)todo;
  return k < 1 ? 1 : k;
}

static busca_status sweep_init(sweep *s, const busca_sweep_def *def, int k,
                               busca_diag *diag) {
  memset(s, 0, sizeof *s);
  s->def = def;
  s->end = def->points * def->trials;
  atomic_init(&s->claim, (long long)def->start);
  s->delivered = def->start;
  s->fail_index = INT64_MAX;
  /* room for every thread's block and as many again (blocks finish out of order) */
  s->window = (int64_t)k * (def->lockstep ? 2 * BLOCK : WINDOW_PER_THREAD);
  s->slots = calloc((size_t)s->window, sizeof *s->slots);
  if (!s->slots) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "sweep: out of memory");
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_mutex_init(&s->lock, NULL);
  pthread_mutex_init(&s->fill_lock, NULL);
  pthread_cond_init(&s->worker_cv, NULL);
  pthread_cond_init(&s->main_cv, &ca);
  pthread_condattr_destroy(&ca);
  clock_gettime(CLOCK_MONOTONIC, &s->t0);
  return BUSCA_OK;
}

static void sweep_fini(sweep *s) {
  pthread_cond_destroy(&s->main_cv);
  pthread_cond_destroy(&s->worker_cv);
  pthread_mutex_destroy(&s->fill_lock);
  pthread_mutex_destroy(&s->lock);
  free(s->slots);
}

/* Starts up to k workers; returns how many started. */
static int start_workers(sweep *s, pthread_t *tids, int k) {
  int started = 0;
  pthread_mutex_lock(&s->lock);
  for (int t = 0; t < k; t++) {
    if (pthread_create(&tids[t], NULL, worker, s) != 0) break;
    s->running++;
    started++;
  }
  pthread_mutex_unlock(&s->lock);
  return started;
}

static busca_status outcome(sweep *s, busca_diag *diag) {
  if (s->delivered == s->end) return BUSCA_OK;
  if (s->delivered == s->fail_index) {
    if (diag) *diag = s->fail_diag;
    return s->fail_status;
  }
  return busca_diag_set(diag, BUSCA_ERR_INTERRUPTED,
                        "sweep interrupted after %lld of %lld realisations",
                        (long long)s->delivered, (long long)s->end);
}

busca_status busca_sweep_run(const busca_sweep_def *def,
                             busca_sweep_summary *summary, busca_diag *diag) {
  busca_status st = check_def(def, diag);
  if (st != BUSCA_OK) return st;
  int64_t total = def->points * def->trials;
  int k = thread_count(def, total - def->start);
  sweep s;
  st = sweep_init(&s, def, k, diag);
  if (st != BUSCA_OK) return st;
  pthread_t *tids = calloc((size_t)k, sizeof *tids);
  int started = 0;
  if (!cancelled(&s) && tids) started = start_workers(&s, tids, k);
  if (started == 0 && def->start < total && !cancelled(&s)) {
    free(tids);
    sweep_fini(&s);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "sweep: cannot start worker threads");
  }
  main_loop(&s);
  for (int t = 0; t < started; t++) pthread_join(tids[t], NULL);
  free(tids);
  st = outcome(&s, diag);
  if (summary) {
    summary->total = total;
    summary->next = s.delivered;
    summary->delivered = s.delivered - def->start;
    summary->threads = started;
    summary->elapsed = seconds_since(&s.t0);
  }
  sweep_fini(&s);
  return st;
}
