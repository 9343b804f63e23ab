/* cli_common.c - flags from the parameter table, errors, progress, signals. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "busca_number.h"
#include "cli.h"

void cli_error(const char *command, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "busca %s: ", command);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

const char *cli_option(const char *command, int argc, char **argv, int *i, const char *name,
                       int *bad) {
  const char *arg = argv[*i];
  size_t n = strlen(name);
  if (strncmp(arg, name, n) != 0) return NULL;
  if (arg[n] == '=') return arg + n + 1;
  if (arg[n] != '\0') return NULL;
  if (*i + 1 >= argc) {
    cli_error(command, "option %s needs a value", name);
    *bad = 1;
    return NULL;
  }
  *i += 1;
  return argv[*i];
}

int cli_param_flag(const char *command, int argc, char **argv, int *i, busca_params *p) {
  const char *arg = argv[*i];
  if (strncmp(arg, "--", 2) != 0) return 0;
  char name[64];
  size_t len = strcspn(arg, "=");
  if (len >= sizeof name) return 0;
  memcpy(name, arg, len);
  name[len] = '\0';
  const busca_param_info *info = busca_params_find(name);
  if (!info || strcmp(name, info->flag) != 0) return 0;
  int bad = 0;
  const char *value = cli_option(command, argc, argv, i, info->flag, &bad);
  if (!value) return -1;
  busca_diag diag;
  if (busca_params_set(p, info->key, value, &diag) != BUSCA_OK) {
    cli_error(command, "%s", diag.message);
    return -1;
  }
  return 1;
}

int cli_number(const char *command, const char *name, const char *text, double *out) {
  double v;
  if (!busca_number_parse(text, &v)) {
    cli_error(command, "bad value '%s' for %s: allowed is a number (" BUSCA_NUMBER_FORMS ")",
              text, name);
    return 0;
  }
  *out = v;
  return 1;
}

int cli_integer(const char *command, const char *name, const char *text, int64_t min,
                int64_t max, int64_t *out) {
  char *end;
  long long v = strtoll(text, &end, 10);
  if (end == text || *end || v < min || v > max) {
    cli_error(command, "bad value '%s' for %s: allowed is an integer in [%lld, %lld]", text,
              name, (long long)min, (long long)max);
    return 0;
  }
  *out = v;
  return 1;
}

void cli_print_param_flags(void) {
  size_t n;
  const busca_param_info *table = busca_params_table(&n);
  busca_params def = busca_params_default();
  busca_diag diag;
  busca_params resolved = def;
  busca_params_resolve(&resolved, &diag);
  for (size_t k = 0; k < n; ++k) {
    char value[64];
    const busca_params *src = !strcmp(table[k].key, "arrivals") ? &def : &resolved;
    busca_params_format(src, &table[k], value, sizeof value);
    if (!strcmp(table[k].key, "bus_fraction")) snprintf(value, sizeof value, "1/lanes");
    char flag[48];
    snprintf(flag, sizeof flag, "%s %s", table[k].flag, table[k].type == BUSCA_PARAM_UPDATE ? "S" : "X");
    printf("  %-22s %s (default %s)\n", flag, table[k].help,
           value[0] ? value : "unset");
  }
}

double cli_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void cli_progress_init(cli_progress *p) {
  p->enabled = isatty(STDERR_FILENO);
  p->start = cli_now();
  p->last = 0.0;
}

void cli_progress_update(cli_progress *p, const char *what, double done, double total) {
  if (!p->enabled) return;
  double now = cli_now();
  if (now - p->last < 0.2) return;
  p->last = now;
  double elapsed = now - p->start;
  double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  fprintf(stderr, "\r%s: %.0f/%.0f (%.1f%%), %.1f s elapsed, ETA %.0f s   ", what, done, total,
          total > 0 ? 100.0 * done / total : 0.0, elapsed, eta);
  fflush(stderr);
}

void cli_progress_done(cli_progress *p) {
  if (p->enabled && p->last > 0.0) fputs("\r\033[K", stderr);
}

volatile sig_atomic_t cli_stop_signal = 0;
static struct sigaction old_int, old_term;

static void on_signal(int sig) { cli_stop_signal = sig; }

void cli_signals_catch(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = (int)SA_RESETHAND; /* a second Ctrl-C stops at once */
  cli_stop_signal = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

