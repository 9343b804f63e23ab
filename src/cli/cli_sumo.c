/* cli_sumo.c - `busca sumo`: the CA's bus rules on SUMO vehicles, one CSV
 * row per realisation in the same columns as `busca run` (model "sumo").
 *
 * A scenario's grid (its <sweep> axes) runs point by point, trials within a
 * point (realisation r = point * trials + trial, trial k on the CA's stream
 * (seed, k)), one fresh SUMO session each, sequentially. With -o FILE the
 * rows stream into FILE.partial (busca_resume.h): a rerun resumes after its
 * last complete row, SIGINT/SIGTERM stop after the current realisation, and
 * FILE appears when the grid is complete. SUMO FCD and the space-time PNG
 * are of realisation 0.
 *
 * The same source builds three executables: `busca` (no SUMO: `busca sumo`
 * re-executes `busca-sumo sumo ...` from its own directory, BUSCA_SUMO_PROGRAM),
 * `busca-sumo` (libsumo, in process) and, with BUSCA_SUMO_GUI, `busca-gui`
 * (libtraci, a sumo-gui child). `busca sumo --gui` re-executes `busca-gui
 * sumo ...` from its own directory. Built without SUMO (BUSCA_HAVE_SUMO and
 * BUSCA_SUMO_PROGRAM unset) the command only says so. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_sanity.h"
#include "cli.h"
#include "cli_spacetime.h"

#ifndef BUSCA_HAVE_SUMO

int cli_sumo_main(int argc, char **argv) {
#ifdef BUSCA_SUMO_PROGRAM /* busca itself: busca-sumo beside it links libsumo */
  return cli_exec_sibling("sumo", BUSCA_SUMO_PROGRAM, argc, argv);
#else
  (void)argc;
  (void)argv;
  cli_error("sumo", "this busca was built without SUMO (cmake -DBUSCA_WITH_SUMO=ON, with the "
                    "Debian package sumo installed)");
  return 1;
#endif
}

#else

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "busca_atomic.h"
#include "busca_cosim.h"
#include "busca_csv.h"
#include "busca_outputs.h"
#include "busca_experiment.h"
#include "busca_net_cache.h"
#include "busca_resume.h"
#include "busca_scenario_xml.h"
#include "busca_statefile.h"
#include "busca_sumo.h"

static const char *const CMD = "sumo";

enum { MAX_OVERRIDES = 64, EXIT_USAGE = 2, EXIT_FAILURE_RUN = 1 };

/* Cost model of --dry-run, measured on the 2-core VM (Release, libsumo):
 * a session's set-up (network, files, SUMO start) and vehicle-substeps per
 * second, single lane and multi-lane (lane changes cost SUMO ~4x). */
#define SETUP_SECONDS 0.15
#define RATE_ONE_LANE 0.6e6
#define RATE_LANES 0.15e6
/* pickup = sumo costs SUMO about 1.8x (persons, onDemand stops; measured on
 * the loaded VM: 3.1 s against 1.8 s, and 6.6 against 3.5 s, L = 500). */
#define PICKUP_SUMO_FACTOR 1.8

