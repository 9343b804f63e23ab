/* busca_net_cache.c - ring networks built once and reused (busca_net_cache.h).
 *
 * Invariants: a cache file under its final name is complete (it got there by
 * busca_atomic's rename); at most one process builds a given name at a time
 * (flock on "<name>.lock", which is never removed: removing a lock file
 * while another process waits on it would let a third one lock a new file).
 * A reader that finds a complete file takes no lock. */
#define _POSIX_C_SOURCE 200809L

#include "busca_net_cache.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "busca_atomic.h"

busca_status busca_net_cache_default_dir(char *buf, size_t size, busca_diag *diag) {
  const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
  int n;
  if (xdg && xdg[0] == '/') n = snprintf(buf, size, "%s/busca", xdg);
  else if (home && home[0]) n = snprintf(buf, size, "%s/.cache/busca", home);
  else
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "no cache directory: neither XDG_CACHE_HOME nor HOME is set");
  if (n < 0 || (size_t)n >= size)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "cache directory path too long");
  return BUSCA_OK;
}

int busca_net_cache_env_dir(char *buf, size_t size) {
  const char *env = getenv("BUSCA_NET_CACHE");
  if (env) {
    int n = snprintf(buf, size, "%s", env);
    return env[0] && n > 0 && (size_t)n < size;
  }
  return busca_net_cache_default_dir(buf, size, NULL) == BUSCA_OK;
}

/* ---- the key --------------------------------------------------------------- */

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

/* The netconvert program busca_spawn would run: its path (looked up on PATH
 * like execvp) and its stat; found = 0 if there is none. */
static void find_program(const char *prog, char *path, size_t size, struct stat *st, int *found) {
  *found = 0;
  path[0] = '\0';
  if (strchr(prog, '/')) {
    snprintf(path, size, "%s", prog);
    *found = stat(path, st) == 0;
    return;
  }
  const char *dirs = getenv("PATH");
  if (!dirs || !dirs[0]) dirs = "/usr/local/bin:/usr/bin:/bin";
  while (*dirs) {
    const char *end = strchr(dirs, ':');
    size_t len = end ? (size_t)(end - dirs) : strlen(dirs);
    int n = snprintf(path, size, "%.*s%s%s", (int)len, dirs, len ? "/" : "", prog);
    if (n > 0 && (size_t)n < size && stat(path, st) == 0 && S_ISREG(st->st_mode) &&
        access(path, X_OK) == 0) {
      *found = 1;
      return;
    }
    dirs += len + (end != NULL);
  }
  path[0] = '\0';
}

busca_status busca_net_cache_name(const busca_net_def *def, char *buf, size_t size,
                                  busca_diag *diag) {
  busca_status st = busca_net_def_check(def, diag);
  if (st != BUSCA_OK) return st;
  char prog[4096];
  struct stat ps;
  int found = 0;
  memset(&ps, 0, sizeof ps);
  find_program(def->netconvert ? def->netconvert : "netconvert", prog, sizeof prog, &ps, &found);
  uint64_t h = 0xcbf29ce484222325ull;
  const int version = BUSCA_NET_CACHE_VERSION;
  h = fnv(h, &version, sizeof version);
  h = fnv(h, &def->cell_length, sizeof def->cell_length);
  h = fnv(h, &def->vmax, sizeof def->vmax);
  h = fnv(h, &def->lane_width, sizeof def->lane_width);
  h = fnv(h, prog, strlen(prog) + 1);
  if (found) {
    long long size_mtime[3] = {(long long)ps.st_size, (long long)ps.st_mtim.tv_sec,
                               (long long)ps.st_mtim.tv_nsec};
    h = fnv(h, size_mtime, sizeof size_mtime);
  }
  int n = snprintf(buf, size, "ring-L%d-N%d-E%d%s-%016llx.net.xml", def->cells, def->lanes,
                   busca_net_edge_count(def), def->nowhere ? "-nowhere" : "",
                   (unsigned long long)h);
  if (n < 0 || (size_t)n >= size)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "cache file name too long");
  return BUSCA_OK;
}

/* ---- the directory ---------------------------------------------------------- */

