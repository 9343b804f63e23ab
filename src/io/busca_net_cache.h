/* busca_net_cache.h - ring networks built once and reused (busca_net.h).
 *
 * netconvert takes about 0.3 s for a 5120-cell ring, more than SUMO needs to
 * load it; a grid of SUMO realisations uses the same few networks over and
 * over. The cache keeps each network, once built, in a directory under a
 * file name made of every input the network depends on:
 *
 *   ring-L<cells>-N<lanes>-E<edges>[-nowhere]-<hash>.net.xml
 *
 * where <hash> (16 hex digits, FNV-1a 64) covers the cell length, vmax and
 * lane width (as exact doubles), the generator's format version
 * (BUSCA_NET_CACHE_VERSION, raised whenever busca_net.c writes other
 * networks) and the netconvert program that built it (its path as found on
 * PATH, size and modification time: upgrading SUMO builds new networks).
 *
 * Safe for concurrent processes (the worker pool runs several busca at
 * once): a network is built under an exclusive lock (flock on
 * <name>.lock beside it), so it is built once, and appears by rename
 * (busca_atomic), so a reader never sees a half-written file; a file found
 * without its closing </net> (truncated by hand, a full disk) is rebuilt.
 * Clearing the cache is removing the directory (or its files): it is filled
 * again on demand. */
#ifndef BUSCA_NET_CACHE_H
#define BUSCA_NET_CACHE_H

#include <stddef.h>

#include "busca_net.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Raise when busca_net.c's output changes (old entries are then ignored). */
#define BUSCA_NET_CACHE_VERSION 1

/* The per-user default: $XDG_CACHE_HOME/busca when XDG_CACHE_HOME is an
 * absolute path, else $HOME/.cache/busca. BUSCA_ERR_STATE when neither is
 * set (then run without a cache), BUSCA_ERR_RANGE when buf is too small. */
busca_status busca_net_cache_default_dir(char *buf, size_t size, busca_diag *diag);

/* The directory a process uses unless told otherwise: $BUSCA_NET_CACHE
 * when set (empty: no cache; busca sumo sets it for the worker processes it
 * starts, from --net-cache / --no-cache), else busca_net_cache_default_dir.
 * Returns 1 with the directory in buf, 0 for no cache. */
int busca_net_cache_env_dir(char *buf, size_t size);

/* The cache file name (no directory) of a checked definition. */
busca_status busca_net_cache_name(const busca_net_def *def, char *buf, size_t size,
                                  busca_diag *diag);

/* Makes sure dir (created with its parents if missing) holds the network of
 * def, building it with busca_net_write if it does not, and writes its path
 * into path. *built (may be NULL) is 1 if this call ran netconvert. */
busca_status busca_net_cache_get(const busca_net_def *def, const char *dir, char *path,
                                 size_t size, int *built, busca_diag *diag);

/* The network of def at dest: from the cache in dir (busca_net_cache_get),
 * copied to dest through busca_atomic (dest is never half-written; not
 * fsynced: a work directory's copy of what the cache keeps); dir NULL or
 * empty builds it at dest with busca_net_write. */
busca_status busca_net_write_cached(const busca_net_def *def, const char *dir, const char *dest,
                                    int *built, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
