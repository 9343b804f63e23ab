/* cli_sumo.c - `busca sumo`: the CA's bus rules on SUMO vehicles, one CSV
 * row per realisation in the same columns as `busca run` (model "sumo"),
 * with optional SUMO FCD and a space-time PNG of the first realisation.
 * Built without SUMO (BUSCA_HAVE_SUMO unset) the command only says so. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#ifndef BUSCA_HAVE_SUMO

int cli_sumo_main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  cli_error("sumo", "this busca was built without SUMO (cmake -DBUSCA_WITH_SUMO=ON, with the "
                    "Debian package sumo installed)");
  return 1;
}

#else

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#include "busca_atomic.h"
#include "busca_cosim.h"
#include "busca_csv.h"
#include "busca_png.h"
#include "busca_scenario_xml.h"
#include "busca_statefile.h"
#include "busca_sumo.h"

static const char *const CMD = "sumo";

static void usage(void) {
  printf(
      "usage: busca sumo [SCENARIO.xml] [OPTIONS]\n"
      "\n"
      "Runs --trials realisations of one scenario in SUMO: the same ring, vehicles\n"
      "(placement from the CA's stream (seed, k)) and passenger/pickup rules as the\n"
      "CA, with SUMO's car-following model moving the vehicles. Writes one CSV row per\n"
      "realisation in the columns of `busca run` (model \"sumo\"). Parameters come from\n"
      "MODEL.md's defaults, then SCENARIO (its <sumo car_following= sigma= step_length=/>\n"
      "element too), then the flags. Steps, transient and waits are CA steps (1.65 s).\n"
      "\n"
      "model parameters:\n");
  cli_print_param_flags();
  printf(
      "\n"
      "SUMO side:\n"
      "  --car-following M      SUMO car-following model (default Krauss; also IDM, EIDM,\n"
      "                         ACC, CACC, KraussPS, KraussOrig1, KraussX, SmartSK, Daniel1,\n"
      "                         IDMM, PWagner2009, BKerner, Wiedemann, W99)\n"
      "  --step-length S        SUMO step, s: 1.65 divided by a whole number, in whole\n"
      "                         ms (1.65, 0.825, 0.55, 0.33, 0.165, 0.15, 0.11, 0.05, ...;\n"
      "                         default 1.65)\n"
      "  --sigma X              SUMO driver imperfection in [0, 1] (default 0.5)\n"
      "  --gui                  watch the run in sumo-gui (needs a display)\n"
      "  --keep-files DIR       write the generated network and additional file into DIR\n"
      "                         and keep them (default: a temporary directory, removed)\n"
      "\n"
      "outputs:\n"
      "  -o FILE                result CSV (default stdout)\n"
      "  --state FILE           start from an explicit state: CSV kind,lane,cell,speed\n"
      "                         (cell k has its front at 5.5 k m; lanes from 1)\n"
      "  --fcd FILE             SUMO's own --fcd-output of the first realisation\n"
      "  --spacetime FILE.png   space-time diagram of the first realisation (a vehicle\n"
      "                         in its nearest cell, once per CA step)\n"
      "  -h, --help             this help\n");
}

typedef struct sumo_opts {
  busca_params params;
  const char *scenario, *state, *out, *fcd, *spacetime, *keep;
  const char *car_following;
  double step_length, sigma;
  int gui;
} sumo_opts;

static int parse_double(const char *name, const char *text, double *out) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end || errno || !isfinite(v)) {
    cli_error(CMD, "bad value '%s' for %s: allowed is a number", text, name);
    return 0;
  }
  *out = v;
  return 1;
}

/* SUMO settings of the scenario's <sumo> element. */
static int sumo_settings(sumo_opts *o, const busca_scenario *sc) {
  for (size_t k = 0; k < sc->n_sumo; ++k) {
    const char *name = sc->sumo[k].name, *value = sc->sumo[k].value;
    if (!strcmp(name, "car_following")) {
      static char model[64];
      snprintf(model, sizeof model, "%s", value);
      o->car_following = model;
    } else if (!strcmp(name, "sigma")) {
      if (!parse_double("sigma", value, &o->sigma)) return 0;
    } else if (!strcmp(name, "step_length")) {
      if (!parse_double("step_length", value, &o->step_length)) return 0;
    } else {
      cli_error(CMD, "%s: unknown <sumo> attribute '%s': allowed are car_following, sigma, "
                     "step_length", o->scenario, name);
      return 0;
    }
  }
  return 1;
}

