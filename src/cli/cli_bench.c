/* cli_bench.c - `busca bench`: vehicle-updates per second of the CA core
 * on one thread (wall clock and CPU time), memory per realisation, and a
 * check that the step loop does not allocate. Figures, not pass/fail:
 * speed is never a unit test.
 *
 * Cases: 1 lane with buses only (rho 0.2 and 0.5), 2, 3 and 4 lanes of
 * mixed traffic (f_B = 1/N, rho 0.3, alpha 0.1), each with both updates
 * and on L = 500 and 5120; and the single-lane cases with 16 trials in
 * lockstep (busca_batch) on every vector path the CPU has. */
#define _POSIX_C_SOURCE 200809L
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "busca_batch.h"
#include "busca_number.h"
#include "busca_road.h"
#include "cli.h"

static const char *const CMD = "bench";

typedef struct bench_case {
  int lanes;
  double density, alpha; /* f_B = 1 / lanes */
} bench_case;

static const bench_case cases[] = {
    {1, 0.2, 0.01}, {1, 0.5, 0.01}, {2, 0.3, 0.1}, {3, 0.3, 0.1}, {4, 0.3, 0.1},
};
enum { NCASES = sizeof cases / sizeof cases[0] };

typedef struct bench_opts {
  double seconds;
  int cells;      /* 0: 500 and 5120 */
  int only_case;  /* 0: all */
  int update;     /* -1: both */
  int trials;     /* lockstep members; 0: 16 */
  int lockstep;   /* -1 both, 0 no lockstep cases, 1 only them */
} bench_opts;

static void usage(void) {
  printf(
      "usage: busca bench [--seconds S] [--cells L] [--case K] [--update parallel|sequential]\n"
      "                   [--trials K] [--lockstep yes|no|only]\n"
      "\n"
      "Measures the CA core on one thread: vehicle-updates per second after a\n"
      "3000-step transient, each case for about S seconds (default 1) as the best\n"
      "of three rounds, by the wall clock and by the thread's CPU time (on a busy\n"
      "machine the CPU-time figure is the steadier one); the heap one realisation\n"
      "takes (mallinfo2 around the create call); and the heap growth during the\n"
      "step loop (must be 0).\n"
      "\n"
      "Cases (--case K): 1 = 1 lane, f_B = 1, alpha = 0.01, rho = 0.2; 2 = the same\n"
      "with rho = 0.5; 3, 4, 5 = 2, 3, 4 lanes, f_B = 1/N, alpha = 0.1, rho = 0.3.\n"
      "Each runs on L = 500 and 5120 (or --cells L), with the parallel and the\n"
      "random-sequential update (or --update). The single-lane parallel cases also\n"
      "run K trials in lockstep (--trials, default 16) through busca_batch on every\n"
      "path the CPU offers (scalar, avx2, avx512); --lockstep no skips them, only\n"
      "runs nothing else. The path column names the code that ran: ring, lanes\n"
      "(scalar), lanes512 (the lanes kernel's AVX-512 path: two lanes, parallel\n"
      "update, p_l = 1, vmax <= 7, no capacity, T_wait = 1) or ref; for the\n"
      "lockstep rows the instruction set.\n"
      "\n"
      "Exit status: 0 success, 1 run-time failure, 2 usage error.\n");
}

