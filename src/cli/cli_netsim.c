/* cli_netsim.c - `busca sumo -c SCENARIO.sumocfg` (or --net/--routes/
 * --additional): the CA's passenger and pickup rules in the user's own
 * SUMO scenario (busca_netsim.h), one result row per realisation in the
 * columns of `busca run` (parameters that the scenario sets instead, such
 * as cells or density, left empty) followed by the scenario's own columns,
 * and a per-stop table.
 *
 * Realisations run one after another, one SUMO session each (trial k on
 * the streams (seed, k)); outputs are written atomically when all are done
 * (an interrupted or failed run leaves none). `busca sumo` hands its
 * arguments here when they hold -c or --net. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#ifdef BUSCA_HAVE_SUMO

#include "busca_atomic.h"
#include "busca_cosim.h"
#include "busca_csv.h"
#include "busca_netsim.h"
#include "busca_sumo.h"
#include "busca_sumocfg.h"

static const char *const CMD = "sumo";

enum { EXIT_USAGE = 2, EXIT_RUN = 1, MAX_LIST = 64 };

/* The parameter-table keys that apply to a scenario of the user's. */
static const char *const used_keys[] = {"alpha", "a_dec",     "capacity", "dwell",
                                        "transient", "steps", "trials",   "seed"};

static void usage(void) {
  printf(
      "usage: busca sumo -c SCENARIO.sumocfg [OPTIONS]\n"
      "       busca sumo --net NET.net.xml [--routes R1,R2] [--additional A1,A2] [OPTIONS]\n"
      "\n"
      "Runs the CA's passenger and pickup rules in your own SUMO scenario: SUMO moves\n"
      "the vehicles as the scenario says (departures, routes, signals, arrivals); busca\n"
      "adds passengers at the scenario's <busStop>s and makes its buses (vehicles of\n"
      "vClass bus) pick them up by the ring's rules: the first bus to come serves a\n"
      "stop, a bus below capacity stops if it can brake at most a_dec, else passes,\n"
      "and stands T_wait CA steps (1.65 s each) per boarding. Writes one row per\n"
      "realisation: the columns of `busca run` (cells, density, ... empty: the\n"
      "scenario sets them), then scenario, sidewalk, waiting, rates, places, passed,\n"
      "stop_events, dwell_mean, teleports, collisions, buses_departed, buses_arrived.\n"
      "Steps, transient and waits are CA steps; arrivals at route ends are normal.\n"
      "\n"
      "passengers and pickup:\n"
      "  --alpha P              arrival probability per stop and 1.65 s (default 0.01)\n"
      "  --arrivals-per-hour R  the same as a rate per stop and hour (alpha = R 1.65/3600)\n"
      "  --rates FILE.csv       per-stop rates: header stop,rate (per hour) or stop,alpha;\n"
      "                         stops not listed use --alpha / --arrivals-per-hour\n"
      "  --capacity C           passengers per bus (default inf)\n"
      "  --dwell T              CA steps a bus stands per boarding (default 1)\n"
      "  --a-dec A              the most a bus brakes for a stop, cells/step^2 (default 2)\n"
      "  --transient N, --steps N, --trials N, --seed N   as for busca run\n"
      "  --sidewalk stops|lanes passengers wait at the <busStop>s (default), or on 5.5 m\n"
      "                         cells along the kerb lane of every bus route (d = 1)\n"
      "  --waiting queue|cell   at a busStop: a queue, one boarding per T_wait (default),\n"
      "                         or the CA's cell (one passenger, none while a vehicle\n"
      "                         stands beside; lane cells are always cells)\n"
      "  --replace-stops        remove the buses' own <stop>s at busStops (default: kept,\n"
      "                         and buses board there too)\n"
      "  --bus-types T1,T2      buses are vehicles of these types (default: vClass bus)\n"
      "  --lines L1,L2          buses are the vehicles of these lines (of --bus-types if\n"
      "                         given, else of any type); stops no chosen bus passes stay\n"
      "                         empty\n"
      "  --headway-stop ID      the row's headway columns at this stop (default: the first\n"
      "                         stop in natural id order; with --sidewalk lanes a cell\n"
      "                         LANE@POS as in --stops)\n"
      "  --bus-lane-changes yes|no, --car-lane-changes yes|no\n"
      "                         no: lane-change mode 0 (the CA's buses never change lanes;\n"
      "                         default yes: as the scenario)\n"
      "\n");
  printf(
      "SUMO side:\n"
      "  --step-length S        override the scenario's step (1.65 s if it sets none); it\n"
      "                         must divide 1.65 s into whole milliseconds (1.65, 0.825,\n"
      "                         0.55, 0.33, 0.165, 0.15, 0.11, 0.05, ...)\n"
      "  --sigma X              set every vehicle type's sigma (default: the vTypes' own)\n"
      "  --gui, --quit-on-end   watch in sumo-gui (see busca sumo --help)\n"
      "\n"
      "outputs:\n"
      "  -o FILE                result rows (default stdout)\n"
      "  --stops FILE.csv       per-stop table: point,trial,stop,lane,pos,alpha,line,seq,\n"
      "                         spawned,boarded,still_waiting,passed,wait_mean,wait_median,\n"
      "                         wait_q1,wait_q3,wait_max,bus_passings,headways,headway_mean,\n"
      "                         headway_cv,stop_events,dwell_mean\n"
      "  --fcd FILE             SUMO's --fcd-output of realisation 0 (buses with\n"
      "                         personNumber, their passengers on board)\n"
      "  --keep-files DIR       DIR/scenario.sumocfg: realisation 0's SUMO run for plain\n"
      "                         sumo / sumo-gui (without busca's passengers and stops)\n"
      "  -h, --help             this help\n"
      "\n"
      "Outputs appear whole when every realisation is done (a file is replaced by a\n"
      "rename, links are followed, devices and FIFOs are written directly); a failed\n"
      "or interrupted run writes none.\n"
      "Exit status: 0 done, 1 run-time failure (a bad scenario, SUMO error, I/O), 2 bad\n"
      "command line, 130/143 interrupted (SIGINT/SIGTERM).\n");
}

