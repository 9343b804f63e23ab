/* busca_resume.c - locking, planning, opening and finishing FILE.partial
 * tables (see header).
 *
 * Invariants: a file handle's `fd` is open on TARGET.partial and holds a
 * write lock on the whole file from begin until finish or end, and `fd` is
 * the only descriptor of the process on that file (the plan maps it, the
 * stream is fdopen'ed on it); a plan's rows were each compared, identity
 * column by identity column, with the row the caller's callback says it
 * would write at that index; the kept bytes end after the last complete
 * row. */
#define _POSIX_C_SOURCE 200809L

#include "busca_resume.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "busca_atomic.h"

struct busca_resume {
  busca_atomic *direct; /* direct output (no .partial), else NULL */
  int is_direct;
  int fd;               /* locked TARGET.partial */
  int created;          /* this run created it */
  int found;            /* it had content before this run */
  FILE *fp;             /* the stream of busca_resume_open */
  char *path;           /* as given */
  char *target;         /* path after symlinks */
  char *partial;        /* target + ".partial" */
  char *header_suffix;  /* busca_resume_set_suffix, or NULL */
  char *row_suffix;
  size_t suffix_fields; /* columns the suffix adds */
};

enum { ROW_MAX = 1 << 16, HEADER_MAX = 8192 };

int busca_resume_is_identity_column(const char *name) {
  static const char *const fixed[] = {"model", "car_following", "step_length", "point",
                                      "trial"};
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (!strcmp(name, fixed[k])) return 1;
  size_t n;
  const busca_param_info *t = busca_params_table(&n);
  for (size_t k = 0; k < n; k++)
    if (t[k].column && !strcmp(name, t[k].column)) return 1;
  return 0;
}

/* The row the run writes at realisation r, with empty observables, parsed
 * into fields by a memory reader over buf (caller closes it). */
static busca_csv_reader *expected_row(busca_resume_row_fn expected, void *user, int64_t r,
                                      const char *suffix, char *buf, size_t size,
                                      busca_diag *d) {
  busca_params p;
  busca_observables obs;
  memset(&obs, 0, sizeof obs);
  busca_csv_row row = {"", "", 0, 0, 0, &p, &obs};
  if (expected(user, r, &row, &p, d) != BUSCA_OK) return NULL;
  row.params = &p;
  row.obs = &obs;
  size_t len = busca_csv_row_format(&row, buf, size);
  if (suffix && len < size) {
    size_t n = strlen(suffix);
    if (len + n < size) memcpy(buf + len, suffix, n + 1);
    len += n;
  }
  if (len >= size) {
    busca_diag_set(d, BUSCA_ERR_RANGE, "row %lld is longer than %zu bytes", (long long)r, size);
    return NULL;
  }
  busca_csv_reader *e = busca_csv_reader_open_memory(buf, len, "expected", d);
  int eof = 1;
  if (e && (busca_csv_reader_next(e, &eof, d) != BUSCA_OK || eof)) {
    busca_csv_reader_close(e);
    return NULL;
  }
  return e;
}

/* Compares the identity columns of the current row of r with e. */
static int row_matches(const busca_csv_reader *r, const busca_csv_reader *e,
                       const unsigned char *identity, char *const *names, size_t columns,
                       char *why, size_t size) {
  if (busca_csv_reader_field_count(e) != columns) {
    snprintf(why, size, "the table has %zu columns, this busca writes %zu", columns,
             busca_csv_reader_field_count(e));
    return 0;
  }
  for (size_t c = 0; c < columns; c++) {
    if (!identity[c]) continue;
    const char *have = busca_csv_reader_field(r, c), *want = busca_csv_reader_field(e, c);
    if (strcmp(have, want)) {
      snprintf(why, size, "column %s is '%.40s', this scenario has '%.40s'", names[c], have,
               want);
      return 0;
    }
  }
  return 1;
}

typedef struct header_info {
  size_t columns;
  unsigned char *identity;
  char **names;
} header_info;

static void header_free(header_info *h) {
  for (size_t c = 0; h->names && c < h->columns; c++) free(h->names[c]);
  free(h->names);
  free(h->identity);
}

/* Reads the header record of r into h; 0 on failure. The last
 * `suffix_fields` columns (busca_resume_set_suffix) are identity columns. */
