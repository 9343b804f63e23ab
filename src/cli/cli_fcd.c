/* cli_fcd.c - `busca fcd`: flow, mean speeds by type, a time series and a
 * space-time diagram from an FCD file (a CA run's or a SUMO run's) on a
 * busca ring, as one tidy CSV row. Every output goes through busca_atomic
 * and is committed only when the whole file was read without error. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_fcd_read.h"
#include "busca_number.h"
#include "busca_outputs.h"
#include "cli.h"
#include "cli_spacetime.h"

static const char *const CMD = "fcd";

/* Largest space-time diagram kept in memory (one byte per lane x cell x
 * timestep); a longer window is an error asking to narrow it. */
#define SPACETIME_MAX_BYTES ((int64_t)1 << 30)

static void usage(void) {
  printf(
      "usage: busca fcd FILE --cells L --lanes N [OPTIONS]\n"
      "\n"
      "Reads an FCD file (SUMO's --fcd-output schema, as `busca run --fcd` and\n"
      "`sumo --fcd-output` write it; \"-\" = standard input; plain XML, streamed,\n"
      "any size) of vehicles on the busca ring of L cells and N lanes (`busca net`\n"
      "geometry: lanes e<edge>_<index>) and writes one CSV row: the window, then\n"
      "the observables of busca run's result table, measured the same way (each\n"
      "CA step of 1.65 s is one record: the FCD's timesteps in it averaged), in\n"
      "the CA's units (cells/step, 5.5 m cells, 1.65 s steps) and in m/s and veh/h.\n"
      "An FCD has no passengers or capacity: boarded, waits, spawned,\n"
      "still_waiting, full_buses, t_cap and the headways are empty; load_bus comes\n"
      "from the buses' personNumber, lane_changes from each id's lane from one\n"
      "timestep to the next.\n"
      "\n"
      "The window counts CA steps, as every busca command: step k is the time\n"
      "(1.65 (k-1), 1.65 k] s, i.e. timestep k of a CA file (a timestep's speeds\n"
      "are the motion of the step ending at it; timestep 0, the initial state, is\n"
      "no step). `busca run --transient A --steps B --fcd F` is measured by\n"
      "`busca fcd F --from A+1` (its steps A+1 .. A+B).\n"
      "\n"
      "  --cells L              ring length in cells (the FCD does not record it)\n"
      "  --lanes N              lanes, 1..4\n"
      "  --edges E              edges of the ring (default as busca net: min(64,\n"
      "                         max(3, L/4)))\n"
      "  --from S               first CA step of the window, inclusive (default 1;\n"
      "                         0 includes timestep 0, the initial state: no motion)\n"
      "  --to S                 last CA step of the window, inclusive (default: the end)\n"
      "  --from-time T          and only timesteps after T seconds (exclusive)\n"
      "  --to-time T            and only timesteps up to T seconds (inclusive)\n"
      "  --model NAME           the model column (default fcd; e.g. ca, Krauss, IDM)\n"
      "  -o FILE                result CSV (default stdout)\n"
      "  --timeseries FILE      per CA step: model,step,time and the observables over\n"
      "                         that step (the columns of busca run --timeseries)\n"
      "  --no-geometry-check    accept x,y that are not on the ring's geometry (by\n"
      "                         default a record more than 0.5 m off is an error:\n"
      "                         it means a wrong --cells, --lanes or --edges)\n"
      "  -h, --help             this help\n");
  cli_spacetime_usage("the window (no passengers: FCD has none; at most 1 GiB of\n"
                      "                         lanes x cells x timesteps)");
  printf(
      "\n"
      "columns: model,file,cells,lanes,edges,from,to,from_time,to_time,steps,\n"
      "timesteps,first_time,last_time,dt,records, then the observables (empty =\n"
      "none or unknown)\n");
  cli_print_exit_status(stdout);
}

typedef struct fcd_opts {
  const char *file, *out, *timeseries, *model;
  cli_spacetime spacetime;
  busca_net_def net;
  int have_cells, have_lanes, no_geometry;
  int64_t from, to;           /* CA steps; to -1 = the end */
  double from_time, to_time;  /* s */
} fcd_opts;

/* Parses a finite number of seconds for `name`; reports and returns 0 on error. */
static int parse_seconds(const char *name, const char *text, double *out) {
  double v;
  if (!busca_number_parse(text, &v)) {
    cli_error(CMD, "bad %s '%s': allowed is a time in seconds (a finite number)", name, text);
    return 0;
  }
  *out = v;
  return 1;
}

