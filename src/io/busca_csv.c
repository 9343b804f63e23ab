/* busca_csv.c - result table writer and a minimal RFC 4180 reader.
 *
 * Writer invariant: busca_csv_header_format and busca_csv_row_format emit
 * the same columns in the same order: the lead and parameter columns, then
 * the observables, both of these generated from their tables (obs_header
 * and obs_row walk busca_obs_table(); test_io checks the field counts). Reader invariant: after a
 * record, `starts[0..nfields)` index NUL-terminated fields in `data`, and
 * `consumed` counts every byte taken from the input. */
#define _POSIX_C_SOURCE 200809L

#include "busca_csv.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Shortest exact doubles -------------------------------------------------- */

size_t busca_csv_format_double(double x, char buf[BUSCA_CSV_DOUBLE_MAX]) {
  if (isnan(x)) {
    memcpy(buf, "nan", 4);
    return 3;
  }
  if (isinf(x)) {
    const char *s = x > 0 ? "inf" : "-inf";
    size_t n = strlen(s);
    memcpy(buf, s, n + 1);
    return n;
  }
  int n = 0;
  for (int prec = 15; prec <= 17; ++prec) {
    n = snprintf(buf, BUSCA_CSV_DOUBLE_MAX, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) break;
  }
  return (size_t)n;
}

size_t busca_csv_format_measured(double x, char buf[BUSCA_CSV_DOUBLE_MAX]) {
  if (isnan(x) || isinf(x)) return busca_csv_format_double(x, buf);
  if (x == 0) x = 0; /* no "-0" */
  return (size_t)snprintf(buf, BUSCA_CSV_DOUBLE_MAX, "%.10g", x);
}

/* Bounded appender with snprintf semantics -------------------------------- */

typedef struct out {
  char *buf;
  size_t size, len;
  int fields; /* fields written on this line */
} out;

static void put(out *o, const char *s, size_t n) {
  if (o->len + 1 < o->size) {
    size_t room = o->size - 1 - o->len;
    memcpy(o->buf + o->len, s, n < room ? n : room);
  }
  o->len += n;
}

static void put_finish(out *o) {
  if (o->size == 0) return;
  o->buf[o->len < o->size ? o->len : o->size - 1] = '\0';
}

static void sep(out *o) {
  if (o->fields++ > 0) put(o, ",", 1);
}

/* A text field, quoted when it holds a separator, quote or line end. */
static void field_str(out *o, const char *s) {
  sep(o);
  if (!s) return;
  if (!strpbrk(s, ",\"\r\n")) {
    put(o, s, strlen(s));
    return;
  }
  put(o, "\"", 1);
  for (const char *p = s; *p; ++p) {
    if (*p == '"') put(o, "\"", 1);
    put(o, p, 1);
  }
  put(o, "\"", 1);
}

void busca_csv_put_text(FILE *fp, const char *s) {
  if (!strpbrk(s, ",\"\r\n")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', fp);
    fputc(*s, fp);
  }
  fputc('"', fp);
}

static void field_double(out *o, double x) {
  sep(o);
  if (isnan(x)) return;
  char b[BUSCA_CSV_DOUBLE_MAX];
  put(o, b, busca_csv_format_double(x, b));
}

/* A measured value: at most 10 significant digits. */
static void field_measured(out *o, double x) {
  sep(o);
  if (isnan(x)) return;
  char b[BUSCA_CSV_DOUBLE_MAX];
  put(o, b, busca_csv_format_measured(x, b));
}

static void field_int(out *o, int64_t v) {
  sep(o);
  char b[24];
  int n = snprintf(b, sizeof b, "%lld", (long long)v);
  put(o, b, (size_t)n);
}

/* An integer where -1 means "does not exist". */
static void field_int_or_missing(out *o, int64_t v) {
  if (v < 0) {
    sep(o);
    return;
  }
  field_int(o, v);
}

/* The table ---------------------------------------------------------------- */

static const char *const lead_columns[] = {"model", "car_following", "step_length",
                                           "point", "trial"};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* The observable part: generated from busca_obs_table(). */
static void obs_header(out *o) {
  size_t n = 0;
  const busca_obs_info *t = busca_obs_table(&n);
  for (size_t i = 0; i < n; ++i) field_str(o, t[i].column);
}

