/* busca_table.c - CSV files into one filtered table (see busca_table.h).
 *
 * Storage: cells row-major, n_columns per row, each a number and an offset
 * into one text arena (offset 0 is the empty string). Reading a file first
 * resolves the header (column and filter indices), then appends rows; a
 * failure truncates the table back to where the file started, so a file is
 * kept whole or not at all. */
#include "busca_table.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_csv.h"

#define GROUP_TOL 1e-9
#define MATCH_TOL 1e-5

/* Values ------------------------------------------------------------------ */

int busca_value_parse(const char *s, double *out) {
  if (!*s) return 0;
  char *end;
  double v = strtod(s, &end);
  if (*end) return 0;
  *out = v;
  return 1;
}

int busca_value_parse_user(const char *s, double *out) {
  if (!strncmp(s, "10^", 3)) {
    double e;
    if (!busca_value_parse(s + 3, &e) || !isfinite(e)) return 0;
    *out = pow(10.0, e);
    return 1;
  }
  return busca_value_parse(s, out);
}

int busca_value_close(double a, double b, double tol) {
  if (a == b) return 1;
  if (!isfinite(a) || !isfinite(b)) return 0;
  double scale = fmax(fabs(a), fabs(b));
  return fabs(a - b) <= tol * scale;
}

int busca_value_same(const char *a, const char *b) {
  double u, v;
  if (busca_value_parse(a, &u) && busca_value_parse(b, &v))
    return busca_value_close(u, v, GROUP_TOL);
  return !strcmp(a, b);
}

int busca_value_compare(const char *a, const char *b) {
  double u, v;
  int na = busca_value_parse(a, &u), nb = busca_value_parse(b, &v);
  if (na && nb) return busca_value_close(u, v, GROUP_TOL) ? 0 : (u < v ? -1 : 1);
  if (na != nb) return na ? -1 : 1;
  return strcmp(a, b);
}

/* Filters ----------------------------------------------------------------- */

busca_status busca_filter_parse(const char *text, const char *default_column, busca_filter *f,
                                busca_diag *diag) {
  memset(f, 0, sizeof *f);
  const char *eq = strchr(text, '=');
  if (!eq && !default_column)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "allowed is COLUMN=VALUE");
  const char *name = default_column;
  size_t len = name ? strlen(name) : 0;
  f->value = text;
  if (eq) {
    if (eq == text)
      return busca_diag_set(diag, BUSCA_ERR_INVALID, "the column name before '=' is empty");
    name = text;
    len = (size_t)(eq - text);
    f->value = eq + 1;
  }
  if (len >= sizeof f->column)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "the column name is longer than %zu characters",
                          sizeof f->column - 1);
  memcpy(f->column, name, len);
  f->column[len] = '\0';
  f->numeric = busca_value_parse_user(f->value, &f->num);
  return BUSCA_OK;
}

int busca_filter_matches(const busca_filter *f, const char *field) {
  double v;
  if (f->numeric && busca_value_parse(field, &v)) return busca_value_close(v, f->num, MATCH_TOL);
  return !strcmp(field, f->value);
}

/* Table ------------------------------------------------------------------- */

typedef struct cell {
  double value;
  size_t text; /* offset into the arena */
} cell;

typedef struct row_source {
  size_t file;
  int line;
} row_source;

struct busca_table {
  busca_column_spec *columns;
  size_t n_columns;
  busca_filter *filters;
  size_t n_filters;
  char separator;
  cell *cells;
  row_source *sources;
  size_t rows, cap_rows, rows_read;
  char *arena;
  size_t arena_len, arena_cap;
  char **files;
  size_t n_files, cap_files;
  char *message; /* last error, whole */
};

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

