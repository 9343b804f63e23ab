/* cli_bench.c - `busca bench`: vehicle-updates per second of the CA core
 * on one core, memory per realisation, and a check that the step loop does
 * not allocate. Figures, not pass/fail: speed is never a unit test. */
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_params.h"
#include "busca_road.h"
#include "cli.h"

static const char *const CMD = "bench";

typedef struct bench_case {
  const char *name;
  int lanes;
  double density, bus_fraction, alpha;
} bench_case;

static const bench_case cases[] = {
    {"1 lane, L=500, f_B=1, alpha=0.01, rho=0.2", 1, 0.2, 1.0, 0.01},
    {"1 lane, L=500, f_B=1, alpha=0.01, rho=0.5", 1, 0.5, 1.0, 0.01},
    {"2 lanes, L=500, f_B=0.5, alpha=0.1, rho=0.3", 2, 0.3, 0.5, 0.1},
};

static void usage(void) {
  printf(
      "usage: busca bench [--seconds S] [--cells L] [--case K] [--update parallel|sequential]\n"
      "\n"
      "Measures the CA core on one thread: vehicle-updates per second for the\n"
      "issue's three cases (1 lane, f_B=1, alpha=0.01, rho=0.2 and 0.5; 2 lanes,\n"
      "f_B=0.5, alpha=0.1, rho=0.3), after a 3000-step transient, each for about\n"
      "S seconds (default 2), the best of three rounds; the heap one road takes\n"
      "(measured with mallinfo2 around busca_road_create); and the heap growth\n"
      "during the step loop (must be 0). --case K runs only case K (1..3), e.g.\n"
      "under perf.\n");
}

static size_t heap_in_use(void) {
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

/* One timed round: steps as many as fit in `seconds`; returns updates/s. */
static double time_round(busca_road *road, double seconds, size_t *heap_growth) {
  int32_t n = busca_road_vehicles(road).n;
  int64_t steps = 0, batch = 200;
  size_t before = heap_in_use();
  double start = cli_now(), elapsed = 0.0;
  while (elapsed < seconds) {
    for (int64_t k = 0; k < batch; ++k) busca_road_step(road);
    steps += batch;
    elapsed = cli_now() - start;
  }
  size_t after = heap_in_use();
  *heap_growth += after > before ? after - before : 0;
  return (double)n * (double)steps / elapsed;
}

int cli_bench_main(int argc, char **argv) {
  double seconds = 2.0;
  int cells = 500;
  int64_t only = -1; /* --case: one case (1-based), -1 = all */
  busca_update update = BUSCA_UPDATE_PARALLEL;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage();
      return 0;
    }
    int bad = 0;
    const char *v;
    int64_t n;
    if ((v = cli_option(CMD, argc, argv, &i, "--seconds", &bad))) {
      char *end;
      seconds = strtod(v, &end);
      if (*end || !(seconds > 0 && seconds <= 600)) {
        cli_error(CMD, "bad value '%s' for --seconds: allowed is a number in (0, 600]", v);
        return 2;
      }
    } else if ((v = cli_option(CMD, argc, argv, &i, "--cells", &bad))) {
      if (!cli_integer(CMD, "--cells", v, 10, 10000000, &n)) return 2;
      cells = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--case", &bad))) {
      if (!cli_integer(CMD, "--case", v, 1, (int64_t)(sizeof cases / sizeof cases[0]), &only))
        return 2;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--update", &bad))) {
      if (!strcmp(v, "parallel")) update = BUSCA_UPDATE_PARALLEL;
      else if (!strcmp(v, "sequential")) update = BUSCA_UPDATE_SEQUENTIAL;
      else {
        cli_error(CMD, "bad value '%s' for --update: allowed is parallel or sequential", v);
        return 2;
      }
    } else {
      if (!bad) cli_error(CMD, "unknown option '%s' (see busca bench --help)", argv[i]);
      return 2;
    }
    if (bad) return 2;
  }
  printf("busca bench: one thread, %s update, best of 3 rounds of %.1f s\n",
         update == BUSCA_UPDATE_PARALLEL ? "parallel" : "sequential", seconds / 3.0);
  printf("%-46s %9s %14s %12s %12s\n", "case", "vehicles", "M updates/s", "road KiB",
         "step allocs");
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    if (only > 0 && (int64_t)c + 1 != only) continue;
    busca_road_def d = busca_road_def_default();
    d.cells = cells;
    d.lanes = cases[c].lanes;
    d.density = cases[c].density;
    d.bus_fraction = cases[c].bus_fraction;
    d.alpha = cases[c].alpha;
    d.update = update;
    busca_diag diag;
    size_t heap_before = heap_in_use();
    busca_road *road = busca_road_create(&d, &diag);
    size_t road_heap = heap_in_use() - heap_before; /* measured, not computed */
    if (!road) {
      cli_error(CMD, "%s", diag.message);
      return 1;
    }
    busca_road_seed(road, 1, c);
    busca_road_place_random(road, NULL);
    for (int t = 0; t < 3000; ++t) busca_road_step(road);
    double best = 0.0;
    size_t growth = 0;
    for (int round = 0; round < 3; ++round) {
      double rate = time_round(road, seconds / 3.0, &growth);
      if (rate > best) best = rate;
    }
    char name[64];
    snprintf(name, sizeof name, "%s", cases[c].name);
    if (cells != 500) {
      char *l = strstr(name, "L=500");
      if (l) snprintf(l, sizeof name - (size_t)(l - name), "L=%d%s", cells, strchr(l, ','));
    }
    printf("%-46s %9d %14.1f %12.1f %12zu\n", name, busca_road_vehicles(road).n, best / 1e6,
           (double)road_heap / 1024.0, growth);
    fflush(stdout);
    busca_road_destroy(road);
  }
  return 0;
}