static void obs_row(out *o, const busca_observables *v, int lanes) {
  size_t n = 0;
  const busca_obs_info *t = busca_obs_table(&n);
  for (size_t i = 0; i < n; ++i) {
    if (t[i].type == BUSCA_OBS_INT) field_int_or_missing(o, busca_obs_int(&t[i], v));
    else field_measured(o, busca_obs_double(&t[i], v, lanes));
  }
}

size_t busca_csv_obs_header_format(char *buf, size_t size) {
  out o = {buf, size, 0, 0};
  obs_header(&o);
  put_finish(&o);
  return o.len;
}

size_t busca_csv_obs_row_format(const busca_observables *obs, int lanes, char *buf,
                                size_t size) {
  out o = {buf, size, 0, 0};
  obs_row(&o, obs, lanes);
  put_finish(&o);
  return o.len;
}

size_t busca_csv_header_format(char *buf, size_t size) {
  out o = {buf, size, 0, 0};
  for (size_t i = 0; i < COUNT(lead_columns); ++i) field_str(&o, lead_columns[i]);
  size_t n = 0;
  const busca_param_info *table = busca_params_table(&n);
  for (size_t i = 0; i < n; ++i)
    if (table[i].column) field_str(&o, table[i].column);
  obs_header(&o);
  put_finish(&o);
  return o.len;
}

size_t busca_csv_row_format(const busca_csv_row *row, char *buf, size_t size) {
  return busca_csv_row_format_unset(row, NULL, buf, size);
}

size_t busca_csv_row_format_unset(const busca_csv_row *row, const unsigned char *unset,
                                  char *buf, size_t size) {
  out o = {buf, size, 0, 0};
  field_str(&o, row->model);
  field_str(&o, row->car_following);
  field_double(&o, row->step_length);
  field_int(&o, row->point);
  field_int(&o, row->trial);
  size_t n = 0;
  const busca_param_info *table = busca_params_table(&n);
  char value[128];
  for (size_t i = 0; i < n; ++i) {
    if (!table[i].column) continue;
    /* a setting that did not take effect in this row's family stays empty */
    if ((unset && unset[i]) || !busca_params_shown(row->params, &table[i])) value[0] = '\0';
    else busca_params_format(row->params, &table[i], value, sizeof value);
    field_str(&o, value);
  }
  obs_row(&o, row->obs, row->params->road.lanes);
  put_finish(&o);
  return o.len;
}

/* Formats into a stack buffer, or a heap one when the line is longer. */
static busca_status write_line(FILE *fp, const busca_csv_row *row) {
  char small[4096];
  size_t n = row ? busca_csv_row_format(row, small, sizeof small)
                 : busca_csv_header_format(small, sizeof small);
  char *line = small;
  if (n >= sizeof small) {
    line = malloc(n + 1);
    if (!line) return BUSCA_ERR_NOMEM;
    if (row) busca_csv_row_format(row, line, n + 1);
    else busca_csv_header_format(line, n + 1);
  }
  line[n] = '\n';
  size_t written = fwrite(line, 1, n + 1, fp);
  if (line != small) free(line);
  return written == n + 1 ? BUSCA_OK : BUSCA_ERR_IO;
}

busca_status busca_csv_write_header(FILE *fp) { return write_line(fp, NULL); }

busca_status busca_csv_write_row(FILE *fp, const busca_csv_row *row) {
  return write_line(fp, row);
}

/* Reader ------------------------------------------------------------------- */

enum { READ_CHUNK = 64 * 1024 };

struct busca_csv_reader {
  FILE *fp; /* NULL when reading memory */
  int own_fp;
  const unsigned char *in; /* current chunk (file buffer or the memory) */
  size_t in_len, in_pos;
  unsigned char *chunk; /* file read buffer */
  int64_t consumed;     /* bytes taken so far */
  int io_error; /* errno of a failed read, 0 if none */
  char name[256];
  int line;        /* line of the next byte */
  int record_line; /* line the current record starts on */
  int terminated;
  int eof_in_quotes; /* the last error was EOF inside a quoted field */
  int sep;           /* field separator; 0 = detect on the first record */
  int records;       /* records read so far */
  char *data;
  size_t data_len, data_cap;
  size_t *starts;
  size_t nfields, fields_cap;
};

