/* cli_sweep.c - `busca sweep`: scenario file + flags -> busca_experiment ->
 * an executor -> CSV. CA-only grids run on busca_sweep (threads, trials in
 * SIMD lockstep); grids with SUMO points on busca_exec_local (threads, and a
 * worker process `busca _worker sweep ARGS...` per thread for the SUMO
 * realisations). The rows are the same bytes either way, for any --jobs.
 *
 * Output invariants: the file (FILE.partial while running) always holds the
 * header and then complete rows 0..k-1 in realisation order, each flushed
 * before the next is written, so an interruption at any moment leaves at
 * most one incomplete trailing line, which a resume truncates. A resume
 * first checks that every kept row is the row this scenario would write at
 * that index (same point, trial and parameter columns), so a .partial left
 * by another scenario is never extended. FILE appears only complete (rename
 * after fsync). Everything printed goes through report() or usage(). */
#define _POSIX_C_SOURCE 200809L

#include "cli_sweep.h"

#include "cli.h"
#include "cli_shard.h"

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "busca_csv.h"
#include "busca_sanity.h"
#include "busca_exec.h"
#include "busca_exec_mpi.h"
#include "busca_experiment.h"
#include "busca_resume.h"
#include "busca_scenario_xml.h"
#include "busca_sweep.h"

enum { MAX_THREADS = 1024 };

typedef struct options {
  const char *scenario;
  const char *output; /* NULL or "-" = stdout */
  int threads;        /* --jobs: 0 = online CPUs */
  busca_override ov[BUSCA_EXPERIMENT_MAX_OVERRIDES]; /* parameter flags */
  size_t n_ov;
  int no_lockstep;    /* --lockstep no: one realisation at a time */
  int64_t shard, shards; /* --shard I/N (default 0/1: the whole grid) */
  int sharded;           /* --shard given: a shard file */
  int resume, quiet, help, dry_run;
} options;

typedef struct cli {
  const busca_scenario *sc;
  busca_experiment *e;
  FILE *out;
  busca_resume *res;    /* -o FILE: the locked FILE.partial (or a direct output) */
  const char *out_name; /* for messages */
  int64_t start;        /* first realisation run in this session */
  int show_progress;
  int progress_shown;
  int argc; /* the command line, for worker processes */
  char **argv;
  int mpi, rank;      /* started by mpirun (busca_exec_mpi), this rank */
  int64_t shard, shards;
  char suffix[96];    /* a shard file's row suffix ",I/N,total", else "" */
} cli;