typedef struct netsim_opts {
  const char *config, *net, *routes, *additional, *out, *stops, *fcd, *keep, *rates_file;
  const char *headway_stop, *bus_types, *lines;
  busca_params params; /* the used keys; the rest stays unset */
  int alpha_set, per_hour_set;
  double per_hour;
  int sidewalk, waiting, waiting_set, replace_stops, bus_lc, car_lc, gui, quit_on_end;
  double step_length, sigma;
  char *type_list[MAX_LIST], *line_list[MAX_LIST];
  size_t n_types, n_lines;
  busca_netsim_rate *rates;
  size_t n_rates;
  char **rate_names;
} netsim_opts;

int cli_netsim_wanted(int argc, char **argv) {
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-c") || !strcmp(argv[i], "--net") || !strncmp(argv[i], "--net=", 6))
      return 1;
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return 0;
  }
  return 0;
}

static int parse_number(const char *name, const char *text, double *out) {
  return cli_number(CMD, name, text, out);
}

static int parse_choice(const char *name, const char *text, const char *a, const char *b,
                        int *out) {
  if (!strcmp(text, a)) *out = 0;
  else if (!strcmp(text, b)) *out = 1;
  else {
    cli_error(CMD, "bad value '%s' for %s: allowed are %s and %s", text, name, a, b);
    return 0;
  }
  return 1;
}

/* Splits a comma list into list (strings owned by the caller's argv copy). */
static int split_list(const char *name, const char *text, char **list, size_t *n) {
  char *copy = strdup(text);
  if (!copy) return 0;
  *n = 0;
  for (char *tok = strtok(copy, ","); tok; tok = strtok(NULL, ",")) {
    if (*n == MAX_LIST) {
      cli_error(CMD, "%s: more than %d names", name, MAX_LIST);
      free(copy);
      return 0;
    }
    list[(*n)++] = strdup(tok);
  }
  free(copy);
  if (*n == 0) cli_error(CMD, "%s needs at least one name", name);
  return *n > 0;
}

