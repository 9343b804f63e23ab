/* busca_atomic.h - output files that appear whole or not at all, and that
 * never harm what they are written to.
 *
 * Every output of every busca command goes through here. What busca does
 * with a destination `path` depends on what is there:
 *  - "-": standard output, written directly (stdout is flushed first; the
 *    handle has its own stream over descriptor 1, which stays open).
 *  - a symlink: followed, to any depth (a relative link relative to the
 *    link's own directory), and what it finally names is treated as below;
 *    the link itself stays a link. A dangling link creates its target path.
 *  - nothing, or a regular file: written to `TARGET.tmp.XXXXXX` (mkstemp) in
 *    the target's directory; commit flushes, fsyncs and renames it over the
 *    target, abort removes it. Until commit the target is untouched, so no
 *    half-written output is ever left under the final name. A replaced file
 *    keeps its mode (and, as root, its owner); a new one gets 0666 minus
 *    the umask.
 *  - a character or block device, a FIFO: opened and written directly,
 *    never renamed over (a reader of the FIFO gets the bytes; /dev/null
 *    stays a device). A Unix socket is connected to and written directly.
 *    Such output cannot be taken back: abort only closes it.
 *  - a directory: refused (EISDIR).
 * Writes go through a stream that records the errno of the first failed
 * write, so every error message carries the system's reason ("No space
 * left on device"). Both commit and abort free the handle. */
#ifndef BUSCA_ATOMIC_H
#define BUSCA_ATOMIC_H

#include <stdio.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_atomic busca_atomic;

/* Opens the destination as described above; NULL and diag on failure
 * (missing directory, permission, a directory, no memory), the message
 * naming `path` and the system's reason. Opening a FIFO waits for a
 * reader, as a shell redirection does. */
busca_atomic *busca_atomic_open(const char *path, busca_diag *diag);

/* The stream to write to (fully buffered, 256 KiB). */
FILE *busca_atomic_file(const busca_atomic *a);

/* The destination path as given to busca_atomic_open. */
const char *busca_atomic_path(const busca_atomic *a);

/* errno of the first failed write on the stream (0 while none failed). */
int busca_atomic_errno(const busca_atomic *a);

/* sync 0: commit renames without fsync (of the file and of its directory),
 * for scratch files in a private work directory that nobody reads after a
 * crash (busca sumo's network, additional file and ring.sumocfg): the rename
 * keeps them whole for every reader, it is only not durable. Default 1. */
void busca_atomic_set_sync(busca_atomic *a, int sync);

/* Checks for write errors, flushes, fsyncs, closes and renames the temporary
 * file over the destination; on any failure removes it instead (the old
 * destination stays as it was). Frees a. */
busca_status busca_atomic_commit(busca_atomic *a, busca_diag *diag);

/* Closes and removes the temporary file, leaving the destination as it was
 * (a device, FIFO or stdout has already received what was flushed). Frees
 * a; NULL is a no-op. */
void busca_atomic_abort(busca_atomic *a);

/* Fails early, before a long run, on a destination that cannot be written
 * (missing or read-only directory, a directory, no write permission),
 * without creating, opening or changing anything: a FIFO's reader sees
 * nothing. BUSCA_OK or BUSCA_ERR_IO with the reason in diag. */
busca_status busca_atomic_check(const char *path, busca_diag *diag);

/* Delivers a complete file `tmp` (written by another program, e.g. SUMO)
 * to `path` by the same rules: renamed over a regular or missing target
 * (symlinks followed, mode kept; copied when on another file system),
 * copied into a device, FIFO, socket or stdout. `tmp` is removed in every
 * case. */
busca_status busca_atomic_install(const char *tmp, const char *path, busca_diag *diag);

/* Follows the symlinks of `path` (as busca_atomic_open does) and writes
 * what it finally names into buf; "-" stays "-". BUSCA_ERR_IO on a loop,
 * BUSCA_ERR_RANGE when buf is too small. */
busca_status busca_atomic_resolve(const char *path, char *buf, size_t size, busca_diag *diag);

/* 1 if `path` is "-" or names (through symlinks) an existing file that is
 * not a regular file or directory (a device, FIFO or socket): output that
 * is written directly and cannot be renamed, resumed or taken back. */
int busca_atomic_is_direct(const char *path);

#ifdef __cplusplus
}
#endif
#endif