static void usage(void) {
  printf(
      "usage: busca sumo [SCENARIO.xml] [OPTIONS]\n"
      "       busca sumo -c SCENARIO.sumocfg [OPTIONS]   your own SUMO scenario: see\n"
      "                                                 busca sumo -c x --help\n"
      "\n"
      "Runs realisations of a scenario in SUMO: the same ring, vehicles (placement\n"
      "from the CA's stream (seed, k)) and passenger/pickup rules as the CA, with\n"
      "SUMO's car-following model moving the vehicles. Writes one CSV row per\n"
      "realisation in the columns of `busca run` (model \"sumo\"). Parameters come from\n"
      "MODEL.md's defaults, then SCENARIO (its <sumo car_following= sigma= step_length=/>\n"
      "element too), then the flags. Steps, transient and waits are CA steps (1.65 s).\n"
      "A scenario with <sweep> axes runs its whole grid as `busca sweep` does (same\n"
      "point and trial columns), one SUMO session per realisation, one at a time;\n"
      "a flag may not set a swept key. One car-following model per run: stack the\n"
      "CSVs of several runs (busca plot a.csv b.csv --by car_following).\n"
      "\n"
      "model parameters:\n");
  cli_print_param_flags();
  printf(
      "\n"
      "SUMO side:\n"
      "  --car-following M      the same as --model M: a SUMO car-following model\n"
      "                         (default Krauss, or the scenario's <sumo car_following>;\n"
      "                         also IDM, EIDM, ACC, CACC, KraussPS, KraussOrig1, KraussX,\n"
      "                         SmartSK, Daniel1, IDMM, PWagner2009, BKerner, Wiedemann,\n"
      "                         W99). --model, --sigma, --step-length and --pickup are\n"
      "                         parameters (above): CSV columns (car_following, sigma,\n"
      "                         step_length, pickup) and part of the resume check.\n"
      "                         --pickup sumo: SUMO's own persons, busStops and onDemand\n"
      "                         stops pick passengers up (d >= 2; use --step-length 0.55\n"
      "                         or less). CA-only settings (--p-slow,\n"
      "                         --update, --p-lane other than 0 or 1) are refused\n"
      "  --gui                  watch the run in sumo-gui (runs busca-gui, the libtraci\n"
      "                         build, from this program's directory; needs a display,\n"
      "                         e.g. xvfb-run -a on a headless machine). Each realisation\n"
      "                         opens a window; close it to go on\n"
      "  --quit-on-end          with --gui: close each window when its run ends\n"
      "  --keep-files DIR       keep realisation 0's generated network, additional file\n"
      "                         and ring.sumocfg in DIR (plain sumo -c DIR/ring.sumocfg\n"
      "                         runs its vehicles; default: a temporary directory)\n"
      "  --net-cache DIR        build each ring network (netconvert) once and keep it in\n"
      "                         DIR for later realisations and runs (default:\n"
      "                         $XDG_CACHE_HOME/busca, else ~/.cache/busca; safe for\n"
      "                         concurrent runs; delete the directory to clear it)\n"
      "  --no-cache             run netconvert for every realisation, keep nothing\n"
      "\n"
      "outputs:\n"
      "  -o FILE                result CSV (default stdout): rows go to FILE.partial,\n"
      "                         flushed row by row, renamed to FILE when complete (locked:\n"
      "                         a second run on the same FILE refuses at once)\n"
      "  --resume               continue FILE.partial after its last complete row (done\n"
      "                         anyway when it belongs to this run; --resume makes a\n"
      "                         mismatch an error instead of starting afresh)\n"
      "  -n, --dry-run          check everything, print points, realisations and an\n"
      "                         estimate of the run time, run nothing\n"
      "  --state FILE           start from an explicit state: CSV kind,lane,cell,speed\n"
      "                         (cell k has its front at 5.5 k m; lanes from 1; one point)\n"
      "  --fcd FILE             SUMO's own --fcd-output of realisation 0 (buses with\n"
      "                         personNumber, their passengers on board)\n"
      "  --timeseries FILE      realisation 0 per CA step: model,step,time and the result\n"
      "                         table's observables over that step, the columns of busca\n"
      "                         run --timeseries and busca fcd --timeseries (the series\n"
      "                         overlay: busca plot a.csv b.csv -x step -y flow --by model)\n"
      "  -h, --help             this help\n");
  cli_spacetime_usage("realisation 0 (a vehicle in its nearest cell, once per CA step)");
  printf(
      "\n"
      "Progress (realisations done, ETA) is shown on stderr when it is a terminal.\n"
      "Ctrl-C (SIGINT) or SIGTERM stops after the current realisation, keeps\n"
      "FILE.partial and exits with 130 (143); run the same command to continue.\n");
  cli_print_exit_status(stdout);
}


typedef struct sumo_opts {
  busca_scenario sc; /* empty (one point of defaults) without a scenario file */
  int has_sc;
  busca_override ov[MAX_OVERRIDES]; /* parameter flags, applied to every point */
  busca_experiment *e;              /* the grid (points checked) */
  int n_ov;
  busca_params first; /* point 0, resolved */
  size_t points;
  int32_t trials;
  const char *scenario, *state, *out, *fcd, *keep, *timeseries;
  const char *net_cache; /* --net-cache DIR */
  int no_cache;          /* --no-cache */
  char cache_dir[PATH_MAX]; /* the network cache used ("" = none) */
  cli_spacetime spacetime;
  const char *car_following; /* model when no model key or flag is given */
  int cf_flag;               /* --car-following given */
  int model_swept;
  int gui, quit_on_end, resume, dry_run;
} sumo_opts;

/* The scenario's <sumo car_following=> is the model of this SUMO run unless
 * a model key or flag says otherwise (sigma and step_length of <sumo> are
 * parameters: busca_scenario_read sets them). */
static int sumo_settings(sumo_opts *o) {
  const char *cf = busca_scenario_sumo_get(&o->sc, "car_following");
  if (cf && !o->cf_flag) o->car_following = cf;
  return 1;
}

