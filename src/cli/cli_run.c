/* cli_run.c - `busca run`: realisations of one scenario, a CSV row each,
 * with optional trajectories, time series, space-time PNG and FCD of the
 * first realisation. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_fcd.h"
#include "busca_outputs.h"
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
      "model parameters:\n");
  cli_print_param_flags();
  printf(
      "\n"
      "outputs:\n"
      "  -o FILE                result CSV (default stdout)\n"
      "  --state FILE           start from an explicit state: CSV kind,lane,cell,speed\n"
      "                         (kind car|bus|passenger; lanes from 1)\n"
      "  --trajectory FILE      every vehicle at every step: step,id,kind,lane,cell,speed\n"
      "  --timeseries FILE      per step: step,flow,speed,waiting,full_buses,boarded,spawned\n"
      "  --fcd FILE             trajectories in SUMO's FCD schema (metres, seconds;\n"
      "                         buses with personNumber, their passengers on board)\n");
  cli_spacetime_usage("the first realisation");
  printf(
      "  --from S --to S        step window of the per-step outputs (default: whole run)\n"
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
}

typedef struct run_opts {
  busca_params params;
  const char *scenario, *state, *out, *trajectory, *timeseries, *fcd;
  cli_spacetime spacetime;
  int64_t from, to;
  int check;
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
      else if (strcmp(argv[i], "--check") && !strchr(argv[i], '=')) {
        cli_error(CMD, "unknown option '%s' (see busca run --help)", argv[i]);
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
    cli_error(CMD, "unknown option '%s' (see busca run --help)", argv[i]);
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
    out->timeseries = busca_timeseries_writer_open(o->timeseries, o->from, to, diag);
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

static busca_status write_row(busca_atomic *csv, const busca_params *p, int32_t trial,
                              const busca_observables *obs, busca_diag *diag) {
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
                              int32_t count, busca_atomic *csv, busca_diag *diag) {
  busca_observables obs[BUSCA_BATCH_WIDTH];
  int32_t done = 0;
  busca_status st = busca_run_trials(&o->params, t, count, state, NULL, o->check, obs, &done,
                                     diag);
  for (int32_t k = 0; k < done; ++k) {
    busca_status w = write_row(csv, &o->params, t + k, &obs[k], diag);
    if (w != BUSCA_OK) return w;
  }
  return st;
}

static busca_status run_trials(const run_opts *o, const busca_state *state, busca_atomic *csv,
                               busca_diag *diag) {
  const busca_params *p = &o->params;
  run_outputs out;
  memset(&out, 0, sizeof out);
  busca_status st = outputs_open(o, &out, diag);
  cli_progress_init(&out.progress);
  double per_trial = (double)(p->transient + p->steps);
  out.step_total = per_trial * p->trials;
  busca_run_hooks progress = {&out, progress_hook};
  if (st == BUSCA_OK) st = busca_csv_write_header(busca_atomic_file(csv));
  /* trial by trial with per-step hooks (outputs of trial 0, progress)
   * unless lockstep may serve: then trial 0 alone only when observed, the
   * others in blocks (progress after each block) */
  int lockstep = !o->no_lockstep && !state && !o->check;
  int observed = out.list.count > 0 || out.progress.enabled;
  for (int32_t trial = 0; trial < p->trials && st == BUSCA_OK;) {
    if (lockstep && (trial > 0 || !observed)) {
      int32_t count = p->trials - trial;
      if (count > BUSCA_BATCH_WIDTH) count = BUSCA_BATCH_WIDTH;
      st = run_block(o, state, trial, count, csv, diag);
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
    if (st == BUSCA_OK) st = write_row(csv, p, trial, &obs, diag);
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
                  !cli_state_fits(&o.params, &state, &diag))) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return 1;
  }
  busca_atomic *csv = busca_atomic_open(o.out ? o.out : "-", &diag);
  if (!csv) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return 1;
  }
  busca_status st = run_trials(&o, o.state ? &state : NULL, csv, &diag);
  if (st == BUSCA_OK) st = busca_atomic_commit(csv, &diag);
  else busca_atomic_abort(csv);
  busca_state_free(&state);
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(st));
    return 1;
  }
  return 0;
}