/* A parameter-table flag: only the used keys apply with a scenario. */
static int param_flag(int argc, char **argv, int *i, netsim_opts *o) {
  char name[64];
  size_t len = strcspn(argv[*i], "=");
  if (len >= sizeof name) return 0;
  memcpy(name, argv[*i], len);
  name[len] = '\0';
  const busca_param_info *info = busca_params_find(name);
  if (!info || strcmp(name, info->flag) != 0) return 0;
  /* --step-length and --sigma are this command's own options */
  if (!strcmp(info->key, "step_length") || !strcmp(info->key, "sigma")) return 0;
  int used = 0;
  for (size_t k = 0; k < sizeof used_keys / sizeof used_keys[0]; ++k)
    used |= !strcmp(used_keys[k], info->key);
  if (!used) {
    cli_error(CMD, "%s does not apply with -c / --net: the scenario sets the network and its "
                   "vehicles (allowed are --alpha, --arrivals-per-hour, --capacity, --dwell, "
                   "--a-dec, --transient, --steps, --trials, --seed)",
              info->flag);
    return -1;
  }
  if (!strcmp(info->key, "alpha")) o->alpha_set = 1;
  return cli_param_flag(CMD, argc, argv, i, &o->params);
}

static const char *const value_opts[] = {
    "-c",         "--net",          "--routes",      "--additional", "-o",
    "--stops",    "--fcd",          "--keep-files",  "--rates",      "--headway-stop",
    "--bus-types", "--lines"};

/* 1 taken, 0 not ours, -1 error reported. */
static int parse_value_option(int argc, char **argv, int *i, netsim_opts *o) {
  const char **dest[] = {&o->config, &o->net,   &o->routes,     &o->additional,
                         &o->out,    &o->stops, &o->fcd,        &o->keep,
                         &o->rates_file, &o->headway_stop, &o->bus_types, &o->lines};
  for (size_t k = 0; k < sizeof value_opts / sizeof value_opts[0]; ++k) {
    int bad = 0;
    const char *v = cli_option(CMD, argc, argv, i, value_opts[k], &bad);
    if (bad) return -1;
    if (v) {
      *dest[k] = v;
      return 1;
    }
  }
  return 0;
}

static int parse_other(int argc, char **argv, int *i, netsim_opts *o) {
  static const char *const names[] = {"--arrivals-per-hour", "--sidewalk", "--waiting",
                                      "--bus-lane-changes",  "--car-lane-changes",
                                      "--step-length",       "--sigma"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
    int bad = 0;
    const char *v = cli_option(CMD, argc, argv, i, names[k], &bad);
    if (bad) return -1;
    if (!v) continue;
    int ok = 1, no = 0;
    switch (k) {
    case 0: ok = parse_number(names[k], v, &o->per_hour), o->per_hour_set = 1; break;
    case 1: ok = parse_choice(names[k], v, "stops", "lanes", &o->sidewalk); break;
    case 2: ok = parse_choice(names[k], v, "queue", "cell", &o->waiting), o->waiting_set = 1; break;
    case 3: ok = parse_choice(names[k], v, "yes", "no", &no), o->bus_lc = !no; break;
    case 4: ok = parse_choice(names[k], v, "yes", "no", &no), o->car_lc = !no; break;
    case 5: ok = parse_number(names[k], v, &o->step_length); break;
    default: ok = parse_number(names[k], v, &o->sigma); break;
    }
    return ok ? 1 : -1;
  }
  if (!strcmp(argv[*i], "--replace-stops")) return o->replace_stops = 1;
  if (!strcmp(argv[*i], "--gui")) return o->gui = 1;
  if (!strcmp(argv[*i], "--quit-on-end")) return o->quit_on_end = 1;
  return 0;
}

/* ---- per-stop rates ---------------------------------------------------------------- */

