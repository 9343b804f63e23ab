/* bench_bridge.c - cost of the bridge's read path.
 *
 * 1024 vehicles on a single-lane ring (default: net/ring5120_1.net.xml,
 * 28,160 m, 64 edges), step length 1.65 s. Runs the same simulation three
 * times in one process (a fresh session each): stepping only, stepping plus a
 * bulk read with getters over the cached ids, stepping plus a bulk read with
 * subscriptions; prints SUMO steps/s and the read cost per step, per vehicle
 * and per getter call. Usage: bench_bridge [net.xml] [steps] [vehicles]. */
#define _POSIX_C_SOURCE 200809L

#include "busca_sumo.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef BUSCA_BENCH_NET
#define BUSCA_BENCH_NET "net/ring5120_1.net.xml"
#endif

#define MAX_EDGES 1024
#define LAPS 2

typedef struct bench {
  const char *net;
  int steps, vehicles, edges;
  char edge_ids[MAX_EDGES][16];
  const char *edge_ptr[MAX_EDGES];
  double edge_len[MAX_EDGES];
} bench;

typedef struct result {
  double step_s, read_s; /* total wall time of steps and of reads */
  int missing, collisions, teleports;
} result;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int check(busca_status st, const busca_diag *d) {
  if (st == BUSCA_OK) return 0;
  fprintf(stderr, "bench_bridge: %s\n", d->message);
  return 1;
}

static int start(const bench *b, busca_diag *d) {
  const char *opts[] = {"-n",
                        b->net,
                        "--step-length",
                        "1.65",
                        "--no-step-log",
                        "true",
                        "--time-to-teleport",
                        "-1",
                        "--no-warnings",
                        "true",
                        "--seed",
                        "1"};
  return check(busca_sumo_start(NULL, (int)(sizeof opts / sizeof opts[0]), opts, d), d);
}

/* Edges e0..e{n-1} as long as they exist, with their lane-0 lengths. */
static int find_edges(bench *b, busca_diag *d) {
  for (b->edges = 0; b->edges < MAX_EDGES; b->edges++) {
    char lane[24];
    int i = b->edges;
    snprintf(b->edge_ids[i], sizeof b->edge_ids[i], "e%d", i);
    snprintf(lane, sizeof lane, "e%d_0", i);
    if (busca_sumo_lane_info(lane, &b->edge_len[i], NULL, NULL) != BUSCA_OK) break;
    b->edge_ptr[i] = b->edge_ids[i];
  }
  if (b->edges < 3) {
    fprintf(stderr, "bench_bridge: %s has no ring edges e0, e1, ...\n", b->net);
    return 1;
  }
  return check(busca_sumo_edges_register(b->edges, b->edge_ptr, d), d);
}

/* Routes r<i>: LAPS laps starting at edge i. */
static int add_routes(const bench *b, busca_diag *d) {
  const char **list = malloc(sizeof *list * (size_t)(b->edges * LAPS + 1));
  int i, k, rc = 0;
  if (list == NULL) return 1;
  for (i = 0; i < b->edges && rc == 0; i++) {
    char id[24];
    for (k = 0; k <= b->edges * LAPS; k++) list[k] = b->edge_ptr[(i + k) % b->edges];
    snprintf(id, sizeof id, "r%d", i);
    rc = check(busca_sumo_route_add(id, b->edges * LAPS + 1, list, d), d);
  }
  free(list);
  return rc;
}

static int add_vehicles(const bench *b, busca_diag *d) {
  busca_sumo_vtype t = busca_sumo_vtype_default();
  double ring = 0.0, gap;
  int i, e = 0;
  double e_start = 0.0;
  t.id = "car";
  t.length = 5.0;
  t.min_gap = 0.5;
  t.max_speed = 16.67;
  t.tau = 1.65;
  t.sigma = 0.5;
  t.speed_factor = 1.0;
  t.speed_dev = 0.0;
  if (check(busca_sumo_vtype_add(&t, d), d)) return 1;
  for (i = 0; i < b->edges; i++) ring += b->edge_len[i];
  gap = ring / b->vehicles;
  for (i = 0; i < b->vehicles; i++) {
    busca_sumo_vehicle v = busca_sumo_vehicle_default();
    char id[24], route[24];
    double s = gap * i;
    while (e + 1 < b->edges && s >= e_start + b->edge_len[e]) e_start += b->edge_len[e++];
    snprintf(id, sizeof id, "v%d", i);
    snprintf(route, sizeof route, "r%d", e);
    v.id = id;
    v.route = route;
    v.type = "car";
    v.depart_lane = 0;
    v.depart_pos = s - e_start;
    v.depart_speed = 0.0;
    if (check(busca_sumo_vehicle_add(&v, NULL, d), d)) return 1;
  }
  return 0;
}

