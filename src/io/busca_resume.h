/* busca_resume.h - result tables that survive an interruption (used by
 * `busca sweep` and `busca sumo`).
 *
 * While a run is in progress its table lives in FILE.partial: the header,
 * then complete rows 0..k-1 in realisation order, each flushed before the
 * next is written, so an interruption leaves at most one cut-off trailing
 * line. A rerun plans from that file: it checks that every kept row is the
 * row this run would write at that index (the identity columns: model,
 * car_following, step_length, point, trial and every parameter column), so
 * a .partial of another run is never extended; it then truncates the
 * cut-off line and appends. When the run is complete the file is fsynced
 * and renamed to FILE, so FILE only ever appears whole. Nothing is printed:
 * errors come back as a status and a one-line diag. */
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

/* 1 if CSV column `name` is an identity column (compared on resume). */
int busca_resume_is_identity_column(const char *name);

/* Plans the resume of `partial`, a table of `total` realisations. A missing
 * or empty file, or one holding only part of the header, gives start 0 and
 * offset -1. Kept rows that all match give their count and the offset
 * where they end. A file that is not a partial run of this one (another
 * header, more than `total` rows, a row that differs) is BUSCA_ERR_PARSE
 * with the reason in diag ("line 7: column seed is '2', this scenario has
 * '1'"); an unreadable file BUSCA_ERR_IO. */
busca_status busca_resume_plan_file(const char *partial, int64_t total,
                                    busca_resume_row_fn expected, void *user,
                                    busca_resume_plan *plan, busca_diag *diag);

/* Opens `partial` for appending after the kept rows (truncating the rest),
 * or creates it and writes the header when plan->offset <= 0. NULL and
 * diag on failure. */
FILE *busca_resume_open(const char *partial, const busca_resume_plan *plan, busca_diag *diag);

/* Checks fp for write errors, flushes, fsyncs and closes it, then renames
 * `partial` to `final_path`; the .partial stays on failure. */
busca_status busca_resume_finish(FILE *fp, const char *partial, const char *final_path,
                                 busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