/* --rates FILE: header stop,rate (per hour) or stop,alpha (per 1.65 s). */
static int read_rates(netsim_opts *o) {
  busca_diag diag;
  busca_csv_reader *r = busca_csv_reader_open(o->rates_file, &diag);
  if (!r) {
    cli_error(CMD, "--rates: %s", diag.message);
    return 0;
  }
  int eof = 0, per_hour = 0, ok = 1;
  if (busca_csv_reader_next(r, &eof, &diag) != BUSCA_OK || eof ||
      busca_csv_reader_field_count(r) != 2 || strcmp(busca_csv_reader_field(r, 0), "stop") ||
      (strcmp(busca_csv_reader_field(r, 1), "rate") &&
       strcmp(busca_csv_reader_field(r, 1), "alpha"))) {
    cli_error(CMD, "%s: the header must be stop,rate (passengers per hour) or stop,alpha "
                   "(per 1.65 s)", o->rates_file);
    busca_csv_reader_close(r);
    return 0;
  }
  per_hour = !strcmp(busca_csv_reader_field(r, 1), "rate");
  while (ok && busca_csv_reader_next(r, &eof, &diag) == BUSCA_OK && !eof) {
    int line = busca_csv_reader_line(r);
    char *end;
    const char *stop = busca_csv_reader_field(r, 0);
    const char *text = busca_csv_reader_field_count(r) == 2 ? busca_csv_reader_field(r, 1) : "";
    double v = strtod(text, &end);
    if (end == text || *end || !(v >= 0)) {
      cli_error(CMD, "%s:%d: bad %s '%s' for stop %s: allowed is a number >= 0", o->rates_file,
                line, per_hour ? "rate" : "alpha", text, stop);
      ok = 0;
      break;
    }
    double alpha = per_hour ? v * BUSCA_STEP_SECONDS / 3600.0 : v;
    if (alpha > 1) {
      cli_error(CMD, "%s:%d: stop %s: %g per 1.65 s is more than one arrival per CA step "
                     "(at most %.0f per hour)", o->rates_file, line, stop, alpha,
                3600.0 / BUSCA_STEP_SECONDS);
      ok = 0;
      break;
    }
    busca_netsim_rate *g = realloc(o->rates, (o->n_rates + 1) * sizeof *g);
    char **names = realloc(o->rate_names, (o->n_rates + 1) * sizeof *names);
    if (g) o->rates = g;
    if (names) o->rate_names = names;
    if (!g || !names || !(names[o->n_rates] = strdup(stop))) {
      cli_error(CMD, "out of memory");
      ok = 0;
      break;
    }
    g[o->n_rates].place = names[o->n_rates];
    g[o->n_rates].alpha = alpha;
    o->n_rates++;
  }
  if (ok && diag.status != BUSCA_OK && !eof) {
    cli_error(CMD, "%s", diag.message);
    ok = 0;
  }
  busca_csv_reader_close(r);
  return ok;
}

/* ---- the command line ---------------------------------------------------------------- */

