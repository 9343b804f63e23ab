/* cli_table.c - inputs, --by, --where, --separator and table loading for
 * `busca plot` and `busca analyze` (see cli_table.h). */
#include "cli_table.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "busca_csv.h"
#include "cli.h"

int cli_table_filter(const char *command, const char *opt, const char *text,
                     const char *default_column, busca_filter *f) {
  busca_diag d;
  if (busca_filter_parse(text, default_column, f, &d) == BUSCA_OK) return 1;
  cli_error(command, "bad value '%s' for %s: %s", text, opt, d.message);
  return 0;
}

static int parse_separator(const char *command, const char *v, char *out) {
  if (!strcmp(v, "auto")) *out = 0;
  else if (!strcmp(v, "tab") || !strcmp(v, "\\t")) *out = '\t';
  else if (strlen(v) == 1 && v[0] != '"' && v[0] != '\n' && v[0] != '\r') *out = v[0];
  else {
    cli_error(command, "bad value '%s' for --separator: allowed are auto, one character "
                       "(e.g. ',' or ';') other than a quote, or tab", v);
    return 0;
  }
  return 1;
}

int cli_table_option(const char *command, int argc, char **argv, int *i, cli_table_opts *o) {
  int bad = 0;
  const char *v = cli_option(command, argc, argv, i, "--by", &bad);
  if (v) {
    if (o->n_by == CLI_MAX_BY) {
      cli_error(command, "too many --by options: allowed are at most %d", CLI_MAX_BY);
      return -1;
    }
    o->by[o->n_by++] = v;
    return 1;
  }
  if (!bad && (v = cli_option(command, argc, argv, i, "--where", &bad))) {
    if (o->n_where == CLI_MAX_WHERE) {
      cli_error(command, "too many --where options: allowed are at most %d", CLI_MAX_WHERE);
      return -1;
    }
    return cli_table_filter(command, "--where", v, NULL, &o->where[o->n_where++]) ? 1 : -1;
  }
  if (!bad && (v = cli_option(command, argc, argv, i, "--separator", &bad)))
    return parse_separator(command, v, &o->separator) ? 1 : -1;
  return bad ? -1 : 0;
}

int cli_table_input(const char *command, const char *arg, cli_table_opts *o) {
  if (o->n_inputs == CLI_MAX_INPUTS) {
    cli_error(command, "too many input files: allowed are at most %d", CLI_MAX_INPUTS);
    return 0;
  }
  o->inputs[o->n_inputs++] = arg;
  return 1;
}

int cli_table_check_xy(const char *command, const cli_table_opts *o, const char *x,
                       const char *y) {
  if (o->n_inputs == 0) {
    cli_error(command, "no input: give a result CSV (see busca %s --help)", command);
    return 0;
  }
  if (!x || !y) {
    cli_error(command, "missing %s COLUMN: both -x and -y are required", x ? "-y" : "-x");
    return 0;
  }
  return 1;
}

busca_table *cli_table_load(const char *command, const cli_table_opts *o,
                            const busca_column_spec *columns, size_t n_columns, int *rc) {
  busca_table_def def = {columns, n_columns, o->where, (size_t)o->n_where, o->separator};
  busca_diag d;
  busca_table *t = busca_table_create(&def, &d);
  if (!t) {
    cli_error(command, "%s", d.message);
    *rc = 1;
    return NULL;
  }
  for (int k = 0; k < o->n_inputs; ++k) {
    busca_status st = busca_table_read(t, o->inputs[k], &d);
    if (st != BUSCA_OK) {
      cli_error(command, "%s", busca_table_message(t));
      *rc = st == BUSCA_ERR_INVALID ? 2 : 1;
      busca_table_destroy(t);
      return NULL;
    }
  }
  return t;
}