void cli_signals_restore(void) {
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
}

/* Did you mean ---------------------------------------------------------------- */

/* Each command's own options (parameter flags are added for run and sumo):
 * what its --help lists. */
static const struct {
  const char *command, *flags;
  int with_params;
} command_flags[] = {
    {"run",
     "-o --state --trajectory --timeseries --fcd --spacetime --spacetime-bin --spacetime-scale "
     "--from --to --check --lockstep --summary --no-summary --help",
     1},
    {"sweep", "--output --threads --jobs --resume --quiet --dry-run --lockstep --help", 1},
    {"merge", "--output --quiet --help", 0},
    {"bench", "--case --cells --lockstep --seconds --trials --update --help", 0},
    {"net", "-o --cells --edges --lanes --netconvert --help", 0},
    {"plot",
     "-o --output -x -y --by --where --separator --trial-column --table --raw --mean "
     "--no-errors --dashed --title --xlabel --ylabel --xmin --xmax --ymin --ymax --logx --logy "
     "--width --height --font-size --format --label --legend --legend-title --name --no-grid "
     "--no-markers --help",
     0},
    {"analyze",
     "-o --output -x -y --by --where --separator --trial-column --boot --level --log10-x "
     "--log10-y --means --min-change --rule --seed --threshold --x-scale --xmin --xmax --help",
     0},
    {"sumo",
     "-o -c --car-following --sigma --step-length --fcd --state --gui --quit-on-end "
     "--keep-files --dry-run --resume --spacetime --spacetime-bin --spacetime-scale "
     "--timeseries --net-cache --no-cache --help",
     1},
    {"sumo -c",
     "-o -c --net --routes --additional --lines --bus-types --stops --rates --arrivals-per-hour "
     "--sidewalk --waiting --headway-stop --replace-stops --bus-lane-changes --car-lane-changes "
     "--capacity --dwell --a-dec --alpha --seed --steps --transient --trials --sigma "
     "--step-length --fcd --gui --quit-on-end --keep-files --help",
     0},
    {"fcd",
     "-o --cells --lanes --edges --from --to --timeseries --no-geometry-check --spacetime "
     "--spacetime-bin --spacetime-scale --help",
     0},
};

/* Optimal string alignment distance (edits: insert, delete, substitute,
 * swap two neighbours), capped at 9. */
static int edit_distance(const char *a, const char *b) {
  size_t n = strlen(a), m = strlen(b);
  if (n > 62 || m > 62) return 9;
  int d[64][64];
  for (size_t i = 0; i <= n; ++i) d[i][0] = (int)i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = (int)j;
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      int cost = a[i - 1] != b[j - 1];
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + cost < v) v = d[i - 1][j - 1] + cost;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
          d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1;
      d[i][j] = v;
    }
  return d[n][m] < 9 ? d[n][m] : 9;
}

/* How far `typed` (normalised: no "=value", '_' as '-', lower case, a single
 * leading dash doubled for long names) is from option `flag`. */
static int flag_distance(const char *typed, const char *flag) {
  int d = 2 * edit_distance(typed, flag); /* in half edits */
  size_t n = strlen(typed);
  /* an abbreviation counts one and a half edits: after a one-edit typo, before two */
  if (n >= 4 && n < strlen(flag) && !strncmp(flag, typed, n) && d > 3) d = 3;
  return d;
}