static int load_scenario(sumo_opts *o) {
  busca_scenario sc;
  busca_diag diag;
  if (busca_scenario_read(o->scenario, &sc, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  int ok = 1;
  if (sc.n_axes > 0) {
    cli_error(CMD, "%s sweeps %zu parameter(s): `busca sumo` runs one point", o->scenario,
              sc.n_axes);
    ok = 0;
  } else {
    o->params = sc.base;
    ok = sumo_settings(o, &sc);
  }
  busca_scenario_free(&sc);
  return ok;
}

static const char *const value_options[] = {"-o",     "--state",         "--fcd",
                                            "--spacetime", "--keep-files", "--car-following",
                                            "--step-length", "--sigma"};

static int takes_value(const char *arg) {
  if (strchr(arg, '=')) return 0;
  for (size_t k = 0; k < sizeof value_options / sizeof value_options[0]; ++k)
    if (!strcmp(arg, value_options[k])) return 1;
  const busca_param_info *info = busca_params_find(arg);
  return info && !strcmp(arg, info->flag);
}

/* 1 if argv[*i] was one of our options (*bad set on a bad value). */
static int parse_option(int argc, char **argv, int *i, sumo_opts *o, int *bad) {
  const char **files[] = {&o->out, &o->state, &o->fcd, &o->spacetime, &o->keep,
                          &o->car_following};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
    const char *v = cli_option(CMD, argc, argv, i, value_options[k], bad);
    if (*bad) return 1;
    if (v) {
      *files[k] = v;
      return 1;
    }
  }
  const char *v = cli_option(CMD, argc, argv, i, "--step-length", bad);
  if (*bad) return 1;
  if (v) return parse_double("--step-length", v, &o->step_length) ? 1 : (*bad = 1);
  v = cli_option(CMD, argc, argv, i, "--sigma", bad);
  if (*bad) return 1;
  if (v) return parse_double("--sigma", v, &o->sigma) ? 1 : (*bad = 1);
  if (!strcmp(argv[*i], "--gui")) {
    o->gui = 1;
    return 1;
  }
  return 0;
}

static int check_sumo_values(const sumo_opts *o) {
  busca_diag diag;
  if (busca_cosim_check_car_following(o->car_following, &diag) != BUSCA_OK ||
      busca_cosim_check_step_length(o->step_length, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  if (!(o->sigma >= 0 && o->sigma <= 1)) {
    cli_error(CMD, "bad value '%g' for --sigma: allowed is a number in [0, 1]", o->sigma);
    return 0;
  }
  return 1;
}

/* 0 = ok, 2 = usage error, -1 = help printed. */
static int parse(int argc, char **argv, sumo_opts *o) {
  busca_cosim_def def = busca_cosim_def_default();
  memset(o, 0, sizeof *o);
  o->params = busca_params_default();
  o->car_following = def.car_following;
  o->step_length = def.step_length;
  o->sigma = def.sigma;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
    if (argv[i][0] == '-') {
      if (takes_value(argv[i])) i++;
      else if (strcmp(argv[i], "--gui") && !strchr(argv[i], '=')) {
        cli_error(CMD, "unknown option '%s' (see busca sumo --help)", argv[i]);
        return 2;
      }
    } else if (o->scenario) {
      cli_error(CMD, "more than one scenario file ('%s' and '%s')", o->scenario, argv[i]);
      return 2;
    } else {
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
    if (parse_option(argc, argv, &i, o, &bad)) {
      if (bad) return 2;
      continue;
    }
    cli_error(CMD, "unknown option '%s' (see busca sumo --help)", argv[i]);
    return 2;
  }
  busca_diag diag;
  if (busca_params_resolve(&o->params, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 2;
  }
  return check_sumo_values(o) ? 0 : 2;
}

/* ---- work directory ------------------------------------------------------------- */

/* Removes the files busca wrote into a temporary work directory, then it. */
static void remove_work_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char path[PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) < (int)sizeof path) unlink(path);
  }
  closedir(d);
  rmdir(dir);
}

static int make_work_dir(const sumo_opts *o, char *dir, size_t size) {
  if (o->keep) {
    snprintf(dir, size, "%s", o->keep);
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
      cli_error(CMD, "cannot create --keep-files directory '%s': %s", dir, strerror(errno));
      return 0;
    }
    return 1;
  }
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, size, "%s/busca-sumo.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(dir)) {
    cli_error(CMD, "cannot create a temporary directory '%s': %s", dir, strerror(errno));
    return 0;
  }
  return 1;
}

/* ---- runs -------------------------------------------------------------------------- */

typedef struct progress_ctx {
  cli_progress progress;
  double base, total;
} progress_ctx;

static busca_status progress_hook(void *user, const busca_cosim *c, busca_diag *diag) {
  (void)diag;
  progress_ctx *p = user;
  cli_progress_update(&p->progress, "busca sumo: CA steps",
                      p->base + (double)busca_cosim_time(c), p->total);
  return BUSCA_OK;
}

