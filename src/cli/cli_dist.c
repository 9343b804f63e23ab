/* cli_dist.c - see cli_dist.h. */
#define _POSIX_C_SOURCE 200809L

#include "cli_dist.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "busca_csv.h"
#include "busca_run.h"

busca_status cli_dist_emit(void *user, int64_t r, const char *row, busca_diag *diag) {
  const cli_dist_out *o = user;
  (void)r;
  if (fputs(row, o->fp) == EOF || fputs(o->suffix, o->fp) == EOF || fputc('\n', o->fp) == EOF ||
      fflush(o->fp) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", o->name, strerror(errno));
  return BUSCA_OK;
}

void cli_dist_row_suffix(char *buf, size_t size, int64_t shard, int64_t shards, int64_t total) {
  snprintf(buf, size, ",%lld/%lld,%lld", (long long)shard, (long long)shards, (long long)total);
}

int64_t cli_dist_sequence_length(int64_t total, int64_t shard, int64_t shards) {
  if (shards <= 1) return total;
  return shard >= total ? 0 : (total - shard + shards - 1) / shards;
}

static busca_real_kind ca_kind(void *user, int64_t r) {
  (void)user;
  (void)r;
  return BUSCA_REAL_THREAD;
}

static busca_status ca_row(void *user, int64_t r, char **row, busca_diag *diag) {
  const busca_scenario *sc = user;
  int32_t trials = sc->base.trials;
  int64_t point = r / trials;
  int32_t trial = (int32_t)(r % trials);
  busca_params p;
  busca_observables obs;
  busca_status st = busca_scenario_point_params(sc, (size_t)point, &p, diag);
  if (st == BUSCA_OK) st = busca_params_resolve(&p, diag);
  if (st == BUSCA_OK) st = busca_run_realisation(&p, trial, NULL, NULL, 0, &obs, diag);
  if (st != BUSCA_OK) {
    char msg[sizeof diag->message];
    snprintf(msg, sizeof msg, "%s", diag && diag->message[0] ? diag->message : busca_status_str(st));
    return busca_diag_set(diag, st, "point %lld trial %d: %.400s", (long long)point, (int)trial,
                          msg);
  }
  busca_csv_row cr = {"ca", "nasch", BUSCA_STEP_SECONDS, point, trial, &p, &obs};
  size_t n = busca_csv_row_format(&cr, NULL, 0);
  *row = malloc(n + 1);
  if (!*row) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  busca_csv_row_format(&cr, *row, n + 1);
  return BUSCA_OK;
}

void cli_dist_ca_grid(const busca_scenario *sc, busca_grid *grid) {
  memset(grid, 0, sizeof *grid);
  grid->total = (int64_t)busca_scenario_points(sc) * sc->base.trials;
  grid->user = (void *)sc;
  grid->kind = ca_kind;
  grid->row = ca_row;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

busca_status cli_dist_run_serial(const busca_exec_def *def, busca_exec_summary *sum,
                                 busca_diag *diag) {
  const busca_grid *g = def->grid;
  int64_t shards = def->shards > 1 ? def->shards : 1, shard = shards > 1 ? def->shard : 0;
  int64_t len = cli_dist_sequence_length(g->total, shard, shards);
  double t0 = now(), last = -1;
  memset(sum, 0, sizeof *sum);
  sum->total = len;
  sum->jobs = 1;
  sum->next = def->start;
  busca_status st = BUSCA_OK;
  for (int64_t i = def->start; i < len; i++) {
    if (def->cancel && *def->cancel) {
      st = busca_diag_set(diag, BUSCA_ERR_INTERRUPTED, "interrupted");
      break;
    }
    int64_t r = shard + i * shards;
    char *row = NULL;
    st = g->row(g->user, r, &row, diag);
    if (st == BUSCA_OK) st = def->emit(def->user, r, row, diag);
    free(row);
    if (st != BUSCA_OK) break;
    sum->next = i + 1;
    sum->delivered++;
    double t = now() - t0;
    if (def->progress && (t - last >= 0.25 || i + 1 == len)) {
      def->progress(def->user, i + 1, len, (double)(i + 1), (double)len, t);
      last = t;
    }
  }
  sum->elapsed = now() - t0;
  return st;
}
