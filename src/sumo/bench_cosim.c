/* bench_cosim.c - cost of the coupling: the same SUMO run (network,
 * vehicles, steps) with and without the controller.
 *
 * Two scenarios: L = 5120, one lane, rho = 0.2, f_B = 1, alpha = 0.01; and
 * L = 5120, two lanes, rho = 0.3, f_B = 0.5, alpha = 0.1 (case 3, only when
 * asked: one lane, rho = 0.2, f_B = 0.5, alpha = 0.01). The controller reads
 * on demand (busca_cosim_def.lazy, one lane), or after every SUMO step with
 * BENCH_COSIM_READS=step in the environment (BENCH_COSIM_ALPHA sets case 1's
 * alpha). For each:
 * - plain SUMO: stepping only, no controller (its buses never stop: other
 *   traffic than the coupled run, so not the reference);
 * - replay: plain SUMO stepping that issues, at the same SUMO steps, the
 *   commands (stops, cancels, route refreshes) the controller issued in the
 *   coupled run: the same SUMO run, with no controller. The reference.
 *   The odometers of every vehicle at the end are compared with the coupled
 *   run's (same seed, same commands: the same trajectories);
 * - replay + reads: the replay, reading after each SUMO step what any
 *   controller of these rows must read (every vehicle's odometer, one
 *   Vehicle::getDistance each, and with two lanes the lanes' vehicle lists,
 *   as the controller reads them): the floor of the controller's overhead;
 * - the controller with alpha = 0 (reads, checks, measurement, no stops);
 * - the controller (the coupled run, recording its commands).
 * An untimed controller run records the commands first (and takes the
 * first-session costs); each timed repeat runs the five modes in an order
 * rotated from the last. Wall time of the stepping only (set-up excluded),
 * median of the repeats;
 * overhead against the replay (of the medians, and of the minima: on a
 * loaded machine the minimum is the steadier figure); SUMO steps/s and
 * vehicle-updates/s.
 *
 * Then the set-up of each case: the time to the first step (busca_cosim_create,
 * which ends with SUMO's first step) without the network cache (netconvert
 * every time) and with it (warm), against SUMO's own load of the same files
 * and first step: the `sumo` program on the kept ring.sumocfg (--end one
 * step), and libsumo in this process (start with the same options, one
 * step). Minimum and median of the repeats. Usage:
 * bench_cosim [CA steps, default 1000] [repeats, default 3] [case: 1, 2 or 3; default 1 and 2]
 * [only mode: 0 plain, 1 replay, 2 replay + reads, 3 controller alpha 0, 4 controller; the
 * others and the set-up part skipped: for callgrind --toggle-collect=bench_stepping]. */
#define _POSIX_C_SOURCE 200809L

#include "busca_cosim.h"
#include "busca_spawn.h"
#include "busca_sumo.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAX_REPEATS 9

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The timed stepping, a function of its own so that callgrind can count
 * its instructions alone (--toggle-collect=bench_stepping). */
__attribute__((noinline)) busca_status bench_stepping(busca_cosim *c, int64_t steps, int n,
                                                      const int *handles, double *dist,
                                                      int *lane, int lanes, busca_diag *diag);
__attribute__((noinline)) busca_status bench_stepping(busca_cosim *c, int64_t steps, int n,
                                                      const int *handles, double *dist,
                                                      int *lane, int lanes, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  for (int64_t k = 0; k < steps && st == BUSCA_OK; ++k) {
    st = busca_cosim_step(c, diag);
    if (st == BUSCA_OK && handles) st = busca_sumo_read_subset(n, handles, dist, NULL, NULL, diag);
    if (st == BUSCA_OK && handles && lanes > 1) st = busca_sumo_read_lanes_fleet(lane, NULL, diag);
  }
  return st;
}

/* Wall and CPU time (s) of `steps` CA steps after set-up, -1 on error;
 * odo (n entries, or NULL) receives the odometers at the end; untimed runs
 * (the recording one) step outside bench_stepping. */