static void report(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

static void report(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("busca sweep: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

/* Command line ------------------------------------------------------------ */

static void usage(FILE *fp) {
  size_t n;
  const busca_param_info *t = busca_params_table(&n);
  fprintf(fp,
          "usage: busca sweep SCENARIO [--jobs K] [-o FILE] [--resume] [--quiet]\n"
          "                            [--dry-run] [--lockstep yes|no] [--shard I/N]\n"
          "                            [PARAMETER FLAGS]\n"
          "       mpirun -n K busca sweep SCENARIO [-o FILE] ...\n"
          "\n"
          "Runs every grid point x trial of a scenario file and writes one CSV row\n"
          "per realisation, in realisation order (r = point * trials + trial): the\n"
          "same bytes for any --jobs. Both model families: a point whose model is ca\n"
          "runs the CA (on threads), any other model SUMO's car-following model (in\n"
          "worker processes, one SUMO session each: libsumo allows one per process).\n"
          "<sweep key=\"model\" values=\"ca Krauss IDM\"/> compares them in one run;\n"
          "then CA-only keys (p_slow, update, ...) apply to the CA points and\n"
          "SUMO-only keys (sigma, step_length) to the SUMO points. Row k is the row\n"
          "of the single run of point k (busca run / busca sumo), byte for byte.\n"
          "The parameter flags of busca run (--trials 5, --cells 200, --sigma 0.2,\n"
          "...) override the file at every point; a flag may not set a swept key.\n"
          "\n"
          "options:\n"
          "  -o, --output FILE  write to FILE: rows go to FILE.partial while running\n"
          "                     (flushed row by row), renamed to FILE when complete;\n"
          "                     without -o (or with -o -) rows go to stdout; FILE.partial\n"
          "                     is locked: a second run on the same FILE refuses at once\n"
          "  -j, --jobs K       threads, each with at most one SUMO worker process\n"
          "                     (default 0 = all %d online CPUs; --threads K is the same)\n"
          "      --resume       continue FILE.partial after its last complete row\n"
          "                     (done automatically when FILE.partial exists and\n"
          "                     belongs to this scenario; --resume makes a\n"
          "                     mismatch an error instead of starting afresh)\n"
          "  -q, --quiet        no progress line and no summary on stderr\n"
          "  -n, --dry-run      check every point, print each axis's values, the size\n"
          "                     and an estimate of the run time; run nothing\n"
          "      --lockstep yes|no  yes (default): a thread runs up to 16 trials of a\n"
          "                     point together, in SIMD lockstep where the CPU and the\n"
          "                     point allow (one lane, parallel update); no: one\n"
          "                     realisation at a time. The rows are the same bytes.\n"
          "      --shard I/N    only realisations r = I, I+N, I+2N, ... (0 <= I < N), for\n"
          "                     array jobs: FILE is a shard file (the rows plus columns\n"
          "                     shard = I/N and realisations = the grid's total),\n"
          "                     resumable like any output; busca merge joins the N\n"
          "                     files into the unsharded bytes\n"
          "  -h, --help         this text\n"
          "\n"
          "Progress (realisations, ETA weighted by cost: a SUMO realisation costs\n"
          "hundreds of CA ones) is shown on stderr when it is a terminal. Ctrl-C (SIGINT) or\n"
          "SIGTERM stops after the realisations in progress, keeps FILE.partial and\n"
          "exits with 130 (143); run the same command again to continue. A second\n"
          "Ctrl-C stops at once (the next run drops the cut-off last line).\n"
          "\n"
          "Started by mpirun (OpenMPI), the realisations are spread over the ranks\n"
          "(rank 0 hands the next one to whichever rank is free, and computes too),\n"
          "one realisation at a time per rank, SUMO ones in the rank's own process:\n"
          "start one rank per core. Only rank 0 writes; FILE has the bytes of a run\n"
          "without mpirun, and a killed job resumes like any run.\n"
          "\n"
          "scenario file (XML):\n"
          "  <busca-scenario name=\"fd-single-lane\" seed=\"1\" trials=\"50\">\n"
          "    <!-- comments are allowed -->\n"
          "    <param key=\"cells\" value=\"500\"/>\n"
          "    <sweep key=\"bus_fraction\" values=\"0 1\"/>\n"
          "    <sweep key=\"density\" from=\"0.02\" to=\"0.98\" step=\"0.02\"/>\n"
          "    <sweep key=\"alpha\" log10-from=\"-3\" log10-to=\"-1\" count=\"21\"/>\n"
          "  </busca-scenario>\n"
          "  <param> fixes a value (any key may also be a root attribute); <sweep>\n"
          "  adds an axis. The grid is the product of the axes in file order, the\n"
          "  last varying fastest; no <sweep> means one point. trials cannot be\n"
          "  swept. Realisation `trial` of a point uses the random stream\n"
          "  (seed, trial), as `busca run` does.\n"
          "\n"
          "keys:\n",
          busca_sweep_online_cpus());
  for (size_t k = 0; k < n; k++)
    fprintf(fp, "  %-13s %s; %s\n", t[k].key, t[k].help, t[k].allowed);
  fprintf(fp, "\nparameter flags (override the file at every point):\n");
  cli_print_param_flags();
  cli_print_exit_status(fp);
}

static int parse_threads(const char *flag, const char *s, int *out) {
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || end == s || *end || v < 0 || v > MAX_THREADS) {
    report("bad value '%s' for %s: allowed is an integer in [0, %d] (0 = all CPUs)", s, flag,
           MAX_THREADS);
    return 0;
  }
  *out = (int)v;
  return 1;
}

/* Value of option `name` at argv[*i]: "--name=V", "--name V" or "-x V". */
static const char *option_value(int argc, char **argv, int *i, const char *lng,
                                const char *shrt, int *matched) {
  const char *a = argv[*i];
  size_t n = strlen(lng);
  *matched = 0;
  if (!strncmp(a, lng, n) && a[n] == '=') {
    *matched = 1;
    return a + n + 1;
  }
  if (strcmp(a, lng) && strcmp(a, shrt)) return NULL;
  *matched = 1;
  if (*i + 1 >= argc) {
    report("option %s needs a value (see busca sweep --help)", a);
    return NULL;
  }
  return argv[++*i];
}

/* A parameter flag of busca run ("--trials 5", "--sigma=0.2"): checked and
 * kept as an override. 1 taken; *matched -1 after an error (reported). */
static int param_flag(int argc, char **argv, int *i, options *o, int *matched) {
  const char *a = argv[*i];
  char name[64];
  size_t len = strcspn(a, "=");
  *matched = 0;
  if (len >= sizeof name || strncmp(a, "--", 2)) return 0;
  memcpy(name, a, len);
  name[len] = '\0';
  const busca_param_info *info = busca_params_find(name);
  if (!info || strcmp(name, info->flag)) return 0;
  *matched = -1;
  const char *value = a[len] == '=' ? a + len + 1 : NULL;
  if (!value) {
    if (*i + 1 >= argc) {
      report("option %s needs a value (see busca sweep --help)", a);
      return 1;
    }
    value = argv[++*i];
  }
  busca_params scratch = busca_params_default();
  busca_diag d;
  busca_diag_clear(&d);
  if (busca_params_set(&scratch, info->key, value, &d) != BUSCA_OK) {
    report("%s", d.message);
    return 1;
  }
  if (o->n_ov == BUSCA_EXPERIMENT_MAX_OVERRIDES) {
    report("more than %d parameter flags", BUSCA_EXPERIMENT_MAX_OVERRIDES);
    return 1;
  }
  o->ov[o->n_ov].key = info->key;
  o->ov[o->n_ov].value = value;
  o->n_ov++;
  *matched = 1;
  return 1;
}

static int parse_args(int argc, char **argv, options *o) {
  memset(o, 0, sizeof *o);
  o->shards = 1;
  int only_positional = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int matched;
    const char *v;
    if (only_positional || a[0] != '-' || !a[1]) {
      if (o->scenario) {
        report("unexpected argument '%s': one SCENARIO only (see busca sweep --help)", a);
        return 0;
      }
      o->scenario = a;
    } else if (!strcmp(a, "--")) {
      only_positional = 1;
    } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      o->help = 1;
    } else if (!strcmp(a, "-n") || !strcmp(a, "--dry-run")) {
      o->dry_run = 1;
    } else if (!strcmp(a, "--resume")) {
      o->resume = 1;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      o->quiet = 1;
    } else if ((v = option_value(argc, argv, &i, "--output", "-o", &matched)) || matched) {
      if (!v) return 0;
      o->output = v;
    } else if ((v = option_value(argc, argv, &i, "--threads", "-j", &matched)) || matched ||
               (v = option_value(argc, argv, &i, "--jobs", "-j", &matched)) || matched) {
      if (!v || !parse_threads(strncmp(a, "--threads", 9) ? "--jobs" : "--threads", v,
                               &o->threads))
        return 0;
    } else if (param_flag(argc, argv, &i, o, &matched) || matched) {
      if (matched < 0) return 0;
    } else if ((v = option_value(argc, argv, &i, "--lockstep", "--lockstep", &matched)) ||
               matched) {
      if (!v) return 0;
      if (strcmp(v, "yes") && strcmp(v, "no")) {
        report("bad value '%s' for --lockstep: allowed is yes or no", v);
        return 0;
      }
      o->no_lockstep = !strcmp(v, "no");
    } else if ((v = option_value(argc, argv, &i, "--shard", "--shard", &matched)) || matched) {
      if (!v) return 0;
      o->sharded = 1;
      if (!cli_shard_parse(v, &o->shard, &o->shards)) {
        report("bad value '%s' for --shard: allowed is I/N with 0 <= I < N <= %d", v,
               CLI_SHARD_MAX);
        return 0;
      }
    } else {
      cli_unknown_option("sweep", a);
      return 0;
    }
  }
  if (o->help) return 1;
  if (!o->scenario) {
    report("missing SCENARIO file (see busca sweep --help)");
    return 0;
  }
  if (o->output && !strcmp(o->output, "-")) o->output = NULL;
  if (o->resume && !o->output) {
    report("--resume needs -o FILE (stdout cannot be resumed)");
    return 0;
  }
  return 1;
}

