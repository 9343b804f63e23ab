/* busca_atomic.h - output files that appear whole or not at all.
 *
 * busca_atomic_open creates `path.tmp.XXXXXX` (mkstemp) in the destination's
 * directory and hands out a buffered FILE*; busca_atomic_commit flushes,
 * fsyncs and renames it over `path`, busca_atomic_abort removes it. Until
 * commit the destination is untouched, so no half-written output is ever
 * left under the final name. The path "-" means stdout: nothing is created,
 * commit only flushes and abort does nothing. A committed file gets the mode
 * of the file it replaces, or 0666 minus the process umask. Both commit and
 * abort free the handle. */
#ifndef BUSCA_ATOMIC_H
#define BUSCA_ATOMIC_H

#include <stdio.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_atomic busca_atomic;

/* Creates the temporary file beside `path` ("-" = stdout); NULL and diag on
 * failure (missing directory, permission, no memory). */
busca_atomic *busca_atomic_open(const char *path, busca_diag *diag);

/* The stream to write to (fully buffered, 256 KiB). */
FILE *busca_atomic_file(const busca_atomic *a);

/* The destination path as given to busca_atomic_open. */
const char *busca_atomic_path(const busca_atomic *a);

/* Checks for write errors, flushes, fsyncs, closes and renames the temporary
 * file over the destination; on any failure removes it instead. Frees a. */
busca_status busca_atomic_commit(busca_atomic *a, busca_diag *diag);

/* Closes and removes the temporary file, leaving the destination as it was.
 * Frees a; NULL is a no-op. */
void busca_atomic_abort(busca_atomic *a);

#ifdef __cplusplus
}
#endif
#endif
