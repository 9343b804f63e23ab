/* cli_run.c - `busca run`: realisations of one scenario, a CSV row each,
 * with optional trajectories, time series, space-time PNG and FCD of the
 * first realisation. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_fcd.h"
#include "busca_outputs.h"
#include "busca_reading.h"
#include "busca_sanity.h"
#include "busca_run.h"
#include "busca_scenario_xml.h"
#include "busca_statefile.h"
#include "cli.h"
#include "cli_spacetime.h"

static const char *const CMD = "run";

static void usage(void) {
  printf(
      "usage: busca run [SCENARIO.xml] [OPTIONS]\n"
      "\n"
      "Runs --trials realisations of one scenario of the bus-car CA (MODEL.md)\n"
      "and writes one CSV row per realisation (header first). Parameters come\n"
      "from MODEL.md's defaults, then SCENARIO (a busca scenario file without\n"
      "sweeps), then the flags below. Realisation k uses the random stream\n"
      "(seed, k), so it is reproducible and matches the same row of a sweep.\n"
      "\n"
      "On a terminal it prints a summary instead (the key observables with\n"
      "units and the state: free flow, platoon or congested); the CSV goes to\n"
      "-o FILE, or to stdout when stdout is a pipe or a file. Numbers accept\n"
      "0.3, 1e-4, 10^-1.6 and 1/3.\n"
      "\n"
      "model parameters:\n");
  cli_print_param_flags();
  printf(
      "\n"
      "outputs:\n"
      "  -o FILE                result CSV (default: stdout unless it is a terminal;\n"
      "                         -o - forces stdout)\n"
      "  --summary              print the summary on stdout also when it is not a\n"
      "                         terminal (the CSV then needs -o FILE)\n"
      "  --no-summary           no summary: the CSV on stdout also on a terminal\n"
      "  --state FILE           start from an explicit state: CSV kind,lane,cell,speed\n"
      "                         (kind car|bus|passenger; lanes from 1)\n"
      "  --trajectory FILE      every vehicle at every step: step,id,kind,lane,cell,speed\n"
      "  --timeseries FILE      per step: model,step,time and the result table's\n"
      "                         observables over that one step (the columns of\n"
      "                         busca fcd --timeseries: the series overlay)\n"
      "  --fcd FILE             trajectories in SUMO's FCD schema (metres, seconds;\n"
      "                         buses with personNumber, their passengers on board)\n");
  cli_spacetime_usage("the first realisation");
  printf(
      "  --from S --to S        step window of the per-step outputs, in CA steps (1.65 s),\n"
      "                         inclusive (default: the whole run; step 0 is the initial\n"
      "                         state, and --timeseries starts at step 1)\n"
      "                         (per-step outputs describe the first realisation)\n"
      "  --check                verify the invariants after every step (slow)\n"
      "  --lockstep yes|no      yes (default): trials run 16 at a time in SIMD lockstep\n"
      "                         where the CPU and the scenario allow (one lane, parallel\n"
      "                         update, no --state or --check); no: one at a time.\n"
      "                         The rows are the same bytes.\n"
      "  -h, --help             this help\n"
      "\n"
      "A file output is replaced whole when the run succeeds (a symlink's target,\n"
      "the link kept); '-', devices and FIFOs are written directly.\n");
  cli_print_exit_status(stdout);
}

typedef struct run_opts {
  busca_params params;
  const char *scenario, *state, *out, *trajectory, *timeseries, *fcd;
  cli_spacetime spacetime;
  int64_t from, to;
  int check;
  int summary; /* 1 --summary, -1 --no-summary, 0 as stdout is */
  int no_lockstep; /* --lockstep no */
} run_opts;

