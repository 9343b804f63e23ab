/* busca_atomic.c - outputs that appear whole and never harm their target
 * (see header).
 *
 * Invariants: while a handle is open, `fp` is a stream over `fd` whose
 * write function records the first failure in `err`; for REPLACE `tmp`
 * names an existing file that only this handle writes, beside `target`
 * (the path after symlinks), so the rename never crosses a file system and
 * never replaces a link. After commit or abort the handle is freed and no
 * temporary file remains. */
#define _GNU_SOURCE /* fopencookie, mkostemp */

#include "busca_atomic.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/un.h>
#include <unistd.h>

enum { STREAM_BUFFER = 256 * 1024, MAX_LINKS = 40, COPY_CHUNK = 64 * 1024 };

typedef enum kind { TO_STDOUT, DIRECT, REPLACE } kind;

struct busca_atomic {
  FILE *fp;
  kind kind;
  int fd;
  int err;      /* errno of the first failed write or close, 0 if none */
  int discard;  /* abort: drop what is still buffered */
  int no_sync;  /* commit without fsync (busca_atomic_set_sync) */
  char *path;   /* destination as given */
  char *target; /* destination after symlinks */
  char *tmp;    /* REPLACE: temporary file beside target */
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
  free(a->target);
  free(a->tmp);
  free(a->buffer);
  free(a);
}

/* Symlinks ------------------------------------------------------------------ */

/* The contents of symlink `path` (malloc'ed), or NULL with errno. */
static char *read_link(const char *path) {
  for (size_t cap = 256;; cap *= 2) {
    char *buf = malloc(cap);
    if (!buf) return NULL;
    ssize_t n = readlink(path, buf, cap);
    if (n < 0) {
      free(buf);
      return NULL;
    }
    if ((size_t)n < cap) {
      buf[n] = '\0';
      return buf;
    }
    free(buf);
    if (cap > 1 << 20) {
      errno = ENAMETOOLONG;
      return NULL;
    }
  }
}

/* Where the link at `from` (whose contents are `link`) points: `link`
 * itself when absolute or when `from` has no directory part, else `link`
 * relative to from's directory. Malloc'ed, or NULL. */
static char *link_target(const char *from, const char *link) {
  const char *slash = strrchr(from, '/');
  if (link[0] == '/' || !slash) return copy_string(link);
  size_t dir = (size_t)(slash - from) + 1, n = strlen(link) + 1;
  char *out = malloc(dir + n);
  if (!out) return NULL;
  memcpy(out, from, dir);
  memcpy(out + dir, link, n);
  return out;
}

/* Follows the symlinks that `path` ends in; *out (malloc'ed) is the final
 * name, *exists says whether it exists (then *st is its lstat). Returns 0
 * or an errno (ELOOP after MAX_LINKS links, ENOMEM, lstat's error other
 * than ENOENT). */
static int follow_links(const char *path, char **out, struct stat *st, int *exists) {
  char *cur = copy_string(path);
  if (!cur) return ENOMEM;
  for (int depth = 0;; depth++) {
    if (lstat(cur, st) != 0) {
      int e = errno;
      if (e == ENOENT) {
        *exists = 0;
        *out = cur;
        return 0;
      }
      free(cur);
      return e;
    }
    if (!S_ISLNK(st->st_mode)) {
      *exists = 1;
      *out = cur;
      return 0;
    }
    if (depth >= MAX_LINKS) {
      free(cur);
      return ELOOP;
    }
    char *link = read_link(cur);
    char *next = link ? link_target(cur, link) : NULL;
    int e = errno;
    free(link);
    free(cur);
    if (!next) return e ? e : ENOMEM;
    cur = next;
  }
}

/* Regular files and directories are not "direct"; devices, FIFOs and
 * sockets are. */
static int is_direct_mode(mode_t m) { return !S_ISREG(m) && !S_ISDIR(m); }

busca_status busca_atomic_resolve(const char *path, char *buf, size_t size, busca_diag *diag) {
  if (!strcmp(path, "-")) {
    if (size < 2) return busca_diag_set(diag, BUSCA_ERR_RANGE, "path buffer too small");
    memcpy(buf, "-", 2);
    return BUSCA_OK;
  }
  char *target;
  struct stat st;
  int exists, e = follow_links(path, &target, &st, &exists);
  if (e) return busca_diag_set(diag, BUSCA_ERR_IO, "cannot resolve '%s': %s", path, strerror(e));
  size_t n = strlen(target) + 1;
  busca_status s = BUSCA_OK;
  if (n > size) s = busca_diag_set(diag, BUSCA_ERR_RANGE, "path too long: '%s'", target);
  else memcpy(buf, target, n);
  free(target);
  return s;
}

int busca_atomic_is_direct(const char *path) {
  if (!strcmp(path, "-")) return 1;
  char *target;
  struct stat st;
  int exists;
  if (follow_links(path, &target, &st, &exists) != 0) return 0;
  free(target);
  return exists && is_direct_mode(st.st_mode);
}