static int header_read(busca_csv_reader *r, size_t suffix_fields, header_info *h,
                       busca_diag *d) {
  int eof = 1;
  memset(h, 0, sizeof *h);
  if (busca_csv_reader_next(r, &eof, d) != BUSCA_OK || eof) {
    busca_diag_set(d, BUSCA_ERR_PARSE, "cannot read its header");
    return 0;
  }
  h->columns = busca_csv_reader_field_count(r);
  h->identity = calloc(h->columns, 1);
  h->names = calloc(h->columns, sizeof *h->names);
  int ok = h->identity && h->names;
  for (size_t c = 0; ok && c < h->columns; c++) {
    h->identity[c] = (unsigned char)(busca_resume_is_identity_column(busca_csv_reader_field(r, c)) ||
                                     c + suffix_fields >= h->columns);
    h->names[c] = strdup(busca_csv_reader_field(r, c));
    ok = h->names[c] != NULL;
  }
  if (!ok) busca_diag_set(d, BUSCA_ERR_NOMEM, "out of memory");
  return ok;
}

/* Checks rows 0..rows-1 of the file against the callback's rows. */
static busca_status verify_rows(const busca_resume *res, const char *data, size_t size,
                                int64_t rows, busca_resume_row_fn expected, void *user,
                                busca_diag *diag) {
  const char *name = res->partial;
  busca_diag d;
  busca_diag_clear(&d);
  busca_csv_reader *r = busca_csv_reader_open_memory(data, size, name, &d);
  if (!r) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "%s", d.message);
  header_info h;
  char *buf = malloc(ROW_MAX);
  char why[640] = "";
  int ok = buf && header_read(r, res->row_suffix ? res->suffix_fields : 0, &h, &d);
  if (!ok) snprintf(why, sizeof why, "%s", buf ? d.message : "out of memory");
  for (int64_t k = 0; ok && k < rows; k++) {
    int eof = 1;
    if (busca_csv_reader_next(r, &eof, &d) != BUSCA_OK || eof) {
      snprintf(why, sizeof why, "row %lld cannot be read", (long long)k + 1);
      ok = 0;
      break;
    }
    busca_csv_reader *e = expected_row(expected, user, k, res->row_suffix, buf, ROW_MAX, &d);
    if (!e) {
      snprintf(why, sizeof why, "row %lld: %s", (long long)k + 1, d.message);
      ok = 0;
      break;
    }
    char detail[256];
    if (!row_matches(r, e, h.identity, h.names, h.columns, detail, sizeof detail)) {
      snprintf(why, sizeof why, "line %d: %s", busca_csv_reader_line(r), detail);
      ok = 0;
    }
    busca_csv_reader_close(e);
  }
  if (buf) header_free(&h);
  free(buf);
  busca_csv_reader_close(r);
  return ok ? BUSCA_OK : busca_diag_set(diag, BUSCA_ERR_PARSE, "%s", why);
}

/* Locking ------------------------------------------------------------------ */

static char *concat(const char *a, const char *b) {
  size_t n = strlen(a), m = strlen(b) + 1;
  char *c = malloc(n + m);
  if (c) {
    memcpy(c, a, n);
    memcpy(c + n, b, m);
  }
  return c;
}

static void resume_free(busca_resume *r) {
  free(r->path);
  free(r->target);
  free(r->partial);
  free(r->header_suffix);
  free(r->row_suffix);
  free(r);
}

/* Opens r->partial, creating it when missing; the descriptor or -1. */
static int open_partial(busca_resume *r) {
  int fd = open(r->partial, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  r->created = fd >= 0;
  if (fd < 0 && errno == EEXIST) fd = open(r->partial, O_RDWR | O_CLOEXEC);
  return fd;
}

/* Locks the whole of r->partial, retrying when the file under the name
 * changed between open and lock (a run that just finished renamed it).
 * BUSCA_OK with r->fd set, or an error naming the holder. */
static busca_status lock_partial(busca_resume *r, busca_diag *diag) {
  for (int attempt = 0; attempt < 16; attempt++) {
    int fd = open_partial(r);
    if (fd < 0)
      return busca_diag_set(diag, BUSCA_ERR_IO, "cannot create %s: %s", r->partial,
                            strerror(errno));
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
      int e = errno;
      struct flock who = fl;
      long pid = fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK ? (long)who.l_pid : 0;
      close(fd);
      if (e != EACCES && e != EAGAIN)
        return busca_diag_set(diag, BUSCA_ERR_IO, "cannot lock %s: %s", r->partial,
                              strerror(e));
      if (pid > 0)
        return busca_diag_set(diag, BUSCA_ERR_IO,
                              "%s is in use by process %ld (another run on the same output); "
                              "wait for it or choose another -o",
                              r->partial, pid);
      return busca_diag_set(diag, BUSCA_ERR_IO,
                            "%s is in use by another process (another run on the same "
                            "output); wait for it or choose another -o",
                            r->partial);
    }
    struct stat held, named;
    if (fstat(fd, &held) == 0 && stat(r->partial, &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      r->fd = fd;
      r->found = held.st_size > 0;
      return BUSCA_OK;
    }
    close(fd); /* renamed away under us: the name is free again */
  }
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot lock %s: it keeps being replaced",
                        r->partial);
}