static size_t heap_in_use(void) {
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Something that steps: a road or a batch. */
typedef struct stepper {
  busca_road *road;
  busca_batch *batch;
} stepper;

static void step(stepper *s) {
  if (s->road) busca_road_step(s->road);
  else busca_batch_step(s->batch);
}

typedef struct rates {
  double wall, cpu; /* best updates per second */
  size_t growth;    /* heap growth in the step loops */
} rates;

/* Three rounds of `seconds` / 3 each; `per_step` vehicle-updates a step. */
static rates measure(stepper *s, double per_step, double seconds) {
  rates r = {0.0, 0.0, 0};
  for (int round = 0; round < 3; ++round) {
    int64_t steps = 0, batch = 50;
    size_t before = heap_in_use();
    double w0 = cli_now(), c0 = cpu_now(), wall = 0.0;
    while (wall < seconds / 3.0) {
      for (int64_t k = 0; k < batch; ++k) step(s);
      steps += batch;
      wall = cli_now() - w0;
    }
    double cpu = cpu_now() - c0;
    size_t after = heap_in_use();
    r.growth += after > before ? after - before : 0;
    double done = per_step * (double)steps;
    if (done / wall > r.wall) r.wall = done / wall;
    if (cpu > 0 && done / cpu > r.cpu) r.cpu = done / cpu;
  }
  return r;
}

static busca_road_def case_def(const bench_case *c, int cells, busca_update update) {
  busca_road_def d = busca_road_def_default();
  d.cells = cells;
  d.lanes = c->lanes;
  d.density = c->density;
  d.bus_fraction = 1.0 / c->lanes;
  d.alpha = c->alpha;
  d.update = update;
  return d;
}

static void print_row(const busca_road_def *d, int trials, const char *path, int32_t vehicles,
                      rates r, double kib) {
  char name[80];
  snprintf(name, sizeof name, "%d lane%s, L=%d, f_B=%.2g, alpha=%g, rho=%g", d->lanes,
           d->lanes > 1 ? "s" : "", d->cells, d->bus_fraction, d->alpha, d->density);
  printf("%-46s %-10s %6d %-8s %9d %9.1f %9.1f %9.1f %6zu\n", name,
         d->update == BUSCA_UPDATE_SEQUENTIAL ? "sequential" : "parallel", trials, path,
         vehicles, r.wall / 1e6, r.cpu / 1e6, kib, r.growth);
  fflush(stdout);
}

static int bench_road(const busca_road_def *d, double seconds, int seed) {
  busca_diag diag;
  size_t heap_before = heap_in_use();
  busca_road *road = busca_road_create(d, &diag);
  size_t heap = heap_in_use() - heap_before;
  if (!road) {
    cli_error(CMD, "%s", diag.message);
    return 1;
  }
  busca_road_seed(road, 1, (uint64_t)seed);
  busca_road_place_random(road, NULL);
  for (int t = 0; t < 3000; ++t) busca_road_step(road);
  int32_t n = busca_road_vehicles(road).n;
  stepper s = {road, NULL};
  rates r = measure(&s, (double)n, seconds);
  const char *path = busca_road_kernel(road) == BUSCA_KERNEL_RING ? "ring"
                     : busca_road_isa(road) == BUSCA_ISA_AVX512    ? "lanes512"
                     : busca_road_kernel(road) == BUSCA_KERNEL_LANES ? "lanes"
                                                                     : "ref";
  print_row(d, 1, path, n, r, (double)heap / 1024.0);
  busca_road_destroy(road);
  return 0;
}

static int bench_batch(const busca_road_def *d, int trials, busca_isa isa, double seconds) {
  busca_diag diag;
  size_t heap_before = heap_in_use();
  busca_batch *b = busca_batch_create(d, trials, &diag);
  size_t heap = heap_in_use() - heap_before;
  if (!b) {
    cli_error(CMD, "%s", diag.message);
    return 1;
  }
  if (busca_batch_force_isa(b, isa, &diag) != BUSCA_OK) {
    busca_batch_destroy(b);
    return 0;
  }
  busca_batch_seed(b, 1, 0);
  busca_batch_place_random(b, NULL);
  for (int t = 0; t < 3000; ++t) busca_batch_step(b);
  int32_t n = busca_road_vehicles(busca_batch_member(b, 0)).n;
  stepper s = {NULL, b};
  rates r = measure(&s, (double)n * trials, seconds);
  print_row(d, trials, busca_isa_name(busca_batch_isa(b)), n, r,
            (double)heap / 1024.0 / trials);
  busca_batch_destroy(b);
  return 0;
}

static int parse(int argc, char **argv, bench_opts *o) {
  o->seconds = 1.0;
  o->cells = 0;
  o->only_case = 0;
  o->update = -1;
  o->trials = 16;
  o->lockstep = -1;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return -1;
    int bad = 0;
    const char *v;
    int64_t n;
    if ((v = cli_option(CMD, argc, argv, &i, "--seconds", &bad))) {
      if (!busca_number_parse(v, &o->seconds) || !(o->seconds > 0 && o->seconds <= 600)) {
        cli_error(CMD, "bad value '%s' for --seconds: allowed is a number in (0, 600]", v);
        return 2;
      }
    } else if ((v = cli_option(CMD, argc, argv, &i, "--cells", &bad))) {
      if (!cli_integer(CMD, "--cells", v, 64, 10000000, &n)) return 2;
      o->cells = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--case", &bad))) {
      if (!cli_integer(CMD, "--case", v, 1, NCASES, &n)) return 2;
      o->only_case = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--trials", &bad))) {
      if (!cli_integer(CMD, "--trials", v, 1, 4096, &n)) return 2;
      o->trials = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--update", &bad))) {
      if (!strcmp(v, "parallel")) o->update = BUSCA_UPDATE_PARALLEL;
      else if (!strcmp(v, "sequential")) o->update = BUSCA_UPDATE_SEQUENTIAL;
      else {
        cli_error(CMD, "bad value '%s' for --update: allowed is parallel or sequential", v);
        return 2;
      }
    } else if ((v = cli_option(CMD, argc, argv, &i, "--lockstep", &bad))) {
      if (!strcmp(v, "yes")) o->lockstep = -1;
      else if (!strcmp(v, "no")) o->lockstep = 0;
      else if (!strcmp(v, "only")) o->lockstep = 1;
      else {
        cli_error(CMD, "bad value '%s' for --lockstep: allowed is yes, no or only", v);
        return 2;
      }
    } else {
      if (!bad) cli_unknown_option(CMD, argv[i]);
      return 2;
    }
    if (bad) return 2;
  }
  return 0;
}

int cli_bench_main(int argc, char **argv) {
  bench_opts o;
  int p = parse(argc, argv, &o);
  if (p < 0) {
    usage();
    return 0;
  }
  if (p) return p;
  printf("busca bench: one thread, best of 3 rounds of %.2g s; CPU: %s\n", o.seconds / 3.0,
         busca_isa_name(busca_isa_detect()));
  printf("%-46s %-10s %6s %-8s %9s %9s %9s %9s %6s\n", "case", "update", "trials", "path",
         "vehicles", "M/s wall", "M/s CPU", "KiB/real", "allocs");
  const int sizes[] = {500, 5120};
  for (int si = 0; si < 2; ++si) {
    int cells = o.cells ? o.cells : sizes[si];
    if (o.cells && si > 0) break;
    for (int c = 0; c < NCASES; ++c) {
      if (o.only_case && o.only_case != c + 1) continue;
      for (int u = 0; u < 2; ++u) {
        if (o.update >= 0 && o.update != u) continue;
        busca_road_def d = case_def(&cases[c], cells, (busca_update)u);
        if (o.lockstep != 1 && bench_road(&d, o.seconds, c)) return 1;
        if (o.lockstep == 0 || d.lanes != 1 || u != BUSCA_UPDATE_PARALLEL) continue;
        for (int isa = BUSCA_ISA_SCALAR; isa <= (int)busca_isa_detect(); ++isa)
          if (bench_batch(&d, o.trials, (busca_isa)isa, o.seconds)) return 1;
      }
    }
  }
  return 0;
}