/* Scenario checks and --dry-run --------------------------------------------- */

static busca_experiment *make_experiment(const options *o, const busca_scenario *sc) {
  busca_experiment_def def;
  memset(&def, 0, sizeof def);
  def.sc = sc;
  def.source = sc->source;
  def.ov = o->ov;
  def.n_ov = o->n_ov;
  busca_diag d;
  busca_diag_clear(&d);
  busca_experiment *e = busca_experiment_create(&def, &d);
  if (!e) report("%s", d.message);
  return e;
}

static void format_duration(double s, char *buf, size_t size) {
  long long t = (long long)(s + 0.5);
  if (t < 60) snprintf(buf, size, "%llds", t);
  else if (t < 3600) snprintf(buf, size, "%lldm%02llds", t / 60, t % 60);
  else snprintf(buf, size, "%lldh%02lldm", t / 3600, (t / 60) % 60);
}

/* Refusals and warnings of every point (busca_sanity.h): a road without
 * vehicles is refused naming the point; the first warning is printed with
 * the number of points warned (--dry-run lists them all). 0 after a
 * refusal. */
static int check_sanity(const busca_scenario *sc, const busca_experiment *e) {
  int64_t points = busca_experiment_points(e), warned = 0;
  char first[1536] = "";
  for (int64_t k = 0; k < points; k++) {
    busca_diag d;
    busca_diag_clear(&d);
    char warn[512], where[512];
    if (busca_params_sanity(busca_experiment_point(e, k), 0, warn, sizeof warn, &d) !=
        BUSCA_OK) {
      busca_experiment_describe_point(e, k, where, sizeof where);
      report("%s: point %lld%s: %s", sc->source, (long long)k, where, d.message);
      return 0;
    }
    if (warn[0] && warned++ == 0) {
      busca_experiment_describe_point(e, k, where, sizeof where);
      snprintf(first, sizeof first, "point %lld%s: %s", (long long)k, where, warn);
    }
  }
  if (warned)
    report("warning: %s%s", first, warned > 1 ? " (and more points: see --dry-run)" : "");
  return 1;
}