void cli_table_report_empty(const char *command, const cli_table_opts *o, const busca_table *t,
                            const char *x, const char *y) {
  char filters[512] = "";
  size_t used = 0;
  for (int k = 0; k < o->n_where && used < sizeof filters; ++k)
    used += (size_t)snprintf(filters + used, sizeof filters - used, " --where %s=%s",
                             o->where[k].column, o->where[k].value);
  if (busca_table_rows_read(t) == 0)
    cli_error(command, "no data rows in the input: nothing to do");
  else if (o->n_where > 0)
    cli_error(command, "no rows left after%s (%zu rows read; missing x/y values skipped)",
              filters, busca_table_rows_read(t));
  else
    cli_error(command, "no rows with both '%s' and '%s' present (%zu rows read)", x, y,
              busca_table_rows_read(t));
}

int cli_table_series(const char *command, const cli_table_opts *o, const cli_series_request *req,
                     busca_table **table, busca_series_set *set, int *rc) {
  memset(set, 0, sizeof *set);
  busca_column_spec cols[3 + CLI_MAX_BY];
  unsigned xy = BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED;
  cols[0] = (busca_column_spec){req->x, "-x", xy};
  cols[1] = (busca_column_spec){req->y, "-y", xy};
  size_t n = 2, by[CLI_MAX_BY];
  for (int k = 0; k < o->n_by; ++k) {
    by[k] = n;
    cols[n++] = (busca_column_spec){o->by[k], "--by", 0};
  }
  long trial = -1;
  if (req->trial) {
    trial = (long)n;
    cols[n++] = (busca_column_spec){req->trial, "--trial-column",
                                    req->trial_required ? 0u : (unsigned)BUSCA_COLUMN_OPTIONAL};
  }
  *table = cli_table_load(command, o, cols, n, rc);
  if (!*table) return 0;
  *rc = 1;
  busca_series_def def = {.x = 0,
                          .y = 1,
                          .by = by,
                          .n_by = (size_t)o->n_by,
                          .trial = trial,
                          .raw = req->raw,
                          .x_range = req->x_range,
                          .x_min = req->x_min,
                          .x_max = req->x_max};
  busca_diag d;
  if (busca_table_rows(*table) == 0) cli_table_report_empty(command, o, *table, req->x, req->y);
  else if (busca_series_build(*table, &def, set, &d) != BUSCA_OK) cli_error(command, "%s", d.message);
  else return 1;
  busca_table_destroy(*table);
  *table = NULL;
  return 0;
}

void cli_table_put_by_names(FILE *fp, const cli_table_opts *o) {
  for (int k = 0; k < o->n_by; ++k) {
    busca_csv_put_text(fp, o->by[k]);
    fputc(',', fp);
  }
}

void cli_table_put_keys(FILE *fp, const cli_table_opts *o, const busca_series *s) {
  for (int k = 0; k < o->n_by; ++k) {
    busca_csv_put_text(fp, s->keys[k]);
    fputc(',', fp);
  }
}

void cli_table_put_exact(FILE *fp, double v) {
  char buf[BUSCA_CSV_DOUBLE_MAX];
  if (isnan(v)) return; /* a missing value: empty field */
  busca_csv_format_double(v, buf);
  fputs(buf, fp);
}

void cli_table_print_help(void) {
  printf(
      "  --by COLUMN        one series (group) per distinct value; repeat for one\n"
      "                     per combination (up to %d)\n"
      "  --where COL=VALUE  keep only rows with COL equal to VALUE; numbers match\n"
      "                     when within 1e-5 relative (six significant digits are\n"
      "                     enough) and may be written 10^E (--where alpha=10^-1.9);\n"
      "                     repeat: the same column again means either value,\n"
      "                     different columns must all match\n"
      "  --separator S      field separator of the inputs: auto (the default: ','\n"
      "                     or ';', whichever comes first on each file's header\n"
      "                     line; SUMO's xml2csv.py writes ';'), one character, or tab\n",
      CLI_MAX_BY);
}