/* Applies a scenario file (no sweeps allowed) to o->params. */
static int load_scenario(run_opts *o) {
  busca_scenario sc;
  busca_diag diag;
  if (busca_scenario_read(o->scenario, &sc, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  int ok = 1;
  if (sc.n_axes > 0) {
    cli_error(CMD, "%s sweeps %zu parameter(s): run it with `busca sweep %s`", o->scenario,
              sc.n_axes, o->scenario);
    ok = 0;
  } else {
    o->params = sc.base;
  }
  busca_scenario_free(&sc);
  return ok;
}

static int parse_output_option(int argc, char **argv, int *i, run_opts *o, int *bad) {
  static const struct {
    const char *name;
    size_t offset;
  } files[] = {
      {"-o", offsetof(run_opts, out)},
      {"--state", offsetof(run_opts, state)},
      {"--trajectory", offsetof(run_opts, trajectory)},
      {"--timeseries", offsetof(run_opts, timeseries)},
      {"--fcd", offsetof(run_opts, fcd)},
  };
  for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
    const char *v = cli_option(CMD, argc, argv, i, files[k].name, bad);
    if (*bad) return 1;
    if (v) {
      memcpy((char *)o + files[k].offset, &v, sizeof v);
      return 1;
    }
  }
  int r = cli_spacetime_option(CMD, argc, argv, i, &o->spacetime);
  if (r) return r < 0 ? (*bad = 1) : 1;
  const char *v = cli_option(CMD, argc, argv, i, "--from", bad);
  if (v) return cli_integer(CMD, "--from", v, 0, INT64_MAX, &o->from) ? 1 : (*bad = 1);
  if (*bad) return 1;
  v = cli_option(CMD, argc, argv, i, "--to", bad);
  if (v) return cli_integer(CMD, "--to", v, 0, INT64_MAX, &o->to) ? 1 : (*bad = 1);
  if (*bad) return 1;
  v = cli_option(CMD, argc, argv, i, "--lockstep", bad);
  if (v) {
    if (strcmp(v, "yes") && strcmp(v, "no")) {
      cli_error(CMD, "bad value '%s' for --lockstep: allowed is yes or no", v);
      return *bad = 1;
    }
    o->no_lockstep = !strcmp(v, "no");
    return 1;
  }
  if (*bad) return 1;
  if (!strcmp(argv[*i], "--check")) {
    o->check = 1;
    return 1;
  }
  if (!strcmp(argv[*i], "--summary") || !strcmp(argv[*i], "--no-summary")) {
    o->summary = argv[*i][2] == 's' ? 1 : -1;
    return 1;
  }
  return 0;
}

/* Options other than parameter flags that take a value. */
static int takes_value(const char *arg) {
  static const char *const names[] = {"-o",    "--state", "--trajectory", "--timeseries",
                                      "--fcd", "--from",  "--to",         "--lockstep"};
  if (strchr(arg, '=')) return 0;
  if (cli_spacetime_takes_value(arg)) return 1;
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k)
    if (!strcmp(arg, names[k])) return 1;
  const busca_param_info *info = busca_params_find(arg);
  return info && !strcmp(arg, info->flag);
}

