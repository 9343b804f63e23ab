/* busca_sweep_cli.c - `busca sweep`: scenario file -> busca_sweep -> CSV.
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

#include "busca_sweep_cli.h"

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "busca_csv.h"
#include "busca_scenario_xml.h"
#include "busca_sweep.h"

enum { MAX_THREADS = 1024 };

typedef struct options {
  const char *scenario;
  const char *output; /* NULL or "-" = stdout */
  int threads;        /* 0 = online CPUs */
  int resume, quiet, help, dry_run;
} options;

typedef struct cli {
  const busca_scenario *sc;
  FILE *out;
  const char *out_name; /* for messages */
  int64_t start;        /* first realisation run in this session */
  int show_progress;
  int progress_shown;
} cli;

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig) { stop_signal = sig; }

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
          "                            [--dry-run]\n"
          "\n"
          "Runs every grid point x trial of a scenario file and writes one CSV row\n"
          "per realisation, in realisation order (r = point * trials + trial): the\n"
          "same bytes for any number of threads.\n"
          "\n"
          "options:\n"
          "  -o, --output FILE  write to FILE: rows go to FILE.partial while running\n"
          "                     (flushed row by row), renamed to FILE when complete;\n"
          "                     without -o (or with -o -) rows go to stdout\n"
          "  -j, --threads K    worker threads (default 0 = all %d online CPUs)\n"
          "      --resume       continue FILE.partial after its last complete row\n"
          "                     (done automatically when FILE.partial exists and\n"
          "                     belongs to this scenario; --resume makes a\n"
          "                     mismatch an error instead of starting afresh)\n"
          "  -q, --quiet        no progress line and no summary on stderr\n"
          "  -n, --dry-run      check the scenario, print its size and cost, run nothing\n"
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

static int is_identity_column(const char *name) {
  static const char *const fixed[] = {"model", "car_following", "step_length", "point",
                                      "trial"};
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (!strcmp(name, fixed[k])) return 1;
  size_t n;
  const busca_param_info *t = busca_params_table(&n);
  for (size_t k = 0; k < n; k++)
    if (!strcmp(name, t[k].column)) return 1;
  return 0;
}

/* The row this scenario writes at realisation r, with empty observables,
 * parsed into fields by a memory reader (caller closes it). */
static busca_csv_reader *expected_row(const busca_scenario *sc, int64_t r, char *buf,
                                      size_t size, busca_diag *d) {
  int32_t trials = sc->base.trials;
  busca_params p;
  busca_observables obs;
  memset(&obs, 0, sizeof obs);
  if (busca_scenario_point_params(sc, (size_t)(r / trials), &p, d) != BUSCA_OK ||
      busca_params_resolve(&p, d) != BUSCA_OK)
    return NULL;
  busca_csv_row row = {"ca", "nasch", BUSCA_STEP_SECONDS, r / trials,
                       (int32_t)(r % trials), &p, &obs};
  size_t len = busca_csv_row_format(&row, buf, size);
  if (len >= size) return NULL;
  busca_csv_reader *e = busca_csv_reader_open_memory(buf, len, "expected", d);
  int eof = 1;
  if (e && (busca_csv_reader_next(e, &eof, d) != BUSCA_OK || eof)) {
    busca_csv_reader_close(e);
    return NULL;
  }
  return e;
}

/* Compares the identity columns of the current row of `r` with `e`. */
static int row_matches(const busca_csv_reader *r, const busca_csv_reader *e,
                       const unsigned char *identity, size_t columns, char *why,
                       size_t size, const char *const *names) {
  if (busca_csv_reader_field_count(e) != columns) {
    snprintf(why, size, "the table has %zu columns, this busca writes %zu", columns,
             busca_csv_reader_field_count(e));
    return 0;
  }
  for (size_t c = 0; c < columns; c++) {
    if (!identity[c]) continue;
    const char *have = busca_csv_reader_field(r, c), *want = busca_csv_reader_field(e, c);
    if (strcmp(have, want)) {
      snprintf(why, size, "column %s is '%.40s', this scenario has '%.40s'", names[c], have,
               want);
      return 0;
    }
  }
  return 1;
}

/* Checks rows 0..rows-1 of the partial file against the scenario; on a
 * mismatch fills `why` ("line 7: column density_requested is ..."). */