/* One option at argv[*i]: 1 consumed, 0 unknown, -1 error reported. */
static int parse_option(int argc, char **argv, int *i, fcd_opts *o) {
  int bad = 0, r;
  const char *v;
  int64_t n;
  if ((v = cli_option(CMD, argc, argv, i, "--cells", &bad))) {
    if (!cli_integer(CMD, "--cells", v, 3, 100000000, &n)) return -1;
    o->net.cells = (int)n;
    o->have_cells = 1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--lanes", &bad))) {
    if (!cli_integer(CMD, "--lanes", v, 1, BUSCA_MAX_LANES, &n)) return -1;
    o->net.lanes = (int)n;
    o->have_lanes = 1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--edges", &bad))) {
    if (!cli_integer(CMD, "--edges", v, 3, 100000000, &n)) return -1;
    o->net.edges = (int)n;
  } else if ((v = cli_option(CMD, argc, argv, i, "--from", &bad))) {
    if (!cli_integer(CMD, "--from", v, 0, INT64_MAX, &o->from)) return -1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--to", &bad))) {
    if (!cli_integer(CMD, "--to", v, 1, INT64_MAX, &o->to)) return -1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--from-time", &bad))) {
    if (!parse_seconds("--from-time", v, &o->from_time)) return -1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--to-time", &bad))) {
    if (!parse_seconds("--to-time", v, &o->to_time)) return -1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--model", &bad))) {
    if (!v[0] || strpbrk(v, ",\"\r\n")) {
      cli_error(CMD, "bad --model '%s': allowed is a name without commas or quotes", v);
      return -1;
    }
    o->model = v;
  } else if ((v = cli_option(CMD, argc, argv, i, "-o", &bad))) {
    o->out = v;
  } else if ((v = cli_option(CMD, argc, argv, i, "--timeseries", &bad))) {
    o->timeseries = v;
  } else if ((r = cli_spacetime_option(CMD, argc, argv, i, &o->spacetime)) != 0) {
    return r;
  } else if (!strcmp(argv[*i], "--no-geometry-check")) {
    o->no_geometry = 1;
  } else {
    return bad ? -1 : 0;
  }
  return bad ? -1 : 1;
}

/* 0 = ok, 2 = usage error, -1 = help printed. */
static int parse(int argc, char **argv, fcd_opts *o) {
  memset(o, 0, sizeof *o);
  cli_spacetime_init(&o->spacetime);
  o->net = busca_net_def_default();
  o->net.cell_length = 5.5;
  o->from = 1;
  o->to = -1;
  o->from_time = -INFINITY;
  o->to_time = INFINITY;
  o->model = "fcd";
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
  }
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-' && argv[i][1] != '\0') {
      int r = parse_option(argc, argv, &i, o);
      if (r < 0) return 2;
      if (r == 0) {
        cli_unknown_option(CMD, argv[i]);
        return 2;
      }
    } else if (o->file) {
      cli_error(CMD, "more than one FCD file ('%s' and '%s')", o->file, argv[i]);
      return 2;
    } else {
      o->file = argv[i];
    }
  }
  if (!o->file) {
    cli_error(CMD, "no FCD file: give FILE (or - for standard input)");
    return 2;
  }
  if (!o->have_cells || !o->have_lanes) {
    cli_error(CMD, "give %s: the ring's size is not in an FCD file (busca net's --cells and "
              "--lanes)", !o->have_cells ? "--cells L" : "--lanes N");
    return 2;
  }
  if (o->net.edges > o->net.cells) {
    cli_error(CMD, "bad --edges %d: allowed is 3..%d (at most one edge per cell)", o->net.edges,
              o->net.cells);
    return 2;
  }
  if (o->to >= 0 && o->to < o->from) {
    cli_error(CMD, "bad step window: --to %lld is before --from %lld", (long long)o->to,
              (long long)o->from);
    return 2;
  }
  if (!(o->from_time < o->to_time)) {
    cli_error(CMD, "bad time window: --to-time %g is not after --from-time %g", o->to_time,
              o->from_time);
    return 2;
  }
  return cli_spacetime_check(CMD, &o->spacetime) ? 0 : 2;
}

/* CSV fields ---------------------------------------------------------------- */

static void put_double(FILE *fp, double x) {
  char buf[BUSCA_CSV_DOUBLE_MAX];
  fputc(',', fp);
  if (isnan(x) || isinf(x)) return; /* missing (or unbounded window): empty */
  busca_csv_format_double(x, buf);
  fputs(buf, fp);
}

static void put_int(FILE *fp, int64_t x) { fprintf(fp, ",%lld", (long long)x); }

static void write_result(FILE *fp, const fcd_opts *o, const busca_fcd_result *r) {
  char obs[4096];
  busca_csv_obs_header_format(obs, sizeof obs);
  fprintf(fp, "model,file,cells,lanes,edges,from,to,from_time,to_time,steps,timesteps,"
              "first_time,last_time,dt,records,%s\n", obs);
  busca_csv_put_text(fp, o->model);
  fputc(',', fp);
  busca_csv_put_text(fp, o->file);
  put_int(fp, o->net.cells);
  put_int(fp, o->net.lanes);
  put_int(fp, busca_net_edge_count(&o->net));
  put_int(fp, o->from);
  if (o->to >= 0) put_int(fp, o->to);
  else fputc(',', fp);
  put_double(fp, o->from_time);
  put_double(fp, o->to_time);
  put_int(fp, r->steps);
  put_int(fp, r->timesteps);
  put_double(fp, r->first_time);
  put_double(fp, r->last_time);
  put_double(fp, r->dt);
  put_int(fp, r->records);
  busca_csv_obs_row_format(&r->obs, o->net.lanes, obs, sizeof obs);
  fprintf(fp, ",%s\n", obs);
}