static double time_run(const busca_cosim_def *def, int64_t steps, int *n, double *odo,
                       double *cpu, int reads, int timed, double *per_step) {
  busca_diag diag;
  busca_cosim *c = busca_cosim_create(def, 0, NULL, &diag);
  if (!c) {
    fprintf(stderr, "bench_cosim: %s\n", diag.message);
    return -1;
  }
  *n = busca_cosim_vehicle_count(c);
  int *handles = reads ? malloc(sizeof *handles * (size_t)(*n + 1)) : NULL;
  int *lane = reads ? malloc(sizeof *lane * (size_t)(*n + 1)) : NULL;
  double *dist = reads ? malloc(sizeof *dist * (size_t)(*n + 1)) : NULL;
  if (reads && (!handles || !lane || !dist)) {
    fprintf(stderr, "bench_cosim: out of memory\n");
    free(handles);
    free(lane);
    free(dist);
    busca_cosim_destroy(c, NULL);
    return -1;
  }
  for (int i = 0; reads && i < *n; ++i) handles[i] = i; /* registered in vehicle order */
  double t0 = clock_s(CLOCK_MONOTONIC), u0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  busca_status st = BUSCA_OK;
  if (timed)
    st = bench_stepping(c, steps, *n, reads ? handles : NULL, dist, lane, def->params.road.lanes,
                        &diag);
  else
    for (int64_t k = 0; k < steps && st == BUSCA_OK; ++k) st = busca_cosim_step(c, &diag);
  double wall = clock_s(CLOCK_MONOTONIC) - t0;
  *cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - u0;
  if (st == BUSCA_OK && odo) st = busca_cosim_odometers(c, odo, &diag);
  busca_cosim_totals tot;
  busca_cosim_totals_get(c, &tot);
  if (per_step) *per_step = (double)tot.reads / ((double)*n * (double)(tot.sumo_steps - 1));
  if (st != BUSCA_OK) fprintf(stderr, "bench_cosim: %s\n", diag.message);
  busca_cosim_destroy(c, NULL);
  free(handles);
  free(lane);
  free(dist);
  return st == BUSCA_OK ? wall : -1;
}

static double median(double *v, int count) {
  qsort(v, (size_t)count, sizeof v[0], cmp_double);
  return v[count / 2];
}

/* ---- set-up ------------------------------------------------------------------ */

/* Seconds of busca_cosim_create (to the first step) and destroy; -1 on error. */
static double time_create(const busca_cosim_def *def) {
  busca_diag diag;
  double t0 = clock_s(CLOCK_MONOTONIC);
  busca_cosim *c = busca_cosim_create(def, 0, NULL, &diag);
  double t = clock_s(CLOCK_MONOTONIC) - t0;
  if (!c) {
    fprintf(stderr, "bench_cosim: %s\n", diag.message);
    return -1;
  }
  busca_cosim_destroy(c, NULL);
  return t;
}

/* SUMO's own load of the files in dir and its first step: the sumo program,
 * or libsumo in this process (inproc). */
static double time_sumo_load(const char *dir, int lanes, int inproc) {
  char cfg[256], net[256], add[256];
  busca_diag diag;
  snprintf(cfg, sizeof cfg, "%s/ring.sumocfg", dir);
  snprintf(net, sizeof net, "%s/ring5120_%d.net.xml", dir, lanes);
  snprintf(add, sizeof add, "%s/cosim.add.xml", dir);
  double t0 = clock_s(CLOCK_MONOTONIC);
  busca_status st;
  if (inproc) {
    const char *opts[] = {"-n", net, "-a", add, "--step-length", "1.650", "--time-to-teleport",
                          "-1", "--no-step-log", "true", "--no-warnings", "true"};
    st = busca_sumo_start(NULL, (int)(sizeof opts / sizeof opts[0]), opts, &diag);
    if (st == BUSCA_OK) st = busca_sumo_step(&diag);
    if (busca_sumo_running()) busca_sumo_close(NULL);
  } else {
    char *argv[] = {"sumo", "-c", cfg, "--end", "1.65", "--no-step-log", "true", "--no-warnings",
                    "true", NULL};
    st = busca_spawn_run(argv, &diag);
  }
  double t = clock_s(CLOCK_MONOTONIC) - t0;
  if (st != BUSCA_OK) fprintf(stderr, "bench_cosim: %s\n", diag.message);
  return st == BUSCA_OK ? t : -1;
}

enum { S_NOCACHE, S_CACHE, S_SUMO, S_LIBSUMO, S_MODES };