static busca_csv_reader *reader_new(const char *name, busca_diag *diag) {
  busca_csv_reader *r = calloc(1, sizeof *r);
  if (!r) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory reading '%s'", name);
    return NULL;
  }
  snprintf(r->name, sizeof r->name, "%s", name);
  r->line = 1;
  r->sep = ',';
  return r;
}

busca_csv_reader *busca_csv_reader_open(const char *path, busca_diag *diag) {
  busca_csv_reader *r = reader_new(path, diag);
  if (!r) return NULL;
  if (strcmp(path, "-") == 0) {
    r->fp = stdin;
  } else {
    r->fp = fopen(path, "rb");
    r->own_fp = 1;
  }
  r->chunk = malloc(READ_CHUNK);
  if (!r->fp || !r->chunk) {
    if (!r->fp)
      busca_diag_set(diag, BUSCA_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    else
      busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory reading '%s'", path);
    busca_csv_reader_close(r);
    return NULL;
  }
  return r;
}

busca_csv_reader *busca_csv_reader_open_memory(const char *data, size_t size,
                                               const char *name, busca_diag *diag) {
  busca_csv_reader *r = reader_new(name, diag);
  if (!r) return NULL;
  r->in = (const unsigned char *)data;
  r->in_len = size;
  return r;
}

busca_status busca_csv_reader_set_separator(busca_csv_reader *r, char sep,
                                            busca_diag *diag) {
  if (sep == '"' || sep == '\n' || sep == '\r')
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "a quote or a line end cannot separate fields");
  if (r->records > 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "%s: the separator is set before the first record", r->name);
  r->sep = (unsigned char)sep;
  return BUSCA_OK;
}

char busca_csv_reader_separator(const busca_csv_reader *r) { return (char)r->sep; }

void busca_csv_reader_close(busca_csv_reader *r) {
  if (!r) return;
  if (r->own_fp && r->fp) fclose(r->fp);
  free(r->chunk);
  free(r->data);
  free(r->starts);
  free(r);
}

/* Makes at least one byte available; 0 at end of input (or read error). */
static int fill(busca_csv_reader *r) {
  if (r->in_pos < r->in_len) return 1;
  if (!r->fp) return 0;
  size_t n = fread(r->chunk, 1, READ_CHUNK, r->fp);
  if (n == 0) {
    if (ferror(r->fp)) r->io_error = errno ? errno : EIO;
    return 0;
  }
  r->in = r->chunk;
  r->in_len = n;
  r->in_pos = 0;
  return 1;
}

static int get(busca_csv_reader *r) {
  if (!fill(r)) return EOF;
  r->consumed++;
  return r->in[r->in_pos++];
}

static int peek(busca_csv_reader *r) {
  if (!fill(r)) return EOF;
  return r->in[r->in_pos];
}

static int append(busca_csv_reader *r, char c) {
  if (r->data_len == r->data_cap) {
    size_t cap = r->data_cap ? 2 * r->data_cap : 256;
    char *d = realloc(r->data, cap);
    if (!d) return 0;
    r->data = d;
    r->data_cap = cap;
  }
  r->data[r->data_len++] = c;
  return 1;
}

static int start_field(busca_csv_reader *r) {
  if (r->nfields == r->fields_cap) {
    size_t cap = r->fields_cap ? 2 * r->fields_cap : 32;
    size_t *s = realloc(r->starts, cap * sizeof *s);
    if (!s) return 0;
    r->starts = s;
    r->fields_cap = cap;
  }
  r->starts[r->nfields++] = r->data_len;
  return 1;
}

static busca_status nomem(busca_csv_reader *r, busca_diag *diag) {
  return busca_diag_set_at(diag, BUSCA_ERR_NOMEM, r->name, r->line,
                           "%s:%d: out of memory", r->name, r->line);
}

/* 1 when c ends a field. In detection mode (sep 0, first record) the first
 * ',' or ';' outside quotes becomes the separator. */
static int is_separator(busca_csv_reader *r, int c) {
  if (r->sep == 0 && (c == ',' || c == ';')) r->sep = c;
  return c == r->sep && c != EOF;
}

/* Reads a quoted field's body (opening quote consumed); returns the byte
 * after the closing quote in *next. */
