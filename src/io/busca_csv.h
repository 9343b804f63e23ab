/* busca_csv.h - the result table, shortest-exact numbers, and a small CSV
 * reader.
 *
 * Result table: one row per realisation, the same columns for CA and SUMO
 * rows so that they stack in one file: model, car_following, step_length,
 * point, trial, then every busca_params_table() entry (its `column` name,
 * table order, busca_params_format values), then the observables (every
 * busca_obs_table() entry, in its order). Missing values (NaN, t_cap or
 * wait_max -1, lanes beyond N) are empty fields, which pandas and R read as
 * NaN/NA. Parameter doubles are written in the shortest of %.15g/%.16g/%.17g
 * that reads back exactly, measured doubles with at most 10 significant
 * digits (busca_csv_format_measured; C locale assumed: the library never
 * calls setlocale). Lines end in "\n".
 *
 * Reader: RFC 4180 with the usual leniencies: LF or CRLF line ends, quoted
 * fields with "" for a quote (and newlines inside), a last line without a
 * newline, blank lines skipped. Records carry the line they start on. The
 * separator is ',' unless set before the first record: any byte but a quote
 * or a line end (';' for SUMO's xml2csv.py), or 0 to take the first ',' or
 * ';' outside quotes on the first record (the header line). */
#ifndef BUSCA_CSV_H
#define BUSCA_CSV_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "busca_measure.h"
#include "busca_params.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Buffer size that always holds a formatted double (with its NUL). */
enum { BUSCA_CSV_DOUBLE_MAX = 32 };

/* Shortest decimal that strtod reads back as exactly x ("0.1", "1e-05",
 * "inf", "nan"); returns the length. buf needs BUSCA_CSV_DOUBLE_MAX bytes. */
size_t busca_csv_format_double(double x, char buf[BUSCA_CSV_DOUBLE_MAX]);

/* A measured value with at most 10 significant digits ("%.10g": 0.50281,
 * 195.4837377, 1.66375), trailing zeros dropped; "inf"/"nan" as above.
 * Parameters are written shortest-exact (busca_csv_format_double), every
 * measured column of every CSV busca writes this way. */
size_t busca_csv_format_measured(double x, char buf[BUSCA_CSV_DOUBLE_MAX]);

/* Writes s as one CSV text field (RFC 4180: quoted, with quotes doubled,
 * when it holds a comma, quote or line end); no separator. */
void busca_csv_put_text(FILE *fp, const char *s);

/* One result row. params must be resolved; obs as busca_measure_result
 * fills it (SUMO rows fill the same struct). */
typedef struct busca_csv_row {
  const char *model;         /* "ca" or "sumo" */
  const char *car_following; /* "nasch" for the CA, SUMO's model otherwise */
  double step_length;        /* seconds per step (1.65 for the CA) */
  int64_t point;             /* sweep grid point index, 0 for `busca run` */
  int32_t trial;             /* realisation index */
  const busca_params *params;
  const busca_observables *obs;
} busca_csv_row;

/* Writes the header line (no newline) into buf, snprintf-style: returns the
 * full length, NUL-terminates when size > 0. */
size_t busca_csv_header_format(char *buf, size_t size);

/* Formats one row (no newline) into buf, snprintf-style, so that threads can
 * format in parallel and write under a lock. */
size_t busca_csv_row_format(const busca_csv_row *row, char *buf, size_t size);

/* The same with some parameter columns left empty: unset has one flag per
 * busca_params_table() entry, 1 for a parameter that does not apply to the
 * row (e.g. cells for a SUMO scenario of the user's); NULL: none. */
size_t busca_csv_row_format_unset(const busca_csv_row *row, const unsigned char *unset,
                                  char *buf, size_t size);

/* The observable columns alone (busca_obs_table order), snprintf-style,
 * no newline, no leading separator: the header part, and one row of obs
 * (lanes beyond `lanes` empty). For the time series and the FCD analysis,
 * which put their own lead columns before them. */
size_t busca_csv_obs_header_format(char *buf, size_t size);
size_t busca_csv_obs_row_format(const busca_observables *obs, int lanes, char *buf,
                                size_t size);

/* Writes the header line plus "\n"; BUSCA_ERR_IO on a stream error. */
busca_status busca_csv_write_header(FILE *fp);

/* Writes one row plus "\n"; BUSCA_ERR_IO on a stream error. */
busca_status busca_csv_write_row(FILE *fp, const busca_csv_row *row);

/* Reader ---------------------------------------------------------------- */

typedef struct busca_csv_reader busca_csv_reader;

/* Opens a file ("-" = stdin) for reading records; NULL and diag on failure. */
busca_csv_reader *busca_csv_reader_open(const char *path, busca_diag *diag);

/* Reads records from memory (not copied: must outlive the reader); `name`
 * is used in messages. For tests and fuzz drivers. */
busca_csv_reader *busca_csv_reader_open_memory(const char *data, size_t size,
                                               const char *name, busca_diag *diag);

void busca_csv_reader_close(busca_csv_reader *r);

/* Sets the field separator before the first record (0 = detect it from the
 * first record: its first ',' or ';' outside quotes, ',' when it has none).
 * BUSCA_ERR_INVALID for a quote or line end, or after the first record. */
busca_status busca_csv_reader_set_separator(busca_csv_reader *r, char sep, busca_diag *diag);

/* The separator in use (0 while still undetected). */
char busca_csv_reader_separator(const busca_csv_reader *r);

/* Reads the next record (the first one is the header). Returns BUSCA_OK and
 * sets *eof = 0 with a record, BUSCA_OK and *eof = 1 at the end, or
 * BUSCA_ERR_PARSE / BUSCA_ERR_IO with "file:line: ..." in diag. */
busca_status busca_csv_reader_next(busca_csv_reader *r, int *eof, busca_diag *diag);

/* Fields of the current record: count, and field i (NUL-terminated; valid
 * until the next call to busca_csv_reader_next). */
size_t busca_csv_reader_field_count(const busca_csv_reader *r);
const char *busca_csv_reader_field(const busca_csv_reader *r, size_t i);

/* Line the current record starts on (1-based). */
int busca_csv_reader_line(const busca_csv_reader *r);

/* 1 when the current record ended with a newline (not cut off by EOF). */
int busca_csv_reader_terminated(const busca_csv_reader *r);

/* Bytes consumed so far: the offset just after the current record. */
int64_t busca_csv_reader_offset(const busca_csv_reader *r);

/* The name used in messages (the path, or the memory name). */
const char *busca_csv_reader_name(const busca_csv_reader *r);

/* Sweep resume: checks that the file at `path` starts with the header line
 * `expected_header` (without newline) and counts the complete data rows
 * (newline-terminated, as many fields as the header). *offset is the byte
 * offset just after the last complete row, where a partial trailing line
 * (an interrupted write) begins; truncate there before appending. An empty
 * file, or one holding only a prefix of the header, gives rows 0 and offset
 * 0 (write the header afresh). A different header or a malformed row is
 * BUSCA_ERR_PARSE naming the line; a missing file is BUSCA_ERR_IO. */
busca_status busca_csv_scan_complete_rows(const char *path, const char *expected_header,
                                          int64_t *rows, int64_t *offset,
                                          busca_diag *diag);

/* Same, over `size` bytes in memory (e.g. a mapped file); `name` is used
 * in messages. */
busca_status busca_csv_scan_complete_rows_memory(const char *data, size_t size,
                                                 const char *name,
                                                 const char *expected_header, int64_t *rows,
                                                 int64_t *offset, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
