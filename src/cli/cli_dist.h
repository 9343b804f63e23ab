/* cli_dist.h - `busca sweep` beyond one machine: --shard I/N and mpirun.
 *
 * The pieces cli_sweep.c uses to run a grid through an executor of
 * busca_exec.h: the row writer (each row plus a shard file's suffix), the
 * shard suffix (cli_shard.h), and, until the library grid exists, the CA
 * grid of a scenario and a one-thread stand-in for busca_exec_local. */
#ifndef BUSCA_CLI_DIST_H
#define BUSCA_CLI_DIST_H

#include <stdint.h>
#include <stdio.h>

#include "busca_exec.h"
#include "busca_scenario_xml.h"

/* Where rows go: emit writes row + suffix + "\n" and flushes. */
typedef struct cli_dist_out {
  FILE *fp;
  const char *name;   /* for messages */
  const char *suffix; /* ",I/N,total" for a shard, "" otherwise */
} cli_dist_out;

busca_status cli_dist_emit(void *user, int64_t r, const char *row, busca_diag *diag);

/* ",I/N,TOTAL" into buf (the row suffix of shard I of N). */
void cli_dist_row_suffix(char *buf, size_t size, int64_t shard, int64_t shards, int64_t total);

/* Length of shard I's sequence of N in total. */
int64_t cli_dist_sequence_length(int64_t total, int64_t shard, int64_t shards);

/* The CA grid of a checked scenario (every point resolves): realisation r
 * is point r / trials, trial r % trials, its row the one `busca sweep`
 * writes. */
void cli_dist_ca_grid(const busca_scenario *sc, busca_grid *grid);

/* Runs def's sequence on this thread, one realisation after another (a
 * stand-in for busca_exec_local). */
busca_status cli_dist_run_serial(const busca_exec_def *def, busca_exec_summary *sum,
                                 busca_diag *diag);

#endif