static busca_status read_quoted(busca_csv_reader *r, int *next, busca_diag *diag) {
  int start_line = r->line;
  for (;;) {
    int c = get(r);
    if (c == EOF) {
      r->eof_in_quotes = 1;
      return busca_diag_set_at(diag, BUSCA_ERR_PARSE, r->name, start_line,
                               "%s:%d: quoted field not closed before the end of the file",
                               r->name, start_line);
    }
    if (c == '"') {
      if (peek(r) != '"') break;
      c = get(r);
    } else if (c == '\n') {
      r->line++;
    }
    if (!append(r, (char)c)) return nomem(r, diag);
  }
  int c = get(r);
  if (!is_separator(r, c) && c != '\n' && c != '\r' && c != EOF) {
    char sep[8];
    if (r->sep == '\t') snprintf(sep, sizeof sep, "a tab");
    else snprintf(sep, sizeof sep, "'%c'", r->sep ? (char)r->sep : ',');
    return busca_diag_set_at(diag, BUSCA_ERR_PARSE, r->name, r->line,
                             "%s:%d: unexpected '%c' after a closing quote: allowed are "
                             "%s or the end of the line",
                             r->name, r->line, (char)c, sep);
  }
  *next = c;
  return BUSCA_OK;
}

/* Reads one physical record; *blank when it was an empty line. */
static busca_status read_record(busca_csv_reader *r, int *got, int *blank,
                                busca_diag *diag) {
  r->nfields = 0;
  r->data_len = 0;
  r->record_line = r->line;
  r->terminated = 0;
  int quoted_any = 0;
  int c = get(r);
  if (c == EOF) {
    *got = 0;
    return BUSCA_OK;
  }
  *got = 1;
  if (!start_field(r)) return nomem(r, diag);
  for (;;) {
    if (c == '"' && r->data_len == r->starts[r->nfields - 1]) {
      quoted_any = 1;
      busca_status st = read_quoted(r, &c, diag);
      if (st != BUSCA_OK) return st;
      continue;
    }
    if (c == '\r' && peek(r) == '\n') c = get(r);
    int sep = is_separator(r, c);
    if (sep || c == '\n' || c == EOF) {
      if (!append(r, '\0')) return nomem(r, diag);
      if (!sep) break;
      if (!start_field(r)) return nomem(r, diag);
    } else if (!append(r, (char)c)) {
      return nomem(r, diag);
    }
    c = get(r);
  }
  if (c == '\n') {
    r->line++;
    r->terminated = 1;
  }
  *blank = r->nfields == 1 && r->data[0] == '\0' && !quoted_any;
  if (!*blank) {
    r->records++;
    if (r->sep == 0) r->sep = ','; /* a header of one column */
  }
  return BUSCA_OK;
}

busca_status busca_csv_reader_next(busca_csv_reader *r, int *eof, busca_diag *diag) {
  r->eof_in_quotes = 0;
  for (;;) {
    int got = 0, blank = 0;
    busca_status st = read_record(r, &got, &blank, diag);
    if (st != BUSCA_OK) return st;
    if (r->io_error)
      return busca_diag_set_at(diag, BUSCA_ERR_IO, r->name, r->line,
                               "%s:%d: read error: %s", r->name, r->line,
                               strerror(r->io_error));
    if (!got) {
      r->nfields = 0;
      *eof = 1;
      return BUSCA_OK;
    }
    if (!blank) break;
  }
  *eof = 0;
  return BUSCA_OK;
}

size_t busca_csv_reader_field_count(const busca_csv_reader *r) { return r->nfields; }

const char *busca_csv_reader_field(const busca_csv_reader *r, size_t i) {
  return i < r->nfields ? r->data + r->starts[i] : NULL;
}

int busca_csv_reader_line(const busca_csv_reader *r) { return r->record_line; }

int busca_csv_reader_terminated(const busca_csv_reader *r) { return r->terminated; }

int64_t busca_csv_reader_offset(const busca_csv_reader *r) { return r->consumed; }

const char *busca_csv_reader_name(const busca_csv_reader *r) { return r->name; }

/* Sweep resume ------------------------------------------------------------- */

/* Length of the expected header without a trailing line end. */
static size_t header_length(const char *h) {
  size_t n = strlen(h);
  while (n > 0 && (h[n - 1] == '\n' || h[n - 1] == '\r')) --n;
  return n;
}

