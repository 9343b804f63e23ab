/* busca_statefile.h - explicit initial states from CSV files.
 *
 * Format: header exactly `kind,lane,cell,speed` (spaces or tabs around any
 * field are ignored, blank lines skipped), then one row per vehicle (`car`
 * or `bus`: lane from 1 beside the sidewalk, cell from 0, speed) or waiting
 * passenger (`passenger`: sidewalk cell; lane and speed are ignored and may
 * be empty, but when given must be non-negative integers). Every row has
 * exactly four fields. The reader checks syntax only; busca_state_apply
 * checks against the road (cell < L, lane <= N, bus in lane 1, one vehicle
 * per cell) and reports the file and line kept in the state. Example:
 *
 *   kind,lane,cell,speed
 *   bus,1,0,5
 *   car,2,17,3
 *   passenger,,42,
 */
#ifndef BUSCA_STATEFILE_H
#define BUSCA_STATEFILE_H

#include "busca_run.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads `path` into *out (lanes converted to 0-based, line numbers and the
 * file name kept for busca_state_apply). On error *out is empty and diag
 * says "file:line: what is wrong, what is allowed". */
busca_status busca_statefile_read(const char *path, busca_state *out, busca_diag *diag);

/* Same, from memory; `name` stands for the file name (tests, fuzzing). */
busca_status busca_statefile_parse(const char *data, size_t size, const char *name,
                                   busca_state *out, busca_diag *diag);

/* Frees what busca_statefile_read allocated and empties *state. */
void busca_state_free(busca_state *state);

#ifdef __cplusplus
}
#endif
#endif