const char *cli_suggest_flag(const char *command, const char *arg) {
  static char best[64];
  char typed[64];
  size_t k = 0;
  const char *s = arg;
  if (s[0] == '-' && s[1] != '-' && strlen(s) > 2) typed[k++] = '-'; /* -density */
  for (; *s && *s != '=' && k + 1 < sizeof typed; ++s)
    typed[k++] = *s == '_' ? '-' : (char)((*s >= 'A' && *s <= 'Z') ? *s - 'A' + 'a' : *s);
  typed[k] = '\0';
  size_t t = 0;
  while (t < sizeof command_flags / sizeof command_flags[0] &&
         strcmp(command_flags[t].command, command))
    t++;
  if (t == sizeof command_flags / sizeof command_flags[0]) return NULL;
  int best_d = 99, ties = 0;
  best[0] = '\0';
  /* the command's own options, then the parameter flags */
  const char *p = command_flags[t].flags;
  size_t n_params = 0;
  const busca_param_info *table = busca_params_table(&n_params);
  if (!command_flags[t].with_params) n_params = 0;
  size_t param = 0;
  for (;;) {
    char flag[64];
    if (*p) {
      size_t len = strcspn(p, " ");
      if (len >= sizeof flag) len = sizeof flag - 1;
      memcpy(flag, p, len);
      flag[len] = '\0';
      p += len;
      p += strspn(p, " ");
    } else if (param < n_params) {
      snprintf(flag, sizeof flag, "%s", table[param++].flag);
    } else {
      break;
    }
    int d = flag_distance(typed, flag);
    if (d < best_d) {
      best_d = d;
      ties = 1;
      snprintf(best, sizeof best, "%s", flag);
    } else if (d == best_d && strcmp(best, flag)) {
      ties++;
    }
  }
  size_t len = strlen(typed);
  int limit = 2 * (len <= 4 ? 1 : len <= 8 ? 2 : 3);
  if (best_d > limit || ties > 1 || !strcmp(best, arg)) return NULL;
  return best;
}

void cli_unknown_option(const char *command, const char *arg) {
  const char *help = !strcmp(command, "sumo -c") ? "sumo -c x" : command;
  const char *name = !strcmp(command, "sumo -c") ? "sumo" : command;
  const char *hint = cli_suggest_flag(command, arg);
  if (hint)
    cli_error(name, "unknown option '%s': did you mean %s? (see busca %s --help)", arg, hint,
              help);
  else
    cli_error(name, "unknown option '%s' (see busca %s --help)", arg, help);
}

void cli_print_exit_status(FILE *fp) {
  fprintf(fp,
      "\n"
      "Exit status: 0 done; 2 a bad command line or busca scenario file (unknown\n"
      "option or key, bad or missing value, a refused parameter set, a scenario\n"
      "file that cannot be read); 1 a run-time failure (a data input such as a\n"
      "state, CSV, FCD file or SUMO configuration that cannot be read or does not\n"
      "hold what is needed, an output that cannot be written, a failed run);\n"
      "128 + N when stopped by signal N (130 for Ctrl-C).\n");
}

int cli_exec_sibling(const char *command, const char *program, int argc, char **argv) {
  char self[PATH_MAX], path[PATH_MAX + 64];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    cli_error(command, "cannot find this program's directory to run %s (/proc/self/exe: %s)",
              program, strerror(errno));
    return 1;
  }
  self[n] = '\0';
  char *slash = strrchr(self, '/');
  if (slash) *slash = '\0';
  snprintf(path, sizeof path, "%s/%s", self, program);
  char **args = calloc((size_t)argc + 2, sizeof *args);
  if (!args) {
    cli_error(command, "out of memory");
    return 1;
  }
  args[0] = path;
  for (int i = 0; i < argc; ++i) args[i + 1] = argv[i];
  execv(path, args);
  cli_error(command, "cannot run %s (the build with SUMO): %s", path, strerror(errno));
  free(args);
  return 1;
}
