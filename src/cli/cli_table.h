/* cli_table.h - what `busca plot` and `busca analyze` share on their
 * command lines: input CSVs, --by, --where, --separator, and reading the
 * inputs into one busca_table with one-line errors.
 * Exit codes: an unknown column is a usage error (2: the command line names
 * a column the inputs lack, and the message lists the allowed ones); an
 * unreadable or malformed input is a run-time failure (1). */
#ifndef BUSCA_CLI_TABLE_H
#define BUSCA_CLI_TABLE_H

#include <stdio.h>

#include "busca_series.h"
#include "busca_table.h"

enum { CLI_MAX_INPUTS = 64, CLI_MAX_BY = 8, CLI_MAX_WHERE = 64 };

typedef struct cli_table_opts {
  const char *inputs[CLI_MAX_INPUTS];
  int n_inputs;
  const char *by[CLI_MAX_BY];
  int n_by;
  busca_filter where[CLI_MAX_WHERE];
  int n_where;
  char separator; /* 0: from each file's header line */
} cli_table_opts;

/* --by COLUMN, --where COLUMN=VALUE, --separator S: returns 1 when argv[*i]
 * was one of them (and advances *i past its value), 0 when not, -1 after
 * reporting a bad or missing value. */
int cli_table_option(const char *command, int argc, char **argv, int *i, cli_table_opts *o);

/* A positional argument (an input file); 0 after reporting too many. */
int cli_table_input(const char *command, const char *arg, cli_table_opts *o);

/* At least one input, and both -x and -y; 0 after reporting. */
int cli_table_check_xy(const char *command, const cli_table_opts *o, const char *x,
                       const char *y);

/* Parses a --where style filter; 0 after reporting "bad value ... for OPT". */
int cli_table_filter(const char *command, const char *opt, const char *text,
                     const char *default_column, busca_filter *f);

/* Reads every input into a table of the given columns, filtered by --where.
 * NULL after reporting the error, with *rc the exit code (2 or 1). */
busca_table *cli_table_load(const char *command, const cli_table_opts *o,
                            const busca_column_spec *columns, size_t n_columns, int *rc);

/* "no rows left after --where ..." (or no data rows, or none with both x and
 * y present), for a table that came out empty. */
void cli_table_report_empty(const char *command, const cli_table_opts *o, const busca_table *t,
                            const char *x, const char *y);

/* What to group: the numeric x and y columns, and optionally a trial label
 * column (required when given with --trial-column, else optional). */
typedef struct cli_series_request {
  const char *x, *y;
  const char *trial;  /* NULL: none */
  int trial_required;
  int raw;            /* one point per row */
  int x_range;        /* keep x_min <= x <= x_max */
  double x_min, x_max;
} cli_series_request;

/* Reads the inputs into a table (columns: x, y, the --by columns, then the
 * trial column) and groups it by --by into *set. 0 after reporting, with
 * *rc the exit code (an empty table is 1); on success the caller frees both
 * (busca_series_set_free, then busca_table_destroy). */
int cli_table_series(const char *command, const cli_table_opts *o, const cli_series_request *req,
                     busca_table **table, busca_series_set *set, int *rc);

/* Output: the --by column names, or a series' key texts, each followed by
 * ','; a number as its shortest exact decimal (NaN: an empty field). */
void cli_table_put_by_names(FILE *fp, const cli_table_opts *o);
void cli_table_put_keys(FILE *fp, const cli_table_opts *o, const busca_series *s);
void cli_table_put_exact(FILE *fp, double v);

/* The --help lines of --by, --where and --separator. */
void cli_table_print_help(void);

#endif