/* Time series rows, written as the CA steps are read. */
static busca_status timeseries_row(void *user, const busca_step_record *r, busca_diag *diag) {
  return busca_series_writer_add(user, r, diag);
}

/* Progress on a terminal: megabytes read of the input's size. */
static void show_progress(void *user, int64_t bytes, int64_t size) {
  cli_progress *p = user;
  double mb = (double)bytes / 1e6;
  cli_progress_update(p, "busca fcd: MB read", mb, size > 0 ? (double)size / 1e6 : mb);
}

/* Reads the file and writes the outputs; all or nothing. */
static busca_status run(const fcd_opts *o, busca_diag *diag) {
  busca_atomic *out = busca_atomic_open(o->out ? o->out : "-", diag);
  if (!out) return diag->status;
  busca_series_writer *ts = NULL;
  if (o->timeseries) {
    ts = busca_series_writer_open(o->timeseries, o->model, o->net.cells, o->net.lanes, 0, -1,
                                  diag);
    if (!ts) {
      busca_atomic_abort(out);
      return diag->status;
    }
  }
  cli_progress progress;
  cli_progress_init(&progress);
  busca_spacetime *st = NULL;
  busca_fcd_opts fo = busca_fcd_opts_default();
  fo.from_step = o->from;
  fo.to_step = o->to >= 0 ? o->to : INT64_MAX;
  fo.from_time = o->from_time;
  fo.to_time = o->to_time;
  fo.check_geometry = !o->no_geometry;
  fo.progress = show_progress;
  fo.progress_user = &progress;
  if (ts) {
    fo.on_record = timeseries_row;
    fo.record_user = ts;
  }
  if (o->spacetime.path) {
    fo.spacetime_out = &st;
    fo.spacetime_max_bytes = SPACETIME_MAX_BYTES;
  }
  busca_fcd_result res;
  busca_status s = busca_fcd_analyse(o->file, &o->net, &fo, &res, diag);
  cli_progress_done(&progress);
  /* the PNG first: it is the output most likely to fail, and a file (not
   * a device, FIFO or stdout; through a link, its target) can be removed
   * again if a commit after it fails */
  char png[4096] = "";
  if (s == BUSCA_OK && st) {
    cli_spacetime sp = o->spacetime;
    if (res.dt > 0) sp.def.row_seconds = res.dt;
    char title[256];
    snprintf(title, sizeof title, "FCD %s: L = %d, N = %d",
             strcmp(o->file, "-") ? o->file : "(stdin)", o->net.cells, o->net.lanes);
    s = cli_spacetime_write(&sp, st, title, 0, diag);
    if (s == BUSCA_OK && !busca_atomic_is_direct(o->spacetime.path) &&
        busca_atomic_resolve(o->spacetime.path, png, sizeof png, NULL) != BUSCA_OK)
      png[0] = '\0';
  }
  busca_spacetime_destroy(st);
  if (s == BUSCA_OK) write_result(busca_atomic_file(out), o, &res);
  if (s == BUSCA_OK && ts) s = busca_series_writer_finish(ts, diag);
  else busca_series_writer_abort(ts);
  if (s == BUSCA_OK) s = busca_atomic_commit(out, diag);
  else busca_atomic_abort(out);
  if (s != BUSCA_OK && png[0]) remove(png);
  return s;
}

/* Fails early on an output that cannot be created (before a long read),
 * without opening it (a FIFO's reader would see an early end). */
static int output_writable(const char *path, busca_diag *diag) {
  return !path || busca_atomic_check(path, diag) == BUSCA_OK;
}

int cli_fcd_main(int argc, char **argv) {
  fcd_opts o;
  int r = parse(argc, argv, &o);
  if (r < 0) {
    usage();
    return 0;
  }
  if (r) return r;
  int to_stdout = !o.out || !strcmp(o.out, "-");
  to_stdout += o.timeseries && !strcmp(o.timeseries, "-");
  to_stdout += o.spacetime.path && !strcmp(o.spacetime.path, "-");
  if (to_stdout > 1) {
    cli_error(CMD, "more than one output on standard output: give -o FILE, or the "
              "--timeseries/--spacetime files");
    return 2;
  }
  busca_diag diag;
  busca_diag_clear(&diag);
  if (!output_writable(o.spacetime.path, &diag)) {
    cli_error(CMD, "%s", diag.message);
    return 1;
  }
  busca_status s = run(&o, &diag);
  if (s != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(s));
    return 1;
  }
  return 0;
}