static int verify_rows(const busca_scenario *sc, const char *path, int64_t rows, char *why,
                       size_t size) {
  busca_diag d;
  busca_csv_reader *r = busca_csv_reader_open(path, &d);
  if (!r) {
    snprintf(why, size, "%s", d.message);
    return 0;
  }
  int eof = 1, ok = 1;
  size_t columns = 0;
  unsigned char *identity = NULL;
  char **names = NULL;
  char *buf = malloc(1 << 16);
  if (!buf || busca_csv_reader_next(r, &eof, &d) != BUSCA_OK || eof) {
    snprintf(why, size, "cannot read its header");
    ok = 0;
  } else {
    columns = busca_csv_reader_field_count(r);
    identity = calloc(columns, 1);
    names = calloc(columns, sizeof *names);
    for (size_t c = 0; identity && names && c < columns; c++) {
      identity[c] = (unsigned char)is_identity_column(busca_csv_reader_field(r, c));
      names[c] = strdup(busca_csv_reader_field(r, c));
      if (!names[c]) ok = 0;
    }
    if (!identity || !names) ok = 0;
    if (!ok) snprintf(why, size, "out of memory");
  }
  for (int64_t k = 0; ok && k < rows; k++) {
    if (busca_csv_reader_next(r, &eof, &d) != BUSCA_OK || eof) {
      snprintf(why, size, "row %lld cannot be read", (long long)k + 1);
      ok = 0;
      break;
    }
    busca_csv_reader *e = expected_row(sc, k, buf, 1 << 16, &d);
    if (!e) {
      snprintf(why, size, "row %lld: %s", (long long)k + 1, d.message);
      ok = 0;
      break;
    }
    char detail[256];
    if (!row_matches(r, e, identity, columns, detail, sizeof detail,
                     (const char *const *)names)) {
      snprintf(why, size, "line %d: %s", busca_csv_reader_line(r), detail);
      ok = 0;
    }
    busca_csv_reader_close(e);
  }
  for (size_t c = 0; names && c < columns; c++) free(names[c]);
  free(names);
  free(identity);
  free(buf);
  busca_csv_reader_close(r);
  return ok;
}

/* Decides where to start from FILE.partial: sets *start and *offset (-1 =
 * write afresh). Returns 0 after reporting an error. */
static int plan_resume(const options *o, const busca_scenario *sc, const char *partial,
                       const char *header, int64_t total, int64_t *start, int64_t *offset) {
  *start = 0;
  *offset = -1;
  if (access(partial, F_OK) != 0) {
    if (o->resume && !o->quiet)
      report("nothing to resume: no %s; starting afresh", partial);
    return 1;
  }
  int64_t rows = 0, off = 0;
  busca_diag d;
  busca_diag_clear(&d);
  char why[640];
  busca_status st = busca_csv_scan_complete_rows(partial, header, &rows, &off, &d);
  if (st == BUSCA_OK && off == 0) return 1; /* empty, or a cut-off header */
  int ok = st == BUSCA_OK;
  if (!ok) snprintf(why, sizeof why, "%s", d.message);
  if (ok && rows > total) {
    snprintf(why, sizeof why, "it has %lld rows, the scenario %lld realisations",
             (long long)rows, (long long)total);
    ok = 0;
  }
  if (ok && !verify_rows(sc, partial, rows, why, sizeof why)) ok = 0;
  if (!ok) {
    if (o->resume) {
      report("cannot resume %s: %s (remove it to start afresh)", partial, why);
      return 0;
    }
    if (!o->quiet)
      report("warning: %s is not a partial run of this scenario (%s); starting afresh",
             partial, why);
    return 1;
  }
  *start = rows;
  *offset = off;
  return 1;
}

/* Output ------------------------------------------------------------------ */

/* Opens FILE.partial: truncated after the kept rows (offset > 0), or new. */
static FILE *open_partial(const char *partial, int64_t offset, int *need_header) {
  *need_header = offset <= 0;
  if (offset > 0) {
    if (truncate(partial, (off_t)offset) != 0) {
      report("cannot truncate %s: %s", partial, strerror(errno));
      return NULL;
    }
    FILE *fp = fopen(partial, "a");
    if (!fp) report("cannot open %s: %s", partial, strerror(errno));
    return fp;
  }
  FILE *fp = fopen(partial, "w");
  if (!fp) report("cannot create %s: %s", partial, strerror(errno));
  return fp;
}

