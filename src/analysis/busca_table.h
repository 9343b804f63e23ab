/* busca_table.h - CSV files read into one table of the columns asked for,
 * with --where filters; the data side of `busca plot` and `busca analyze`.
 *
 * Any number of files are read into one table: each file's header names its
 * columns, and the columns asked for are found there by name (files may
 * order them differently or hold other columns). The separator is ',' or,
 * with separator 0, found per file from its header line (';' for SUMO's
 * xml2csv.py). Every kept row stores, per column, its text and its number
 * (NaN when empty or not a number); it remembers the file and line it came
 * from, for messages.
 *
 * Rows are filtered while reading: a row is kept when it passes every
 * filter column (filters on the same column mean "either value"), no
 * NEEDED column is empty, and every NUMERIC column that is not empty holds
 * a number (otherwise the read fails naming the file, line and value).
 *
 * Values: a number is a whole-string strtod number ("0.1", "1e-3", "inf");
 * a filter value may also be written 10^E. Filter values match numbers
 * within 1e-5 relative (a value typed to six significant digits), group
 * values (busca_value_same) within 1e-9 relative (the same grid value
 * written by the same program), text otherwise exactly. */
#ifndef BUSCA_TABLE_H
#define BUSCA_TABLE_H

#include <stddef.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Values ------------------------------------------------------------------ */

/* Whole-string number; 0 for empty or other text. */
int busca_value_parse(const char *s, double *out);

/* A number as a user types it: a number, or 10^E (E finite). */
int busca_value_parse_user(const char *s, double *out);

/* a == b, or both finite and |a - b| <= tol * max(|a|, |b|). */
int busca_value_close(double a, double b, double tol);

/* Two texts are the same group value: numbers within 1e-9 relative, else
 * equal text. */
int busca_value_same(const char *a, const char *b);

/* Order of group values: numbers numerically (within 1e-9 relative they are
 * equal), before other text, which is ordered by strcmp. */
int busca_value_compare(const char *a, const char *b);

/* Filters ----------------------------------------------------------------- */

enum { BUSCA_FILTER_NAME_MAX = 128 };

typedef struct busca_filter {
  char column[BUSCA_FILTER_NAME_MAX];
  const char *value; /* points into the parsed text */
  int numeric;       /* value read as a number (busca_value_parse_user) */
  double num;
} busca_filter;

/* Parses "COLUMN=VALUE". With default_column non-NULL a plain "VALUE" takes
 * that column. BUSCA_ERR_INVALID with "allowed is COLUMN=VALUE" (or what
 * else is wrong: an empty or too long column name) in diag. */
busca_status busca_filter_parse(const char *text, const char *default_column, busca_filter *f,
                                busca_diag *diag);

/* The field text matches the filter's value: numerically within 1e-5
 * relative when both are numbers, as text otherwise. */
int busca_filter_matches(const busca_filter *f, const char *field);

/* Table ------------------------------------------------------------------- */

enum {
  BUSCA_COLUMN_NUMERIC = 1,  /* a non-empty value must be a number */
  BUSCA_COLUMN_NEEDED = 2,   /* a row with this value empty is skipped */
  BUSCA_COLUMN_OPTIONAL = 4  /* may be absent from a file (its values are empty) */
};

typedef struct busca_column_spec {
  const char *name;
  const char *role; /* for messages, e.g. "-x" or "--by" */
  unsigned flags;   /* BUSCA_COLUMN_* */
} busca_column_spec;

typedef struct busca_table_def {
  const busca_column_spec *columns;
  size_t n_columns;
  const busca_filter *filters; /* their columns need not be among `columns` */
  size_t n_filters;
  char separator; /* 0: ',' or ';' from each file's header line */
} busca_table_def;

typedef struct busca_table busca_table;

/* A table of def's columns (def and its strings are copied); NULL and diag
 * when out of memory. */
busca_table *busca_table_create(const busca_table_def *def, busca_diag *diag);

void busca_table_destroy(busca_table *t);

/* Appends the rows of one file ("-" = stdin) that pass. A column or filter
 * column missing from the header is BUSCA_ERR_INVALID ("unknown column ..."
 * listing the file's columns); an unreadable file BUSCA_ERR_IO; a malformed
 * one (no header, a row with another number of fields, a value that is not
 * a number in a NUMERIC column) BUSCA_ERR_PARSE "file:line: ...". On error
 * no row of the file is kept. */
busca_status busca_table_read(busca_table *t, const char *path, busca_diag *diag);

/* The same from memory (tests and fuzzing); `name` is used in messages. */
busca_status busca_table_read_memory(busca_table *t, const char *data, size_t size,
                                     const char *name, busca_diag *diag);

/* The last error's whole message (diag's copy is cut at its buffer size:
 * "allowed are ..." lists can be longer); "" when there was none. */
const char *busca_table_message(const busca_table *t);

size_t busca_table_rows(const busca_table *t);      /* kept rows */
size_t busca_table_rows_read(const busca_table *t); /* data rows read, kept or not */
size_t busca_table_columns(const busca_table *t);
const char *busca_table_column_name(const busca_table *t, size_t col);

/* Text of a cell ("" when empty or the column was absent from its file). */
const char *busca_table_text(const busca_table *t, size_t row, size_t col);

/* Number of a cell; NaN when empty or text. */
double busca_table_value(const busca_table *t, size_t row, size_t col);

/* The file and line a row was read from. */
const char *busca_table_row_file(const busca_table *t, size_t row);
int busca_table_row_line(const busca_table *t, size_t row);

#ifdef __cplusplus
}
#endif
#endif
