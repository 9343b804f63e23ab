/* busca_exec_mpi.c - busca_exec_mpi: the realisations of a grid over the
 * ranks of an MPI job (OpenMPI's mpirun).
 *
 * Rank 0 is the master and also computes: its main thread (the one that
 * called busca_exec_mpi) does all the MPI traffic, emits rows in order and
 * shows progress; a second thread of rank 0 runs realisations like any
 * other rank. Every other rank runs the realisations the master sends it,
 * one at a time, and sends back the row (or its one-line error).
 *
 * Scheduling is dynamic: the next realisation of the sequence goes to
 * whichever rank is free. The master keeps up to DEPTH realisations handed
 * to each rank (the first to every rank before a second to any), so a rank
 * never waits for the master between two realisations; rank 0's own thread
 * takes the next index itself. Rows arriving out of order wait in a reorder
 * buffer until every earlier row has been emitted.
 *
 * Failure and cancel: after a failed realisation, a failed emit or a
 * cancel, no further realisation is handed out; the realisations in flight
 * finish, the completed prefix is emitted, and every rank is told to stop
 * (so all ranks return and the job ends cleanly). The first failure in
 * realisation order is the one returned.
 *
 * Waiting polls (MPI_Iprobe, then a short sleep growing to 1 ms): OpenMPI's
 * blocking receive spins on a core, which on a machine with one rank per
 * core would take a core from the ranks computing.
 *
 * Messages (MPI_COMM_WORLD, MPI_BYTE):
 *   TASK  master -> rank: int64 r (the realisation, already mapped
 *         through the shard's sequence)
 *   STOP  master -> rank: int64 0, no more tasks
 *   ROW   rank -> master: int64 r, then the row with its NUL
 *   ERR   rank -> master: int64 r, int32 status, then the message with NUL
 */
#define _POSIX_C_SOURCE 200809L

#include "busca_exec_mpi.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *env_value(const char *name) {
  const char *v = getenv(name);
  return v && *v ? v : NULL;
}

int busca_exec_mpi_rank(void) {
  const char *v = env_value("OMPI_COMM_WORLD_RANK");
  if (!v) v = env_value("PMIX_RANK");
  if (!v) return 0;
  long r = strtol(v, NULL, 10);
  return r > 0 && r < 1 << 30 ? (int)r : 0;
}

#ifndef BUSCA_HAVE_MPI

int busca_exec_mpi_launched(void) { return 0; }

busca_status busca_exec_mpi_setup(busca_status status, busca_diag *diag) {
  (void)status;
  return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                        "this busca was built without MPI (configure with OpenMPI's "
                        "libopenmpi-dev installed, or -DBUSCA_WITH_MPI=ON)");
}

busca_status busca_exec_mpi(const busca_exec_def *def, busca_exec_summary *summary,
                            busca_diag *diag) {
  (void)def;
  if (summary) memset(summary, 0, sizeof *summary);
  return busca_exec_mpi_setup(BUSCA_OK, diag);
}

#else /* BUSCA_HAVE_MPI */

#include <errno.h>
#include <mpi.h>
#include <pthread.h>
#include <stdint.h>
#include <time.h>

enum { TAG_TASK = 1, TAG_STOP = 2, TAG_ROW = 3, TAG_ERR = 4 };
enum { DEPTH = 2 };

int busca_exec_mpi_launched(void) {
  return env_value("OMPI_COMM_WORLD_SIZE") != NULL || env_value("PMIX_RANK") != NULL;
}

static void finalize_at_exit(void) {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}

/* MPI_Init once per process (only the calling thread talks MPI); finalized
 * at exit. */
static busca_status ensure_init(busca_diag *diag) {
  int inited = 0, finalized = 0;
  MPI_Initialized(&inited);
  if (inited) {
    MPI_Finalized(&finalized);
    return finalized ? busca_diag_set(diag, BUSCA_ERR_STATE, "MPI was already finalized")
                     : BUSCA_OK;
  }
  int provided = 0;
  if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    return busca_diag_set(diag, BUSCA_ERR_STATE, "MPI_Init failed");
  atexit(finalize_at_exit);
  /* Errors come back as codes, and a failing call stops the run cleanly. */
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  return BUSCA_OK;
}