busca_table *busca_table_create(const busca_table_def *def, busca_diag *diag) {
  busca_table *t = calloc(1, sizeof *t);
  int ok = t != NULL;
  if (ok) {
    t->columns = calloc(def->n_columns ? def->n_columns : 1, sizeof *t->columns);
    t->filters = calloc(def->n_filters ? def->n_filters : 1, sizeof *t->filters);
    t->arena = malloc(256);
    ok = t->columns && t->filters && t->arena;
  }
  for (size_t c = 0; ok && c < def->n_columns; ++c) {
    t->columns[c].flags = def->columns[c].flags;
    t->columns[c].name = copy_string(def->columns[c].name);
    t->columns[c].role = copy_string(def->columns[c].role ? def->columns[c].role : "");
    t->n_columns = c + 1;
    ok = t->columns[c].name && t->columns[c].role;
  }
  if (ok) {
    for (size_t k = 0; k < def->n_filters; ++k) t->filters[k] = def->filters[k];
    t->n_filters = def->n_filters;
    t->separator = def->separator;
    t->arena[0] = '\0';
    t->arena_len = 1;
    t->arena_cap = 256;
  }
  for (size_t k = 0; ok && k < t->n_filters; ++k) { /* own copies of the values */
    char *v = copy_string(def->filters[k].value ? def->filters[k].value : "");
    t->filters[k].value = v;
    ok = v != NULL;
  }
  if (!ok) {
    busca_table_destroy(t);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  return t;
}

void busca_table_destroy(busca_table *t) {
  if (!t) return;
  for (size_t c = 0; c < t->n_columns; ++c) {
    free((char *)t->columns[c].name);
    free((char *)t->columns[c].role);
  }
  for (size_t k = 0; k < t->n_filters; ++k) free((char *)t->filters[k].value);
  for (size_t f = 0; f < t->n_files; ++f) free(t->files[f]);
  free(t->columns);
  free(t->filters);
  free(t->cells);
  free(t->sources);
  free(t->arena);
  free(t->files);
  free(t->message);
  free(t);
}

/* Records the whole message and fills diag (cut to its size). */
static busca_status fail(busca_table *t, busca_diag *diag, busca_status st, const char *fmt,
                         ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static busca_status fail(busca_table *t, busca_diag *diag, busca_status st, const char *fmt,
                         ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  free(t->message);
  t->message = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (t->message) {
    va_start(ap, fmt);
    vsnprintf(t->message, (size_t)n + 1, fmt, ap);
    va_end(ap);
    for (char *c = t->message; *c; ++c) /* one line, as busca_diag_set makes it */
      if (*c == '\n' || *c == '\r') *c = ' ';
  }
  return busca_diag_set(diag, st, "%s", t->message ? t->message : "out of memory");
}

const char *busca_table_message(const busca_table *t) { return t->message ? t->message : ""; }

size_t busca_table_rows(const busca_table *t) { return t->rows; }
size_t busca_table_rows_read(const busca_table *t) { return t->rows_read; }
size_t busca_table_columns(const busca_table *t) { return t->n_columns; }

const char *busca_table_column_name(const busca_table *t, size_t col) {
  return col < t->n_columns ? t->columns[col].name : NULL;
}

const char *busca_table_text(const busca_table *t, size_t row, size_t col) {
  return t->arena + t->cells[row * t->n_columns + col].text;
}

double busca_table_value(const busca_table *t, size_t row, size_t col) {
  return t->cells[row * t->n_columns + col].value;
}

const char *busca_table_row_file(const busca_table *t, size_t row) {
  return t->files[t->sources[row].file];
}

int busca_table_row_line(const busca_table *t, size_t row) { return t->sources[row].line; }

/* Reading ----------------------------------------------------------------- */

/* Where each column and filter is in one file's header (-1: absent). */
typedef struct header_map {
  char **names;
  size_t n;
  long *column; /* per table column */
  long *filter; /* per filter */
} header_map;

static void header_free(header_map *h) {
  for (size_t i = 0; h->names && i < h->n; ++i) free(h->names[i]);
  free(h->names);
  free(h->column);
  free(h->filter);
}

static long find_name(const header_map *h, const char *name) {
  for (size_t i = 0; i < h->n; ++i)
    if (!strcmp(h->names[i], name)) return (long)i;
  return -1;
}

/* "unknown column 'foo' for -y in a.csv: allowed are model, ... (n)" */
static busca_status unknown_column(busca_table *t, busca_diag *diag, const char *name,
                                   const char *role, const char *file, const header_map *h) {
  size_t len = 1;
  for (size_t i = 0; i < h->n; ++i) len += strlen(h->names[i]) + 2;
  char *list = malloc(len);
  if (!list) return fail(t, diag, BUSCA_ERR_INVALID, "unknown column '%s' for %s in %s", name,
                         role, file);
  list[0] = '\0';
  for (size_t i = 0; i < h->n; ++i) {
    if (i) strcat(list, ", ");
    strcat(list, h->names[i]);
  }
  for (char *c = list; *c; ++c)
    if (*c == '\n' || *c == '\r') *c = ' ';
  busca_status st = fail(t, diag, BUSCA_ERR_INVALID,
                         "unknown column '%s' for %s in %s: allowed are %s", name, role, file,
                         list);
  free(list);
  return st;
}

static busca_status read_header(busca_table *t, busca_csv_reader *r, header_map *h,
                                busca_diag *diag) {
  const char *file = busca_csv_reader_name(r);
  int eof = 0;
  busca_diag d;
  if (busca_csv_reader_next(r, &eof, &d) != BUSCA_OK) return fail(t, diag, d.status, "%s",
                                                                  d.message);
  if (eof)
    return fail(t, diag, BUSCA_ERR_PARSE,
                "%s: empty file: expected a header line (the column names)", file);
  h->n = busca_csv_reader_field_count(r);
  h->names = calloc(h->n, sizeof *h->names);
  h->column = calloc(t->n_columns + 1, sizeof *h->column);
  h->filter = calloc(t->n_filters + 1, sizeof *h->filter);
  if (!h->names || !h->column || !h->filter) return fail(t, diag, BUSCA_ERR_NOMEM,
                                                         "out of memory reading %s", file);
  for (size_t i = 0; i < h->n; ++i) {
    h->names[i] = copy_string(busca_csv_reader_field(r, i));
    if (!h->names[i]) return fail(t, diag, BUSCA_ERR_NOMEM, "out of memory reading %s", file);
  }
  for (size_t c = 0; c < t->n_columns; ++c) {
    const busca_column_spec *s = &t->columns[c];
    h->column[c] = find_name(h, s->name);
    if (h->column[c] < 0 && !(s->flags & BUSCA_COLUMN_OPTIONAL))
      return unknown_column(t, diag, s->name, s->role, file, h);
  }
  for (size_t k = 0; k < t->n_filters; ++k) {
    h->filter[k] = find_name(h, t->filters[k].column);
    if (h->filter[k] < 0) return unknown_column(t, diag, t->filters[k].column, "--where", file,
                                                h);
  }
  return BUSCA_OK;
}

/* --where: for each column, any of its values; all columns. */
static int row_passes(const busca_table *t, const header_map *h, const busca_csv_reader *r) {
  for (size_t k = 0; k < t->n_filters; ++k) {
    int any = 0, seen_before = 0;
    for (size_t j = 0; j < k; ++j) seen_before |= !strcmp(t->filters[j].column, t->filters[k].column);
    if (seen_before) continue; /* this column was checked with its first filter */
    for (size_t j = k; j < t->n_filters; ++j) {
      if (strcmp(t->filters[j].column, t->filters[k].column)) continue;
      any |= busca_filter_matches(&t->filters[j], busca_csv_reader_field(r, (size_t)h->filter[j]));
    }
    if (!any) return 0;
  }
  return 1;
}

static const char *field_of(const header_map *h, const busca_csv_reader *r, size_t c) {
  return h->column[c] < 0 ? "" : busca_csv_reader_field(r, (size_t)h->column[c]);
}

/* *keep = 0 when a needed value is empty; BUSCA_ERR_PARSE for a value that
 * is not a number in a numeric column. */
static busca_status check_row(busca_table *t, const header_map *h, const busca_csv_reader *r,
                              int *keep, busca_diag *diag) {
  for (size_t c = 0; c < t->n_columns; ++c) {
    const busca_column_spec *s = &t->columns[c];
    const char *v = field_of(h, r, c);
    double x;
    if ((s->flags & BUSCA_COLUMN_NUMERIC) && *v && !busca_value_parse(v, &x))
      return fail(t, diag, BUSCA_ERR_PARSE,
                  "%s:%d: value '%s' of column '%s' (%s) is not a number: %s needs a numeric "
                  "column",
                  busca_csv_reader_name(r), busca_csv_reader_line(r), v, s->name, s->role,
                  s->role);
  }
  *keep = 1;
  for (size_t c = 0; c < t->n_columns; ++c)
    if ((t->columns[c].flags & BUSCA_COLUMN_NEEDED) && !*field_of(h, r, c)) *keep = 0;
  return BUSCA_OK;
}

static int arena_add(busca_table *t, const char *s, size_t *offset) {
  size_t n = strlen(s);
  if (n == 0) return *offset = 0, 1;
  if (t->arena_len + n + 1 > t->arena_cap) {
    size_t cap = t->arena_cap;
    while (t->arena_len + n + 1 > cap) cap *= 2;
    char *a = realloc(t->arena, cap);
    if (!a) return 0;
    t->arena = a;
    t->arena_cap = cap;
  }
  memcpy(t->arena + t->arena_len, s, n + 1);
  *offset = t->arena_len;
  t->arena_len += n + 1;
  return 1;
}

static int add_row(busca_table *t, const header_map *h, const busca_csv_reader *r) {
  if (t->rows == t->cap_rows) {
    size_t cap = t->cap_rows ? 2 * t->cap_rows : 256;
    cell *c = realloc(t->cells, cap * (t->n_columns ? t->n_columns : 1) * sizeof *c);
    if (!c) return 0;
    t->cells = c;
    row_source *s = realloc(t->sources, cap * sizeof *s);
    if (!s) return 0;
    t->sources = s;
    t->cap_rows = cap;
  }
  cell *row = t->cells + t->rows * t->n_columns;
  for (size_t c = 0; c < t->n_columns; ++c) {
    const char *v = field_of(h, r, c);
    if (!busca_value_parse(v, &row[c].value)) row[c].value = NAN;
    if (!arena_add(t, v, &row[c].text)) return 0;
  }
  t->sources[t->rows] = (row_source){t->n_files - 1, busca_csv_reader_line(r)};
  t->rows++;
  return 1;
}

static busca_status read_rows(busca_table *t, busca_csv_reader *r, const header_map *h,
                              busca_diag *diag) {
  for (;;) {
    int eof = 0;
    busca_diag d;
    if (busca_csv_reader_next(r, &eof, &d) != BUSCA_OK)
      return fail(t, diag, d.status, "%s", d.message);
    if (eof) return BUSCA_OK;
    if (busca_csv_reader_field_count(r) != h->n)
      return fail(t, diag, BUSCA_ERR_PARSE, "%s:%d: %zu fields, the header has %zu",
                  busca_csv_reader_name(r), busca_csv_reader_line(r),
                  busca_csv_reader_field_count(r), h->n);
    t->rows_read++;
    if (!row_passes(t, h, r)) continue;
    int keep = 0;
    busca_status st = check_row(t, h, r, &keep, diag);
    if (st != BUSCA_OK) return st;
    if (keep && !add_row(t, h, r))
      return fail(t, diag, BUSCA_ERR_NOMEM, "out of memory reading %s", busca_csv_reader_name(r));
  }
}

static int add_file(busca_table *t, const char *name) {
  if (t->n_files == t->cap_files) {
    size_t cap = t->cap_files ? 2 * t->cap_files : 8;
    char **f = realloc(t->files, cap * sizeof *f);
    if (!f) return 0;
    t->files = f;
    t->cap_files = cap;
  }
  t->files[t->n_files] = copy_string(name);
  if (!t->files[t->n_files]) return 0;
  t->n_files++;
  return 1;
}

static busca_status read_reader(busca_table *t, busca_csv_reader *r, busca_diag *diag) {
  size_t rows0 = t->rows, read0 = t->rows_read, arena0 = t->arena_len;
  busca_diag d;
  busca_status st = busca_csv_reader_set_separator(r, t->separator, &d);
  if (st != BUSCA_OK) st = fail(t, diag, st, "%s", d.message);
  else if (!add_file(t, busca_csv_reader_name(r)))
    st = fail(t, diag, BUSCA_ERR_NOMEM, "out of memory reading %s", busca_csv_reader_name(r));
  header_map h;
  memset(&h, 0, sizeof h);
  if (st == BUSCA_OK) st = read_header(t, r, &h, diag);
  if (st == BUSCA_OK) st = read_rows(t, r, &h, diag);
  header_free(&h);
  busca_csv_reader_close(r);
  if (st != BUSCA_OK) { /* keep the file whole or not at all */
    t->rows = rows0;
    t->rows_read = read0;
    t->arena_len = arena0;
  }
  return st;
}

busca_status busca_table_read(busca_table *t, const char *path, busca_diag *diag) {
  busca_diag d;
  busca_csv_reader *r = busca_csv_reader_open(path, &d);
  if (!r) return fail(t, diag, d.status, "%s", d.message);
  return read_reader(t, r, diag);
}

busca_status busca_table_read_memory(busca_table *t, const char *data, size_t size,
                                     const char *name, busca_diag *diag) {
  busca_diag d;
  busca_csv_reader *r = busca_csv_reader_open_memory(data, size, name, &d);
  if (!r) return fail(t, diag, d.status, "%s", d.message);
  return read_reader(t, r, diag);
}
