/* busca_exec.h - executors: how the realisations of a grid are run.
 *
 * A grid, as an executor sees it, is `total` realisations r = 0..total-1
 * (r = point * trials + trial), each giving one CSV row (text, no newline).
 * What a row means is the grid's business (CA or SUMO backend, registry,
 * observables); an executor only decides where and when each realisation
 * runs and hands the rows to `emit` strictly in realisation order, so an
 * output built from them has the same bytes for any executor, any number
 * of jobs, threads or MPI ranks.
 *
 * Kinds: a THREAD realisation (the CA) may run on any thread of the
 * process; a PROCESS realisation (SUMO through libsumo, which allows one
 * simulation per process) runs in a worker process of its own: a child
 * started from `worker_argv` that builds the same grid from the same
 * arguments and serves realisations over a pipe (busca_exec_serve).
 *
 * Shards: with shards = N > 1 only the realisations r = shard, shard + N,
 * shard + 2N, ... run (the shard's sequence); `start` counts within that
 * sequence (resume). The executors do no file I/O of their own: output,
 * resume and progress are the caller's. */
#ifndef BUSCA_EXEC_H
#define BUSCA_EXEC_H

#include <signal.h>
#include <stdint.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum busca_real_kind {
  BUSCA_REAL_THREAD = 0, /* runs on any thread (CA) */
  BUSCA_REAL_PROCESS = 1 /* needs a process to itself (libsumo) */
} busca_real_kind;

typedef struct busca_grid {
  int64_t total; /* realisations */
  void *user;
  /* Kind of realisation r. */
  busca_real_kind (*kind)(void *user, int64_t r);
  /* Relative cost of realisation r (for progress and ETA: a CA realisation
   * about 1, a SUMO one several hundred). May be NULL (all 1). */
  double (*cost)(void *user, int64_t r);
  /* Runs realisation r and returns its CSV row (no newline) in *row,
   * malloc'd, freed by the executor. Called concurrently from several
   * threads for THREAD realisations. */
  busca_status (*row)(void *user, int64_t r, char **row, busca_diag *diag);
} busca_grid;

/* Receives row r, in realisation order, on the thread that called the
 * executor (on MPI: on rank 0 only). A non-OK status stops the run. */
typedef busca_status (*busca_exec_emit_fn)(void *user, int64_t r, const char *row,
                                           busca_diag *diag);

/* Progress: `done` of `total` realisations of this run's sequence
 * delivered, `done_cost` of `total_cost` by cost, `elapsed` seconds. */
typedef void (*busca_exec_progress_fn)(void *user, int64_t done, int64_t total,
                                       double done_cost, double total_cost,
                                       double elapsed);

typedef struct busca_exec_def {
  const busca_grid *grid;
  int64_t start;            /* first index of the sequence to run (resume) */
  int64_t shard, shards;    /* this shard of `shards` (default 0 of 1) */
  int jobs;                 /* threads and worker processes; 0 = online CPUs */
  void *user;               /* passed to emit and progress */
  busca_exec_emit_fn emit;  /* required */
  busca_exec_progress_fn progress; /* may be NULL */
  double progress_interval; /* seconds (default 0.25) */
  volatile sig_atomic_t *cancel; /* may be NULL; nonzero = stop */
  /* argv (NULL-terminated) of a worker process that serves this grid's
   * PROCESS realisations: busca_exec_serve on its stdin/stdout. Required
   * when the grid has PROCESS realisations and the executor is local. */
  char *const *worker_argv;
} busca_exec_def;

typedef struct busca_exec_summary {
  int64_t total;     /* length of this run's sequence */
  int64_t next;      /* first index not delivered (total when complete) */
  int64_t delivered; /* rows delivered by this call */
  int jobs;          /* threads / worker processes / ranks used */
  double elapsed;    /* seconds */
} busca_exec_summary;

/* Defaults: no grid, start 0, shard 0 of 1, all CPUs, interval 0.25 s. */
busca_exec_def busca_exec_def_default(void);

/* Length of the sequence of shard `shard` of `shards` in `total`. */
int64_t busca_exec_sequence_length(int64_t total, int64_t shard, int64_t shards);

/* Runs the sequence on this machine: `jobs` threads; a thread that meets a
 * PROCESS realisation hands it to a worker process of its own (started on
 * first use, kept for later ones). Returns BUSCA_OK when complete,
 * BUSCA_ERR_INTERRUPTED when cancelled (after delivering the completed
 * prefix), otherwise the first failure in order (its diag names the
 * realisation). */
busca_status busca_exec_local(const busca_exec_def *def, busca_exec_summary *summary,
                              busca_diag *diag);

/* Worker side: serves realisations of `grid` read from `in_fd`, writing
 * rows (or one-line errors) to `out_fd`, until end of input. */
busca_status busca_exec_serve(const busca_grid *grid, int in_fd, int out_fd,
                              busca_diag *diag);

/* Nonzero when this process was started by mpirun (OpenMPI's environment)
 * and busca was built with MPI. */
int busca_exec_mpi_launched(void);

/* Runs the sequence over the MPI ranks: rank 0 hands realisations out one
 * at a time as ranks become free (dynamic scheduling), collects the rows
 * and emits them in order; every rank runs its realisations itself (SUMO
 * in process: one rank is one process). Every rank must call it with the
 * same grid and def; only rank 0 calls emit and progress. */
busca_status busca_exec_mpi(const busca_exec_def *def, busca_exec_summary *summary,
                            busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
