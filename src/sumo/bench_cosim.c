/* bench_cosim.c - cost of the coupling: the same SUMO run (network,
 * vehicles, steps) stepped plainly and with the controller.
 *
 * Two scenarios: L = 5120, one lane, rho = 0.2, f_B = 1, alpha = 0.01; and
 * L = 5120, two lanes, rho = 0.3, f_B = 0.5, alpha = 0.1. For each: plain
 * SUMO stepping (controller off), the controller with alpha = 0 (reads,
 * checks and measurement, no stops: the bookkeeping alone), and the full
 * controller. Wall time of the stepping only (set-up excluded), median of
 * the repeats; SUMO steps/s and vehicle-updates/s. Usage:
 * bench_cosim [CA steps, default 1000] [repeats, default 3]. */
#define _POSIX_C_SOURCE 200809L

#include "busca_cosim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAX_REPEATS 9

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median wall time (s) of `steps` CA steps after set-up; -1 on error. */
static double time_run(const busca_cosim_def *def, int64_t steps, int repeats, int *n) {
  double t[MAX_REPEATS];
  for (int r = 0; r < repeats; ++r) {
    busca_diag diag;
    busca_cosim *c = busca_cosim_create(def, 0, NULL, &diag);
    if (!c) {
      fprintf(stderr, "bench_cosim: %s\n", diag.message);
      return -1;
    }
    *n = busca_cosim_vehicle_count(c);
    double t0 = now();
    for (int64_t k = 0; k < steps; ++k)
      if (busca_cosim_step(c, &diag) != BUSCA_OK) {
        fprintf(stderr, "bench_cosim: %s\n", diag.message);
        busca_cosim_destroy(c, NULL);
        return -1;
      }
    t[r] = now() - t0;
    busca_cosim_destroy(c, NULL);
  }
  qsort(t, (size_t)repeats, sizeof t[0], cmp_double);
  return t[repeats / 2];
}

static int bench(const char *name, int lanes, double rho, double f_b, double alpha,
                 int64_t steps, int repeats, const char *dir) {
  busca_cosim_def def = busca_cosim_def_default();
  busca_diag diag;
  def.params.road.cells = 5120;
  def.params.road.lanes = lanes;
  def.params.road.density = rho;
  def.params.road.bus_fraction = f_b;
  def.params.transient = 0;
  def.params.steps = steps;
  def.work_dir = dir;
  const char *labels[] = {"plain SUMO", "controller, alpha 0", "controller"};
  double wall[3];
  int n = 0;
  for (int mode = 0; mode < 3; ++mode) {
    busca_cosim_def d = def;
    d.params.road.alpha = mode == 1 ? 0.0 : alpha;
    d.control = mode > 0;
    if (busca_params_resolve(&d.params, &diag) != BUSCA_OK) {
      fprintf(stderr, "bench_cosim: %s\n", diag.message);
      return 1;
    }
    wall[mode] = time_run(&d, steps, repeats, &n);
    if (wall[mode] < 0) return 1;
  }
  printf("%s: L=5120, N=%d, rho=%g, f_B=%g, alpha=%g: %d vehicles, %lld steps of 1.65 s\n", name,
         lanes, rho, f_b, alpha, n, (long long)steps);
  for (int mode = 0; mode < 3; ++mode)
    printf("  %-20s %7.3f s  %6.0f SUMO steps/s  %5.2f M vehicle-updates/s  overhead %+5.1f %%\n",
           labels[mode], wall[mode], (double)steps / wall[mode],
           (double)steps * n / wall[mode] / 1e6, 100.0 * (wall[mode] / wall[0] - 1.0));
  return 0;
}

int main(int argc, char **argv) {
  int64_t steps = argc > 1 ? atoll(argv[1]) : 1000;
  int repeats = argc > 2 ? atoi(argv[2]) : 3;
  if (steps < 1 || repeats < 1 || repeats > MAX_REPEATS || argc > 3) {
    fprintf(stderr, "usage: bench_cosim [CA steps >= 1] [repeats 1..%d]\n", MAX_REPEATS);
    return 2;
  }
  char dir[] = "/tmp/bench_cosim.XXXXXX";
  if (!mkdtemp(dir)) {
    perror("bench_cosim: mkdtemp");
    return 1;
  }
  int rc = bench("single lane, all buses", 1, 0.2, 1.0, 0.01, steps, repeats, dir);
  if (!rc) rc = bench("two lanes, mixed", 2, 0.3, 0.5, 0.1, steps, repeats, dir);
  char path[64];
  snprintf(path, sizeof path, "%s/cosim.add.xml", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/ring5120_1.net.xml", dir);
  unlink(path);
  snprintf(path, sizeof path, "%s/ring5120_2.net.xml", dir);
  unlink(path);
  rmdir(dir);
  return rc;
}