typedef struct first_outputs {
  char fcd_tmp[PATH_MAX];
  busca_spacetime *st;
} first_outputs;

static busca_status finish_first(const sumo_opts *o, first_outputs *f, busca_diag *diag) {
  if (o->fcd && rename(f->fcd_tmp, o->fcd) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot rename '%s' to '%s': %s", f->fcd_tmp,
                          o->fcd, strerror(errno));
  f->fcd_tmp[0] = '\0';
  if (o->spacetime) {
    busca_png_opts opts = busca_png_opts_default();
    return busca_png_write_spacetime(o->spacetime, f->st, &opts, diag);
  }
  return BUSCA_OK;
}

static busca_status run_trials(const sumo_opts *o, const busca_state *state, const char *dir,
                               busca_atomic *csv, busca_diag *diag) {
  const busca_params *p = &o->params;
  busca_cosim_def def = busca_cosim_def_default();
  def.params = *p;
  def.car_following = o->car_following;
  def.step_length = o->step_length;
  def.sigma = o->sigma;
  def.work_dir = dir;
  def.program = o->gui ? "sumo-gui" : NULL;
  first_outputs f;
  memset(&f, 0, sizeof f);
  int64_t total = p->transient + p->steps;
  busca_status st = BUSCA_OK;
  if (o->fcd) snprintf(f.fcd_tmp, sizeof f.fcd_tmp, "%s.tmp.%ld", o->fcd, (long)getpid());
  if (o->spacetime) {
    f.st = busca_spacetime_create(p->road.cells, p->road.lanes, 0, total + 1, diag);
    if (!f.st) st = diag->status;
  }
  progress_ctx prog;
  cli_progress_init(&prog.progress);
  prog.total = (double)total * p->trials;
  busca_cosim_hooks hooks = {&prog, progress_hook};
  FILE *fp = busca_atomic_file(csv);
  if (st == BUSCA_OK) st = busca_csv_write_header(fp);
  for (int32_t trial = 0; trial < p->trials && st == BUSCA_OK; ++trial) {
    busca_observables obs;
    def.fcd_output = trial == 0 && o->fcd ? f.fcd_tmp : NULL;
    prog.base = (double)total * trial;
    st = busca_cosim_run(&def, trial, state, trial == 0 ? f.st : NULL,
                         prog.progress.enabled ? &hooks : NULL, &obs, diag);
    if (st == BUSCA_OK && trial == 0) st = finish_first(o, &f, diag);
    if (st != BUSCA_OK) break;
    busca_csv_row row = {"sumo", o->car_following, o->step_length, 0, trial, p, &obs};
    st = busca_csv_write_row(fp, &row);
    if (st != BUSCA_OK) busca_diag_set(diag, st, "cannot write the result CSV");
  }
  cli_progress_done(&prog.progress);
  if (f.fcd_tmp[0]) unlink(f.fcd_tmp);
  busca_spacetime_destroy(f.st);
  return st;
}

static int state_fits(const busca_params *p, const busca_state *state, busca_diag *diag) {
  busca_road *road = busca_road_create(&p->road, diag);
  if (!road) return 0;
  busca_status st = busca_state_apply(state, road, diag);
  busca_road_destroy(road);
  return st == BUSCA_OK;
}

int cli_sumo_main(int argc, char **argv) {
  sumo_opts o;
  int r = parse(argc, argv, &o);
  if (r < 0) {
    usage();
    return 0;
  }
  if (r) return r;
  if (o.gui && strcmp(busca_sumo_backend(), "libtraci") != 0) {
    cli_error(CMD, "--gui needs the libtraci build (busca-sumo-gui): this busca runs SUMO "
                   "in-process with libsumo, whose GUI is not built on Debian");
    return 2;
  }
  busca_diag diag;
  busca_diag_clear(&diag);
  busca_state state;
  memset(&state, 0, sizeof state);
  if (o.state && (busca_statefile_read(o.state, &state, &diag) != BUSCA_OK ||
                  !state_fits(&o.params, &state, &diag))) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return 1;
  }
  char dir[PATH_MAX];
  if (!make_work_dir(&o, dir, sizeof dir)) {
    busca_state_free(&state);
    return 1;
  }
  busca_atomic *csv = busca_atomic_open(o.out ? o.out : "-", &diag);
  busca_status st = csv ? run_trials(&o, o.state ? &state : NULL, dir, csv, &diag) : diag.status;
  if (csv && st == BUSCA_OK) st = busca_atomic_commit(csv, &diag);
  else busca_atomic_abort(csv);
  busca_state_free(&state);
  if (!o.keep) remove_work_dir(dir);
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(st));
    return 1;
  }
  return 0;
}

#endif