busca_resume *busca_resume_begin(const char *path, busca_diag *diag) {
  busca_resume *r = calloc(1, sizeof *r);
  if (!r || !(r->path = concat(path, ""))) {
    free(r);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory opening '%s'", path);
    return NULL;
  }
  r->fd = -1;
  if (busca_atomic_is_direct(path)) {
    r->is_direct = 1;
    return r;
  }
  char target[4096];
  if (busca_atomic_resolve(path, target, sizeof target, diag) != BUSCA_OK) {
    resume_free(r);
    return NULL;
  }
  r->target = concat(target, "");
  r->partial = concat(target, ".partial");
  if (!r->target || !r->partial) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory opening '%s'", path);
    resume_free(r);
    return NULL;
  }
  if (lock_partial(r, diag) != BUSCA_OK) {
    resume_free(r);
    return NULL;
  }
  return r;
}

const char *busca_resume_partial(const busca_resume *r) { return r->partial; }

int busca_resume_found(const busca_resume *r) { return r->found; }

busca_status busca_resume_set_suffix(busca_resume *r, const char *header_suffix,
                                     const char *row_suffix, busca_diag *diag) {
  free(r->header_suffix);
  free(r->row_suffix);
  r->header_suffix = r->row_suffix = NULL;
  r->suffix_fields = 0;
  if (!header_suffix || !*header_suffix) return BUSCA_OK;
  r->header_suffix = concat(header_suffix, "");
  r->row_suffix = concat(row_suffix ? row_suffix : "", "");
  if (!r->header_suffix || !r->row_suffix)
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  for (const char *c = header_suffix; *c; c++) r->suffix_fields += *c == ',';
  return BUSCA_OK;
}

/* The header line the run writes (with the suffix), plus "\n". */
static busca_status write_header(const busca_resume *r, FILE *fp) {
  if (!r->header_suffix) return busca_csv_write_header(fp);
  char header[HEADER_MAX];
  if (busca_csv_header_format(header, sizeof header) >= sizeof header) return BUSCA_ERR_RANGE;
  if (fputs(header, fp) == EOF || fputs(r->header_suffix, fp) == EOF || fputc('\n', fp) == EOF)
    return BUSCA_ERR_IO;
  return BUSCA_OK;
}

/* Planning, writing, finishing ------------------------------------------------ */

/* Plans from the mapped contents of the locked file. */
static busca_status plan_mapped(busca_resume *r, const char *data, size_t size, int64_t total,
                                busca_resume_row_fn expected, void *user,
                                busca_resume_plan *plan, busca_diag *diag) {
  char header[HEADER_MAX];
  size_t hl = busca_csv_header_format(header, sizeof header);
  if (hl >= sizeof header ||
      (r->header_suffix && hl + strlen(r->header_suffix) >= sizeof header))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "CSV header longer than %d bytes", HEADER_MAX);
  if (r->header_suffix) memcpy(header + hl, r->header_suffix, strlen(r->header_suffix) + 1);
  int64_t rows = 0, off = 0;
  busca_status st = busca_csv_scan_complete_rows_memory(data, size, r->partial, header, &rows,
                                                        &off, diag);
  if (st != BUSCA_OK) return st;
  if (off == 0) return BUSCA_OK; /* a cut-off header */
  if (rows > total)
    return busca_diag_set(diag, BUSCA_ERR_PARSE, "it has %lld rows, the scenario %lld realisations",
                          (long long)rows, (long long)total);
  st = verify_rows(r, data, size, rows, expected, user, diag);
  if (st != BUSCA_OK) return st;
  plan->start = rows;
  plan->offset = off;
  return BUSCA_OK;
}