/* Modes ---------------------------------------------------------------------- */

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

/* Gives descriptor fd the owner (as root) and mode of the file it will
 * replace (st, when `exists`), or a new file's mode. */
static void take_over_mode(int fd, const struct stat *st, int exists) {
  if (exists && geteuid() == 0) (void)fchown(fd, st->st_uid, st->st_gid);
  (void)fchmod(fd, exists ? st->st_mode & 07777 : (mode_t)(0666 & ~current_umask()));
}

/* The stream ------------------------------------------------------------------ */

/* fopencookie write: all of buf, or 0 (the stream's error) with the first
 * errno kept. */
static ssize_t stream_write(void *cookie, const char *buf, size_t n) {
  busca_atomic *a = cookie;
  if (a->discard) return (ssize_t)n;
  if (a->err) return 0;
  size_t done = 0;
  while (done < n) {
    ssize_t w = write(a->fd, buf + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      a->err = w < 0 ? errno : EIO;
      return 0;
    }
    done += (size_t)w;
  }
  return (ssize_t)n;
}

static int stream_close(void *cookie) {
  busca_atomic *a = cookie;
  if (a->kind == TO_STDOUT || a->fd < 0) return 0;
  int rc = close(a->fd);
  a->fd = -1;
  if (rc != 0 && errno != EINTR) {
    if (!a->err) a->err = errno;
    return -1;
  }
  return 0;
}

static int start_stream(busca_atomic *a) {
  cookie_io_functions_t io = {NULL, stream_write, NULL, stream_close};
  a->buffer = malloc(STREAM_BUFFER);
  if (!a->buffer) return 0;
  a->fp = fopencookie(a, "w", io);
  if (!a->fp) return 0;
  setvbuf(a->fp, a->buffer, _IOFBF, STREAM_BUFFER);
  return 1;
}

/* Opening ----------------------------------------------------------------------- */

/* Connects to the Unix socket at path; a descriptor or -1 with errno. */
static int connect_socket(const char *path) {
  struct sockaddr_un addr;
  memset(&addr, 0, sizeof addr);
  addr.sun_family = AF_UNIX;
  if (strlen(path) >= sizeof addr.sun_path) {
    errno = ENAMETOOLONG;
    return -1;
  }
  strcpy(addr.sun_path, path);
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (connect(fd, (const struct sockaddr *)&addr, sizeof addr) != 0) {
    int e = errno;
    close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

/* Opens a->target for direct writing; 0 on success, else an errno. */
static int open_direct(busca_atomic *a, const struct stat *st) {
  a->kind = DIRECT;
  a->fd = S_ISSOCK(st->st_mode) ? connect_socket(a->target)
                                : open(a->target, O_WRONLY | O_CLOEXEC | O_NOCTTY);
  return a->fd < 0 ? errno : 0;
}

/* Creates the temporary file beside a->target; 0 or an errno. */
static int open_replace(busca_atomic *a, const struct stat *st, int exists) {
  static const char suffix[] = ".tmp.XXXXXX";
  size_t n = strlen(a->target);
  a->kind = REPLACE;
  a->tmp = malloc(n + sizeof suffix);
  if (!a->tmp) return ENOMEM;
  memcpy(a->tmp, a->target, n);
  memcpy(a->tmp + n, suffix, sizeof suffix);
  a->fd = mkostemp(a->tmp, O_CLOEXEC);
  if (a->fd < 0) {
    int e = errno;
    free(a->tmp);
    a->tmp = NULL;
    return e;
  }
  take_over_mode(a->fd, st, exists);
  return 0;
}

busca_atomic *busca_atomic_open(const char *path, busca_diag *diag) {
  busca_atomic *a = calloc(1, sizeof *a);
  if (!a || !(a->path = copy_string(path))) {
    free(a);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory opening '%s'", path);
    return NULL;
  }
  a->fd = -1;
  int e = 0;
  if (!strcmp(path, "-")) {
    fflush(stdout);
    a->kind = TO_STDOUT;
    a->fd = STDOUT_FILENO;
  } else {
    struct stat st;
    int exists = 0;
    e = follow_links(path, &a->target, &st, &exists);
    if (!e && exists && S_ISDIR(st.st_mode)) e = EISDIR;
    else if (!e) e = exists && is_direct_mode(st.st_mode) ? open_direct(a, &st)
                                                         : open_replace(a, &st, exists);
  }
  if (!e && !start_stream(a)) e = ENOMEM;
  if (e) {
    busca_diag_set(diag, e == ENOMEM ? BUSCA_ERR_NOMEM : BUSCA_ERR_IO, "cannot write '%s': %s",
                   path, strerror(e));
    if (a->fp) {
      a->discard = 1;
      fclose(a->fp);
    } else if (a->fd >= 0 && a->kind != TO_STDOUT) {
      close(a->fd);
    }
    if (a->tmp) unlink(a->tmp);
    atomic_free(a);
    return NULL;
  }
  return a;
}

FILE *busca_atomic_file(const busca_atomic *a) { return a->fp; }

const char *busca_atomic_path(const busca_atomic *a) { return a->path; }

int busca_atomic_errno(const busca_atomic *a) { return a->err; }

/* Committing ---------------------------------------------------------------------- */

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
  int fd = open(dir, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  (void)fsync(fd);
  close(fd);
}

void busca_atomic_set_sync(busca_atomic *a, int sync) {
  if (a) a->no_sync = !sync;
}

busca_status busca_atomic_commit(busca_atomic *a, busca_diag *diag) {
  int bad = ferror(a->fp) || fflush(a->fp) != 0 || a->err;
  if (!bad && a->kind == REPLACE && !a->no_sync && fsync(a->fd) != 0 && errno != EINVAL) {
    a->err = errno;
    bad = 1;
  }
  if (fclose(a->fp) != 0) bad = 1;
  a->fp = NULL;
  int e = a->err ? a->err : EIO;
  busca_status st = BUSCA_OK;
  if (bad) {
    if (a->kind == TO_STDOUT)
      st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write to standard output: %s",
                          strerror(e));
    else
      st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", a->path, strerror(e));
  } else if (a->kind == REPLACE && rename(a->tmp, a->target) != 0) {
    st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot rename '%s' to '%s': %s", a->tmp,
                        a->target, strerror(errno));
  } else if (a->kind == REPLACE) {
    if (!a->no_sync) sync_directory(a->target);
    free(a->tmp);
    a->tmp = NULL;
  }
  if (a->tmp) unlink(a->tmp);
  atomic_free(a);
  return st;
}