static int bench_setup(const char *name, int lanes, double rho, double f_b, double alpha,
                       int repeats, const char *dir) {
  busca_cosim_def def = busca_cosim_def_default();
  busca_diag diag;
  char cache[256];
  snprintf(cache, sizeof cache, "%s/cache", dir);
  def.params.road.cells = 5120;
  def.params.road.lanes = lanes;
  def.params.road.density = rho;
  def.params.road.bus_fraction = f_b;
  def.params.road.alpha = alpha;
  def.params.transient = 0;
  def.params.steps = 1000;
  def.work_dir = dir;
  if (busca_params_resolve(&def.params, &diag) != BUSCA_OK) {
    fprintf(stderr, "bench_cosim: %s\n", diag.message);
    return 1;
  }
  const char *labels[S_MODES] = {"busca, no cache", "busca, warm cache", "sumo program",
                                 "libsumo in process"};
  double t[S_MODES][MAX_REPEATS];
  busca_cosim_def cached = def;
  cached.net_cache = cache;
  if (time_create(&cached) < 0) return 1; /* fills the cache */
  for (int r = 0; r < repeats; ++r) {
    t[S_NOCACHE][r] = time_create(&def);
    t[S_CACHE][r] = time_create(&cached);
    t[S_SUMO][r] = time_sumo_load(dir, lanes, 0);
    t[S_LIBSUMO][r] = time_sumo_load(dir, lanes, 1);
    for (int m = 0; m < S_MODES; ++m)
      if (t[m][r] < 0) return 1;
  }
  printf("%s: time to the first step, L=5120, N=%d, rho=%g, f_B=%g, min / median of %d\n", name,
         lanes, rho, f_b, repeats);
  double lo[S_MODES];
  for (int m = 0; m < S_MODES; ++m) {
    qsort(t[m], (size_t)repeats, sizeof t[m][0], cmp_double);
    lo[m] = t[m][0];
  }
  for (int m = 0; m < S_MODES; ++m)
    printf("  %-20s %8.3f s %8.3f s   min x%.2f of sumo, x%.2f of libsumo\n", labels[m], lo[m],
           t[m][repeats / 2], lo[m] / lo[S_SUMO], lo[m] / lo[S_LIBSUMO]);
  return 0;
}

enum { PLAIN, REPLAY, READS, ALPHA0, CONTROL, MODES };

/* Each repeat runs the five modes in turn (rotated from one repeat to the
 * next), so that a change of machine load affects them alike; medians and
 * minima over the repeats. */
static int bench(const char *name, int lanes, double rho, double f_b, double alpha,
                 int64_t steps, int repeats, const char *dir, int only, int lazy) {
  busca_cosim_def def = busca_cosim_def_default();
  busca_diag diag;
  def.params.road.cells = 5120;
  def.params.road.lanes = lanes;
  def.params.road.density = rho;
  def.params.road.bus_fraction = f_b;
  def.params.transient = 0;
  def.params.steps = steps;
  def.work_dir = dir;
  const char *labels[MODES] = {"plain SUMO", "replay (reference)", "replay + reads (floor)",
                               "controller, alpha 0", "controller"};
  const int order[MODES] = {REPLAY, CONTROL, READS, PLAIN, ALPHA0};
  double walls[MODES][MAX_REPEATS], cpus[MODES][MAX_REPEATS], wall[MODES], cpu[MODES];
  int n = 0, rc = 1;
  double per_step[MODES] = {0};
  busca_cosim_log log = {0};
  double *odo[2] = {calloc(5120 * 4, sizeof(double)), calloc(5120 * 4, sizeof(double))};
  double worst = 0;
  if (!odo[0] || !odo[1]) {
    fprintf(stderr, "bench_cosim: out of memory\n");
    goto done;
  }
  /* An untimed controller run first records the commands for the replay;
   * it also takes the costs of a process's first session (page faults of a
   * growing heap, SUMO's lazy set-up), which would otherwise fall on
   * whichever mode ran first. The timed repeats then rotate the order. */
  for (int r = -1; r < repeats; ++r) {
    for (int j = 0; j < (r < 0 ? 1 : MODES); ++j) {
      int mode = r < 0 ? CONTROL : order[(j + r) % MODES];
      busca_cosim_def d = def;
      d.params.road.alpha = mode == ALPHA0 ? 0.0 : alpha;
      d.control = mode == ALPHA0 || mode == CONTROL;
      d.lazy = lazy; /* the controller's reads: on demand (one lane), or every step */
      d.record = r < 0 ? &log : NULL;
      d.replay = mode == REPLAY || mode == READS ? &log : NULL;
      if (busca_params_resolve(&d.params, &diag) != BUSCA_OK) {
        fprintf(stderr, "bench_cosim: %s\n", diag.message);
        goto done;
      }
      double *o = r < 0 ? odo[0] : r == 0 && mode == REPLAY ? odo[1] : NULL;
      double w, u;
      if (r >= 0 && only >= 0 && mode != only) {
        walls[mode][r] = cpus[mode][r] = 1;
        continue;
      }
      w = time_run(&d, steps, &n, o, &u, mode == READS, r >= 0, &per_step[mode]);
      if (w < 0) goto done;
      if (r < 0) continue;
      walls[mode][r] = w;
      cpus[mode][r] = u;
    }
  }
  double wall_min[MODES], cpu_min[MODES];
  for (int mode = 0; mode < MODES; ++mode) {
    wall[mode] = median(walls[mode], repeats); /* sorts: [0] is the minimum */
    cpu[mode] = median(cpus[mode], repeats);
    wall_min[mode] = walls[mode][0];
    cpu_min[mode] = cpus[mode][0];
  }
  for (int i = 0; i < n; ++i) {
    double diff = fabs(odo[0][i] - odo[1][i]);
    if (!(diff <= worst)) worst = diff; /* NaN counts as a difference */
  }
  printf("%s: L=5120, N=%d, rho=%g, f_B=%g, alpha=%g: %d vehicles, %lld steps of 1.65 s, "
         "median of %d\n",
         name, lanes, rho, f_b, alpha, n, (long long)steps, repeats);
  printf("  replayed %zu commands; largest odometer difference, coupled vs replay: %.3g m%s\n",
         log.count, worst,
         only >= 0 && only != REPLAY ? " (replay not run: not compared)"
         : worst < 1e-6              ? " (the same run)"
                                     : " (NOT the same run)");
  printf("  controller reads %s: %.3f odometers per vehicle and SUMO step (alpha 0: %.3f)\n",
         lazy ? "on demand" : "every step", per_step[CONTROL], per_step[ALPHA0]);
  printf("  %-22s %8s %8s %11s %17s %12s %12s %12s %12s\n", "", "wall s", "CPU s", "SUMO st/s",
         "M veh-updates/s", "wall extra", "CPU extra", "min wall", "min CPU");
  for (int mode = 0; mode < MODES; ++mode)
    printf("  %-22s %8.3f %8.3f %11.0f %17.2f %+11.1f%% %+11.1f%% %+11.1f%% %+11.1f%%\n",
           labels[mode], wall[mode], cpu[mode], (double)steps / wall[mode],
           (double)steps * n / wall[mode] / 1e6, 100.0 * (wall[mode] / wall[REPLAY] - 1.0),
           100.0 * (cpu[mode] / cpu[REPLAY] - 1.0),
           100.0 * (wall_min[mode] / wall_min[REPLAY] - 1.0),
           100.0 * (cpu_min[mode] / cpu_min[REPLAY] - 1.0));
  rc = 0;
done:
  busca_cosim_log_free(&log);
  free(odo[0]);
  free(odo[1]);
  return rc;
}

