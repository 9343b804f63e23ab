/* busca_atomic.c - write to a temporary file, then rename (see header).
 *
 * Invariant: while a handle is open, `tmp` names an existing file that only
 * this handle writes; after commit or abort the handle is freed and no
 * temporary file remains. */
#define _POSIX_C_SOURCE 200809L

#include "busca_atomic.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { STREAM_BUFFER = 256 * 1024 };

struct busca_atomic {
  FILE *fp;
  int is_stdout;
  char *path;   /* destination */
  char *tmp;    /* temporary file beside it */
  char *buffer; /* stdio buffer of fp */
};

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

static void atomic_free(busca_atomic *a) {
  free(a->path);
  free(a->tmp);
  free(a->buffer);
  free(a);
}

/* The process umask, read without changing it (umask(2) would race with
 * other threads): Linux reports it in /proc/self/status. */
static mode_t current_umask(void) {
  mode_t mask = 022;
  FILE *f = fopen("/proc/self/status", "r");
  if (!f) return mask;
  char line[256];
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "Umask:", 6) == 0) {
      mask = (mode_t)strtoul(line + 6, NULL, 8);
      break;
    }
  }
  fclose(f);
  return mask;
}

static mode_t target_mode(const char *path) {
  struct stat st;
  if (stat(path, &st) == 0) return st.st_mode & 07777;
  return (mode_t)(0666 & ~current_umask());
}

busca_atomic *busca_atomic_open(const char *path, busca_diag *diag) {
  busca_atomic *a = calloc(1, sizeof *a);
  if (!a) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory opening '%s'", path);
    return NULL;
  }
  a->path = copy_string(path);
  if (!a->path) goto nomem;
  if (strcmp(path, "-") == 0) {
    a->is_stdout = 1;
    a->fp = stdout;
    return a;
  }
  size_t n = strlen(path);
  a->tmp = malloc(n + sizeof ".tmp.XXXXXX");
  a->buffer = malloc(STREAM_BUFFER);
  if (!a->tmp || !a->buffer) goto nomem;
  memcpy(a->tmp, path, n);
  memcpy(a->tmp + n, ".tmp.XXXXXX", sizeof ".tmp.XXXXXX");
  int fd = mkstemp(a->tmp);
  if (fd < 0) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot create a temporary file for '%s': %s",
                   path, strerror(errno));
    atomic_free(a);
    return NULL;
  }
  (void)fchmod(fd, target_mode(path));
  a->fp = fdopen(fd, "wb");
  if (!a->fp) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot open '%s': %s", a->tmp, strerror(errno));
    close(fd);
    unlink(a->tmp);
    atomic_free(a);
    return NULL;
  }
  setvbuf(a->fp, a->buffer, _IOFBF, STREAM_BUFFER);
  return a;
nomem:
  busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory opening '%s'", path);
  atomic_free(a);
  return NULL;
}

FILE *busca_atomic_file(const busca_atomic *a) { return a->fp; }

const char *busca_atomic_path(const busca_atomic *a) { return a->path; }

/* fsync the directory holding `path` so that the rename itself is durable;
 * failures are ignored (some file systems refuse directory fsync). */
static void sync_directory(const char *path) {
  const char *slash = strrchr(path, '/');
  char dir[4096];
  if (!slash) {
    snprintf(dir, sizeof dir, ".");
  } else if (slash == path) {
    snprintf(dir, sizeof dir, "/");
  } else {
    size_t n = (size_t)(slash - path);
    if (n >= sizeof dir) return;
    memcpy(dir, path, n);
    dir[n] = '\0';
  }
  int fd = open(dir, O_RDONLY);
  if (fd < 0) return;
  (void)fsync(fd);
  close(fd);
}

static busca_status commit_stdout(busca_atomic *a, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  if (fflush(stdout) != 0 || ferror(stdout))
    st = busca_diag_set(diag, BUSCA_ERR_IO, "error writing to standard output: %s",
                        strerror(errno));
  atomic_free(a);
  return st;
}

busca_status busca_atomic_commit(busca_atomic *a, busca_diag *diag) {
  if (a->is_stdout) return commit_stdout(a, diag);
  const char *what = NULL;
  if (ferror(a->fp)) what = "write";
  else if (fflush(a->fp) != 0) what = "flush";
  else if (fsync(fileno(a->fp)) != 0 && errno != EINVAL) what = "fsync";
  int saved = errno;
  if (fclose(a->fp) != 0 && !what) {
    what = "close";
    saved = errno;
  }
  a->fp = NULL;
  if (!what && rename(a->tmp, a->path) != 0) {
    what = "rename";
    saved = errno;
  }
  if (what) {
    unlink(a->tmp);
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s' (%s failed): %s", a->path,
                   what, strerror(saved));
    atomic_free(a);
    return BUSCA_ERR_IO;
  }
  sync_directory(a->path);
  atomic_free(a);
  return BUSCA_OK;
}

void busca_atomic_abort(busca_atomic *a) {
  if (!a) return;
  if (!a->is_stdout) {
    if (a->fp) fclose(a->fp);
    unlink(a->tmp);
  } else {
    fflush(stdout);
  }
  atomic_free(a);
}
