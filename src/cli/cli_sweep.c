/* cli_sweep.c - `busca sweep`: scenario file -> busca_sweep -> CSV.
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

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "busca_csv.h"
#include "busca_resume.h"
#include "busca_scenario_xml.h"
#include "busca_sweep.h"

enum { MAX_THREADS = 1024 };

typedef struct options {
  const char *scenario;
  const char *output; /* NULL or "-" = stdout */
  int threads;        /* 0 = online CPUs */
  int no_lockstep;    /* --lockstep no: one realisation at a time */
  int resume, quiet, help, dry_run;
} options;

typedef struct cli {
  const busca_scenario *sc;
  FILE *out;
  busca_resume *res;    /* -o FILE: the locked FILE.partial (or a direct output) */
  const char *out_name; /* for messages */
  int64_t start;        /* first realisation run in this session */
  int show_progress;
  int progress_shown;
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
          "usage: busca sweep SCENARIO [--threads K] [-o FILE] [--resume] [--quiet]\n"
          "                            [--dry-run] [--lockstep yes|no]\n"
          "\n"
          "Runs every grid point x trial of a scenario file and writes one CSV row\n"
          "per realisation, in realisation order (r = point * trials + trial): the\n"
          "same bytes for any number of threads.\n"
          "\n"
          "options:\n"
          "  -o, --output FILE  write to FILE: rows go to FILE.partial while running\n"
          "                     (flushed row by row), renamed to FILE when complete;\n"
          "                     without -o (or with -o -) rows go to stdout; FILE.partial\n"
          "                     is locked: a second run on the same FILE refuses at once\n"
          "  -j, --threads K    worker threads (default 0 = all %d online CPUs)\n"
          "      --resume       continue FILE.partial after its last complete row\n"
          "                     (done automatically when FILE.partial exists and\n"
          "                     belongs to this scenario; --resume makes a\n"
          "                     mismatch an error instead of starting afresh)\n"
          "  -q, --quiet        no progress line and no summary on stderr\n"
          "  -n, --dry-run      check the scenario, print its size and cost, run nothing\n"
          "      --lockstep yes|no  yes (default): a thread runs up to 16 trials of a\n"
          "                     point together, in SIMD lockstep where the CPU and the\n"
          "                     point allow (one lane, parallel update); no: one\n"
          "                     realisation at a time. The rows are the same bytes.\n"
          "  -h, --help         this text\n"
          "\n"
          "Progress is shown on stderr when it is a terminal. Ctrl-C (SIGINT) or\n"
          "SIGTERM stops after the realisations in progress, keeps FILE.partial and\n"
          "exits with 130 (143); run the same command again to continue. A second\n"
          "Ctrl-C stops at once (the next run drops the cut-off last line).\n"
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
}

