/* busca_resume.c - planning, opening and finishing FILE.partial tables.
 *
 * Invariant: a plan's rows were each compared, identity column by identity
 * column, with the row the caller's callback says it would write at that
 * index; the kept bytes end after the last complete row. */
#define _POSIX_C_SOURCE 200809L

#include "busca_resume.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { ROW_MAX = 1 << 16, HEADER_MAX = 8192 };

int busca_resume_is_identity_column(const char *name) {
  static const char *const fixed[] = {"model", "car_following", "step_length", "point",
                                      "trial"};
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (!strcmp(name, fixed[k])) return 1;
  size_t n;
  const busca_param_info *t = busca_params_table(&n);
  for (size_t k = 0; k < n; k++)
    if (!strcmp(name, t[k].column)) return 1;
  return 0;
}

/* The row the run writes at realisation r, with empty observables, parsed
 * into fields by a memory reader over buf (caller closes it). */
static busca_csv_reader *expected_row(busca_resume_row_fn expected, void *user, int64_t r,
                                      char *buf, size_t size, busca_diag *d) {
  busca_params p;
  busca_observables obs;
  memset(&obs, 0, sizeof obs);
  busca_csv_row row = {"", "", 0, 0, 0, &p, &obs};
  if (expected(user, r, &row, &p, d) != BUSCA_OK) return NULL;
  row.params = &p;
  row.obs = &obs;
  size_t len = busca_csv_row_format(&row, buf, size);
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

/* Reads the header record of r into h; 0 on failure. */
static int header_read(busca_csv_reader *r, header_info *h, busca_diag *d) {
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
    h->identity[c] = (unsigned char)busca_resume_is_identity_column(busca_csv_reader_field(r, c));
    h->names[c] = strdup(busca_csv_reader_field(r, c));
    ok = h->names[c] != NULL;
  }
  if (!ok) busca_diag_set(d, BUSCA_ERR_NOMEM, "out of memory");
  return ok;
}

/* Checks rows 0..rows-1 of the file against the callback's rows. */
static busca_status verify_rows(const char *path, int64_t rows, busca_resume_row_fn expected,
                                void *user, busca_diag *diag) {
  busca_diag d;
  busca_diag_clear(&d);
  busca_csv_reader *r = busca_csv_reader_open(path, &d);
  if (!r) return busca_diag_set(diag, BUSCA_ERR_IO, "%s", d.message);
  header_info h;
  char *buf = malloc(ROW_MAX);
  char why[640] = "";
  int ok = buf && header_read(r, &h, &d);
  if (!ok) snprintf(why, sizeof why, "%s", buf ? d.message : "out of memory");
  for (int64_t k = 0; ok && k < rows; k++) {
    int eof = 1;
    if (busca_csv_reader_next(r, &eof, &d) != BUSCA_OK || eof) {
      snprintf(why, sizeof why, "row %lld cannot be read", (long long)k + 1);
      ok = 0;
      break;
    }
    busca_csv_reader *e = expected_row(expected, user, k, buf, ROW_MAX, &d);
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

busca_status busca_resume_plan_file(const char *partial, int64_t total,
                                    busca_resume_row_fn expected, void *user,
                                    busca_resume_plan *plan, busca_diag *diag) {
  plan->start = 0;
  plan->offset = -1;
  if (access(partial, F_OK) != 0) return BUSCA_OK;
  char header[HEADER_MAX];
  if (busca_csv_header_format(header, sizeof header) >= sizeof header)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "CSV header longer than %d bytes", HEADER_MAX);
  int64_t rows = 0, off = 0;
  busca_status st = busca_csv_scan_complete_rows(partial, header, &rows, &off, diag);
  if (st != BUSCA_OK) return st;
  if (off == 0) return BUSCA_OK; /* empty, or a cut-off header */
  if (rows > total)
    return busca_diag_set(diag, BUSCA_ERR_PARSE, "it has %lld rows, the scenario %lld realisations",
                          (long long)rows, (long long)total);
  st = verify_rows(partial, rows, expected, user, diag);
  if (st != BUSCA_OK) return st;
  plan->start = rows;
  plan->offset = off;
  return BUSCA_OK;
}

FILE *busca_resume_open(const char *partial, const busca_resume_plan *plan, busca_diag *diag) {
  if (plan->offset > 0) {
    if (truncate(partial, (off_t)plan->offset) != 0) {
      busca_diag_set(diag, BUSCA_ERR_IO, "cannot truncate %s: %s", partial, strerror(errno));
      return NULL;
    }
    FILE *fp = fopen(partial, "a");
    if (!fp) busca_diag_set(diag, BUSCA_ERR_IO, "cannot open %s: %s", partial, strerror(errno));
    return fp;
  }
  FILE *fp = fopen(partial, "w");
  if (!fp) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot create %s: %s", partial, strerror(errno));
    return NULL;
  }
  if (busca_csv_write_header(fp) != BUSCA_OK || fflush(fp) != 0) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", partial, strerror(errno));
    fclose(fp);
    return NULL;
  }
  return fp;
}

busca_status busca_resume_finish(FILE *fp, const char *partial, const char *final_path,
                                 busca_diag *diag) {
  int bad = fflush(fp) != 0 || ferror(fp);
  if (!bad && fsync(fileno(fp)) != 0 && errno != EINVAL) bad = 1;
  int err = errno;
  if (fclose(fp) != 0 && !bad) {
    bad = 1;
    err = errno;
  }
  if (bad)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", partial, strerror(err));
  if (rename(partial, final_path) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot rename %s to %s: %s", partial, final_path,
                          strerror(errno));
  return BUSCA_OK;
}
