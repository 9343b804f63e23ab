/* cli_shard.h - shard files: what `busca sweep --shard I/N` writes and
 * `busca merge` reads.
 *
 * A shard file is the sweep's CSV for the realisations r = I, I + N,
 * I + 2N, ... (in that order) with two trailing columns: `shard` = "I/N"
 * and `realisations` = the grid's total. Dropping those two columns and
 * interleaving the shards' rows in realisation order gives the bytes of the
 * unsharded run. */
#ifndef BUSCA_CLI_SHARD_H
#define BUSCA_CLI_SHARD_H

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>

/* What a shard file's header adds to the sweep's header. */
#define CLI_SHARD_COLUMNS ",shard,realisations"

/* Most shards of a sweep. */
enum { CLI_SHARD_MAX = 1000000 };

/* Parses "I/N" (0 <= I < N <= CLI_SHARD_MAX, plain decimal); 1 on success. */
static inline int cli_shard_parse(const char *s, int64_t *shard, int64_t *shards) {
  char *end;
  if (*s < '0' || *s > '9') return 0;
  errno = 0;
  long long i = strtoll(s, &end, 10);
  if (errno || *end != '/' || end[1] < '0' || end[1] > '9') return 0;
  long long n = strtoll(end + 1, &end, 10);
  if (errno || *end || n < 1 || n > CLI_SHARD_MAX || i < 0 || i >= n) return 0;
  *shard = i;
  *shards = n;
  return 1;
}

#endif