/* 0 = ok, 2 = usage error, -1 = help printed. */
static int parse(int argc, char **argv, run_opts *o) {
  memset(o, 0, sizeof *o);
  cli_spacetime_init(&o->spacetime);
  o->params = busca_params_default();
  o->to = -1;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
    if (argv[i][0] == '-') {
      if (takes_value(argv[i])) i++;
      else if (strcmp(argv[i], "--check") && strcmp(argv[i], "--summary") &&
               strcmp(argv[i], "--no-summary") && !strchr(argv[i], '=')) {
        cli_unknown_option(CMD, argv[i]);
        return 2;
      }
    } else {
      if (o->scenario) {
        cli_error(CMD, "more than one scenario file ('%s' and '%s')", o->scenario, argv[i]);
        return 2;
      }
      o->scenario = argv[i];
    }
  }
  if (o->scenario && !load_scenario(o)) return 2;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') continue;
    int bad = 0;
    int r = cli_param_flag(CMD, argc, argv, &i, &o->params);
    if (r < 0) return 2;
    if (r > 0) continue;
    if (parse_output_option(argc, argv, &i, o, &bad)) {
      if (bad) return 2;
      continue;
    }
    cli_unknown_option(CMD, argv[i]);
    return 2;
  }
  busca_diag diag;
  if (o->params.model != 0) {
    cli_error(CMD, "--model %s is a SUMO model: busca run runs the CA (use busca sumo or busca "
                   "sweep for SUMO)",
              busca_params_models(NULL)[o->params.model]);
    return 2;
  }
  if (busca_params_check_family(&o->params, &diag) != BUSCA_OK ||
      busca_params_resolve(&o->params, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 2;
  }
  char warn[1024];
  if (busca_params_sanity(&o->params, o->state != NULL, warn, sizeof warn, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 2;
  }
  if (warn[0]) cli_error(CMD, "warning: %s", warn);
  if (o->summary > 0 && o->out && !strcmp(o->out, "-")) {
    cli_error(CMD, "--summary and -o - both write to stdout: give -o FILE for the CSV");
    return 2;
  }
  if (!cli_spacetime_check(CMD, &o->spacetime)) return 2;
  if (o->to >= 0 && o->to < o->from) {
    cli_error(CMD, "bad step window: --to %lld is before --from %lld", (long long)o->to,
              (long long)o->from);
    return 2;
  }
  return 0;
}

/* Per-step outputs of the first realisation. */
typedef struct run_outputs {
  busca_trajectory_writer *trajectory;
  busca_timeseries_writer *timeseries;
  busca_fcd_writer *fcd;
  busca_spacetime *spacetime;
  cli_progress progress;
  double step_total, step_base;
  busca_hook_list list;
} run_outputs;

static busca_status progress_hook(void *user, const busca_road *road, busca_diag *diag) {
  (void)diag;
  run_outputs *out = user;
  cli_progress_update(&out->progress, "busca run: steps",
                      out->step_base + (double)busca_road_time(road), out->step_total);
  return BUSCA_OK;
}

static void outputs_abort(run_outputs *out) {
  busca_trajectory_writer_abort(out->trajectory);
  busca_timeseries_writer_abort(out->timeseries);
  busca_fcd_writer_abort(out->fcd);
  busca_spacetime_destroy(out->spacetime);
  memset(out, 0, sizeof *out);
}

static busca_status outputs_open(const run_opts *o, run_outputs *out, busca_diag *diag) {
  const busca_params *p = &o->params;
  int64_t total = p->transient + p->steps;
  int64_t to = o->to < 0 || o->to > total ? total : o->to;
  busca_hook_list_init(&out->list);
  if (o->trajectory) {
    out->trajectory = busca_trajectory_writer_open(o->trajectory, o->from, to, diag);
    if (!out->trajectory) return diag->status;
    busca_hook_list_add(&out->list, busca_trajectory_writer_hooks(out->trajectory), diag);
  }
  if (o->timeseries) {
    out->timeseries = busca_timeseries_writer_open(o->timeseries, &p->road, o->from, to, diag);
    if (!out->timeseries) return diag->status;
    busca_hook_list_add(&out->list, busca_timeseries_writer_hooks(out->timeseries), diag);
  }
  if (o->fcd) {
    out->fcd = busca_fcd_writer_open(o->fcd, &p->road, o->from, to, diag);
    if (!out->fcd) return diag->status;
    busca_hook_list_add(&out->list, busca_fcd_writer_hooks(out->fcd), diag);
  }
  if (o->spacetime.path) {
    out->spacetime = busca_spacetime_create(p->road.cells, p->road.lanes, o->from,
                                            to - o->from + 1, diag);
    if (!out->spacetime) return diag->status;
    busca_hook_list_add(&out->list, busca_spacetime_hooks(out->spacetime), diag);
  }
  return BUSCA_OK;
}

static busca_status outputs_finish(const run_opts *o, run_outputs *out, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  if (out->trajectory) {
    st = busca_trajectory_writer_finish(out->trajectory, diag);
    out->trajectory = NULL;
  }
  if (st == BUSCA_OK && out->timeseries) {
    st = busca_timeseries_writer_finish(out->timeseries, diag);
    out->timeseries = NULL;
  }
  if (st == BUSCA_OK && out->fcd) {
    st = busca_fcd_writer_finish(out->fcd, diag);
    out->fcd = NULL;
  }
  if (st == BUSCA_OK && out->spacetime) {
    char title[256];
    cli_spacetime_title("CA", &o->params.road, title, sizeof title);
    st = cli_spacetime_write(&o->spacetime, out->spacetime, title, 1, diag);
  }
  outputs_abort(out);
  return st;
}

/* The summary ------------------------------------------------------------- */

typedef struct acc {
  double sum, sumsq;
  int64_t n;
} acc;

static void acc_add(acc *a, double x) {
  if (isnan(x)) return;
  a->sum += x;
  a->sumsq += x * x;
  a->n++;
}

static double acc_mean(const acc *a) { return a->n ? a->sum / (double)a->n : NAN; }

/* Standard error of the mean over realisations (NaN for fewer than two). */
static double acc_se(const acc *a) {
  if (a->n < 2) return NAN;
  double m = acc_mean(a);
  double var = (a->sumsq - (double)a->n * m * m) / (double)(a->n - 1);
  return var > 0 ? sqrt(var / (double)a->n) : 0.0;
}

enum {
  S_VEHICLES, S_BUSES, S_DENSITY, S_FLOW, S_SPEED, S_SPEED_BUS, S_SPEED_CAR, S_BOARDED,
  S_WAIT_MEAN, S_WAIT_MEDIAN, S_STILL_WAITING, S_HEADWAYS, S_HEADWAY_MEAN, S_HEADWAY_CV,
  S_FULL_BUSES, S_LANE_CHANGES, S_COUNT
};

typedef struct summary {
  acc v[S_COUNT];
  int64_t readings[BUSCA_READING_COUNT];
  int64_t trials;
} summary;

static void summary_add(summary *s, const busca_params *p, const busca_observables *o) {
  const double x[S_COUNT] = {
      (double)o->vehicles, (double)o->buses, o->density, o->flow, o->speed, o->speed_bus,
      o->speed_car, (double)o->boarded, o->wait_mean, o->wait_median, (double)o->still_waiting,
      (double)o->bus_headways, o->headway_mean, o->headway_cv, (double)o->full_buses,
      (double)o->lane_changes};
  for (int k = 0; k < S_COUNT; ++k) acc_add(&s->v[k], x[k]);
  s->readings[busca_reading_of(p, o)]++;
  s->trials++;
}

/* "0.5028" or "0.5028 +- 0.0012" (mean, standard error over realisations). */
static const char *value(const summary *s, int k, char *buf, size_t size) {
  double m = acc_mean(&s->v[k]), se = acc_se(&s->v[k]);
  const char *f = fabs(m) >= 1e4 ? "%.0f" : "%.4g";
  int n = 0;
  if (isnan(m)) n = snprintf(buf, size, "-");
  else n = snprintf(buf, size, f, m);
  if (!isnan(m) && !isnan(se) && se > 0 && n > 0 && (size_t)n < size)
    snprintf(buf + n, size - (size_t)n, fabs(se) >= 1e4 ? " \xc2\xb1 %.0f" : " \xc2\xb1 %.2g",
             se);
  return buf;
}

static void summary_print(const run_opts *o, const summary *s, FILE *fp) {
  const busca_params *p = &o->params;
  const busca_road_def *d = &p->road;
  char a[64], b[64];
  /* units: 1 cell = 5.5 m, 1 step = 1.65 s, so 1 cell/step = 12 km/h */
  const double kmh = BUSCA_CELL_METRES / BUSCA_STEP_SECONDS * 3.6;
  const double per_hour = 3600.0 / BUSCA_STEP_SECONDS;
  char cap[32];
  if (d->capacity) snprintf(cap, sizeof cap, "%d", d->capacity);
  else snprintf(cap, sizeof cap, "inf");
  fprintf(fp,
          "busca run: %lld realisation%s of L = %d cells x %d lane%s, rho = %g, f_B = %g, "
          "alpha = %g, d = %d, c = %s\n"
          "           (%lld transient + %lld measured steps of 1.65 s, seed %llu%s)\n\n",
          (long long)s->trials, s->trials == 1 ? "" : "s", d->cells, d->lanes,
          d->lanes == 1 ? "" : "s", d->density, d->bus_fraction, d->alpha, d->stop_spacing, cap,
          (long long)p->transient, (long long)p->steps, (unsigned long long)p->seed,
          s->trials > 1 ? "; mean \xc2\xb1 standard error over realisations" : "");
  double buses = acc_mean(&s->v[S_BUSES]), vehicles = acc_mean(&s->v[S_VEHICLES]);
  fprintf(fp, "  vehicles      %s (%s buses); realised density %s per cell\n",
          value(s, S_VEHICLES, a, sizeof a), value(s, S_BUSES, b, sizeof b),
          value(s, S_DENSITY, (char[64]){0}, 64));
  double flow = acc_mean(&s->v[S_FLOW]);
  fprintf(fp, "  flow          %s vehicles per cell per step (%.4g vehicles/h per lane)\n",
          value(s, S_FLOW, a, sizeof a), flow * per_hour);
  double v_free = (double)d->vmax - d->p_slow;
  fprintf(fp, "  mean speed    %s cells/step (%.4g km/h; free speed vmax - p_slow = %g = %.3g km/h)\n",
          value(s, S_SPEED, a, sizeof a), acc_mean(&s->v[S_SPEED]) * kmh, v_free, v_free * kmh);
  if (buses > 0 && buses < vehicles) {
    fprintf(fp, "  bus speed     %s cells/step (%.4g km/h)\n", value(s, S_SPEED_BUS, a, sizeof a),
            acc_mean(&s->v[S_SPEED_BUS]) * kmh);
    fprintf(fp, "  car speed     %s cells/step (%.4g km/h)\n", value(s, S_SPEED_CAR, a, sizeof a),
            acc_mean(&s->v[S_SPEED_CAR]) * kmh);
  }
  if (s->v[S_HEADWAY_CV].n > 0)
    fprintf(fp,
            "  bus headways  CV %s (0 regular, 1 random, > 1 bunched), mean %s steps (%.4g s)\n",
            value(s, S_HEADWAY_CV, a, sizeof a), value(s, S_HEADWAY_MEAN, b, sizeof b),
            acc_mean(&s->v[S_HEADWAY_MEAN]) * BUSCA_STEP_SECONDS);
  if (buses > 0) {
    double wm = acc_mean(&s->v[S_WAIT_MEAN]), wq = acc_mean(&s->v[S_WAIT_MEDIAN]);
    fprintf(fp, "  passengers    %s boarded, %s still waiting at the end\n",
            value(s, S_BOARDED, a, sizeof a), value(s, S_STILL_WAITING, b, sizeof b));
    if (!isnan(wm))
      fprintf(fp, "  waiting time  mean %s steps (%.4g min), median %s steps (%.4g min)\n",
              value(s, S_WAIT_MEAN, a, sizeof a), wm * BUSCA_STEP_SECONDS / 60.0,
              value(s, S_WAIT_MEDIAN, b, sizeof b), wq * BUSCA_STEP_SECONDS / 60.0);
    if (d->capacity)
      fprintf(fp, "  full buses    %s at the end\n", value(s, S_FULL_BUSES, a, sizeof a));
  }
  if (d->lanes > 1)
    fprintf(fp, "  lane changes  %s\n", value(s, S_LANE_CHANGES, a, sizeof a));
  /* the state: the reading of each realisation */
  int top = 0;
  for (int r = 1; r < BUSCA_READING_COUNT; ++r)
    if (s->readings[r] > s->readings[top]) top = r;
  fprintf(fp, "\n  state: %s", busca_reading_name((busca_reading)top));
  if (s->trials > 1 && s->readings[top] == s->trials) {
    fprintf(fp, " (all %lld realisations)", (long long)s->trials);
  } else if (s->trials > 1) {
    fprintf(fp, " (");
    int first = 1;
    for (int r = 0; r < BUSCA_READING_COUNT; ++r) {
      if (!s->readings[r]) continue;
      fprintf(fp, "%s%s %lld", first ? "" : ", ", busca_reading_name((busca_reading)r),
              (long long)s->readings[r]);
      first = 0;
    }
    fprintf(fp, " of %lld realisations)", (long long)s->trials);
  }
  fprintf(fp, ": %s\n\n", busca_reading_meaning((busca_reading)top));
  if (o->out)
    fprintf(fp, "CSV (one row per realisation, every column): %s\n",
            !strcmp(o->out, "-") ? "stdout" : o->out);
  else
    fprintf(fp, "CSV not written: add -o FILE, or pipe the output (busca run ... > run.csv)\n");
}

/* One realisation's result: into the summary, and a CSV row when there is a CSV. */
static busca_status write_row(busca_atomic *csv, summary *sum, const busca_params *p,
                              int32_t trial, const busca_observables *obs, busca_diag *diag) {
  summary_add(sum, p, obs);
  if (!csv) return BUSCA_OK;
  busca_csv_row row = {"ca", "nasch", 1.65, 0, trial, p, obs};
  busca_status st = busca_csv_write_row(busca_atomic_file(csv), &row);
  if (st != BUSCA_OK)
    busca_diag_set(diag, st, "cannot write the result CSV '%s': %s", busca_atomic_path(csv),
                   strerror(busca_atomic_errno(csv) ? busca_atomic_errno(csv) : EIO));
  return st;
}

/* Trials t .. t+count-1 without hooks (busca_run_trials: in lockstep where
 * it applies), their rows written in order. */
static busca_status run_block(const run_opts *o, const busca_state *state, int32_t t,
                              int32_t count, busca_atomic *csv, summary *sum,
                              busca_diag *diag) {
  busca_observables obs[BUSCA_BATCH_WIDTH];
  int32_t done = 0;
  busca_status st = busca_run_trials(&o->params, t, count, state, NULL, o->check, obs, &done,
                                     diag);
  for (int32_t k = 0; k < done; ++k) {
    busca_status w = write_row(csv, sum, &o->params, t + k, &obs[k], diag);
    if (w != BUSCA_OK) return w;
  }
  return st;
}

static busca_status run_trials(const run_opts *o, const busca_state *state, busca_atomic *csv,
                               summary *sum, busca_diag *diag) {
  const busca_params *p = &o->params;
  run_outputs out;
  memset(&out, 0, sizeof out);
  busca_status st = outputs_open(o, &out, diag);
  cli_progress_init(&out.progress);
  double per_trial = (double)(p->transient + p->steps);
  out.step_total = per_trial * p->trials;
  busca_run_hooks progress = {&out, progress_hook};
  if (st == BUSCA_OK && csv) st = busca_csv_write_header(busca_atomic_file(csv));
  /* trial by trial with per-step hooks (outputs of trial 0, progress)
   * unless lockstep may serve: then trial 0 alone only when observed, the
   * others in blocks (progress after each block) */
  int lockstep = !o->no_lockstep && !state && !o->check;
  int observed = out.list.count > 0 || out.progress.enabled;
  for (int32_t trial = 0; trial < p->trials && st == BUSCA_OK;) {
    if (lockstep && (trial > 0 || !observed)) {
      int32_t count = p->trials - trial;
      if (count > BUSCA_BATCH_WIDTH) count = BUSCA_BATCH_WIDTH;
      st = run_block(o, state, trial, count, csv, sum, diag);
      trial += count;
      cli_progress_update(&out.progress, "busca run: steps", per_trial * trial, out.step_total);
      continue;
    }
    busca_hook_list list = trial == 0 ? out.list : (busca_hook_list){0};
    if (out.progress.enabled) busca_hook_list_add(&list, progress, diag);
    busca_run_hooks hooks = busca_hook_list_hooks(&list);
    busca_observables obs;
    out.step_base = per_trial * trial;
    st = busca_run_realisation(p, trial, state, &hooks, o->check, &obs, diag);
    if (st == BUSCA_OK && trial == 0) st = outputs_finish(o, &out, diag);
    if (st == BUSCA_OK) st = write_row(csv, sum, p, trial, &obs, diag);
    trial++;
  }
  cli_progress_done(&out.progress);
  outputs_abort(&out);
  return st;
}

int cli_run_main(int argc, char **argv) {
  run_opts o;
  int r = parse(argc, argv, &o);
  if (r < 0) {
    usage();
    return 0;
  }
  if (r) return r;
  busca_diag diag;
  busca_diag_clear(&diag);
  busca_state state;
  memset(&state, 0, sizeof state);
  if (o.state && (busca_statefile_read(o.state, &state, &diag) != BUSCA_OK ||
                  busca_state_fits(&o.params, &state, &diag) != BUSCA_OK)) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return 1;
  }
  /* the summary on a terminal (or with --summary); the CSV to -o, or to a
   * stdout that is not a terminal */
  int to_stdout = o.out && !strcmp(o.out, "-");
  int show = o.summary > 0 || (o.summary == 0 && !to_stdout && isatty(STDOUT_FILENO));
  busca_atomic *csv = NULL;
  if (o.out || !show) {
    csv = busca_atomic_open(o.out ? o.out : "-", &diag);
    if (!csv) {
      cli_error(CMD, "%s", diag.message);
      busca_state_free(&state);
      return 1;
    }
  }
  summary sum;
  memset(&sum, 0, sizeof sum);
  busca_status st = run_trials(&o, o.state ? &state : NULL, csv, &sum, &diag);
  if (csv) {
    if (st == BUSCA_OK) st = busca_atomic_commit(csv, &diag);
    else busca_atomic_abort(csv);
  }
  busca_state_free(&state);
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(st));
    return 1;
  }
  if (show) {
    summary_print(&o, &sum, stdout);
    if (fflush(stdout) != 0 || ferror(stdout)) {
      cli_error(CMD, "cannot write the summary to stdout: %s", strerror(errno));
      return 1;
    }
  }
  return 0;
}