static int load_scenario(sumo_opts *o) {
  busca_diag diag;
  if (busca_scenario_read(o->scenario, &o->sc, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  o->has_sc = 1;
  for (size_t a = 0; a < o->sc.n_axes; a++)
    if (!strcmp(o->sc.axes[a].key, "model")) o->model_swept = 1;
  for (size_t a = 0; a < o->sc.n_axes; a++)
    if (!strcmp(o->sc.axes[a].key, "trials")) {
      cli_error(CMD, "%s:%d: trials cannot be swept (set it once; points x trials is the grid)",
                o->scenario, o->sc.axes[a].line);
      return 0;
    }
  return sumo_settings(o);
}

static const char *const value_options[] = {"-o",         "--state",         "--fcd",
                                            "--keep-files", "--car-following", "--timeseries",
                                            "--net-cache"};
static const char *const flag_options[] = {"--gui", "--quit-on-end", "--resume", "--dry-run",
                                           "-n",    "--no-cache"};

static int takes_value(const char *arg) {
  if (strchr(arg, '=')) return 0;
  if (cli_spacetime_takes_value(arg)) return 1;
  for (size_t k = 0; k < sizeof value_options / sizeof value_options[0]; ++k)
    if (!strcmp(arg, value_options[k])) return 1;
  const busca_param_info *info = busca_params_find(arg);
  return info && !strcmp(arg, info->flag);
}

static int is_flag_option(const char *arg) {
  for (size_t k = 0; k < sizeof flag_options / sizeof flag_options[0]; ++k)
    if (!strcmp(arg, flag_options[k])) return 1;
  return 0;
}

/* 1 if argv[*i] was one of our options (*bad set on a bad value). */
static int parse_option(int argc, char **argv, int *i, sumo_opts *o, int *bad) {
  int r = cli_spacetime_option(CMD, argc, argv, i, &o->spacetime);
  if (r) return r < 0 ? (*bad = 1) : 1;
  const char **files[] = {&o->out, &o->state, &o->fcd, &o->keep, &o->car_following,
                          &o->timeseries};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
    const char *v = cli_option(CMD, argc, argv, i, value_options[k], bad);
    if (*bad) return 1;
    if (v) {
      *files[k] = v;
      if (k == 4) o->cf_flag = 1;
      return 1;
    }
  }
  const char *v = cli_option(CMD, argc, argv, i, "--net-cache", bad);
  if (*bad) return 1;
  if (v) {
    if (!v[0]) {
      cli_error(CMD, "bad value '' for --net-cache: allowed is a directory");
      return *bad = 1;
    }
    o->net_cache = v;
    return 1;
  }
  int *flags[] = {&o->gui, &o->quit_on_end, &o->resume, &o->dry_run, &o->dry_run, &o->no_cache};
  for (size_t k = 0; k < sizeof flags / sizeof flags[0]; ++k)
    if (!strcmp(argv[*i], flag_options[k])) {
      *flags[k] = 1;
      return 1;
    }
  return 0;
}

/* Parameter flag at argv[*i]: checked, and kept as an override of every
 * point. 1 taken, 0 not a parameter flag, -1 error (reported). */
static int parse_param_flag(int argc, char **argv, int *i, sumo_opts *o) {
  int i0 = *i;
  busca_params scratch = busca_params_default();
  int r = cli_param_flag(CMD, argc, argv, i, &scratch);
  if (r <= 0) return r;
  char name[64];
  const char *arg = argv[i0], *eq = strchr(arg, '=');
  size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
  snprintf(name, sizeof name, "%.*s", (int)len, arg);
  const busca_param_info *info = busca_params_find(name);
  for (size_t a = 0; o->has_sc && a < o->sc.n_axes; a++)
    if (!strcmp(o->sc.axes[a].key, info->key)) {
      cli_error(CMD, "%s sets %s, which %s:%d sweeps: drop the flag or the <sweep>", info->flag,
                info->key, o->scenario, o->sc.axes[a].line);
      return -1;
    }
  if (o->n_ov == MAX_OVERRIDES) {
    cli_error(CMD, "more than %d parameter flags", MAX_OVERRIDES);
    return -1;
  }
  o->ov[o->n_ov].key = info->key;
  o->ov[o->n_ov].value = eq ? eq + 1 : argv[i0 + 1];
  o->n_ov++;
  return 1;
}

/* Resolved parameters of grid point k (the experiment checked them). */
static busca_status point_params(const sumo_opts *o, size_t k, busca_params *p,
                                 busca_diag *diag) {
  (void)diag;
  *p = *busca_experiment_point(o->e, (int64_t)k);
  return BUSCA_OK;
}

/* Builds the grid (busca_experiment: the same points and rows as busca
 * sweep), checking every point before any SUMO run; fills first, points
 * and trials. */
static int check_points(sumo_opts *o) {
  if (o->cf_flag) {
    if (o->n_ov == MAX_OVERRIDES) {
      cli_error(CMD, "more than %d parameter flags", MAX_OVERRIDES);
      return 0;
    }
    o->ov[o->n_ov].key = "model";
    o->ov[o->n_ov].value = o->car_following;
    o->n_ov++;
  }
  busca_experiment_def def;
  memset(&def, 0, sizeof def);
  def.sc = o->has_sc ? &o->sc : NULL;
  def.source = o->scenario ? o->scenario : "busca sumo";
  def.ov = o->ov;
  def.n_ov = (size_t)o->n_ov;
  def.default_model = o->car_following;
  def.require_family = 1;
  busca_diag diag;
  busca_diag_clear(&diag);
  o->e = busca_experiment_create(&def, &diag);
  if (!o->e) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  o->points = (size_t)busca_experiment_points(o->e);
  /* refused: no vehicles; warned: a stop spacing that does not divide L... */
  size_t warned = 0;
  for (size_t k = 0; k < o->points; k++) {
    char warn[512], where[512];
    busca_diag_clear(&diag);
    busca_status st = busca_params_sanity(busca_experiment_point(o->e, (int64_t)k),
                                          o->state != NULL, warn, sizeof warn, &diag);
    if (st != BUSCA_OK || (warn[0] && warned++ == 0)) {
      busca_experiment_describe_point(o->e, (int64_t)k, where, sizeof where);
      const char *text = st != BUSCA_OK ? diag.message : warn;
      if (o->points > 1)
        cli_error(CMD, "%s%s: point %zu%s: %s", st != BUSCA_OK ? "" : "warning: ",
                  o->scenario ? o->scenario : "busca sumo", k, where, text);
      else
        cli_error(CMD, "%s%s", st != BUSCA_OK ? "" : "warning: ", text);
      if (st != BUSCA_OK) return 0;
    }
  }
  o->first = *busca_experiment_point(o->e, 0);
  o->trials = o->first.trials;
  if (o->state && o->points > 1) {
    cli_error(CMD, "--state gives one initial state, but %s has %zu points: use a scenario "
                   "without <sweep>", o->scenario, o->points);
    return 0;
  }
  return 1;
}

static int check_sumo_values(const sumo_opts *o) {
  busca_diag diag;
  if (busca_cosim_check_car_following(o->car_following, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 0;
  }
  if (o->resume && !o->out) {
    cli_error(CMD, "--resume needs -o FILE (stdout cannot be resumed)");
    return 0;
  }
  if (o->quit_on_end && !o->gui) {
    cli_error(CMD, "--quit-on-end only applies with --gui");
    return 0;
  }
  if (o->no_cache && o->net_cache) {
    cli_error(CMD, "--no-cache and --net-cache exclude each other");
    return 0;
  }
  return 1;
}

/* The network cache: --net-cache DIR, none with --no-cache, else
 * $BUSCA_NET_CACHE or the per-user default ($XDG_CACHE_HOME/busca,
 * ~/.cache/busca; none when neither variable is set). The choice goes into
 * BUSCA_NET_CACHE for the worker processes of the grid. */
static void choose_cache(sumo_opts *o) {
  o->cache_dir[0] = '\0';
  if (o->net_cache) snprintf(o->cache_dir, sizeof o->cache_dir, "%s", o->net_cache);
  else if (!o->no_cache && !busca_net_cache_env_dir(o->cache_dir, sizeof o->cache_dir))
    o->cache_dir[0] = '\0';
  setenv("BUSCA_NET_CACHE", o->cache_dir, 1);
}

/* First pass: help, unknown options, the scenario file. 0, 2 or -1 (help). */
static int scan_args(int argc, char **argv, sumo_opts *o) {
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
    if (argv[i][0] == '-') {
      if (takes_value(argv[i])) i++;
      else if (!is_flag_option(argv[i]) && !strchr(argv[i], '=')) {
        cli_unknown_option(CMD, argv[i]);
        return EXIT_USAGE;
      }
    } else if (o->scenario) {
      cli_error(CMD, "more than one scenario file ('%s' and '%s')", o->scenario, argv[i]);
      return EXIT_USAGE;
    } else {
      o->scenario = argv[i];
    }
  }
  return 0;
}

/* 0 = ok, 2 = usage error, -1 = help printed. */
static int parse(int argc, char **argv, sumo_opts *o) {
  busca_cosim_def def = busca_cosim_def_default();
  memset(o, 0, sizeof *o);
  cli_spacetime_init(&o->spacetime);
  o->car_following = def.car_following;
#ifdef BUSCA_SUMO_GUI
  o->gui = 1; /* busca-gui always drives sumo-gui */
#endif
  int r = scan_args(argc, argv, o);
  if (r) return r;
  if (o->scenario && !load_scenario(o)) return EXIT_USAGE;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') continue;
    int bad = 0;
    r = parse_param_flag(argc, argv, &i, o);
    if (r < 0) return EXIT_USAGE;
    if (r > 0) continue;
    if (parse_option(argc, argv, &i, o, &bad)) {
      if (bad) return EXIT_USAGE;
      continue;
    }
    cli_unknown_option(CMD, argv[i]);
    return EXIT_USAGE;
  }
  if (o->out && !strcmp(o->out, "-")) o->out = NULL;
  if (!cli_spacetime_check(CMD, &o->spacetime)) return EXIT_USAGE;
  if (!check_sumo_values(o) || !check_points(o)) return EXIT_USAGE;
  choose_cache(o);
  return 0;
}