static int finish_file(FILE *fp, const char *partial, const char *final_path) {
  int bad = fflush(fp) != 0 || ferror(fp);
  if (!bad && fsync(fileno(fp)) != 0 && errno != EINVAL) bad = 1;
  int err = errno;
  if (fclose(fp) != 0 && !bad) {
    bad = 1;
    err = errno;
  }
  if (bad) {
    report("cannot write %s: %s", partial, strerror(err));
    return 0;
  }
  if (rename(partial, final_path) != 0) {
    report("cannot rename %s to %s: %s", partial, final_path, strerror(errno));
    return 0;
  }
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

typedef struct signals {
  struct sigaction old_int, old_term;
} signals;

static void catch_signals(signals *s) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = (int)SA_RESETHAND; /* a second Ctrl-C stops at once */
  stop_signal = 0;
  sigaction(SIGINT, &sa, &s->old_int);
  sigaction(SIGTERM, &sa, &s->old_term);
}

static void restore_signals(const signals *s) {
  sigaction(SIGINT, &s->old_int, NULL);
  sigaction(SIGTERM, &s->old_term, NULL);
}

/* Runs the sweep from `start` into c->out; returns the sweep status. */
static busca_status run(cli *c, const options *o, int64_t start, busca_sweep_summary *sum,
                        busca_diag *d) {
  busca_sweep_def def = busca_sweep_def_default();
  def.points = (int64_t)busca_scenario_points(c->sc);
  def.trials = c->sc->base.trials;
  def.start = start;
  def.threads = o->threads;
  def.user = c;
  def.fill_params = fill;
  def.on_result = on_result;
  def.on_progress = on_progress;
  def.cancel = &stop_signal;
  signals sig;
  catch_signals(&sig);
  busca_status st = busca_sweep_run(&def, sum, d);
  restore_signals(&sig);
  if (c->progress_shown) fputc('\n', stderr);
  return st;
}

static int interrupted(const options *o, const char *partial, const busca_sweep_summary *s) {
  int sig = stop_signal ? (int)stop_signal : SIGINT;
  if (o->output)
    report("interrupted after %lld of %lld realisations; %s keeps the rows done: run the "
           "same command again to resume",
           (long long)s->next, (long long)s->total, partial);
  else
    report("interrupted after %lld of %lld realisations; the output is incomplete (with "
           "-o FILE a sweep can be resumed)",
           (long long)s->next, (long long)s->total);
  return 128 + sig;
}

static int sweep_to(cli *c, const options *o, const char *partial, int64_t start) {
  busca_sweep_summary sum;
  busca_diag d;
  busca_diag_clear(&d);
  c->start = start;
  c->show_progress = !o->quiet && isatty(STDERR_FILENO);
  busca_status st = run(c, o, start, &sum, &d);
  if (st == BUSCA_ERR_INTERRUPTED) {
    if (o->output) fclose(c->out);
    return interrupted(o, partial, &sum);
  }
  if (st != BUSCA_OK) {
    report("%s", d.message[0] ? d.message : busca_status_str(st));
    if (o->output) fclose(c->out);
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  if (o->output) {
    if (!finish_file(c->out, partial, o->output)) return BUSCA_SWEEP_EXIT_FAILURE;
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

static int sweep_scenario(const options *o, const busca_scenario *sc) {
  if (!check_points(sc)) return BUSCA_SWEEP_EXIT_FAILURE;
  if (o->dry_run) return dry_run(sc);
  char header[8192];
  if (busca_csv_header_format(header, sizeof header) >= sizeof header) {
    report("internal error: CSV header too long");
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  int64_t total = (int64_t)busca_scenario_points(sc) * sc->base.trials;
  cli c = {sc, stdout, "stdout", 0, 0, 0};
  char *partial = NULL;
  int64_t start = 0, offset = -1;
  int need_header = 1;
  if (o->output) {
    size_t n = strlen(o->output) + sizeof ".partial";
    partial = malloc(n);
    if (!partial) {
      report("out of memory");
      return BUSCA_SWEEP_EXIT_FAILURE;
    }
    snprintf(partial, n, "%s.partial", o->output);
    if (!plan_resume(o, sc, partial, header, total, &start, &offset) ||
        !(c.out = open_partial(partial, offset, &need_header))) {
      free(partial);
      return BUSCA_SWEEP_EXIT_FAILURE;
    }
    c.out_name = partial;
    if (start > 0 && !o->quiet)
      report("resuming %s after %lld of %lld realisations", partial, (long long)start,
             (long long)total);
  }
  if (need_header && (busca_csv_write_header(c.out) != BUSCA_OK || fflush(c.out) != 0)) {
    report("cannot write %s: %s", c.out_name, strerror(errno));
    if (o->output) fclose(c.out);
    free(partial);
    return BUSCA_SWEEP_EXIT_FAILURE;
  }
  int rc = sweep_to(&c, o, partial, start);
  free(partial);
  return rc;
}

int busca_sweep_main(int argc, char **argv) {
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