void busca_atomic_abort(busca_atomic *a) {
  if (!a) return;
  a->discard = 1;
  fclose(a->fp);
  if (a->tmp) unlink(a->tmp);
  atomic_free(a);
}

/* Checking and installing --------------------------------------------------------- */

/* Directory part of path ("." when it has none) into dir. */
static void dir_of(const char *path, char *dir, size_t size) {
  const char *slash = strrchr(path, '/');
  if (!slash) snprintf(dir, size, ".");
  else if (slash == path) snprintf(dir, size, "/");
  else snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

busca_status busca_atomic_check(const char *path, busca_diag *diag) {
  if (!strcmp(path, "-")) return BUSCA_OK;
  char *target, dir[4096];
  struct stat st;
  int exists, e = follow_links(path, &target, &st, &exists);
  if (!e && exists && S_ISDIR(st.st_mode)) {
    e = EISDIR;
  } else if (!e && exists && is_direct_mode(st.st_mode)) {
    if (access(target, W_OK) != 0) e = errno;
  } else if (!e) {
    dir_of(target, dir, sizeof dir);
    if (access(dir, W_OK | X_OK) != 0) e = errno;
  }
  if (!e) {
    free(target);
    return BUSCA_OK;
  }
  free(target);
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", path, strerror(e));
}

/* Copies the file `from` into a busca_atomic output `path`. */
static busca_status copy_into(const char *from, const char *path, busca_diag *diag) {
  FILE *in = fopen(from, "rb");
  if (!in)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s': %s", from, strerror(errno));
  busca_atomic *out = busca_atomic_open(path, diag);
  if (!out) {
    fclose(in);
    return BUSCA_ERR_IO;
  }
  char *buf = malloc(COPY_CHUNK);
  size_t n = 0;
  int ok = buf != NULL;
  while (ok && (n = fread(buf, 1, COPY_CHUNK, in)) > 0)
    ok = fwrite(buf, 1, n, busca_atomic_file(out)) == n;
  int read_err = ferror(in) ? errno : 0;
  free(buf);
  fclose(in);
  if (ok && !read_err) return busca_atomic_commit(out, diag);
  int write_err = busca_atomic_errno(out);
  busca_atomic_abort(out);
  if (read_err)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s': %s", from, strerror(read_err));
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", path,
                        strerror(write_err ? write_err : ENOMEM));
}

busca_status busca_atomic_install(const char *tmp, const char *path, busca_diag *diag) {
  busca_status s = BUSCA_OK;
  char *target = NULL;
  struct stat st;
  int exists = 0, e = strcmp(path, "-") ? follow_links(path, &target, &st, &exists) : 0;
  if (e) {
    s = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", path, strerror(e));
  } else if (!target || (exists && is_direct_mode(st.st_mode))) {
    s = copy_into(tmp, path, diag);
  } else if (exists && S_ISDIR(st.st_mode)) {
    s = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", path, strerror(EISDIR));
  } else {
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      take_over_mode(fd, &st, exists);
      close(fd);
    }
    if (rename(tmp, target) == 0) sync_directory(target);
    else if (errno == EXDEV) s = copy_into(tmp, path, diag);
    else s = busca_diag_set(diag, BUSCA_ERR_IO, "cannot rename '%s' to '%s': %s", tmp, target,
                            strerror(errno));
  }
  free(target);
  unlink(tmp);
  return s;
}