static int check_opts(netsim_opts *o) {
  if (!!o->config == !!o->net) {
    cli_error(CMD, o->config ? "-c and --net exclude each other: give one scenario"
                             : "--routes and --additional need --net (or give -c SCENARIO)");
    return 0;
  }
  if ((o->routes || o->additional) && o->config) {
    cli_error(CMD, "--routes and --additional go with --net; a .sumocfg names its own files");
    return 0;
  }
  if (o->alpha_set && o->per_hour_set) {
    cli_error(CMD, "--alpha and --arrivals-per-hour exclude each other: give one");
    return 0;
  }
  if (o->per_hour_set) {
    double a = o->per_hour * BUSCA_STEP_SECONDS / 3600.0;
    if (!(a >= 0 && a <= 1)) {
      cli_error(CMD, "bad value '%g' for --arrivals-per-hour: allowed is a rate in [0, %.0f] "
                     "(at most one arrival per 1.65 s)", o->per_hour, 3600.0 / BUSCA_STEP_SECONDS);
      return 0;
    }
    o->params.road.alpha = a;
  }
  if (isnan(o->params.road.alpha)) o->params.road.alpha = 0.01;
  busca_diag diag;
  if (o->step_length != 0 && busca_cosim_check_step_length(o->step_length, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  if (!isnan(o->sigma) && !(o->sigma >= 0 && o->sigma <= 1)) {
    cli_error(CMD, "bad value '%g' for --sigma: allowed is a number in [0, 1]", o->sigma);
    return 0;
  }
  if (o->sidewalk == BUSCA_NETSIM_LANES) {
    if (o->waiting_set && o->waiting != BUSCA_NETSIM_CELL) {
      cli_error(CMD, "--sidewalk lanes has cells of one passenger each: --waiting queue is for "
                     "busStops");
      return 0;
    }
    o->waiting = BUSCA_NETSIM_CELL;
  }
  if (o->quit_on_end && !o->gui) {
    cli_error(CMD, "--quit-on-end only applies with --gui");
    return 0;
  }
  if (o->bus_types && !split_list("--bus-types", o->bus_types, o->type_list, &o->n_types))
    return 0;
  if (o->lines && !split_list("--lines", o->lines, o->line_list, &o->n_lines)) return 0;
  return 1;
}

/* 0 ok, 2 usage error, -1 help printed. */
static int parse(int argc, char **argv, netsim_opts *o) {
  memset(o, 0, sizeof *o);
  o->params = busca_params_default();
  o->bus_lc = o->car_lc = 1;
  o->sigma = NAN;
#ifdef BUSCA_SUMO_GUI
  o->gui = 1;
#endif
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
    int r = param_flag(argc, argv, &i, o);
    if (r == 0) r = parse_value_option(argc, argv, &i, o);
    if (r == 0) r = parse_other(argc, argv, &i, o);
    if (r < 0) return EXIT_USAGE;
    if (r == 0) {
      if (argv[i][0] == '-')
        cli_unknown_option("sumo -c", argv[i]);
      else
        cli_error(CMD, "unexpected argument '%s': with -c or --net the scenario is SUMO's, "
                       "not a busca scenario file", argv[i]);
      return EXIT_USAGE;
    }
  }
  if (o->out && !strcmp(o->out, "-")) o->out = NULL;
  return check_opts(o) ? 0 : EXIT_USAGE;
}

static void opts_free(netsim_opts *o) {
  for (size_t i = 0; i < o->n_types; ++i) free(o->type_list[i]);
  for (size_t i = 0; i < o->n_lines; ++i) free(o->line_list[i]);
  for (size_t i = 0; i < o->n_rates; ++i) free(o->rate_names[i]);
  free(o->rates);
  free(o->rate_names);
}

/* ---- outputs ------------------------------------------------------------------------ */

static const char *const extra_columns =
    "scenario,sidewalk,waiting,rates,places,passed,stop_events,dwell_mean,teleports,collisions,"
    "buses_departed,buses_arrived";

static const char *const stop_columns =
    "point,trial,stop,lane,pos,alpha,line,seq,spawned,boarded,still_waiting,passed,wait_mean,"
    "wait_median,wait_q1,wait_q3,wait_max,bus_passings,headways,headway_mean,headway_cv,"
    "stop_events,dwell_mean";

static void put_double(FILE *fp, double x) {
  fputc(',', fp);
  if (isnan(x)) return;
  char b[BUSCA_CSV_DOUBLE_MAX];
  busca_csv_format_double(x, b);
  fputs(b, fp);
}

/* A measured value: at most 10 significant digits, as the result CSV's. */
static void put_measured(FILE *fp, double x) {
  fputc(',', fp);
  if (isnan(x)) return;
  char b[BUSCA_CSV_DOUBLE_MAX];
  busca_csv_format_measured(x, b);
  fputs(b, fp);
}

static void put_int(FILE *fp, int64_t v) { fprintf(fp, ",%lld", (long long)v); }

static void put_text(FILE *fp, const char *s) {
  fputc(',', fp);
  busca_csv_put_text(fp, s ? s : "");
}

static int write_header(FILE *fp) {
  char head[8192];
  busca_csv_header_format(head, sizeof head);
  return fprintf(fp, "%s,%s\n", head, extra_columns) > 0;
}

/* The parameter columns that apply (the rest empty), per table entry. */
static void unset_mask(const netsim_opts *o, unsigned char *unset, size_t n) {
  const busca_param_info *table = busca_params_table(&n);
  for (size_t k = 0; k < n; ++k) {
    unset[k] = 1;
    for (size_t j = 0; j < sizeof used_keys / sizeof used_keys[0]; ++j)
      if (!strcmp(table[k].key, used_keys[j])) unset[k] = 0;
    if (!strcmp(table[k].key, "alpha") && o->n_rates) unset[k] = 1;
  }
}

typedef struct run_info {
  const netsim_opts *o;
  const char *car_following, *scenario;
  FILE *rows, *stops;
  int64_t collisions;       /* vehicles in collisions, all realisations */
  int32_t first_collision;  /* the first realisation with some, -1 */
  double step_length;       /* SUMO's step of that realisation, s */
} run_info;

static int write_row(const run_info *ri, int32_t trial, double dt, const busca_observables *obs,
                     int lanes, const busca_netsim_totals *t) {
  const netsim_opts *o = ri->o;
  size_t n = 0;
  busca_params_table(&n);
  unsigned char unset[128];
  if (n > sizeof unset) return 0;
  unset_mask(o, unset, n);
  busca_params p = o->params;
  p.road.lanes = lanes > 0 ? lanes : 1;
  busca_csv_row row = {"sumo", ri->car_following, dt, 0, trial, &p, obs};
  char line[16384];
  if (busca_csv_row_format_unset(&row, unset, line, sizeof line) >= sizeof line) return 0;
  FILE *fp = ri->rows;
  fputs(line, fp);
  put_text(fp, ri->scenario);
  put_text(fp, o->sidewalk == BUSCA_NETSIM_LANES ? "lanes" : "stops");
  put_text(fp, o->waiting == BUSCA_NETSIM_CELL ? "cell" : "queue");
  put_text(fp, o->rates_file);
  put_int(fp, t->places);
  put_int(fp, t->passed);
  put_int(fp, t->stop_events);
  put_measured(fp, t->dwell_mean);
  put_int(fp, t->teleports);
  put_int(fp, t->collisions);
  put_int(fp, t->buses_departed);
  put_int(fp, t->buses_arrived);
  return fputc('\n', fp) != EOF;
}

static void write_stops(const run_info *ri, const busca_netsim *ns, int32_t trial) {
  FILE *fp = ri->stops;
  for (size_t i = 0; fp && i < busca_netsim_place_count(ns); ++i) {
    busca_netsim_place_stats s;
    busca_netsim_place_get(ns, i, &s);
    fprintf(fp, "0,%d", (int)trial);
    put_text(fp, s.id);
    put_text(fp, s.lane);
    put_double(fp, s.pos);
    put_double(fp, s.alpha);
    put_text(fp, s.line);
    if (s.seq >= 0) put_int(fp, s.seq);
    else fputc(',', fp);
    put_int(fp, s.spawned);
    put_int(fp, s.boarded);
    put_int(fp, s.still_waiting);
    put_int(fp, s.passed);
    put_measured(fp, s.wait_mean);
    put_measured(fp, s.wait_median);
    put_measured(fp, s.wait_q1);
    put_measured(fp, s.wait_q3);
    if (s.wait_max >= 0) put_int(fp, s.wait_max);
    else fputc(',', fp);
    put_int(fp, s.bus_passings);
    put_int(fp, s.headways);
    put_measured(fp, s.headway_mean);
    put_measured(fp, s.headway_cv);
    put_int(fp, s.stop_events);
    put_measured(fp, s.dwell_mean);
    fputc('\n', fp);
  }
}

/* ---- runs ------------------------------------------------------------------------------ */

static busca_netsim_def make_def(const netsim_opts *o, const busca_sumocfg *sc) {
  busca_netsim_def d = busca_netsim_def_default();
  d.scenario = sc;
  d.config = o->config;
  d.step_length = o->step_length;
  d.sigma = o->sigma;
  d.bus_types = (const char *const *)o->type_list;
  d.n_bus_types = o->n_types;
  d.lines = (const char *const *)o->line_list;
  d.n_lines = o->n_lines;
  d.sidewalk = o->sidewalk;
  d.waiting = o->waiting;
  d.replace_stops = o->replace_stops;
  d.bus_lane_changes = o->bus_lc;
  d.car_lane_changes = o->car_lc;
  d.alpha = o->params.road.alpha;
  d.rates = o->rates;
  d.n_rates = o->n_rates;
  d.capacity = o->params.road.capacity;
  d.dwell = o->params.road.dwell;
  d.a_dec = o->params.road.a_dec;
  d.transient = o->params.transient;
  d.steps = o->params.steps;
  d.seed = o->params.seed;
  d.headway_stop = o->headway_stop;
  d.program = o->gui ? "sumo-gui" : NULL;
  return d;
}

/* One realisation: its row (and stop rows) into the open outputs. */
static busca_status run_trial(run_info *ri, const busca_netsim_def *d0, int32_t trial,
                              const char *fcd_tmp, busca_diag *diag) {
  busca_netsim_def d = *d0;
  d.fcd_output = trial == 0 ? fcd_tmp : NULL;
  busca_netsim *ns = busca_netsim_create(&d, trial, diag);
  if (!ns) return diag->status ? diag->status : BUSCA_ERR_SUMO;
  busca_status st = BUSCA_OK;
  cli_progress prog;
  cli_progress_init(&prog);
  int64_t total = d.transient + d.steps;
  while (st == BUSCA_OK && busca_netsim_time(ns) < total) {
    if (cli_stop_signal) st = BUSCA_ERR_INTERRUPTED;
    if (st == BUSCA_OK) st = busca_netsim_step(ns, diag);
    if (st == BUSCA_OK && busca_netsim_time(ns) == total) st = busca_netsim_check_served(ns, diag);
    cli_progress_update(&prog, "busca sumo: CA steps", (double)busca_netsim_time(ns) +
                        (double)trial * (double)total, (double)total * ri->o->params.trials);
  }
  cli_progress_done(&prog);
  if (st == BUSCA_OK) {
    busca_observables obs;
    busca_netsim_totals t;
    int lanes = 1;
    busca_netsim_result(ns, &obs, &lanes);
    busca_netsim_totals_get(ns, &t);
    if (t.collisions > 0 && ri->first_collision < 0) {
      ri->first_collision = trial;
      ri->step_length = busca_netsim_step_length(ns);
    }
    ri->collisions += t.collisions;
    if (!write_row(ri, trial, busca_netsim_step_length(ns), &obs, lanes, &t))
      st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot format the result row");
    write_stops(ri, ns, trial);
  }
  busca_status close = busca_netsim_destroy(ns, st == BUSCA_OK ? diag : NULL);
  return st != BUSCA_OK ? st : close;
}

/* The car-following column: the one model of the scenario's vTypes, or
 * "mixed" (SUMO's default Krauss when it defines none). */
static const char *models_label(const busca_sumocfg *sc, char *buf, size_t size) {
  busca_vtype_models m;
  busca_diag diag;
  snprintf(buf, size, "Krauss");
  if (busca_sumocfg_vtype_models(sc, &m, &diag) != BUSCA_OK) return buf;
  for (size_t i = 0; i < m.count; ++i) {
    if (i == 0) snprintf(buf, size, "%s", m.items[i].model);
    else if (strcmp(buf, m.items[i].model) != 0) snprintf(buf, size, "mixed");
  }
  busca_vtype_models_free(&m);
  return buf;
}

static busca_status keep_files(const netsim_opts *o, const busca_netsim_def *d, busca_diag *diag) {
  if (mkdir(o->keep, 0777) != 0 && errno != EEXIST)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot create --keep-files directory '%s': %s",
                          o->keep, strerror(errno));
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/scenario.sumocfg", o->keep);
  return busca_netsim_save_config(d, 0, path, diag);
}

