/* busca_spawn.h - running a SUMO tool (netconvert, sumo) as a child process.
 *
 * The child's stdout and stderr are captured (the first 4 KiB kept), never
 * shown; a failure comes back as one line naming the program and the
 * first "Error:" line it printed. */
#ifndef BUSCA_SPAWN_H
#define BUSCA_SPAWN_H

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Runs argv (argv[0] looked up in PATH, NULL-terminated) and waits for it.
 * BUSCA_ERR_IO if it cannot be started ("cannot run 'prog': ..."),
 * BUSCA_ERR_SUMO if it exits non-zero ("prog exited with status 1: Error:
 * ...") or is killed. */
busca_status busca_spawn_run(char *const argv[], busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