static int jobs_of(const options *o) {
  return o->threads > 0 ? o->threads : busca_sweep_online_cpus();
}

/* --dry-run: every axis's values, the size and the cost on stdout. */
static int dry_run(const options *o, const busca_scenario *sc, const busca_experiment *e) {
  int64_t points = busca_experiment_points(e), total = busca_experiment_total(e);
  int64_t sumo = busca_experiment_sumo_points(e) * busca_experiment_trials(e);
  double updates = 0, seconds = 0;
  for (int64_t k = 0; k < points; k++) {
    const busca_params *p = busca_experiment_point(e, k);
    updates += (double)busca_road_def_vehicles(&p->road) * (double)(p->transient + p->steps) *
               (double)p->trials;
  }
  for (int64_t r = 0; r < total; r++) seconds += busca_experiment_cost(e, r);
  for (size_t a = 0; a < sc->n_axes; a++) {
    printf("%s: %zu value%s:", sc->axes[a].key, sc->axes[a].n_values,
           sc->axes[a].n_values == 1 ? "" : "s");
    for (size_t v = 0; v < sc->axes[a].n_values; v++) printf(" %s", sc->axes[a].values[v]);
    printf("\n");
  }
  int jobs = jobs_of(o);
  char one[32], all[32];
  format_duration(seconds, one, sizeof one);
  format_duration(seconds / (double)(jobs < total ? jobs : (total > 0 ? total : 1)), all, sizeof all);
  printf("%s: %lld points x %d trials = %lld realisations (%lld CA, %lld SUMO), %.3g "
         "CA-step vehicle-updates, about %s on one core, %s on %d jobs\n",
         sc->source, (long long)points, (int)busca_experiment_trials(e), (long long)total,
         (long long)(total - sumo), (long long)sumo, updates, one, all, jobs);
  /* the warnings of every point */
  for (int64_t k = 0; k < points; k++) {
    char warn[512], where[512];
    if (busca_params_sanity(busca_experiment_point(e, k), 0, warn, sizeof warn, NULL) !=
            BUSCA_OK ||
        !warn[0])
      continue;
    busca_experiment_describe_point(e, k, where, sizeof where);
    printf("warning: point %lld%s: %s\n", (long long)k, where, warn);
  }
  return fflush(stdout) == 0 ? BUSCA_SWEEP_EXIT_OK : BUSCA_SWEEP_EXIT_FAILURE;
}