/* mkdir -p; BUSCA_ERR_IO naming the directory that cannot be made. */
static busca_status make_dirs(const char *dir, busca_diag *diag) {
  char path[4096];
  int n = snprintf(path, sizeof path, "%s", dir);
  if (n < 0 || (size_t)n >= sizeof path)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "cache directory path too long: '%s'", dir);
  for (char *p = path + 1;; ++p) {
    char c = *p;
    if (c != '/' && c != '\0') continue;
    *p = '\0';
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
      int e = errno;
      return busca_diag_set(diag, BUSCA_ERR_IO, "cannot create cache directory '%s': %s", path,
                            strerror(e));
    }
    *p = c;
    if (c == '\0') break;
  }
  struct stat st;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot use cache directory '%s': %s", dir,
                          strerror(errno ? errno : ENOTDIR));
  return BUSCA_OK;
}

/* 1 if path is a regular file that ends with "</net>" and a newline. */
static int complete(const char *path) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  struct stat st;
  char tail[16];
  int ok = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > (off_t)sizeof tail &&
           pread(fd, tail, sizeof tail, st.st_size - (off_t)sizeof tail) == (ssize_t)sizeof tail;
  close(fd);
  if (!ok) return 0;
  int k = (int)sizeof tail;
  while (k > 0 && (tail[k - 1] == '\n' || tail[k - 1] == '\r' || tail[k - 1] == ' ')) --k;
  return k >= 6 && memcmp(tail + k - 6, "</net>", 6) == 0;
}

busca_status busca_net_cache_get(const busca_net_def *def, const char *dir, char *path,
                                 size_t size, int *built, busca_diag *diag) {
  char name[256], lock[4200];
  if (built) *built = 0;
  busca_status st = busca_net_cache_name(def, name, sizeof name, diag);
  if (st != BUSCA_OK) return st;
  if (!dir || !dir[0]) return busca_diag_set(diag, BUSCA_ERR_INVALID, "cache directory is empty");
  int n = snprintf(path, size, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= size || strlen(path) + 6 >= sizeof lock)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "cache path too long: '%s'", dir);
  if (complete(path)) return BUSCA_OK;
  st = make_dirs(dir, diag);
  if (st != BUSCA_OK) return st;
  snprintf(lock, sizeof lock, "%s.lock", path);
  int fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot open cache lock '%s': %s", lock,
                          strerror(errno));
  int r;
  while ((r = flock(fd, LOCK_EX)) != 0 && errno == EINTR) {
  }
  if (r != 0) {
    int e = errno;
    close(fd);
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot lock '%s': %s", lock, strerror(e));
  }
  if (!complete(path)) { /* nobody built it while we waited */
    st = busca_net_write(def, path, diag);
    if (st == BUSCA_OK && built) *built = 1;
  }
  close(fd); /* releases the lock */
  return st;
}

/* ---- delivery ---------------------------------------------------------------- */

static busca_status copy_file(const char *from, const char *dest, busca_diag *diag) {
  FILE *in = fopen(from, "rb");
  if (!in) return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s': %s", from, strerror(errno));
  busca_atomic *out = busca_atomic_open(dest, diag);
  if (!out) {
    fclose(in);
    return diag ? diag->status : BUSCA_ERR_IO;
  }
  busca_atomic_set_sync(out, 0); /* a copy: the cache keeps the network */
  char buf[65536];
  size_t k;
  int ok = 1;
  while (ok && (k = fread(buf, 1, sizeof buf, in)) > 0)
    ok = fwrite(buf, 1, k, busca_atomic_file(out)) == k;
  int read_err = ferror(in) ? errno : 0;
  fclose(in);
  if (ok && !read_err) return busca_atomic_commit(out, diag);
  int write_err = busca_atomic_errno(out);
  busca_atomic_abort(out);
  if (read_err)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s': %s", from, strerror(read_err));
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", dest,
                        strerror(write_err ? write_err : EIO));
}

busca_status busca_net_write_cached(const busca_net_def *def, const char *dir, const char *dest,
                                    int *built, busca_diag *diag) {
  if (built) *built = 0;
  if (!dir || !dir[0]) {
    busca_status st = busca_net_write(def, dest, diag);
    if (st == BUSCA_OK && built) *built = 1;
    return st;
  }
  char path[4400];
  busca_status st = busca_net_cache_get(def, dir, path, sizeof path, built, diag);
  return st == BUSCA_OK ? copy_file(path, dest, diag) : st;
}