static busca_status mpi_failed(busca_diag *diag, int code, const char *what) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(code, text, &len) != MPI_SUCCESS) snprintf(text, sizeof text, "code %d", code);
  return busca_diag_set(diag, BUSCA_ERR_IO, "MPI %s failed: %s", what, text);
}

/* How long an idle round waits: a little longer each round, up to 2 ms
 * (a rank has its next realisation queued, so this latency costs nothing). */
static long idle_ns(int rounds) {
  return rounds < 5 ? 50000L : rounds < 20 ? 500000L : 2000000L;
}

static void idle(int *rounds) {
  struct timespec ts = {0, idle_ns(*rounds)};
  nanosleep(&ts, NULL);
  (*rounds)++;
}

/* busca_exec_sequence_length, kept here so that this file stands alone. */
static int64_t sequence_length(int64_t total, int64_t shard, int64_t shards) {
  if (shards <= 1) return total;
  return shard >= total ? 0 : (total - shard + shards - 1) / shards;
}

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

busca_status busca_exec_mpi_setup(busca_status status, busca_diag *diag) {
  busca_diag local;
  busca_diag_clear(&local);
  if (ensure_init(&local) != BUSCA_OK) {
    if (diag) *diag = local;
    return local.status;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int mine = status == BUSCA_OK ? size : rank; /* lowest failing rank wins */
  int first = size;
  int rc = MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (rc != MPI_SUCCESS) return mpi_failed(diag, rc, "set-up check");
  if (first == size) return BUSCA_OK;
  /* The failing rank's status and message go to rank 0. */
  char msg[sizeof local.message + 8];
  memset(msg, 0, sizeof msg);
  if (rank == first) {
    int32_t st = (int32_t)status;
    memcpy(msg, &st, sizeof st);
    snprintf(msg + 4, sizeof msg - 4, "%s",
             diag && diag->message[0] ? diag->message : busca_status_str(status));
  }
  rc = MPI_Bcast(msg, (int)sizeof msg, MPI_BYTE, first, MPI_COMM_WORLD);
  if (rc != MPI_SUCCESS) return mpi_failed(diag, rc, "set-up check");
  int32_t st;
  memcpy(&st, msg, sizeof st);
  if (st <= BUSCA_OK || st >= BUSCA_STATUS_COUNT) st = BUSCA_ERR_STATE;
  if (rank == 0) {
    if (first != 0) busca_diag_set(diag, (busca_status)st, "rank %d: %s", first, msg + 4);
  } else {
    busca_diag_clear(diag); /* rank 0 reports it */
    if (diag) diag->status = (busca_status)st;
  }
  return (busca_status)st;
}

/* A realisation's outcome, as any rank computes it. */
static busca_status compute(const busca_grid *g, int64_t r, char **row, busca_diag *d) {
  busca_diag_clear(d);
  *row = NULL;
  busca_status st = g->row(g->user, r, row, d);
  if (st == BUSCA_OK && !*row)
    st = busca_diag_set(d, BUSCA_ERR_STATE, "realisation %lld gave no row", (long long)r);
  if (st != BUSCA_OK) {
    free(*row);
    *row = NULL;
    if (!d->message[0])
      busca_diag_set(d, st, "realisation %lld: %s", (long long)r, busca_status_str(st));
    d->status = st;
  }
  return st;
}

/* Worker ranks ---------------------------------------------------------- */

static busca_status send_result(int64_t r, busca_status st, const char *row,
                                const busca_diag *d, busca_diag *diag) {
  const char *text = st == BUSCA_OK ? row : d->message;
  size_t head = st == BUSCA_OK ? 8 : 12, len = strlen(text) + 1;
  if (head + len > (size_t)INT32_MAX)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "row of realisation %lld too long", (long long)r);
  char *buf = malloc(head + len);
  if (!buf) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  memcpy(buf, &r, 8);
  if (st != BUSCA_OK) {
    int32_t s = (int32_t)st;
    memcpy(buf + 8, &s, 4);
  }
  memcpy(buf + head, text, len);
  int rc = MPI_Send(buf, (int)(head + len), MPI_BYTE, 0, st == BUSCA_OK ? TAG_ROW : TAG_ERR,
                    MPI_COMM_WORLD);
  free(buf);
  return rc == MPI_SUCCESS ? BUSCA_OK : mpi_failed(diag, rc, "send");
}