/* Resume -------------------------------------------------------------------- */

/* Decides where to start from FILE.partial (busca_resume_plan_file); a
 * file of another scenario is started afresh with a warning, or is an
 * error with --resume. Returns 0 after reporting an error. */
/* Row k of the table: realisation shard + k * shards of the experiment. */
static busca_status expected_row(void *user, int64_t k, busca_csv_row *row, busca_params *p,
                                 busca_diag *d) {
  const cli *c = user;
  return busca_experiment_expected_row(c->e, c->shard + k * c->shards, row, p, d);
}

static int plan_resume(const options *o, cli *c, busca_resume *res, int64_t total,
                       busca_resume_plan *plan) {
  const char *partial = busca_resume_partial(res);
  plan->start = 0;
  plan->offset = -1;
  if (!busca_resume_found(res)) {
    if (o->resume && !o->quiet)
      report("nothing to resume: %s %s; starting afresh", partial ? "no" : o->output,
             partial ? partial : "is written directly (not a regular file)");
    return 1;
  }
  busca_diag d;
  busca_diag_clear(&d);
  if (busca_resume_plan_file(res, total, expected_row, c, plan, &d) == BUSCA_OK)
    return 1;
  plan->start = 0;
  plan->offset = -1;
  if (o->resume) {
    report("cannot resume %s: %s (remove it to start afresh)", partial, d.message);
    return 0;
  }
  if (!o->quiet)
    report("warning: %s is not a partial run of this scenario (%s); starting afresh", partial,
           d.message);
  return 1;
}

/* Executor callbacks -------------------------------------------------------- */

static busca_status write_line(cli *c, const char *line, busca_diag *diag) {
  if (fputs(line, c->out) < 0 || fputs(c->suffix, c->out) < 0 || fputc('\n', c->out) < 0 ||
      fflush(c->out) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", c->out_name,
                          strerror(errno));
  return BUSCA_OK;
}

/* busca_sweep (CA grids): the point's parameters and the result rows. */
static busca_status fill(void *user, int64_t point, busca_params *out, busca_diag *diag) {
  const cli *c = user;
  (void)diag;
  *out = *busca_experiment_point_unresolved(c->e, point);
  return BUSCA_OK;
}

static busca_status on_result(void *user, int64_t point, int32_t trial,
                              const busca_params *p, const busca_observables *obs,
                              busca_diag *diag) {
  cli *c = user;
  char *line = busca_experiment_format_row(p, point, trial, obs);
  if (!line) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  busca_status st = write_line(c, line, diag);
  free(line);
  return st;
}

/* busca_exec_local (grids with SUMO points). */
static busca_status emit(void *user, int64_t r, const char *row, busca_diag *diag) {
  (void)r;
  return write_line(user, row, diag);
}

