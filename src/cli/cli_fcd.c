/* cli_fcd.c - `busca fcd`: flow, mean speeds by type, a time series and a
 * space-time diagram from an FCD file (a CA run's or a SUMO run's) on a
 * busca ring, as one tidy CSV row. Every output goes through busca_atomic
 * and is committed only when the whole file was read without error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_fcd_read.h"
#include "busca_number.h"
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
      "geometry: lanes e<edge>_<index>) and writes one CSV row: flow, flow per\n"
      "lane and mean speeds by type (\"bus\", anything else is a car), in the CA's\n"
      "units (cells/step, 5.5 m cells, 1.65 s steps) and in m/s and veh/h.\n"
      "\n"
      "The window is the timesteps with from < time <= to (seconds): a timestep's\n"
      "speeds are the motion of the step ending at it, so the measurement window\n"
      "of `busca run --transient A --steps B --fcd F` is --from 1.65*A (its\n"
      "timestep 0 is the initial state, not a step).\n"
      "\n"
      "  --cells L              ring length in cells (the FCD does not record it)\n"
      "  --lanes N              lanes, 1..4\n"
      "  --edges E              edges of the ring (default as busca net: min(64,\n"
      "                         max(3, L/4)))\n"
      "  --from S               window start in seconds, exclusive (default: none)\n"
      "  --to S                 window end in seconds, inclusive (default: none)\n"
      "  -o FILE                result CSV (default stdout)\n"
      "  --timeseries FILE      per timestep: time,vehicles,buses,cars,density,flow,\n"
      "                         flow_lane1..4,speed,speed_bus,speed_car,speed_ms,\n"
      "                         load_bus\n"
      "  --no-geometry-check    accept x,y that are not on the ring's geometry (by\n"
      "                         default a record more than 0.5 m off is an error:\n"
      "                         it means a wrong --cells, --lanes or --edges)\n"
      "  -h, --help             this help\n");
  cli_spacetime_usage("the window (no passengers: FCD has none; at most 1 GiB of\n"
                      "                         lanes x cells x timesteps)");
  printf(
      "\n"
      "columns: file,cells,lanes,edges,from,to,timesteps,first_time,last_time,dt,\n"
      "records,vehicles,buses,cars,density,flow,flow_lane1..4,flow_veh_h_lane,\n"
      "speed,speed_bus,speed_car,speed_ms,speed_bus_ms,speed_car_ms,load_bus (empty =\n"
      "none); load_bus is the mean passengers on board per bus record, from the\n"
      "records' personNumber (written by busca run --fcd and busca sumo --fcd)\n");
  cli_print_exit_status(stdout);
}

typedef struct fcd_opts {
  const char *file, *out, *timeseries;
  cli_spacetime spacetime;
  busca_net_def net;
  int have_cells, have_lanes, no_geometry;
  double from, to;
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
    if (!parse_seconds("--from", v, &o->from)) return -1;
  } else if ((v = cli_option(CMD, argc, argv, i, "--to", &bad))) {
    if (!parse_seconds("--to", v, &o->to)) return -1;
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
  o->from = -INFINITY;
  o->to = INFINITY;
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
  if (!(o->from < o->to)) {
    cli_error(CMD, "bad window: --to %g is not after --from %g", o->to, o->from);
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
  fputs("file,cells,lanes,edges,from,to,timesteps,first_time,last_time,dt,records,vehicles,"
        "buses,cars,density,flow,flow_lane1,flow_lane2,flow_lane3,flow_lane4,"
        "flow_veh_h_lane,speed,speed_bus,speed_car,speed_ms,speed_bus_ms,speed_car_ms,"
        "load_bus\n",
        fp);
  busca_csv_put_text(fp, o->file);
  put_int(fp, o->net.cells);
  put_int(fp, o->net.lanes);
  put_int(fp, busca_net_edge_count(&o->net));
  put_double(fp, o->from);
  put_double(fp, o->to);
  put_int(fp, r->timesteps);
  put_double(fp, r->first_time);
  put_double(fp, r->last_time);
  put_double(fp, r->dt);
  put_int(fp, r->records);
  put_int(fp, r->vehicles);
  put_int(fp, r->buses);
  put_int(fp, r->cars);
  put_double(fp, r->density);
  put_double(fp, r->flow);
  for (int k = 0; k < BUSCA_MAX_LANES; ++k) put_double(fp, r->flow_lane[k]);
  put_double(fp, r->flow_veh_h_lane);
  put_double(fp, r->speed);
  put_double(fp, r->speed_bus);
  put_double(fp, r->speed_car);
  put_double(fp, r->speed_ms);
  put_double(fp, r->speed_bus_ms);
  put_double(fp, r->speed_car_ms);
  put_double(fp, r->load_bus);
  fputc('\n', fp);
}

/* Time series rows, written as the timesteps are read. */
static busca_status timeseries_row(void *user, const busca_fcd_timestep *ts, busca_diag *diag) {
  busca_atomic *a = user;
  FILE *fp = busca_atomic_file(a);
  char buf[BUSCA_CSV_DOUBLE_MAX];
  busca_csv_format_double(ts->time, buf);
  fputs(buf, fp);
  put_int(fp, ts->vehicles);
  put_int(fp, ts->buses);
  put_int(fp, ts->cars);
  put_double(fp, ts->density);
  put_double(fp, ts->flow);
  for (int k = 0; k < BUSCA_MAX_LANES; ++k) put_double(fp, ts->flow_lane[k]);
  put_double(fp, ts->speed);
  put_double(fp, ts->speed_bus);
  put_double(fp, ts->speed_car);
  put_double(fp, ts->speed_ms);
  put_double(fp, ts->load_bus);
  if (fputc('\n', fp) == EOF)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write the time series '%s': %s",
                          busca_atomic_path(a),
                          strerror(busca_atomic_errno(a) ? busca_atomic_errno(a) : EIO));
  return BUSCA_OK;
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
  busca_atomic *ts = NULL;
  if (o->timeseries) {
    ts = busca_atomic_open(o->timeseries, diag);
    if (!ts) {
      busca_atomic_abort(out);
      return diag->status;
    }
    fputs("time,vehicles,buses,cars,density,flow,flow_lane1,flow_lane2,flow_lane3,"
          "flow_lane4,speed,speed_bus,speed_car,speed_ms,load_bus\n",
          busca_atomic_file(ts));
  }
  cli_progress progress;
  cli_progress_init(&progress);
  busca_spacetime *st = NULL;
  busca_fcd_opts fo = busca_fcd_opts_default();
  fo.from = o->from;
  fo.to = o->to;
  fo.check_geometry = !o->no_geometry;
  fo.progress = show_progress;
  fo.progress_user = &progress;
  if (ts) {
    fo.on_timestep = timeseries_row;
    fo.timestep_user = ts;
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
  if (s == BUSCA_OK && ts) s = busca_atomic_commit(ts, diag);
  else busca_atomic_abort(ts);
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
