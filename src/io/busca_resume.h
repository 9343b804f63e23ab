/* busca_resume.h - result tables that survive an interruption and that two
 * runs never write at once (used by `busca sweep` and `busca sumo`).
 *
 * busca_resume_begin(FILE) follows FILE's symlinks (busca_atomic rules) to
 * the TARGET it names. While a run is in progress its table lives in
 * TARGET.partial: the header, then complete rows 0..k-1 in realisation
 * order, each flushed before the next is written, so an interruption leaves
 * at most one cut-off trailing line. TARGET.partial is opened (created when
 * missing) and held with an exclusive POSIX record lock (fcntl F_SETLK) from
 * begin to finish or end: a second run on the same output refuses at once,
 * naming the file and the other process's pid, before it reads anything.
 * The plan reads the locked file through its own descriptor (mmap): while
 * the handle lives, nothing in the process may open and close TARGET.partial
 * by another descriptor (POSIX drops a process's locks on a file when any
 * of its descriptors for it is closed).
 *
 * A rerun plans from that file: it checks that every kept row is the row
 * this run would write at that index (the identity columns: model,
 * car_following, step_length, point, trial and every parameter column), so
 * a .partial of another run is never extended; it then truncates the
 * cut-off line and appends. When the run is complete the file is fsynced,
 * given the mode of the file it replaces and renamed to TARGET (the lock is
 * released after the rename), so TARGET only ever appears whole.
 *
 * "-" and a FILE that is a device, FIFO or socket are written directly
 * (busca_atomic): no .partial, no lock, nothing to resume. Nothing is
 * printed: errors come back as a status and a one-line diag carrying the
 * system's reason. */
#ifndef BUSCA_RESUME_H
#define BUSCA_RESUME_H

#include <stdint.h>
#include <stdio.h>

#include "busca_csv.h"
#include "busca_params.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The identity of realisation r as the run writes it: fills row->model,
 * car_following, step_length, point, trial, and *params (resolved), which
 * row->params must point to (row->obs is ignored). */
typedef busca_status (*busca_resume_row_fn)(void *user, int64_t r, busca_csv_row *row,
                                            busca_params *params, busca_diag *diag);

typedef struct busca_resume_plan {
  int64_t start;  /* first realisation still to run */
  int64_t offset; /* bytes of the file to keep; -1 = write it afresh */
} busca_resume_plan;

/* An output of a resumable run: the locked TARGET.partial, or a direct
 * output. */
typedef struct busca_resume busca_resume;

/* 1 if CSV column `name` is an identity column (compared on resume). */
int busca_resume_is_identity_column(const char *name);

/* Opens the output `path` (see above) and, for a file, locks
 * TARGET.partial. NULL and diag on failure; when another process holds the
 * lock the message is "out.csv.partial is in use by process 1234 (another
 * run on the same output); wait for it or choose another -o". */
busca_resume *busca_resume_begin(const char *path, busca_diag *diag);

/* TARGET.partial, or NULL for a direct output. */
const char *busca_resume_partial(const busca_resume *r);

/* 1 when TARGET.partial existed with some content before this run. */
int busca_resume_found(const busca_resume *r);

/* Extra trailing columns (a shard file's ",shard,realisations"): the
 * header the run writes and expects is the CSV header + header_suffix, and
 * every row ends in row_suffix (",1/4,300"), which a kept row must match
 * too. Call before planning; NULL or "" = none. */
busca_status busca_resume_set_suffix(busca_resume *r, const char *header_suffix,
                                     const char *row_suffix, busca_diag *diag);

/* Plans the resume of a table of `total` realisations. An empty file, one
 * holding only part of the header, or a direct output gives start 0 and
 * offset -1. Kept rows that all match give their count and the offset
 * where they end. A file that is not a partial run of this one (another
 * header, more than `total` rows, a row that differs) is BUSCA_ERR_PARSE
 * with the reason in diag ("line 7: column seed is '2', this scenario has
 * '1'"); an unreadable file BUSCA_ERR_IO. */
busca_status busca_resume_plan_file(busca_resume *r, int64_t total,
                                    busca_resume_row_fn expected, void *user,
                                    busca_resume_plan *plan, busca_diag *diag);

/* The stream to write rows to: the .partial truncated after the kept rows
 * (plan->offset > 0), or emptied with the header written (offset <= 0);
 * a direct output with the header written. Owned by r. NULL and diag on
 * failure. */
FILE *busca_resume_open(busca_resume *r, const busca_resume_plan *plan, busca_diag *diag);

/* Checks the stream for write errors, flushes, fsyncs, renames the .partial
 * to TARGET and releases the lock; the .partial stays on failure. Frees r. */
busca_status busca_resume_finish(busca_resume *r, busca_diag *diag);

/* Stops without finishing (interruption, error): flushes what was written,
 * keeps the .partial (removes it if this run created it and wrote
 * nothing) and releases the lock. Frees r; NULL is a no-op. */
void busca_resume_end(busca_resume *r);

#ifdef __cplusplus
}
#endif
#endif