typedef struct outputs {
  busca_atomic *rows, *stops;
  char fcd_dir[PATH_MAX], fcd_tmp[PATH_MAX + 16]; /* SUMO writes the FCD here */
} outputs;

static busca_status open_outputs(const netsim_opts *o, outputs *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  out->rows = busca_atomic_open(o->out ? o->out : "-", diag);
  if (!out->rows) return diag->status;
  if (o->stops) {
    out->stops = busca_atomic_open(o->stops, diag);
    if (!out->stops) return diag->status;
    fprintf(busca_atomic_file(out->stops), "%s\n", stop_columns);
  }
  if (o->fcd) {
    const char *tmp = getenv("TMPDIR");
    snprintf(out->fcd_dir, sizeof out->fcd_dir, "%s/busca-netsim.XXXXXX",
             tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(out->fcd_dir)) {
      busca_status st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot create a temporary directory "
                                       "'%s': %s", out->fcd_dir, strerror(errno));
      out->fcd_dir[0] = '\0';
      return st;
    }
    snprintf(out->fcd_tmp, sizeof out->fcd_tmp, "%s/fcd.xml", out->fcd_dir);
  }
  return write_header(busca_atomic_file(out->rows)) ? BUSCA_OK
                                                   : busca_diag_set(diag, BUSCA_ERR_IO,
                                                                    "cannot write the header");
}