static int parse_threads(const char *s, int *out) {
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || end == s || *end || v < 0 || v > MAX_THREADS) {
    report("bad value '%s' for --threads: allowed is an integer in [0, %d] (0 = all CPUs)",
           s, MAX_THREADS);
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

static int parse_args(int argc, char **argv, options *o) {
  memset(o, 0, sizeof *o);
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
    } else if ((v = option_value(argc, argv, &i, "--threads", "-j", &matched)) || matched) {
      if (!v || !parse_threads(v, &o->threads)) return 0;
    } else if ((v = option_value(argc, argv, &i, "--lockstep", "--lockstep", &matched)) ||
               matched) {
      if (!v) return 0;
      if (strcmp(v, "yes") && strcmp(v, "no")) {
        report("bad value '%s' for --lockstep: allowed is yes or no", v);
        return 0;
      }
      o->no_lockstep = !strcmp(v, "no");
    } else {
      report("unknown option '%s' (see busca sweep --help)", a);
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

/* Scenario checks ----------------------------------------------------------- */

/* "density=0.26, alpha=0.001": the swept values of point k. */
static void describe_point(const busca_scenario *sc, size_t k, char *buf, size_t size) {
  size_t idx[64];
  buf[0] = 0;
  if (sc->n_axes == 0 || sc->n_axes > 64) return;
  busca_scenario_point_indices(sc, k, idx);
  size_t len = 0;
  for (size_t a = 0; a < sc->n_axes && len < size; a++) {
    int w = snprintf(buf + len, size - len, "%s%s=%s", a ? ", " : " (", sc->axes[a].key,
                     sc->axes[a].values[idx[a]]);
    if (w < 0) break;
    len += (size_t)w;
  }
  if (len + 1 < size) {
    buf[len] = ')';
    buf[len + 1] = 0;
  }
}

/* Resolves every grid point up front, so that a bad combination (f_B above
 * 1/lanes, alpha and arrivals both set...) fails before any work. */
static int check_points(const busca_scenario *sc) {
  for (size_t a = 0; a < sc->n_axes; a++) {
    if (!strcmp(sc->axes[a].key, "trials")) {
      report("%s:%d: trials cannot be swept (set it once; points x trials is the grid)",
             sc->source, sc->axes[a].line);
      return 0;
    }
  }
  size_t points = busca_scenario_points(sc);
  for (size_t k = 0; k < points; k++) {
    busca_params p;
    busca_diag d;
    busca_diag_clear(&d);
    busca_status st = busca_scenario_point_params(sc, k, &p, &d);
    if (st == BUSCA_OK) st = busca_params_resolve(&p, &d);
    if (st != BUSCA_OK) {
      char where[512];
      describe_point(sc, k, where, sizeof where);
      report("%s: point %zu%s: %s", sc->source, k, where,
             d.message[0] ? d.message : busca_status_str(st));
      return 0;
    }
  }
  return 1;
}

/* --dry-run: points, realisations and vehicle-updates on stdout. */
static int dry_run(const busca_scenario *sc) {
  size_t points = busca_scenario_points(sc);
  double updates = 0;
  for (size_t k = 0; k < points; k++) {
    busca_params p;
    if (busca_scenario_point_params(sc, k, &p, NULL) != BUSCA_OK ||
        busca_params_resolve(&p, NULL) != BUSCA_OK)
      return BUSCA_SWEEP_EXIT_FAILURE; /* check_points passed: cannot happen */
    updates += (double)busca_road_def_vehicles(&p.road) * (double)(p.transient + p.steps) *
               (double)p.trials;
  }
  printf("%s: %zu points x %d trials = %lld realisations, %.3g vehicle-updates\n",
         sc->source, points, (int)sc->base.trials,
         (long long)points * (long long)sc->base.trials, updates);
  return fflush(stdout) == 0 ? BUSCA_SWEEP_EXIT_OK : BUSCA_SWEEP_EXIT_FAILURE;
}

/* Resume -------------------------------------------------------------------- */

/* The identity of realisation r in this scenario (busca_resume_row_fn). */
static busca_status expected_row(void *user, int64_t r, busca_csv_row *row,
                                 busca_params *p, busca_diag *d) {
  const busca_scenario *sc = user;
  int32_t trials = sc->base.trials;
  busca_status st = busca_scenario_point_params(sc, (size_t)(r / trials), p, d);
  if (st == BUSCA_OK) st = busca_params_resolve(p, d);
  busca_csv_row id = {"ca", "nasch", BUSCA_STEP_SECONDS, r / trials, (int32_t)(r % trials), p,
                      row->obs};
  *row = id;
  return st;
}

/* Decides where to start from FILE.partial (busca_resume_plan_file); a
 * file of another scenario is started afresh with a warning, or is an
 * error with --resume. Returns 0 after reporting an error. */
static int plan_resume(const options *o, const busca_scenario *sc, busca_resume *res,
                       int64_t total, busca_resume_plan *plan) {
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
  if (busca_resume_plan_file(res, total, expected_row, (void *)sc, plan, &d) == BUSCA_OK)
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

/* Sweep callbacks --------------------------------------------------------- */

static busca_status fill(void *user, int64_t point, busca_params *out, busca_diag *diag) {
  const cli *c = user;
  return busca_scenario_point_params(c->sc, (size_t)point, out, diag);
}

static busca_status on_result(void *user, int64_t point, int32_t trial,
                              const busca_params *p, const busca_observables *obs,
                              busca_diag *diag) {
  cli *c = user;
  busca_csv_row row = {"ca", "nasch", BUSCA_STEP_SECONDS, point, trial, p, obs};
  if (busca_csv_write_row(c->out, &row) != BUSCA_OK || fflush(c->out) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write %s: %s", c->out_name,
                          strerror(errno));
  return BUSCA_OK;
}

static void format_duration(double s, char *buf, size_t size) {
  long long t = (long long)(s + 0.5);
  if (t < 60) snprintf(buf, size, "%llds", t);
  else if (t < 3600) snprintf(buf, size, "%lldm%02llds", t / 60, t % 60);
  else snprintf(buf, size, "%lldh%02lldm", t / 3600, (t / 60) % 60);
}

static void on_progress(void *user, int64_t done, int64_t total, double elapsed) {
  cli *c = user;
  if (!c->show_progress) return;
  char eta[32] = "--";
  if (done > c->start && elapsed > 0)
    format_duration((double)(total - done) * elapsed / (double)(done - c->start), eta,
                    sizeof eta);
  fprintf(stderr, "\rsweep: %lld/%lld realisations (%.1f%%), %.1f s elapsed, ETA %s   ",
          (long long)done, (long long)total,
          total ? 100.0 * (double)done / (double)total : 100.0, elapsed, eta);
  fflush(stderr);
  c->progress_shown = 1;
}

/* The run ----------------------------------------------------------------- */


/* Runs the sweep from `start` into c->out; returns the sweep status. */
static busca_status run(cli *c, const options *o, int64_t start, busca_sweep_summary *sum,
                        busca_diag *d) {
  busca_sweep_def def = busca_sweep_def_default();
  def.points = (int64_t)busca_scenario_points(c->sc);
  def.trials = c->sc->base.trials;
  def.start = start;
  def.threads = o->threads;
  def.lockstep = !o->no_lockstep;
  def.user = c;
  def.fill_params = fill;
  def.on_result = on_result;
  def.on_progress = on_progress;
  def.cancel = &cli_stop_signal;
  cli_signals_catch();
  busca_status st = busca_sweep_run(&def, sum, d);
  cli_signals_restore();
  if (c->progress_shown) fputc('\n', stderr);
  return st;
}

static int interrupted(const char *partial, const busca_sweep_summary *s) {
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
  busca_sweep_summary sum;
  busca_diag d;
  busca_diag_clear(&d);
  c->start = start;
  c->show_progress = !o->quiet && isatty(STDERR_FILENO);
  busca_status st = run(c, o, start, &sum, &d);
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
    report("%lld realisation%s%s%s in %.1f s on %d thread%s%s%s", (long long)sum.delivered,
           sum.delivered == 1 ? "" : "s", start ? " (resumed)" : "",
           o->output ? "" : " done", sum.elapsed, sum.threads, sum.threads == 1 ? "" : "s",
           o->output ? ", written to " : "", o->output ? o->output : "");
  return BUSCA_SWEEP_EXIT_OK;
}

/* -o FILE: locks FILE.partial, plans the resume and opens the stream. */
static int open_output(const options *o, const busca_scenario *sc, int64_t total, cli *c,
                       busca_resume_plan *plan) {
  busca_diag d;
  busca_diag_clear(&d);
  if (!(c->res = busca_resume_begin(o->output, &d))) {
    report("%s", d.message);
    return 0;
  }
  const char *partial = busca_resume_partial(c->res);
  if (!plan_resume(o, sc, c->res, total, plan) || !(c->out = busca_resume_open(c->res, plan, &d))) {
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

static int sweep_scenario(const options *o, const busca_scenario *sc) {
  if (!check_points(sc)) return BUSCA_SWEEP_EXIT_FAILURE;
  if (o->dry_run) return dry_run(sc);
  int64_t total = (int64_t)busca_scenario_points(sc) * sc->base.trials;
  cli c = {sc, stdout, NULL, "stdout", 0, 0, 0};
  busca_resume_plan plan = {0, -1};
  if (o->output) {
    if (!open_output(o, sc, total, &c, &plan)) return BUSCA_SWEEP_EXIT_FAILURE;
  } else if (busca_csv_write_header(c.out) != BUSCA_OK || fflush(c.out) != 0) {
    report("cannot write %s: %s", c.out_name, strerror(errno));
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  return sweep_to(&c, o, plan.start);
}

int cli_sweep_main(int argc, char **argv) {
  options o;
  if (!parse_args(argc, argv, &o)) return BUSCA_SWEEP_EXIT_USAGE;
  if (o.help) {
    usage(stdout);
    return fflush(stdout) == 0 ? BUSCA_SWEEP_EXIT_OK : BUSCA_SWEEP_EXIT_FAILURE;
  }
  busca_scenario sc;
  busca_diag d;
  busca_diag_clear(&d);
  if (busca_scenario_read(o.scenario, &sc, &d) != BUSCA_OK) {
    report("%s", d.message);
    busca_scenario_free(&sc);
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  int rc = sweep_scenario(&o, &sc);
  busca_scenario_free(&sc);
  return rc;
}