/* mode: 0 = step only, 1 = getters, 2 = subscriptions. */
static int run(bench *b, int mode, result *r) {
  busca_diag d;
  int *edge = malloc(sizeof *edge * (size_t)b->vehicles);
  int *lane = malloc(sizeof *lane * (size_t)b->vehicles);
  double *pos = malloc(sizeof *pos * (size_t)b->vehicles);
  double *speed = malloc(sizeof *speed * (size_t)b->vehicles);
  busca_sumo_state out = {edge, lane, pos, speed, NULL};
  busca_sumo_counters c;
  int i, rc = 1, pending = 0;
  memset(r, 0, sizeof *r);
  if (!edge || !lane || !pos || !speed) goto done;
  if (start(b, &d) || find_edges(b, &d) || add_routes(b, &d) || add_vehicles(b, &d)) goto done;
  if (mode == 2 && check(busca_sumo_set_read_mode(BUSCA_SUMO_READ_SUBSCRIPTIONS, &d), &d))
    goto done;
  if (check(busca_sumo_step(&d), &d) || check(busca_sumo_pending_count(&pending, &d), &d))
    goto done;
  if (pending != 0) {
    fprintf(stderr, "bench_bridge: %d vehicles not inserted\n", pending);
    goto done;
  }
  for (i = 0; i < b->steps; i++) {
    double t0 = now(), t1;
    int missing = 0;
    if (check(busca_sumo_step(&d), &d)) goto done;
    t1 = now();
    r->step_s += t1 - t0;
    if (mode != 0) {
      if (check(busca_sumo_read(&out, &missing, &d), &d)) goto done;
      r->read_s += now() - t1;
      r->missing += missing;
    }
    if (check(busca_sumo_counters_read(&c, &d), &d)) goto done;
    r->collisions += c.colliding;
    r->teleports += c.teleports_starting;
  }
  rc = 0;
done:
  busca_sumo_close(NULL);
  free(edge);
  free(lane);
  free(pos);
  free(speed);
  return rc;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#define MAX_REPEATS 15

int main(int argc, char **argv) {
  static bench b;
  static const char *names[] = {"step only", "getters", "subscriptions"};
  double step_s[3][MAX_REPEATS], read_s[3][MAX_REPEATS], over_s[MAX_REPEATS];
  result r;
  int mode, k, repeats;
  b.net = argc > 1 ? argv[1] : BUSCA_BENCH_NET;
  b.steps = argc > 2 ? atoi(argv[2]) : 1000;
  b.vehicles = argc > 3 ? atoi(argv[3]) : 1024;
  repeats = argc > 4 ? atoi(argv[4]) : 3;
  if (b.steps < 1 || b.vehicles < 1 || repeats < 1 || repeats > MAX_REPEATS) {
    fprintf(stderr, "usage: bench_bridge [net.xml] [steps >= 1] [vehicles >= 1] [repeats 1..%d]\n",
            MAX_REPEATS);
    return 2;
  }
  printf("bench_bridge: %s (%s), %d vehicles, %d steps of 1.65 s, median of %d runs\n", b.net,
         busca_sumo_backend(), b.vehicles, b.steps, repeats);
  for (k = 0; k < repeats; k++) {
    for (mode = 0; mode < 3; mode++) {
      if (run(&b, mode, &r)) return 1;
      if (r.missing || r.collisions || r.teleports)
        printf("  (%s run %d: missing %d, collisions %d, teleports %d)\n", names[mode], k,
               r.missing, r.collisions, r.teleports);
      step_s[mode][k] = r.step_s / b.steps;
      read_s[mode][k] = r.read_s / b.steps;
    }
  }
  for (mode = 0; mode < 3; mode++) {
    double st, rd, total;
    /* subscriptions are computed inside the step: count the step's growth */
    for (k = 0; k < repeats; k++) over_s[k] = step_s[mode][k] + read_s[mode][k] - step_s[0][k];
    total = median(over_s, repeats);
    st = median(step_s[mode], repeats);
    rd = median(read_s[mode], repeats);
    printf("%-14s step %.3f ms (%.0f steps/s)", names[mode], 1e3 * st, 1.0 / st);
    if (mode != 0)
      printf("; read call %.3f ms = %.3f us/value; cost over stepping %.3f ms/step = %.3f us/value",
             1e3 * rd, 1e6 * rd / b.vehicles / 4, 1e3 * total, 1e6 * total / b.vehicles / 4);
    printf("\n");
  }
  printf("(a value is one of edge, lane, position, speed for one vehicle: %d per step)\n",
         4 * b.vehicles);
  return 0;
}