static busca_status close_outputs(const netsim_opts *o, outputs *out, busca_status st,
                                  busca_diag *diag) {
  /* SUMO's FCD delivered by the output rules (renamed, or copied into a
   * device or FIFO) */
  if (st == BUSCA_OK && o->fcd) st = busca_atomic_install(out->fcd_tmp, o->fcd, diag);
  if (out->fcd_tmp[0]) unlink(out->fcd_tmp);
  if (out->fcd_dir[0]) rmdir(out->fcd_dir);
  if (st == BUSCA_OK && out->stops) st = busca_atomic_commit(out->stops, diag);
  else busca_atomic_abort(out->stops);
  if (st == BUSCA_OK) return busca_atomic_commit(out->rows, diag);
  busca_atomic_abort(out->rows);
  return st;
}

static int run_command(netsim_opts *o) {
  busca_diag diag;
  busca_diag_clear(&diag);
  busca_sumocfg sc;
  busca_status st = o->config ? busca_sumocfg_read(o->config, &sc, &diag)
                              : busca_sumocfg_from_files(o->net, o->routes, o->additional, &sc,
                                                         &diag);
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return EXIT_RUN;
  }
  if (o->rates_file && !read_rates(o)) {
    busca_sumocfg_free(&sc);
    return EXIT_RUN;
  }
  char cf[64];
  run_info ri = {o,    models_label(&sc, cf, sizeof cf), o->config ? o->config : o->net, NULL,
                 NULL, 0, -1, 0};
  busca_netsim_def d = make_def(o, &sc);
  outputs out;
  st = busca_netsim_def_check(&d, &diag);
  if (st == BUSCA_OK && o->keep) st = keep_files(o, &d, &diag);
  if (st == BUSCA_OK) st = open_outputs(o, &out, &diag);
  else memset(&out, 0, sizeof out), out.rows = NULL;
  if (st == BUSCA_OK) {
    ri.rows = busca_atomic_file(out.rows);
    ri.stops = out.stops ? busca_atomic_file(out.stops) : NULL;
    for (int32_t k = 0; k < o->params.trials && st == BUSCA_OK; ++k)
      st = run_trial(&ri, &d, k, o->fcd ? out.fcd_tmp : NULL, &diag);
    if (st != BUSCA_OK && cli_stop_signal) st = BUSCA_ERR_INTERRUPTED;
    st = close_outputs(o, &out, st, &diag);
    /* counted, not an error (column collisions), but rarely wanted: SUMO's
     * vehicles collide when their tau is below the step length */
    if (st == BUSCA_OK && ri.collisions > 0)
      cli_error(CMD, "warning: %lld vehicles were in collisions (from realisation %d on; column "
                     "collisions): vehicle types need a tau of at least the step length, %g s; "
                     "try a shorter --step-length (0.55, 0.33, ...)",
                (long long)ri.collisions, (int)ri.first_collision, ri.step_length);
  }
  busca_sumocfg_free(&sc);
  if (st == BUSCA_ERR_INTERRUPTED) {
    cli_error(CMD, "interrupted: no output written");
    return 128 + (cli_stop_signal ? (int)cli_stop_signal : SIGINT);
  }
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(st));
    return EXIT_RUN;
  }
  return 0;
}

int cli_netsim_main(int argc, char **argv) {
  netsim_opts o;
  int r = parse(argc, argv, &o);
  if (r < 0) usage();
  if (r == 0 && o.gui && cli_sumo_gui(o.quit_on_end, argc, argv, &r)) {
    opts_free(&o);
    return r;
  }
  if (r == 0) {
    /* caught from the start: a signal during the set-up (reading the
     * scenario, SUMO's start) stops the run at its first step */
    cli_signals_catch();
    r = run_command(&o);
    cli_signals_restore();
  }
  opts_free(&o);
  return r < 0 ? 0 : r;
}

#else

int cli_netsim_wanted(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return 0;
}

int cli_netsim_main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return 1;
}

#endif