busca_status busca_resume_plan_file(busca_resume *r, int64_t total,
                                    busca_resume_row_fn expected, void *user,
                                    busca_resume_plan *plan, busca_diag *diag) {
  plan->start = 0;
  plan->offset = -1;
  if (r->is_direct) return BUSCA_OK;
  struct stat st;
  if (fstat(r->fd, &st) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read %s: %s", r->partial, strerror(errno));
  if (st.st_size == 0) return BUSCA_OK;
  size_t size = (size_t)st.st_size;
  void *map = mmap(NULL, size, PROT_READ, MAP_PRIVATE, r->fd, 0);
  if (map == MAP_FAILED)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read %s: %s", r->partial, strerror(errno));
  busca_status s = plan_mapped(r, map, size, total, expected, user, plan, diag);
  munmap(map, size);
  if (s != BUSCA_OK) {
    plan->start = 0;
    plan->offset = -1;
  }
  return s;
}

FILE *busca_resume_open(busca_resume *r, const busca_resume_plan *plan, busca_diag *diag) {
  if (r->is_direct) {
    r->direct = busca_atomic_open(r->path, diag);
    if (!r->direct) return NULL;
    r->fp = busca_atomic_file(r->direct);
    if (write_header(r, r->fp) != BUSCA_OK || fflush(r->fp) != 0) {
      int e = busca_atomic_errno(r->direct);
      busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", r->path,
                     strerror(e ? e : EIO));
      return NULL;
    }
    return r->fp;
  }
  off_t keep = plan->offset > 0 ? (off_t)plan->offset : 0;
  if (ftruncate(r->fd, keep) != 0 || lseek(r->fd, keep, SEEK_SET) < 0) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot truncate %s: %s", r->partial, strerror(errno));
    return NULL;
  }
  r->fp = fdopen(r->fd, "w");
  if (!r->fp) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot open %s: %s", r->partial, strerror(errno));
    return NULL;
  }
  if (keep == 0 && (write_header(r, r->fp) != BUSCA_OK || fflush(r->fp) != 0)) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", r->partial, strerror(errno));
    return NULL;
  }
  return r->fp;
}

/* Closes the stream or the descriptor (releasing the lock); 0 or errno. */
static int release(busca_resume *r) {
  int e = 0;
  if (r->fp && fclose(r->fp) != 0) e = errno;
  else if (!r->fp && r->fd >= 0 && close(r->fd) != 0) e = errno;
  r->fp = NULL;
  r->fd = -1;
  return e;
}

busca_status busca_resume_finish(busca_resume *r, busca_diag *diag) {
  if (r->is_direct) {
    busca_status st = r->direct ? busca_atomic_commit(r->direct, diag) : BUSCA_OK;
    r->direct = NULL;
    resume_free(r);
    return st;
  }
  busca_status st = BUSCA_OK;
  int bad = !r->fp || fflush(r->fp) != 0 || ferror(r->fp);
  int err = r->fp ? errno : EBADF;
  if (!bad && fsync(r->fd) != 0 && errno != EINVAL) {
    bad = 1;
    err = errno;
  }
  struct stat old;
  if (!bad && stat(r->target, &old) == 0) {
    if (geteuid() == 0) (void)fchown(r->fd, old.st_uid, old.st_gid);
    (void)fchmod(r->fd, old.st_mode & 07777);
  }
  if (bad)
    st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", r->partial, strerror(err));
  else if (rename(r->partial, r->target) != 0)
    st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot rename %s to %s: %s", r->partial, r->target,
                        strerror(errno));
  int e = release(r);
  if (st == BUSCA_OK && e)
    st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", r->target, strerror(e));
  resume_free(r);
  return st;
}

void busca_resume_end(busca_resume *r) {
  if (!r) return;
  if (r->is_direct) {
    busca_atomic_abort(r->direct);
  } else {
    if (r->fp) fflush(r->fp);
    struct stat st;
    if (r->created && fstat(r->fd, &st) == 0 && st.st_size == 0) unlink(r->partial);
    release(r);
  }
  resume_free(r);
}