int main(int argc, char **argv) {
  int64_t steps = argc > 1 ? atoll(argv[1]) : 1000;
  int repeats = argc > 2 ? atoi(argv[2]) : 3;
  int which = argc > 3 ? atoi(argv[3]) : 0;
  int only = argc > 4 ? atoi(argv[4]) : -1;
  const char *reads = getenv("BENCH_COSIM_READS"); /* "step": the per-step reads */
  int lazy = !(reads && !strcmp(reads, "step"));
  if (steps < 1 || repeats < 1 || repeats > MAX_REPEATS || argc > 5 || which < 0 || which > 3 ||
      only < -1 || only >= MODES) {
    fprintf(stderr,
            "usage: bench_cosim [CA steps >= 1] [repeats 1..%d] [case 1, 2 or 3] [only mode 0..%d: "
            "plain, replay, replay + reads, alpha 0, controller; no set-up part]\n",
            MAX_REPEATS, MODES - 1);
    return 2;
  }
  char dir[] = "/tmp/bench_cosim.XXXXXX";
  if (!mkdtemp(dir)) {
    perror("bench_cosim: mkdtemp");
    return 1;
  }
  int rc = 0;
  if (which == 3)
    rc = bench("single lane, half buses", 1, 0.2, 0.5, 0.01, steps, repeats, dir, only, lazy);
  const char *alpha1 = getenv("BENCH_COSIM_ALPHA"); /* case 1's alpha (default 0.01) */
  if (which == 0 || which == 1)
    rc = bench("single lane, all buses", 1, 0.2, 1.0, alpha1 ? atof(alpha1) : 0.01, steps, repeats,
               dir, only, lazy);
  if (!rc && (which == 0 || which == 2))
    rc = bench("two lanes, mixed", 2, 0.3, 0.5, 0.1, steps, repeats, dir, only, lazy);
  if (!rc && (which == 0 || which == 1) && only < 0)
    rc = bench_setup("single lane, all buses", 1, 0.2, 1.0, 0.01, repeats, dir);
  if (!rc && (which == 0 || which == 2) && only < 0)
    rc = bench_setup("two lanes, mixed", 2, 0.3, 0.5, 0.1, repeats, dir);
  char path[256];
  snprintf(path, sizeof path, "%s/ring.sumocfg", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/cache", dir);
  DIR *d = opendir(path);
  for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
    char f[512];
    if (e->d_name[0] == '.') continue;
    snprintf(f, sizeof f, "%s/cache/%s", dir, e->d_name);
    unlink(f);
  }
  if (d) closedir(d);
  snprintf(path, sizeof path, "%s/cache", dir);
  rmdir(path);
  snprintf(path, sizeof path, "%s/cosim.add.xml", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/ring5120_1.net.xml", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/ring5120_2.net.xml", dir);
  unlink(path);
  rmdir(dir);
  return rc;
}
