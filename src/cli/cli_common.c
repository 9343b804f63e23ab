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
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end || errno || !isfinite(v)) {
    cli_error(command, "bad value '%s' for %s: allowed is a number", text, name);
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

int cli_state_fits(const busca_params *p, const busca_state *state, busca_diag *diag) {
  busca_road *road = busca_road_create(&p->road, diag);
  if (!road) return 0;
  busca_status st = busca_state_apply(state, road, diag);
  busca_road_destroy(road);
  return st == BUSCA_OK;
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