static busca_status serve(const busca_grid *g, busca_diag *diag) {
  int64_t queue[DEPTH + 4];
  int head = 0, count = 0, stop = 0, rounds = 0;
  const int cap = DEPTH + 4;
  for (;;) {
    /* Take every message that has arrived; wait when there is nothing to do. */
    for (;;) {
      int flag = 0;
      MPI_Status ms;
      int rc = MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
      if (rc != MPI_SUCCESS) return mpi_failed(diag, rc, "probe");
      if (!flag) {
        if (count || stop) break;
        idle(&rounds);
        continue;
      }
      rounds = 0;
      int64_t v = 0;
      rc = MPI_Recv(&v, 8, MPI_BYTE, 0, ms.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (rc != MPI_SUCCESS) return mpi_failed(diag, rc, "receive");
      if (ms.MPI_TAG == TAG_STOP) {
        stop = 1;
      } else if (ms.MPI_TAG == TAG_TASK && count < cap) {
        queue[(head + count) % cap] = v;
        count++;
      } else {
        return busca_diag_set(diag, BUSCA_ERR_STATE, "unexpected MPI message (tag %d)",
                              ms.MPI_TAG);
      }
    }
    if (stop) return BUSCA_OK; /* the master waits for nothing queued here */
    int64_t r = queue[head];
    head = (head + 1) % cap;
    count--;
    char *row;
    busca_diag d;
    busca_status st = compute(g, r, &row, &d);
    busca_status ss = send_result(r, st, row, &d, diag);
    free(row);
    if (ss != BUSCA_OK) return ss;
  }
}

/* Rank 0 ------------------------------------------------------------------ */

typedef struct slot {
  char *row;   /* the row, or NULL */
  char *error; /* the one-line error of a failed realisation, or NULL */
  int status;  /* its status */
  int rank;    /* the rank that computed it */
  int done;
} slot;

typedef struct master {
  const busca_exec_def *def;
  int64_t start, len; /* sequence indices start..len-1 */
  slot *slots;        /* index i - start */
  pthread_mutex_t lock;
  pthread_cond_t wake; /* rank 0's thread stored a result */
  int64_t next;       /* next sequence index to hand out */
  int halt;           /* nothing more is handed out */
  int local_running;
} master;

static int64_t seq_to_r(const master *m, int64_t i) {
  return m->def->shards > 1 ? m->def->shard + i * m->def->shards : i;
}

/* The next index to hand out, or -1; under the lock. */
static int64_t take(master *m) {
  if (m->halt || m->next >= m->len) return -1;
  return m->next++;
}

static void store(master *m, int64_t i, int rank, busca_status st, char *row,
                  const char *error) {
  slot *s = &m->slots[i - m->start];
  s->row = row;
  s->status = (int)st;
  s->rank = rank;
  if (st != BUSCA_OK) {
    s->error = strdup(error && *error ? error : busca_status_str(st));
    m->halt = 1;
  }
  s->done = 1;
}

static void *local_thread(void *arg) {
  master *m = arg;
  for (;;) {
    pthread_mutex_lock(&m->lock);
    int64_t i = take(m);
    if (i < 0) {
      m->local_running = 0;
      pthread_cond_signal(&m->wake);
      pthread_mutex_unlock(&m->lock);
      return NULL;
    }
    pthread_mutex_unlock(&m->lock);
    char *row;
    busca_diag d;
    busca_status st = compute(m->def->grid, seq_to_r(m, i), &row, &d);
    pthread_mutex_lock(&m->lock);
    store(m, i, 0, st, row, d.message);
    pthread_cond_signal(&m->wake);
    pthread_mutex_unlock(&m->lock);
  }
}

static int64_t seq_index(const master *m, int64_t r) {
  return m->def->shards > 1 ? (r - m->def->shard) / m->def->shards : r;
}

/* Receives one result message (already probed) into its slot. */
static busca_status receive_result(master *m, const MPI_Status *ms, int *outstanding,
                                   busca_diag *diag) {
  int n = 0;
  MPI_Get_count(ms, MPI_BYTE, &n);
  int head = ms->MPI_TAG == TAG_ROW ? 8 : 12;
  char *buf = malloc(n > 0 ? (size_t)n : 1);
  if (!buf) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  int rc = MPI_Recv(buf, n, MPI_BYTE, ms->MPI_SOURCE, ms->MPI_TAG, MPI_COMM_WORLD,
                    MPI_STATUS_IGNORE);
  if (rc != MPI_SUCCESS) {
    free(buf);
    return mpi_failed(diag, rc, "receive");
  }
  int64_t r = 0;
  int32_t st = BUSCA_OK;
  if (n < head + 1 || buf[n - 1]) {
    free(buf);
    return busca_diag_set(diag, BUSCA_ERR_STATE, "malformed MPI message from rank %d",
                          ms->MPI_SOURCE);
  }
  memcpy(&r, buf, 8);
  if (ms->MPI_TAG == TAG_ERR) memcpy(&st, buf + 8, 4);
  int64_t i = seq_index(m, r);
  if (i < m->start || i >= m->len || m->slots[i - m->start].done) {
    free(buf);
    return busca_diag_set(diag, BUSCA_ERR_STATE, "unexpected realisation %lld from rank %d",
                          (long long)r, ms->MPI_SOURCE);
  }
  if (st <= BUSCA_OK || st >= BUSCA_STATUS_COUNT) st = ms->MPI_TAG == TAG_ERR ? BUSCA_ERR_STATE : BUSCA_OK;
  outstanding[ms->MPI_SOURCE]--;
  pthread_mutex_lock(&m->lock);
  if (st == BUSCA_OK) {
    char *row = malloc((size_t)(n - head));
    if (!row) {
      pthread_mutex_unlock(&m->lock);
      free(buf);
      return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    }
    memcpy(row, buf + head, (size_t)(n - head));
    store(m, i, ms->MPI_SOURCE, BUSCA_OK, row, NULL);
  } else {
    store(m, i, ms->MPI_SOURCE, (busca_status)st, NULL, buf + head);
  }
  pthread_mutex_unlock(&m->lock);
  free(buf);
  return BUSCA_OK;
}

static void free_slots(master *m) {
  for (int64_t k = 0; k < m->len - m->start; k++) {
    free(m->slots[k].row);
    free(m->slots[k].error);
  }
  free(m->slots);
}

static busca_status run_master(const busca_exec_def *def, int size, busca_exec_summary *sum,
                               busca_diag *diag) {
  const busca_grid *g = def->grid;
  master m;
  memset(&m, 0, sizeof m);
  m.def = def;
  m.len = sequence_length(g->total, def->shard, def->shards);
  m.start = def->start < 0 ? 0 : def->start > m.len ? m.len : def->start;
  m.next = m.start;
  sum->total = m.len;
  sum->next = m.start;
  sum->delivered = 0;
  sum->jobs = size;
  double t0 = now_seconds();
  size_t n = (size_t)(m.len - m.start);
  m.slots = calloc(n ? n : 1, sizeof *m.slots);
  int *outstanding = calloc((size_t)size, sizeof *outstanding);
  if (!m.slots || !outstanding) {
    free(m.slots);
    free(outstanding);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  double total_cost = 0, done_cost = 0;
  for (int64_t i = 0; i < m.len; i++) {
    double c = g->cost ? g->cost(g->user, seq_to_r(&m, i)) : 1.0;
    total_cost += c;
    if (i < m.start) done_cost += c;
  }
  pthread_mutex_init(&m.lock, NULL);
  pthread_cond_init(&m.wake, NULL);
  pthread_t th;
  m.local_running = 1;
  if (pthread_create(&th, NULL, local_thread, &m) != 0) m.local_running = 0;
  int thread_started = m.local_running;

  busca_status result = BUSCA_OK; /* a failure of the master itself */
  busca_diag first;               /* first failed realisation in order */
  busca_diag_clear(&first);
  int interrupted = 0, rounds = 0;
  int64_t emitted = m.start;
  double interval = def->progress_interval > 0 ? def->progress_interval : 0.25;
  double last_progress = -1;
  int in_flight = 0; /* handed to other ranks, not yet returned */
  for (;;) {
    int busy = 0;
    if (def->cancel && *def->cancel && !interrupted) {
      interrupted = 1;
      pthread_mutex_lock(&m.lock);
      m.halt = 1;
      pthread_mutex_unlock(&m.lock);
    }
    /* Hand out: the first task to every free rank, then the second... */
    for (int depth = 1; depth <= DEPTH && result == BUSCA_OK; depth++) {
      for (int k = 1; k < size; k++) {
        if (outstanding[k] >= depth) continue;
        pthread_mutex_lock(&m.lock);
        int64_t i = take(&m);
        pthread_mutex_unlock(&m.lock);
        if (i < 0) break;
        int64_t r = seq_to_r(&m, i);
        int rc = MPI_Send(&r, 8, MPI_BYTE, k, TAG_TASK, MPI_COMM_WORLD);
        if (rc != MPI_SUCCESS) {
          result = mpi_failed(diag, rc, "send");
          break;
        }
        outstanding[k]++;
        in_flight++;
        busy = 1;
      }
    }
    /* Collect. */
    for (;;) {
      int flag = 0;
      MPI_Status ms;
      if (in_flight == 0) break;
      int rc = MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
      if (rc != MPI_SUCCESS) {
        if (result == BUSCA_OK) result = mpi_failed(diag, rc, "probe");
        in_flight = 0; /* cannot wait for them */
        break;
      }
      if (!flag) break;
      if (ms.MPI_TAG != TAG_ROW && ms.MPI_TAG != TAG_ERR) {
        if (result == BUSCA_OK)
          result = busca_diag_set(diag, BUSCA_ERR_STATE, "unexpected MPI message (tag %d)",
                                  ms.MPI_TAG);
        in_flight = 0;
        break;
      }
      busca_status st = receive_result(&m, &ms, outstanding, diag);
      in_flight--;
      busy = 1;
      if (st != BUSCA_OK && result == BUSCA_OK) {
        result = st;
        pthread_mutex_lock(&m.lock);
        m.halt = 1;
        pthread_mutex_unlock(&m.lock);
      }
    }
    /* Emit the completed prefix, in order, up to the first failure. */
    for (;;) {
      pthread_mutex_lock(&m.lock);
      slot *s = emitted < m.len ? &m.slots[emitted - m.start] : NULL;
      int ready = s && s->done;
      pthread_mutex_unlock(&m.lock);
      if (!ready) break;
      if (s->status != BUSCA_OK) {
        if (size > 1)
          busca_diag_set(&first, (busca_status)s->status, "rank %d: %s", s->rank, s->error);
        else
          busca_diag_set(&first, (busca_status)s->status, "%s", s->error);
        break;
      }
      if (result == BUSCA_OK) {
        busca_diag ed;
        busca_diag_clear(&ed);
        busca_status st = def->emit(def->user, seq_to_r(&m, emitted), s->row, &ed);
        if (st != BUSCA_OK) {
          result = st;
          if (diag) *diag = ed;
          if (!ed.message[0]) busca_diag_set(diag, st, "%s", busca_status_str(st));
          pthread_mutex_lock(&m.lock);
          m.halt = 1;
          pthread_mutex_unlock(&m.lock);
          break;
        }
      }
      if (result != BUSCA_OK) break;
      done_cost += g->cost ? g->cost(g->user, seq_to_r(&m, emitted)) : 1.0;
      free(s->row);
      s->row = NULL;
      emitted++;
      sum->delivered++;
      busy = 1;
    }
    sum->next = emitted;
    double t = now_seconds() - t0;
    if (def->progress && (t - last_progress >= interval || emitted == m.len)) {
      def->progress(def->user, emitted, m.len, done_cost, total_cost, t);
      last_progress = t;
    }
    pthread_mutex_lock(&m.lock);
    int local = m.local_running;
    int more = !m.halt && m.next < m.len;
    if (local || in_flight || (more && result == BUSCA_OK)) {
      if (!busy) {
        /* wait for rank 0's thread (signalled), or poll the other ranks again */
        int ready = result == BUSCA_OK && !first.message[0] && emitted < m.len &&
                    m.slots[emitted - m.start].done;
        if (!ready) {
          struct timespec ts;
          clock_gettime(CLOCK_REALTIME, &ts);
          long ns = ts.tv_nsec + (in_flight ? idle_ns(rounds) : 50000000L);
          ts.tv_sec += ns / 1000000000L;
          ts.tv_nsec = ns % 1000000000L;
          pthread_cond_timedwait(&m.wake, &m.lock, &ts);
        }
        rounds++;
      } else {
        rounds = 0;
      }
    }
    pthread_mutex_unlock(&m.lock);
    if (!local && in_flight == 0 && (!more || result != BUSCA_OK)) break;
  }
  if (thread_started) pthread_join(th, NULL);
  /* Tell every rank to stop (also after a failure, so that all return). */
  for (int k = 1; k < size; k++) {
    int64_t zero = 0;
    int rc = MPI_Send(&zero, 8, MPI_BYTE, k, TAG_STOP, MPI_COMM_WORLD);
    if (rc != MPI_SUCCESS && result == BUSCA_OK) result = mpi_failed(diag, rc, "send");
  }
  sum->elapsed = now_seconds() - t0;
  pthread_cond_destroy(&m.wake);
  pthread_mutex_destroy(&m.lock);
  free_slots(&m);
  free(outstanding);
  if (result != BUSCA_OK) return result;
  if (first.message[0]) {
    if (diag) *diag = first;
    return first.status;
  }
  if (emitted < m.len) {
    if (!thread_started && size == 1)
      return busca_diag_set(diag, BUSCA_ERR_STATE, "cannot start a thread");
    busca_diag_set(diag, BUSCA_ERR_INTERRUPTED, "interrupted");
    return BUSCA_ERR_INTERRUPTED;
  }
  return BUSCA_OK;
}

busca_status busca_exec_mpi(const busca_exec_def *def, busca_exec_summary *summary,
                            busca_diag *diag) {
  busca_exec_summary local;
  busca_exec_summary *sum = summary ? summary : &local;
  memset(sum, 0, sizeof *sum);
  busca_diag_clear(diag);
  if (!def || !def->grid || !def->grid->row || def->grid->total < 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "busca_exec_mpi: no grid");
  if (def->shards < 1 || def->shard < 0 || def->shard >= def->shards)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "shard %lld of %lld: allowed is 0..N-1 of N >= 1",
                          (long long)def->shard, (long long)def->shards);
  busca_status st = ensure_init(diag);
  if (st != BUSCA_OK) return st;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank != 0) {
    sum->jobs = size;
    return serve(def->grid, diag);
  }
  if (!def->emit) {
    /* Still stop the other ranks, so that none waits forever. */
    for (int k = 1; k < size; k++) {
      int64_t zero = 0;
      MPI_Send(&zero, 8, MPI_BYTE, k, TAG_STOP, MPI_COMM_WORLD);
    }
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "busca_exec_mpi: no emit");
  }
  return run_master(def, size, sum, diag);
}

#endif /* BUSCA_HAVE_MPI */