static void show_progress(cli *c, int64_t done, int64_t total, double done_cost,
                          double total_cost, double elapsed) {
  if (!c->show_progress) return;
  char eta[32] = "--";
  if (done > c->start && elapsed > 0 && done_cost > 0)
    format_duration((total_cost - done_cost) * elapsed / done_cost, eta, sizeof eta);
  fprintf(stderr, "\rsweep: %lld/%lld realisations (%.1f%%), %.1f s elapsed, ETA %s   ",
          (long long)done, (long long)total,
          total ? 100.0 * (double)done / (double)total : 100.0, elapsed, eta);
  fflush(stderr);
  c->progress_shown = 1;
}

static void on_exec_progress(void *user, int64_t done, int64_t total, double done_cost,
                             double total_cost, double elapsed) {
  show_progress(user, done, total, done_cost, total_cost, elapsed);
}

/* busca_sweep reports counts: CA realisations all cost alike there. */
static void on_progress(void *user, int64_t done, int64_t total, double elapsed) {
  cli *c = user;
  show_progress(c, done, total, (double)(done - c->start), (double)(total - c->start), elapsed);
}

/* The run ----------------------------------------------------------------- */

/* The worker argv: this program, "_worker", then the command line. */
static char **worker_argv(int argc, char **argv) {
  static char self[4096];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return NULL;
  self[n] = '\0';
  char **w = calloc((size_t)argc + 3, sizeof *w);
  if (!w) return NULL;
  w[0] = self;
  w[1] = "_worker";
  for (int i = 0; i < argc; i++) w[2 + i] = argv[i];
  w[argc + 2] = NULL;
  return w;
}

/* Runs the grid from `start` into c->out; returns the executor's status. */
static busca_status run(cli *c, const options *o, int64_t start, busca_exec_summary *sum,
                        busca_diag *d) {
  busca_status st;
  cli_signals_catch();
  if (busca_experiment_sumo_points(c->e) == 0 && !c->mpi && !o->sharded) {
    busca_sweep_def def = busca_sweep_def_default();
    def.points = busca_experiment_points(c->e);
    def.trials = busca_experiment_trials(c->e);
    def.start = start;
    def.threads = o->threads;
    def.lockstep = !o->no_lockstep;
    def.user = c;
    def.fill_params = fill;
    def.on_result = on_result;
    def.on_progress = on_progress;
    def.cancel = &cli_stop_signal;
    busca_sweep_summary s;
    st = busca_sweep_run(&def, &s, d);
    busca_exec_summary es = {s.total, s.next, s.delivered, s.threads, s.elapsed};
    *sum = es;
  } else {
    /* MPI: every rank runs its SUMO realisations in its own process */
    char **wargv = c->mpi ? NULL : worker_argv(c->argc, c->argv);
    busca_grid grid = busca_experiment_grid(c->e);
    busca_exec_def def = busca_exec_def_default();
    def.grid = &grid;
    def.start = start;
    def.shard = o->shard;
    def.shards = o->shards;
    def.jobs = o->threads;
    def.user = c;
    def.emit = emit;
    def.progress = on_exec_progress;
    def.cancel = &cli_stop_signal;
    def.worker_argv = wargv;
    if (c->mpi)
      st = busca_exec_mpi(&def, sum, d);
    else
      st = wargv ? busca_exec_local(&def, sum, d)
                 : busca_diag_set(d, BUSCA_ERR_IO,
                                  "cannot find this program (/proc/self/exe): %s",
                                  strerror(errno));
    free(wargv);
  }
  cli_signals_restore();
  if (c->progress_shown) fputc('\n', stderr);
  return st;
}

static int interrupted(const char *partial, const busca_exec_summary *s) {
  int sig = cli_stop_signal ? (int)cli_stop_signal : SIGINT;
  if (partial)
    report("interrupted after %lld of %lld realisations; %s keeps the rows done: run the "
           "same command again to resume",
           (long long)s->next, (long long)s->total, partial);
  else
    report("interrupted after %lld of %lld realisations; the output is incomplete (with "
           "-o FILE a sweep can be resumed)",
           (long long)s->next, (long long)s->total);
  return 128 + sig;
}