/* Compares the header record with `expected` column by column. */
static busca_status check_header(const busca_csv_reader *r, const char *expected,
                                 size_t exp_len, busca_diag *diag) {
  const char *p = expected, *end = expected + exp_len;
  size_t i = 0;
  for (;; ++i) {
    const char *comma = memchr(p, ',', (size_t)(end - p));
    size_t n = comma ? (size_t)(comma - p) : (size_t)(end - p);
    const char *got = busca_csv_reader_field(r, i);
    if (!got || strlen(got) != n || memcmp(got, p, n) != 0)
      return busca_diag_set_at(
          diag, BUSCA_ERR_PARSE, r->name, 1,
          "%s:1: header differs from the current one at column %zu: '%s' in the file, "
          "'%.*s' expected (was it written by another busca version?)",
          r->name, i + 1, got ? got : "(none)", (int)n, p);
    if (!comma) break;
    p = comma + 1;
  }
  if (r->nfields != i + 1)
    return busca_diag_set_at(diag, BUSCA_ERR_PARSE, r->name, 1,
                             "%s:1: header has %zu columns, the current one %zu",
                             r->name, r->nfields, i + 1);
  return BUSCA_OK;
}

/* 1 when an unterminated header record is a prefix of the expected one. */
static int header_prefix(const busca_csv_reader *r, const char *expected, size_t exp_len) {
  size_t pos = 0;
  for (size_t i = 0; i < r->nfields; ++i) {
    const char *f = busca_csv_reader_field(r, i);
    size_t n = strlen(f);
    if (i > 0) {
      if (pos >= exp_len || expected[pos] != ',') return 0;
      ++pos;
    }
    if (pos + n > exp_len || memcmp(expected + pos, f, n) != 0) return 0;
    pos += n;
  }
  return 1;
}

static busca_status scan_complete_rows(busca_csv_reader *r, const char *expected_header,
                                       int64_t *rows, int64_t *offset, busca_diag *diag);

busca_status busca_csv_scan_complete_rows(const char *path, const char *expected_header,
                                          int64_t *rows, int64_t *offset,
                                          busca_diag *diag) {
  *rows = 0;
  *offset = 0;
  busca_csv_reader *r = busca_csv_reader_open(path, diag);
  if (!r) return BUSCA_ERR_IO;
  return scan_complete_rows(r, expected_header, rows, offset, diag);
}

busca_status busca_csv_scan_complete_rows_memory(const char *data, size_t size,
                                                 const char *name,
                                                 const char *expected_header, int64_t *rows,
                                                 int64_t *offset, busca_diag *diag) {
  *rows = 0;
  *offset = 0;
  busca_csv_reader *r = busca_csv_reader_open_memory(data, size, name, diag);
  if (!r) return BUSCA_ERR_NOMEM;
  return scan_complete_rows(r, expected_header, rows, offset, diag);
}

/* The scan over an open reader, which it closes. */
static busca_status scan_complete_rows(busca_csv_reader *r, const char *expected_header,
                                       int64_t *rows, int64_t *offset, busca_diag *diag) {
  size_t exp_len = header_length(expected_header);
  int eof = 0;
  busca_status st = busca_csv_reader_next(r, &eof, diag);
  if (st != BUSCA_OK || eof) goto done;
  if (!r->terminated) {
    if (!header_prefix(r, expected_header, exp_len))
      st = check_header(r, expected_header, exp_len, diag);
    goto done;
  }
  st = check_header(r, expected_header, exp_len, diag);
  if (st != BUSCA_OK) goto done;
  size_t columns = r->nfields;
  int64_t good_rows = 0, good_offset = r->consumed;
  for (;;) {
    st = busca_csv_reader_next(r, &eof, diag);
    if (st != BUSCA_OK && r->eof_in_quotes) st = BUSCA_OK; /* cut inside quotes */
    if (st != BUSCA_OK || eof || r->eof_in_quotes || !r->terminated) break;
    if (r->nfields != columns) {
      st = busca_diag_set_at(diag, BUSCA_ERR_PARSE, r->name, r->record_line,
                             "%s:%d: %zu fields, the header has %zu", r->name,
                             r->record_line, r->nfields, columns);
      break;
    }
    good_rows++;
    good_offset = r->consumed;
  }
  if (st == BUSCA_OK) {
    *rows = good_rows;
    *offset = good_offset;
  }
done:
  busca_csv_reader_close(r);
  return st;
}