/* ---- --gui: the libtraci build ------------------------------------------------- */

#ifndef BUSCA_SUMO_GUI
/* Replaces this process by busca-gui from the same directory. */
static int exec_gui(int argc, char **argv) {
  char self[PATH_MAX], path[PATH_MAX + 16];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    cli_error(CMD, "--gui: cannot find this program's directory (/proc/self/exe: %s)",
              strerror(errno));
    return EXIT_FAILURE_RUN;
  }
  self[n] = '\0';
  char *slash = strrchr(self, '/');
  if (slash) *slash = '\0';
  snprintf(path, sizeof path, "%s/busca-gui", self);
  char **args = calloc((size_t)argc + 2, sizeof *args);
  if (!args) {
    cli_error(CMD, "out of memory");
    return EXIT_FAILURE_RUN;
  }
  args[0] = path;
  for (int i = 0; i < argc; ++i) args[i + 1] = argv[i];
  execv(path, args);
  cli_error(CMD, "--gui runs %s (the libtraci build, which drives sumo-gui): %s", path,
            strerror(errno));
  free(args);
  return EXIT_FAILURE_RUN;
}
#endif

#ifdef BUSCA_SUMO_GUI
/* Fails fast when sumo-gui could not open a window. */
static int gui_ready(int quit_on_end) {
  const char *display = getenv("DISPLAY");
  if (!display || !display[0]) {
    cli_error(CMD, "--gui needs a display, and $DISPLAY is not set (on a headless machine: "
                   "xvfb-run -a busca sumo --gui ...)");
    return 0;
  }
  if (quit_on_end) {
    static const char *const quit[] = {"--quit-on-end", "true"};
    busca_diag diag;
    if (busca_sumo_set_extra_options(2, quit, &diag) != BUSCA_OK) {
      cli_error(CMD, "%s", diag.message);
      return 0;
    }
  }
  return 1;
}
#endif