static int sweep_to(cli *c, const options *o, int64_t start) {
  busca_exec_summary sum;
  memset(&sum, 0, sizeof sum);
  busca_diag d;
  busca_diag_clear(&d);
  c->start = start;
  c->show_progress = c->rank == 0 && !o->quiet && isatty(STDERR_FILENO);
  busca_status st = run(c, o, start, &sum, &d);
  if (c->rank != 0) return st == BUSCA_OK ? BUSCA_SWEEP_EXIT_OK : BUSCA_SWEEP_EXIT_FAILURE;
  const char *partial = c->res ? busca_resume_partial(c->res) : NULL;
  if (st == BUSCA_ERR_INTERRUPTED) {
    int rc = interrupted(partial, &sum);
    busca_resume_end(c->res);
    return rc;
  }
  if (st != BUSCA_OK) {
    report("%s", d.message[0] ? d.message : busca_status_str(st));
    busca_resume_end(c->res);
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  if (c->res) {
    busca_status fs = busca_resume_finish(c->res, &d);
    c->res = NULL;
    if (fs != BUSCA_OK) {
      report("%s", d.message);
      return BUSCA_SWEEP_EXIT_FAILURE;
    }
  } else if (fflush(stdout) != 0 || ferror(stdout)) {
    report("cannot write to stdout: %s", strerror(errno));
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  if (!o->quiet)
    report("%lld realisation%s%s%s in %.1f s on %d %s%s%s%s", (long long)sum.delivered,
           sum.delivered == 1 ? "" : "s", start ? " (resumed)" : "",
           o->output ? "" : " done", sum.elapsed, sum.jobs, c->mpi ? "MPI rank" : "thread",
           sum.jobs == 1 ? "" : "s", o->output ? ", written to " : "",
           o->output ? o->output : "");
  return BUSCA_SWEEP_EXIT_OK;
}

/* -o FILE: locks FILE.partial, plans the resume and opens the stream. */
static int open_output(const options *o, int64_t total, cli *c, busca_resume_plan *plan) {
  busca_diag d;
  busca_diag_clear(&d);
  if (!(c->res = busca_resume_begin(o->output, &d))) {
    report("%s", d.message);
    return 0;
  }
  const char *partial = busca_resume_partial(c->res);
  if ((*c->suffix &&
       busca_resume_set_suffix(c->res, CLI_SHARD_COLUMNS, c->suffix, &d) != BUSCA_OK) ||
      !plan_resume(o, c, c->res, total, plan) ||
      !(c->out = busca_resume_open(c->res, plan, &d))) {
    if (d.message[0]) report("%s", d.message);
    busca_resume_end(c->res);
    c->res = NULL;
    return 0;
  }
  c->out_name = partial ? partial : o->output;
  if (plan->start > 0 && !o->quiet)
    report("resuming %s after %lld of %lld realisations", partial, (long long)plan->start,
           (long long)total);
  return 1;
}

static int sweep_scenario(const options *o, const busca_scenario *sc, int argc, char **argv) {
  busca_experiment *e = make_experiment(o, sc);
  if (!e) return BUSCA_SWEEP_EXIT_USAGE; /* a refused point of the scenario: 2 */
  if (!check_sanity(sc, e)) {
    busca_experiment_destroy(e);
    return BUSCA_SWEEP_EXIT_USAGE;
  }
  int mpi = busca_exec_mpi_launched(), rank = mpi ? busca_exec_mpi_rank() : 0;
  if (o->dry_run) {
    int rc = rank == 0 ? dry_run(o, sc, e) : BUSCA_SWEEP_EXIT_OK;
    busca_experiment_destroy(e);
    return rc;
  }
#ifdef BUSCA_SUMO_PROGRAM
  /* busca itself does not link libsumo: a grid with SUMO points runs in
   * busca-sumo beside it (the same command), whose worker processes and MPI
   * ranks then run SUMO in process. */
  if (busca_experiment_sumo_points(e) > 0) {
    busca_experiment_destroy(e);
    return cli_exec_sibling("sweep", BUSCA_SUMO_PROGRAM, argc, argv);
  }
#endif
  int64_t total = busca_exec_sequence_length(busca_experiment_total(e), o->shard, o->shards);
  cli c;
  memset(&c, 0, sizeof c);
  c.sc = sc;
  c.e = e;
  c.out = stdout;
  c.out_name = "stdout";
  c.argc = argc;
  c.argv = argv;
  c.mpi = mpi;
  c.rank = rank;
  c.shard = o->shard;
  c.shards = o->shards;
  if (o->sharded)
    snprintf(c.suffix, sizeof c.suffix, ",%lld/%lld,%lld", (long long)o->shard,
             (long long)o->shards, (long long)busca_experiment_total(e));
  busca_resume_plan plan = {0, -1};
  int rc;
  /* Under mpirun only rank 0 opens the output; then the ranks agree. */
  busca_status setup = BUSCA_OK;
  if (rank == 0) {
    char header[8192];
    if (o->output) {
      if (!open_output(o, total, &c, &plan)) setup = BUSCA_ERR_IO; /* reported */
    } else if (busca_csv_header_format(header, sizeof header) >= sizeof header ||
               fputs(header, c.out) < 0 || fputs(o->sharded ? CLI_SHARD_COLUMNS : "", c.out) < 0 ||
               fputc('\n', c.out) < 0 || fflush(c.out) != 0) {
      report("cannot write %s: %s", c.out_name, strerror(errno));
      setup = BUSCA_ERR_IO;
    }
  }
  if (mpi) {
    busca_diag d;
    busca_diag_clear(&d);
    if (busca_exec_mpi_setup(setup, &d) != BUSCA_OK) {
      if (rank == 0 && setup == BUSCA_OK) report("%s", d.message);
      setup = BUSCA_ERR_IO;
    }
  }
  if (setup != BUSCA_OK) {
    busca_resume_end(c.res);
    busca_experiment_destroy(e);
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  rc = sweep_to(&c, o, plan.start);
  busca_experiment_destroy(e);
  return rc;
}

static int read_scenario(const options *o, busca_scenario *sc) {
  busca_diag d;
  busca_diag_clear(&d);
  if (busca_scenario_read(o->scenario, sc, &d) != BUSCA_OK) {
    report("%s", d.message);
    busca_scenario_free(sc);
    return 0;
  }
  return 1;
}

int cli_sweep_main(int argc, char **argv) {
  options o;
  if (!parse_args(argc, argv, &o)) return BUSCA_SWEEP_EXIT_USAGE;
  if (o.help) {
    usage(stdout);
    return fflush(stdout) == 0 ? BUSCA_SWEEP_EXIT_OK : BUSCA_SWEEP_EXIT_FAILURE;
  }
  busca_scenario sc;
  /* the scenario named is missing or wrong: 2, as a bad flag */
  if (!read_scenario(&o, &sc)) return BUSCA_SWEEP_EXIT_USAGE;
  int rc = sweep_scenario(&o, &sc, argc, argv);
  busca_scenario_free(&sc);
  return rc;
}

int cli_sweep_worker_main(int argc, char **argv) {
  options o;
  if (argc < 1 || strcmp(argv[0], "sweep") || !parse_args(argc, argv, &o) || o.help)
    return BUSCA_SWEEP_EXIT_USAGE;
  busca_scenario sc;
  if (!read_scenario(&o, &sc)) return BUSCA_SWEEP_EXIT_FAILURE;
  busca_experiment *e = make_experiment(&o, &sc);
  int rc = BUSCA_SWEEP_EXIT_FAILURE;
  if (e) {
    /* rows go to the pipe on fd 1; anything SUMO prints goes to stderr */
    int out = dup(STDOUT_FILENO);
    busca_diag d;
    busca_diag_clear(&d);
    if (out >= 0 && dup2(STDERR_FILENO, STDOUT_FILENO) >= 0) {
      busca_grid grid = busca_experiment_grid(e);
      if (busca_exec_serve(&grid, STDIN_FILENO, out, &d) == BUSCA_OK) rc = BUSCA_SWEEP_EXIT_OK;
      else report("%s", d.message);
    }
    busca_experiment_destroy(e);
  }
  busca_scenario_free(&sc);
  return rc;
}