int cli_sumo_gui(int quit_on_end, int argc, char **argv, int *exit_code) {
#ifdef BUSCA_SUMO_GUI
  (void)argc;
  (void)argv;
  if (gui_ready(quit_on_end)) return 0;
  *exit_code = EXIT_USAGE;
  return 1;
#else
  (void)quit_on_end;
  *exit_code = exec_gui(argc, argv); /* returns only when it failed */
  return 1;
#endif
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

static int make_work_dir(const sumo_opts *o, int keep, char *dir, size_t size) {
  if (keep) {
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

/* ---- SUMO_HOME ---------------------------------------------------------------------- */

#ifndef BUSCA_SUMO_HOME
#define BUSCA_SUMO_HOME "/usr/share/sumo"
#endif

/* Where SUMO_HOME came from, for --dry-run: "" = the environment. */
static const char *sumo_home_origin = "";

/* SUMO reads $SUMO_HOME/data/xsd to validate an XML file that names its
 * schema (without it: "unable to resolve host/address 'sumo.dlr.de'"), and
 * sumo-gui and SUMO's Python tools need it too; Debian's package does not
 * set it. When it is unset or empty, busca sets it, for SUMO in this process
 * and its sumo-gui child, to the SUMO it was built with (BUSCA_SUMO_HOME,
 * from CMake's SUMO package) or /usr/share/sumo, whichever has data/xsd. */
static void find_sumo_home(void) {
  const char *home = getenv("SUMO_HOME");
  if (home && *home) return;
  static const char *const candidates[] = {BUSCA_SUMO_HOME, "/usr/share/sumo"};
  for (size_t k = 0; k < sizeof candidates / sizeof candidates[0]; ++k) {
    char xsd[PATH_MAX];
    snprintf(xsd, sizeof xsd, "%s/data/xsd", candidates[k]);
    if (access(xsd, R_OK) == 0 && setenv("SUMO_HOME", candidates[k], 1) == 0) {
      sumo_home_origin = " (set by busca: the environment had none)";
      return;
    }
  }
  sumo_home_origin = " (unset, and no SUMO data found: SUMO cannot validate XML files)";
}

/* ---- --dry-run ------------------------------------------------------------------- */

static int dry_run(const sumo_opts *o) {
  double updates = 0, seconds = 0, sumo_steps = 0;
  for (size_t k = 0; k < o->points; k++) {
    busca_params p;
    if (point_params(o, k, &p, NULL) != BUSCA_OK) return EXIT_FAILURE_RUN; /* checked */
    double substeps = (double)(p.transient + p.steps) * BUSCA_STEP_SECONDS / p.step_length;
    double u = (double)busca_road_def_vehicles(&p.road) * substeps * p.trials;
    updates += u;
    sumo_steps += substeps * p.trials;
    seconds += SETUP_SECONDS * p.trials + u / (p.road.lanes > 1 ? RATE_LANES : RATE_ONE_LANE) *
                                              (p.pickup ? PICKUP_SUMO_FACTOR : 1.0);
  }
  printf("%s: %zu points x %d trials = %lld realisations, %.3g SUMO steps, %.3g "
         "vehicle-updates, about %.*f s on one core (%s)\n",
         o->scenario ? o->scenario : "busca sumo", o->points, (int)o->trials,
         (long long)o->points * o->trials, sumo_steps, updates, seconds < 10 ? 1 : 0, seconds,
         o->gui ? "sumo-gui over TraCI is slower" : "libsumo");
  /* every axis's values, in grid order (the last varies fastest) */
  for (size_t a = 0; o->has_sc && a < o->sc.n_axes; a++) {
    printf("%s: %zu value%s:", o->sc.axes[a].key, o->sc.axes[a].n_values,
           o->sc.axes[a].n_values == 1 ? "" : "s");
    for (size_t v = 0; v < o->sc.axes[a].n_values; v++) printf(" %s", o->sc.axes[a].values[v]);
    putchar('\n');
  }
  const char *home = getenv("SUMO_HOME");
  printf("SUMO_HOME=%s%s\n", home ? home : "", sumo_home_origin);
  printf("network cache=%s\n", o->cache_dir[0] ? o->cache_dir : "(none: built per realisation)");
  return fflush(stdout) == 0 ? 0 : EXIT_FAILURE_RUN;
}

/* ---- runs -------------------------------------------------------------------------- */


typedef struct progress_ctx {
  cli_progress progress;
  const char *what;
  double done, total, steps; /* realisations (this session), CA steps of one */
} progress_ctx;

/* After each CA step: progress, and realisation 0's time series. */
typedef struct step_ctx {
  progress_ctx *prog;
  busca_series_writer *series;
} step_ctx;

static busca_status step_hook(void *user, const busca_cosim *c, busca_diag *diag) {
  step_ctx *s = user;
  progress_ctx *p = s->prog;
  if (p->progress.enabled)
    cli_progress_update(&p->progress, p->what,
                        p->done + (double)busca_cosim_time(c) / (p->steps > 0 ? p->steps : 1),
                        p->total);
  const busca_step_record *r = s->series ? busca_cosim_last_record(c) : NULL;
  return r ? busca_series_writer_add(s->series, r, diag) : BUSCA_OK;
}

typedef struct first_outputs {
  char fcd_tmp[PATH_MAX];
  busca_spacetime *st;
  busca_series_writer *series; /* --timeseries of realisation 0 */
} first_outputs;

static busca_status finish_first(const sumo_opts *o, first_outputs *f, busca_diag *diag) {
  if (f->series) {
    busca_series_writer *w = f->series;
    f->series = NULL;
    busca_status st = busca_series_writer_finish(w, diag);
    if (st != BUSCA_OK) return st;
  }
  if (o->fcd) {
    busca_status st = busca_atomic_install(f->fcd_tmp, o->fcd, diag);
    f->fcd_tmp[0] = '\0';
    if (st != BUSCA_OK) return st;
  }
  if (o->spacetime.path) {
    char title[256], prefix[96];
    snprintf(prefix, sizeof prefix, "SUMO %s, %g s steps", busca_params_models(NULL)[o->first.model],
             o->first.step_length);
    cli_spacetime_title(prefix, &o->first.road, title, sizeof title);
    return cli_spacetime_write(&o->spacetime, f->st, title, 1, diag);
  }
  return BUSCA_OK;
}

typedef struct run_ctx {
  const sumo_opts *o;
  const busca_state *state;
  const char *dir;
  const char *rest; /* work directory of realisations 1, ... when dir is kept */
  FILE *out;
  const char *out_name;
  int64_t start, next, total;
} run_ctx;

/* Realisation r: one fresh SUMO session, one flushed CSV row. */
static busca_status run_one(run_ctx *rc, int64_t r, first_outputs *f, progress_ctx *prog,
                            busca_diag *diag) {
  const sumo_opts *o = rc->o;
  int64_t point = r / o->trials;
  int32_t trial = (int32_t)(r % o->trials);
  busca_cosim_def def = busca_cosim_def_default();
  busca_status st = point_params(o, (size_t)point, &def.params, diag);
  if (st != BUSCA_OK) return st;
  def.car_following = busca_params_models(NULL)[def.params.model];
  def.step_length = def.params.step_length;
  def.sigma = def.params.sigma;
  def.pickup = def.params.pickup;
  def.net_cache = o->cache_dir[0] ? o->cache_dir : NULL;
  def.work_dir = r > 0 && rc->rest ? rc->rest : rc->dir; /* --keep-files: realisation 0 */
  def.program = o->gui ? "sumo-gui" : NULL;
  def.fcd_output = r == 0 && o->fcd ? f->fcd_tmp : NULL;
  prog->steps = (double)(def.params.transient + def.params.steps);
  step_ctx sc = {prog, r == 0 ? f->series : NULL};
  def.lazy = sc.series == NULL; /* reads on demand unless a time series wants every step */
  busca_cosim_hooks hooks = {&sc, step_hook};
  busca_observables obs;
  st = busca_cosim_run(&def, trial, rc->state, r == 0 ? f->st : NULL,
                       prog->progress.enabled || sc.series ? &hooks : NULL, &obs, diag);
  if (st == BUSCA_OK && r == 0) st = finish_first(o, f, diag);
  if (st != BUSCA_OK) return st;
  busca_csv_row row = busca_experiment_csv_row(&def.params, point, trial, &obs);
  if (busca_csv_write_row(rc->out, &row) != BUSCA_OK || fflush(rc->out) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", rc->out_name,
                          strerror(errno));
  return BUSCA_OK;
}

/* Realisations start..total-1; stops between two when a signal came. */
static busca_status run_all(run_ctx *rc, busca_diag *diag) {
  const sumo_opts *o = rc->o;
  first_outputs f;
  memset(&f, 0, sizeof f);
  busca_status st = BUSCA_OK;
  if (rc->start == 0 && o->fcd) {
    /* SUMO writes its FCD in the work directory; finish_first delivers it */
    int n = snprintf(f.fcd_tmp, sizeof f.fcd_tmp, "%s/fcd.%ld.xml", rc->dir, (long)getpid());
    if (n < 0 || (size_t)n >= sizeof f.fcd_tmp)
      st = busca_diag_set(diag, BUSCA_ERR_RANGE, "work directory path too long: '%s'", rc->dir);
    else if (busca_atomic_check(o->fcd, diag) != BUSCA_OK)
      st = diag->status;
  }
  if (st == BUSCA_OK && rc->start == 0 && o->timeseries) {
    f.series = busca_series_writer_open(o->timeseries, busca_params_models(NULL)[o->first.model],
                                        o->first.road.cells, o->first.road.lanes, 0, -1, diag);
    if (!f.series) st = diag->status;
  }
  if (rc->start == 0 && o->spacetime.path) {
    f.st = busca_spacetime_create(o->first.road.cells, o->first.road.lanes, 0,
                                  o->first.transient + o->first.steps + 1, diag);
    if (!f.st) st = diag->status;
  }
  progress_ctx prog;
  cli_progress_init(&prog.progress);
  prog.what = rc->start ? "busca sumo: realisations (resumed)" : "busca sumo: realisations";
  prog.total = (double)(rc->total - rc->start);
  cli_signals_catch();
  for (rc->next = rc->start; rc->next < rc->total && st == BUSCA_OK; ++rc->next) {
    if (cli_stop_signal) break;
    prog.done = (double)(rc->next - rc->start);
    st = run_one(rc, rc->next, &f, &prog, diag);
  }
  if (st == BUSCA_OK && cli_stop_signal && rc->next < rc->total) st = BUSCA_ERR_INTERRUPTED;
  if (st != BUSCA_OK && st != BUSCA_ERR_INTERRUPTED && cli_stop_signal) {
    /* e.g. Ctrl-C also reached a sumo-gui child: the realisation is lost */
    st = BUSCA_ERR_INTERRUPTED;
  }
  cli_signals_restore();
  cli_progress_done(&prog.progress);
  if (f.fcd_tmp[0]) unlink(f.fcd_tmp);
  busca_series_writer_abort(f.series); /* not finished: realisation 0 did not complete */
  busca_spacetime_destroy(f.st);
  return st;
}

/* Opens the output: stdout, or FILE.partial (locked) resumed or afresh. */
static FILE *open_output(const sumo_opts *o, busca_resume *res, int64_t total,
                         int64_t *start) {
  *start = 0;
  busca_diag diag;
  busca_diag_clear(&diag);
  if (!res) {
    if (busca_csv_write_header(stdout) == BUSCA_OK && fflush(stdout) == 0) return stdout;
    cli_error(CMD, "cannot write to stdout: %s", strerror(errno));
    return NULL;
  }
  const char *partial = busca_resume_partial(res);
  busca_resume_plan plan = {0, -1};
  if (busca_resume_plan_file(res, total, busca_experiment_expected_row, o->e, &plan, &diag) != BUSCA_OK) {
    if (o->resume) {
      cli_error(CMD, "cannot resume %s: %s (remove it to start afresh)", partial, diag.message);
      return NULL;
    }
    cli_error(CMD, "warning: %s is not a partial run of this one (%s); starting afresh",
              partial, diag.message);
    plan.start = 0;
    plan.offset = -1;
  }
  FILE *fp = busca_resume_open(res, &plan, &diag);
  if (!fp) {
    cli_error(CMD, "%s", diag.message);
    return NULL;
  }
  if (plan.start > 0)
    cli_error(CMD, "resuming %s after %lld of %lld realisations%s", partial,
              (long long)plan.start, (long long)total,
              o->fcd || o->spacetime.path || o->timeseries
                  ? " (--fcd, --timeseries and --spacetime are of realisation 0: not "
                                       "written again)" : "");
  *start = plan.start;
  return fp;
}


/* The run proper, into -o FILE (res) or stdout; returns the exit code. */
static int run_grid(const sumo_opts *o, const busca_state *state, const char *dir,
                    const char *rest, busca_resume *res) {
  const char *partial = res ? busca_resume_partial(res) : NULL;
  run_ctx rc = {o, state, dir, rest, NULL, partial ? partial : res ? o->out : "stdout", 0, 0, 0};
  rc.total = (int64_t)o->points * o->trials;
  /* realisation 0's outputs fail before the result file is opened */
  const char *first[] = {o->fcd, o->timeseries};
  for (size_t k = 0; k < sizeof first / sizeof first[0]; ++k) {
    busca_diag d;
    busca_diag_clear(&d);
    if (first[k] && busca_atomic_check(first[k], &d) != BUSCA_OK) {
      cli_error(CMD, "%s", d.message);
      busca_resume_end(res);
      return EXIT_FAILURE_RUN;
    }
  }
  rc.out = open_output(o, res, rc.total, &rc.start);
  if (!rc.out) {
    busca_resume_end(res);
    return EXIT_FAILURE_RUN;
  }
  busca_diag diag;
  busca_diag_clear(&diag);
  busca_status st = run_all(&rc, &diag);
  if (st == BUSCA_ERR_INTERRUPTED) {
    int sig = cli_stop_signal ? (int)cli_stop_signal : SIGINT;
    if (partial)
      cli_error(CMD, "interrupted after %lld of %lld realisations; %s keeps the rows done: run "
                     "the same command again to resume",
                (long long)rc.next, (long long)rc.total, partial);
    else
      cli_error(CMD, "interrupted after %lld of %lld realisations; the output is incomplete "
                     "(with -o FILE a run can be resumed)",
                (long long)rc.next, (long long)rc.total);
    busca_resume_end(res);
    return 128 + sig;
  }
  if (st == BUSCA_OK && res) st = busca_resume_finish(res, &diag);
  else if (res) busca_resume_end(res);
  else if (st == BUSCA_OK && (fflush(stdout) != 0 || ferror(stdout)))
    st = busca_diag_set(&diag, BUSCA_ERR_IO, "cannot write to stdout: %s", strerror(errno));
  if (st != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message[0] ? diag.message : busca_status_str(st));
    return EXIT_FAILURE_RUN;
  }
  return 0;
}

static int run_command(const sumo_opts *o) {
  busca_diag diag;
  busca_diag_clear(&diag);
  busca_state state;
  memset(&state, 0, sizeof state);
  if (o->state && (busca_statefile_read(o->state, &state, &diag) != BUSCA_OK ||
                   busca_state_fits(&o->first, &state, &diag) != BUSCA_OK)) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return EXIT_FAILURE_RUN;
  }
  char dir[PATH_MAX], rest[PATH_MAX];
  busca_resume *res = o->out ? busca_resume_begin(o->out, &diag) : NULL;
  if (o->out && !res) {
    cli_error(CMD, "%s", diag.message);
    busca_state_free(&state);
    return EXIT_FAILURE_RUN;
  }
  int more = o->keep && (int64_t)o->points * o->trials > 1;
  if (!make_work_dir(o, o->keep != NULL, dir, sizeof dir) ||
      (more && !make_work_dir(o, 0, rest, sizeof rest))) {
    if (!o->keep) remove_work_dir(dir);
    busca_resume_end(res);
    busca_state_free(&state);
    return EXIT_FAILURE_RUN;
  }
  int rc = run_grid(o, o->state ? &state : NULL, dir, more ? rest : NULL, res);
  busca_state_free(&state);
  if (!o->keep) remove_work_dir(dir);
  if (more) remove_work_dir(rest);
  return rc;
}

int cli_sumo_main(int argc, char **argv) {
  if (cli_netsim_wanted(argc, argv)) return cli_netsim_main(argc, argv); /* -c / --net */
  sumo_opts o;
  find_sumo_home();
  int r = parse(argc, argv, &o);
  if (r < 0) usage();
  if (r == 0 && o.gui && !o.dry_run && cli_sumo_gui(o.quit_on_end, argc, argv, &r)) {
    busca_experiment_destroy(o.e);
    busca_scenario_free(&o.sc);
    return r;
  }
  if (r == 0) r = o.dry_run ? dry_run(&o) : run_command(&o);
  busca_experiment_destroy(o.e);
  busca_scenario_free(&o.sc);
  return r < 0 ? 0 : r;
}

#endif
