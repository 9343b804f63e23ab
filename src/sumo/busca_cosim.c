/* busca_cosim.c - the SUMO co-simulation controller (see busca_cosim.h).
 *
 * Invariants kept between calls: s[i] = fmod(s0[i] + dist[i], ring) is the
 * front of vehicle i on the ring; a sidewalk cell holds at most one
 * passenger, and a passenger is claimed by at most one bus (the one in phase
 * APPROACH whose target it is); buses are in lane 0; every vehicle is in the
 * network. Nothing here prints. */
#define _POSIX_C_SOURCE 200809L

#include "busca_cosim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_net.h"
#include "busca_net_cache.h"
#include "busca_ptsim.h"
#include "busca_rng.h"
#include "busca_road.h"
#include "busca_sumo.h"
#include "busca_sumocfg.h"

/* Laps of a loop route: at least LOOP_LAPS, and enough for a vehicle at
 * vmax to drive the whole run (so that the kept files run in plain SUMO),
 * up to LOOP_EDGES_MAX edges per route; refreshed when fewer than two laps
 * are left (only runs longer than that limit need it). */
#define LOOP_LAPS 8
#define LOOP_EDGES_MAX 100000
/* Vehicle body and gap (m): length 5 + minGap 0.5 = one cell. */
#define VEH_LENGTH 5.0
#define VEH_MIN_GAP 0.5
/* Lazy reads: CA steps reading every vehicle after one that needed 3/4 of them. */
#define LAZY_RETRY 20
/* A vehicle slower than this (m/s) counts as standing. */
#define STANDING 0.1

static const char *const cf_models[] = {"Krauss", "KraussOrig1", "KraussPS", "KraussX",
                                        "SmartSK", "Daniel1",    "IDM",      "IDMM",
                                        "EIDM",    "PWagner2009", "BKerner", "Wiedemann",
                                        "W99",     "ACC",        "CACC",     NULL};

struct busca_cosim {
  busca_cosim_def def;
  busca_params p;
  int32_t trial;
  busca_net_def net;
  int edges, lanes, cells, k; /* k = SUMO steps per CA step */
  int laps;                   /* laps of each loop route */
  double ring, dt, a_ms;      /* ring length m, step s, a_dec in m/s^2 */
  int window;                 /* bus look-ahead, cells */
  char net_path[4096], add_path[4096];
  int running;
  /* vehicles */
  int32_t n, n_bus;
  int32_t *id;
  uint8_t *kind;
  uint8_t *kind_bus; /* 1 for a bus (busca_ptsim) */
  int *handles, *lane, *lane_prev;
  double *s0, *dist, *dist_prev, *s, *speed, *refresh_at;
  double *lap; /* whole laps in s0 + dist (a multiple of ring): s = s0 + dist - lap */
  /* buses (indexed by vehicle; unused for cars) */
  int *load, *target;
  int32_t *bus_order; /* buses by initial ring position: they never overtake */
  int32_t *bus_rank;  /* bus_order[bus_rank[i]] = i */
  uint8_t *phase;
  int64_t *boarded, *passed, *last_passed;
  double *stop_pos, *stop_time, *leave_time;
  /* sidewalk */
  int64_t *appeared;
  uint64_t *waiting_bits; /* bit x set iff appeared[x] >= 0 (bus_look's quick test) */
  int64_t n_waiting;      /* cells x with appeared[x] >= 0 */
  int32_t *claimed;
  uint8_t *occupied;
  busca_rng rng;
  uint64_t alpha_threshold;
  /* time */
  int64_t step;      /* CA steps done */
  int64_t substeps;  /* SUMO steps done (the first at t = 0 included) */
  double time;       /* simulated s after the last SUMO step */
  /* measurement (busca_observe.h): the record of the CA step being run,
   * its substeps' speed sums, boarding waits and bus crossing times, and
   * the accumulator over the window (CA steps transient+1 .. transient+steps) */
  busca_step_record rec;
  double sub_lane[BUSCA_MAX_LANES], sub_bus, sub_car;
  int32_t *rec_waits;
  double *rec_crossings;
  int64_t waits_cap, crossings_cap;
  int rec_nomem;
  busca_obs_acc *acc;
  busca_cosim_totals totals;
  busca_ptsim *pt;    /* pickup = sumo: SUMO's persons and stops */
  size_t replay_next; /* next command of def.replay */
  int log_failed;     /* def.record could not grow */
  /* lazy reads (busca_cosim_def.lazy): vehicle i was last read after
   * seen[i] SUMO steps, when its odometer was dist[i]; since then it moved at
   * most bound x (SUMO steps) metres */
  int lazy;
  int64_t all_left;  /* CA steps left that read every vehicle (the rules needed most) */
  double bound;
  int64_t *seen;
  double *d_start;   /* odometers at the window's start */
  double *fresh;     /* a bulk read's odometers, by handle */
  int *pick;         /* handles of a bulk read */
  int32_t *pick_veh; /* their vehicles */
  uint8_t *look;     /* bus_look due this SUMO step */
  uint64_t *drawn_bits; /* spawn: cells drawn this CA step, nobody waiting */
  int32_t *drawn;
};

/* ---- definitions ---------------------------------------------------------- */

busca_cosim_def busca_cosim_def_default(void) {
  busca_cosim_def d;
  memset(&d, 0, sizeof d);
  d.params = busca_params_default();
  d.car_following = "Krauss";
  d.step_length = BUSCA_STEP_SECONDS;
  d.sigma = 0.5;
  d.control = 1;
  return d;
}

const char *const *busca_cosim_car_following_models(void) { return cf_models; }

busca_status busca_cosim_check_car_following(const char *name, busca_diag *diag) {
  for (int i = 0; name && cf_models[i]; ++i)
    if (!strcmp(name, cf_models[i])) return BUSCA_OK;
  char list[512] = "";
  for (int i = 0; cf_models[i]; ++i) {
    strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
    strncat(list, cf_models[i], sizeof list - strlen(list) - 1);
  }
  return busca_diag_set(diag, BUSCA_ERR_INVALID, "unknown car-following model '%s': allowed are %s",
                        name ? name : "(null)", list);
}

/* Substeps per CA step for a valid step length, else 0. */
static int substeps_of(double step_length) {
  if (!(step_length > 0) || step_length > BUSCA_STEP_SECONDS + 1e-9) return 0;
  double ms = step_length * 1000.0;
  long ims = lround(ms);
  if (ims < 1 || fabs(ms - (double)ims) > 1e-6 || 1650 % ims != 0) return 0;
  return (int)(1650 / ims);
}

busca_status busca_cosim_check_step_length(double step_length, busca_diag *diag) {
  /* the rule and its message live in the parameter table */
  return busca_params_check_step_length(step_length, diag);
}

int busca_cosim_lazy(const busca_cosim_def *def) {
  return def->lazy && def->control && def->pickup != BUSCA_PICKUP_SUMO && !def->fcd_output &&
         def->params.road.lanes == 1;
}

busca_status busca_cosim_def_check(const busca_cosim_def *def, busca_diag *diag) {
  if (isnan(def->params.road.alpha))
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "parameters not resolved (alpha unset): call busca_params_resolve");
  busca_status st = busca_road_def_validate(&def->params.road, diag);
  if (st != BUSCA_OK) return st;
  st = busca_cosim_check_car_following(def->car_following, diag);
  if (st != BUSCA_OK) return st;
  st = busca_cosim_check_step_length(def->step_length, diag);
  if (st != BUSCA_OK) return st;
  st = busca_params_check_value("sigma", def->sigma, diag); /* the table's range */
  if (st != BUSCA_OK) return st;
  if (!def->work_dir || !def->work_dir[0])
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "no work directory for the SUMO files");
  if (def->params.road.lanes > BUSCA_MAX_LANES)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad lanes %d: allowed is 1..%d",
                          def->params.road.lanes, BUSCA_MAX_LANES);
  if (def->params.road.full_bus != BUSCA_FULL_BUS_IGNORE)
    return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                          "full_bus brake is CA-only: the SUMO controller implements ignore "
                          "(MODEL.md)");
  if (!busca_pickup_name(def->pickup))
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "bad pickup %d: allowed are busca, sumo",
                          def->pickup);
  if (def->pickup == BUSCA_PICKUP_SUMO)
    return busca_ptsim_check(def->params.road.cells, def->params.road.stop_spacing,
                             def->params.road.vmax, diag);
  return BUSCA_OK;
}

/* ---- small helpers ---------------------------------------------------------- */

static double cell_pos(int cell) { return BUSCA_CELL_METRES * cell; }

/* fmod(s0[i] + d, ring) for an odometer d >= the last one, without the
 * division: the laps so far are kept, and x - lap is exact (both multiples
 * of x's ulp, ring being a multiple of 0.5 m), so the bits are fmod's. */
static double ring_pos(busca_cosim *c, int32_t i, double d) {
  double x = c->s0[i] + d, s = x - c->lap[i];
  if (s >= c->ring || s < 0) {
    c->lap[i] = x - fmod(x, c->ring);
    s = x - c->lap[i];
  }
  return s;
}

/* floor of q >= 0 and ceil of q > -1 (positions / 5.5) without libm calls */
static int floor_pos(double q) { return (int)q; }
static int ceil_pos(double q) {
  int x = (int)q;
  return (double)x < q ? x + 1 : x;
}

static int nearest_cell(const busca_cosim *c, double s) {
  int x = floor_pos(s / BUSCA_CELL_METRES + 0.5);
  return x >= c->cells ? x - c->cells : x;
}

/* Ring distance from a ahead to b, in [0, ring). For a, b in [0, ring)
 * (positions), |b - a| < ring and fmod would return b - a unchanged: it is
 * called only otherwise. */
static double ahead(const busca_cosim *c, double a, double b) {
  double g = b - a;
  if (!(g < c->ring && g > -c->ring)) g = fmod(g, c->ring);
  return g < 0 ? g + c->ring : g;
}

/* Ring distance between two positions, m, in [0, ring / 2]. */
static double ring_gap(const busca_cosim *c, double a, double b) {
  double g = ahead(c, a, b);
  return g > c->ring / 2 ? c->ring - g : g;
}

/* Edge and position for a front at ring position s; a front at an edge's
 * very start is put at the end of the previous edge (the whole body on it). */
static int place_on_edge(const busca_cosim *c, double s, double *pos) {
  int e = busca_net_locate(&c->net, s, pos);
  if (*pos < 1e-6) {
    e = (e + c->edges - 1) % c->edges;
    *pos = busca_net_edge_length(&c->net, e);
  }
  return e;
}

static const char *veh_name(const busca_cosim *c, int32_t i, char *buf, size_t size) {
  snprintf(buf, size, "%s%d", c->kind[i] == BUSCA_BUS ? "bus" : "car", (int)c->id[i]);
  return buf;
}

/* waiting_bits mirrors the sidewalk: bit x iff a passenger waits at cell x;
 * n_waiting counts them. */
static void set_waiting(busca_cosim *c, int x, int on) {
  uint64_t bit = 1ull << (x & 63);
  int was = (c->waiting_bits[x >> 6] & bit) != 0;
  c->n_waiting += on - was;
  if (on) c->waiting_bits[x >> 6] |= bit;
  else c->waiting_bits[x >> 6] &= ~bit;
}

/* Whether a passenger waits in cells from, from+1, ..., from+len-1 (mod L). */
static int any_bit(const busca_cosim *c, const uint64_t *bits, int from, int len) {
  if (len >= c->cells) len = c->cells;
  if (len <= 64 && from + len <= c->cells) { /* within two words, no wrap: the usual case */
    int w = from >> 6, b = from & 63;
    uint64_t v = bits[w] >> b;
    if (b + len > 64) v |= bits[w + 1] << (64 - b); /* b > 0; word w + 1 holds cell from + len - 1 */
    return (v & (len == 64 ? ~0ull : (1ull << len) - 1)) != 0;
  }
  while (len > 0) {
    int room = c->cells - from, n = len < room ? len : room; /* up to the ring's end */
    int lo = from, hi = from + n; /* [lo, hi) */
    while (lo < hi) {
      int w = lo >> 6, b = lo & 63, m = hi - lo < 64 - b ? hi - lo : 64 - b;
      uint64_t mask = (m == 64 ? ~0ull : ((1ull << m) - 1)) << b;
      if (bits[w] & mask) return 1;
      lo += m;
    }
    len -= n;
    from = 0;
  }
  return 0;
}

static int any_waiting(const busca_cosim *c, int from, int len) {
  return any_bit(c, c->waiting_bits, from, len);
}

/* ---- set-up ------------------------------------------------------------------ */

static void *xcalloc(size_t n, size_t size, int *ok) {
  void *p = calloc(n ? n : 1, size);
  if (!p) *ok = 0;
  return p;
}

static busca_status alloc_arrays(busca_cosim *c, busca_diag *diag) {
  size_t n = (size_t)c->n, L = (size_t)c->cells;
  int ok = 1;
  c->id = xcalloc(n, sizeof *c->id, &ok);
  c->kind = xcalloc(n, 1, &ok);
  c->kind_bus = xcalloc(n, 1, &ok);
  c->handles = xcalloc(n, sizeof(int), &ok);
  c->lane = xcalloc(n, sizeof(int), &ok);
  c->lane_prev = xcalloc(n, sizeof(int), &ok);
  c->s0 = xcalloc(n, sizeof(double), &ok);
  c->dist = xcalloc(n, sizeof(double), &ok);
  c->dist_prev = xcalloc(n, sizeof(double), &ok);
  c->s = xcalloc(n, sizeof(double), &ok);
  c->speed = xcalloc(n, sizeof(double), &ok);
  c->refresh_at = xcalloc(n, sizeof(double), &ok);
  c->lap = xcalloc(n, sizeof(double), &ok);
  c->load = xcalloc(n, sizeof(int), &ok);
  c->target = xcalloc(n, sizeof(int), &ok);
  c->bus_order = xcalloc(n ? n : 1, sizeof(int32_t), &ok);
  c->bus_rank = xcalloc(n ? n : 1, sizeof(int32_t), &ok);
  c->phase = xcalloc(n, 1, &ok);
  c->boarded = xcalloc(n, sizeof(int64_t), &ok);
  c->passed = xcalloc(n, sizeof(int64_t), &ok);
  c->last_passed = xcalloc(n, sizeof(int64_t), &ok);
  c->stop_pos = xcalloc(n, sizeof(double), &ok);
  c->stop_time = xcalloc(n, sizeof(double), &ok);
  c->leave_time = xcalloc(n, sizeof(double), &ok);
  c->appeared = xcalloc(L, sizeof(int64_t), &ok);
  c->waiting_bits = xcalloc((L + 63) / 64, sizeof(uint64_t), &ok);
  c->claimed = xcalloc(L, sizeof(int32_t), &ok);
  c->occupied = xcalloc(L, 1, &ok);
  c->waits_cap = c->crossings_cap = 2 * (int64_t)(n ? n : 1);
  c->rec_waits = xcalloc((size_t)c->waits_cap, sizeof(int32_t), &ok);
  c->rec_crossings = xcalloc((size_t)c->crossings_cap, sizeof(double), &ok);
  if (c->lazy) {
    c->seen = xcalloc(n, sizeof(int64_t), &ok);
    c->d_start = xcalloc(n, sizeof(double), &ok);
    c->fresh = xcalloc(n, sizeof(double), &ok);
    c->pick = xcalloc(n, sizeof(int), &ok);
    c->pick_veh = xcalloc(n, sizeof(int32_t), &ok);
    c->look = xcalloc(n, 1, &ok);
    c->drawn_bits = xcalloc((L + 63) / 64, sizeof(uint64_t), &ok);
    c->drawn = xcalloc(L, sizeof(int32_t), &ok);
  }
  if (!ok) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %d vehicles", c->n);
  return BUSCA_OK;
}

/* The CA's initial condition for (seed, trial): vehicles and passengers. */
static busca_status initial_state(busca_cosim *c, const busca_state *initial, busca_diag *diag) {
  busca_road *road = busca_road_create(&c->p.road, diag);
  if (!road) return diag ? diag->status : BUSCA_ERR_NOMEM;
  busca_road_seed(road, c->p.seed, (uint64_t)c->trial);
  busca_status st =
      initial ? busca_state_apply(initial, road, diag) : busca_road_place_random(road, diag);
  if (st == BUSCA_OK) {
    busca_vehicles v = busca_road_vehicles(road);
    c->n = v.n;
    c->n_bus = v.n_bus;
    st = alloc_arrays(c, diag);
    for (int32_t j = 0; st == BUSCA_OK && j < v.n; ++j) {
      int32_t i = j;
      c->id[i] = v.id[j];
      c->kind[i] = v.kind[j];
      c->kind_bus[i] = v.kind[j] == BUSCA_BUS;
      c->lane[i] = c->lane_prev[i] = v.lane[j];
      c->s0[i] = c->s[i] = cell_pos(v.cell[j]);
      c->speed[i] = v.speed[j] * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS;
    }
    const int64_t *side = busca_road_sidewalk(road);
    for (int x = 0; st == BUSCA_OK && x < c->cells; ++x) {
      c->appeared[x] = side[x];
      if (side[x] >= 0) set_waiting(c, x, 1);
      c->claimed[x] = -1;
    }
  }
  busca_road_destroy(road);
  return st;
}

/* Largest speed from which a follower stops within gap g behind a standing
 * leader, Krauss-style (v tau + v^2 / 2b <= g). */
static double safe_speed(double g, double b, double tau) {
  if (g <= 0) return 0;
  return -b * tau + sqrt(b * tau * b * tau + 2 * b * g);
}

static const double *sort_pos;
static int cmp_pos(const void *a, const void *b) {
  double x = sort_pos[*(const int *)a], y = sort_pos[*(const int *)b];
  return (x > y) - (x < y);
}

/* Depart speeds: the CA's, capped by the safe speed to the leader in the
 * same lane (a jam at vmax has no continuous counterpart). */
static void depart_speeds(busca_cosim *c, double tau) {
  int *order = malloc(sizeof *order * (size_t)(c->n ? c->n : 1));
  if (!order) return; /* speeds stay the CA's; insertion then reports */
  for (int l = 0; l < c->lanes; ++l) {
    int m = 0;
    for (int i = 0; i < c->n; ++i)
      if (c->lane[i] == l) order[m++] = i;
    sort_pos = c->s0;
    qsort(order, (size_t)m, sizeof *order, cmp_pos);
    for (int j = 0; j < m; ++j) {
      int i = order[j], lead = order[(j + 1) % m];
      double gap = m == 1 ? c->ring : ahead(c, c->s0[i], c->s0[lead]);
      if (m > 1 && gap == 0) gap = c->ring;
      double v = safe_speed(gap - VEH_LENGTH - VEH_MIN_GAP, c->a_ms, tau);
      if (c->speed[i] > v) c->speed[i] = v;
    }
  }
  free(order);
}

/* Buses in ring order of their start (lane 0 only, no overtaking: the order
 * holds for the whole run), so that the rules can visit them front to back. */
static void order_buses(busca_cosim *c) {
  int32_t m = 0;
  for (int32_t i = 0; i < c->n; ++i)
    if (c->kind[i] == BUSCA_BUS) c->bus_order[m++] = i;
  sort_pos = c->s0;
  qsort(c->bus_order, (size_t)m, sizeof *c->bus_order, cmp_pos);
  for (int32_t k = 0; k < m; ++k) c->bus_rank[c->bus_order[k]] = k;
}

static void write_vtype(FILE *fp, const busca_cosim *c, const char *id, const char *vclass,
                        const char *color, double tau) {
  double vmax = c->p.road.vmax * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS;
  double accel = BUSCA_CELL_METRES / (BUSCA_STEP_SECONDS * BUSCA_STEP_SECONDS);
  fprintf(fp,
          "  <vType id=\"%s\" vClass=\"%s\" length=\"%.17g\" minGap=\"%.17g\" maxSpeed=\"%.17g\" "
          "accel=\"%.17g\" decel=\"%.17g\" tau=\"%.17g\" sigma=\"%.17g\" speedFactor=\"1\" "
          "speedDev=\"0\" carFollowModel=\"%s\" color=\"%s\"",
          id, vclass, VEH_LENGTH, VEH_MIN_GAP, vmax, accel, c->a_ms, tau, c->def.sigma,
          c->def.car_following, color);
  if (c->pt && !strcmp(id, "bus")) busca_ptsim_write_vtype_attributes(c->pt, fp);
  fputs("/>\n", fp);
}

static void write_bus_stops(FILE *fp, const busca_cosim *c) {
  if (c->p.road.stop_spacing <= 1) return;
  for (int x = 0; x < c->cells; x += c->p.road.stop_spacing) {
    double end;
    int e = place_on_edge(c, cell_pos(x), &end);
    double start = end - BUSCA_CELL_METRES;
    fprintf(fp, "  <busStop id=\"stop%d\" lane=\"e%d_0\" startPos=\"%.17g\" endPos=\"%.17g\"/>\n",
            x / c->p.road.stop_spacing, e, start > 0 ? start : 0.0, end);
  }
}

/* Route loop<e>: edges e, e+1, ... (mod E), laps x E + 1 of them. Written
 * lap by lap from one text of two laps (" e0 e1 ... e<E-1> e0 ..."): a
 * route is its first edge, then laps copies of the lap text starting at
 * edge e+1 (tens of thousands of edge ids: one fprintf each cost more than
 * the rest of the file). */
static busca_status write_routes(FILE *fp, const busca_cosim *c, busca_diag *diag) {
  size_t cap = (size_t)c->edges * 2 * 16 + 1, used = 0;
  size_t *at = malloc(sizeof *at * (size_t)(2 * c->edges + 1));
  char *laps2 = malloc(cap);
  if (!at || !laps2) {
    free(at);
    free(laps2);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  for (int k = 0; k < 2 * c->edges; ++k) {
    at[k] = used;
    used += (size_t)snprintf(laps2 + used, cap - used, " e%d", k % c->edges);
  }
  at[2 * c->edges] = used;
  size_t lap = at[c->edges]; /* length of one lap's text */
  for (int e = 0; e < c->edges; ++e) {
    fprintf(fp, "  <route id=\"loop%d\" edges=\"e%d", e, e);
    const char *from = laps2 + at[(e + 1) % c->edges];
    for (int k = 0; k < c->laps; ++k) fwrite(from, 1, lap, fp);
    fputs("\"/>\n", fp);
  }
  free(at);
  free(laps2);
  return BUSCA_OK;
}

/* With FCD output a bus starts with its load as the generic parameter
 * personNumber (SUMO writes it through --fcd-output.params). */
static void write_vehicles(FILE *fp, const busca_cosim *c) {
  for (int32_t i = 0; i < c->n; ++i) {
    char name[32];
    double pos;
    int e = place_on_edge(c, c->s0[i], &pos);
    int load = c->def.fcd_output && c->kind[i] == BUSCA_BUS;
    int pt = c->pt && c->kind[i] == BUSCA_BUS;
    fprintf(fp,
            "  <vehicle id=\"%s\" type=\"%s\" route=\"loop%d\" depart=\"0\" departLane=\"%d\" "
            "departPos=\"%.17g\" departSpeed=\"%.17g\" insertionChecks=\"none\"",
            veh_name(c, i, name, sizeof name), c->kind[i] == BUSCA_BUS ? "bus" : "car", e,
            c->lane[i], pos, c->speed[i]);
    if (pt) busca_ptsim_write_bus_line(fp);
    fputs(load || pt ? ">\n" : "/>\n", fp);
    if (load) fprintf(fp, "    <param key=\"personNumber\" value=\"%d\"/>\n", c->load[i]);
    if (pt) busca_ptsim_write_bus_stops(c->pt, c->s0[i], fp);
    if (load || pt) fputs("  </vehicle>\n", fp);
  }
}

static busca_status write_additional(busca_cosim *c, double tau, busca_diag *diag) {
  busca_atomic *a = busca_atomic_open(c->add_path, diag);
  if (!a) return diag ? diag->status : BUSCA_ERR_IO;
  busca_atomic_set_sync(a, 0); /* a work directory's file */
  FILE *fp = busca_atomic_file(a);
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by busca sumo -->\n"
        "<additional>\n", fp);
  write_vtype(fp, c, "car", "passenger", "yellow", tau);
  write_vtype(fp, c, "bus", "bus", "red", tau);
  write_bus_stops(fp, c);
  busca_status st = write_routes(fp, c, diag);
  if (st != BUSCA_OK) {
    busca_atomic_abort(a);
    return st;
  }
  if (c->pt) busca_ptsim_write_routes(c->pt, fp);
  write_vehicles(fp, c);
  fputs("</additional>\n", fp);
  return busca_atomic_commit(a, diag);
}

/* SUMO's own stream (sigma) from (seed, trial), as a positive int. */
int busca_cosim_sumo_seed(uint64_t seed, int32_t trial) {
  busca_rng r;
  busca_rng_seed(&r, seed, (uint64_t)trial);
  return (int)(busca_rng_next(&r) >> 34);
}

static int sumo_seed(const busca_cosim *c) { return busca_cosim_sumo_seed(c->p.seed, c->trial); }

/* ring.sumocfg beside the network and additional file: the same SUMO run in
 * plain sumo / sumo-gui (without the controller's passengers and stops). */
static busca_status write_config(const busca_cosim *c, busca_diag *diag) {
  char path[4200], comment[256];
  const char *net = strrchr(c->net_path, '/'), *add = strrchr(c->add_path, '/');
  const char *adds[] = {add ? add + 1 : c->add_path};
  snprintf(path, sizeof path, "%s/ring.sumocfg", c->def.work_dir);
  snprintf(comment, sizeof comment,
           "busca sumo: ring of %d cells x %d lanes, trial %d; plain SUMO runs the vehicles, "
           "not busca's passengers and stops",
           c->cells, c->lanes, (int)c->trial);
  busca_sumocfg_out o = {net ? net + 1 : c->net_path, NULL, 0, adds, 1, 0,
                         (double)(c->p.transient + c->p.steps) * BUSCA_STEP_SECONDS, c->dt, -1,
                         sumo_seed(c), comment, 1};
  return busca_sumocfg_write(path, &o, diag);
}

static busca_status start_sumo(busca_cosim *c, busca_diag *diag) {
  char step[32], seed[32];
  snprintf(step, sizeof step, "%.3f", c->dt);
  snprintf(seed, sizeof seed, "%d", sumo_seed(c));
  const char *opts[] = {"-n",
                        c->net_path,
                        "-a",
                        c->add_path,
                        "--step-length",
                        step,
                        "--time-to-teleport",
                        "-1",
                        "--no-step-log",
                        "true",
                        "--no-warnings",
                        "true",
                        "--seed",
                        seed,
                        "--start",
                        "true",
                        "--fcd-output",
                        c->def.fcd_output ? c->def.fcd_output : "",
                        "--fcd-output.params",
                        "personNumber"};
  int gui = c->def.program && strstr(c->def.program, "gui");
  const char *argv[sizeof opts / sizeof opts[0]];
  int m = 0;
  for (int i = 0; i < (int)(sizeof opts / sizeof opts[0]); i += 2) {
    if (!strcmp(opts[i], "--start") && !gui) continue; /* a sumo-gui option */
    if (!strncmp(opts[i], "--fcd-output", 12) && !c->def.fcd_output) continue;
    argv[m++] = opts[i];
    argv[m++] = opts[i + 1];
  }
  busca_status st = busca_sumo_start(c->def.program, m, argv, diag);
  if (st != BUSCA_OK) return st;
  c->running = 1;
  return BUSCA_OK;
}

static busca_status register_all(busca_cosim *c, busca_diag *diag) {
  const char **edge_ids = malloc(sizeof *edge_ids * (size_t)c->edges);
  char *names = malloc((size_t)c->edges * 16);
  if (!edge_ids || !names) {
    free(edge_ids);
    free(names);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  for (int e = 0; e < c->edges; ++e) {
    busca_net_edge_id(e, names + 16 * e, 16);
    edge_ids[e] = names + 16 * e;
  }
  busca_status st = busca_sumo_edges_register(c->edges, edge_ids, diag);
  free(edge_ids);
  free(names);
  for (int32_t i = 0; st == BUSCA_OK && i < c->n; ++i) {
    char name[32];
    st = busca_sumo_vehicle_register(veh_name(c, i, name, sizeof name), &c->handles[i], diag);
  }
  return st;
}

static busca_ptsim_buses pt_buses(busca_cosim *c) {
  busca_ptsim_buses b = {c->n, c->kind_bus, c->handles, c->s0, c->dist, c->load};
  return b;
}

/* After SUMO's first step: every vehicle inserted, none pending. */
static busca_status check_inserted(busca_cosim *c, busca_diag *diag) {
  int pending = 0, missing = 0;
  busca_status st = busca_sumo_pending_count(&pending, diag);
  if (st == BUSCA_OK)
    st = busca_sumo_read_subset(c->n, c->handles, c->dist, c->lane, &missing, diag);
  if (st != BUSCA_OK) return st;
  if (pending == 0 && missing == 0) return BUSCA_OK;
  for (int32_t i = 0; i < c->n; ++i)
    if (c->lane[i] < 0) {
      char name[32];
      return busca_diag_set(diag, BUSCA_ERR_SUMO,
                            "vehicle %s was not inserted at t=0 (%d of %d missing, %d pending): "
                            "is its cell and lane valid on the ring?",
                            veh_name(c, i, name, sizeof name), missing, c->n, pending);
    }
  return busca_diag_set(diag, BUSCA_ERR_SUMO, "%d vehicles pending insertion at t=0", pending);
}

static busca_status setup_vehicles(busca_cosim *c, busca_diag *diag) {
  busca_status st = register_all(c, diag);
  if (st == BUSCA_OK) st = busca_sumo_step(diag);
  c->substeps = 1;
  c->time = 0;
  if (st == BUSCA_OK) st = check_inserted(c, diag);
  if (st == BUSCA_OK && c->pt) {
    busca_ptsim_buses b = pt_buses(c);
    st = busca_ptsim_start(c->pt, &b, diag);
  }
  for (int32_t i = 0; st == BUSCA_OK && i < c->n; ++i) {
    c->dist_prev[i] = c->dist[i];
    if (c->lazy) {
      c->seen[i] = c->substeps;
      c->d_start[i] = c->dist[i]; /* the window's start when transient = 0 */
    }
    c->refresh_at[i] = (c->laps - 2) * c->ring;
    c->target[i] = -1;
    c->last_passed[i] = -1;
    c->stop_pos[i] = c->stop_time[i] = c->leave_time[i] = NAN;
    if (c->kind[i] == BUSCA_BUS)
      st = busca_sumo_vehicle_set_lane_change_mode(c->handles[i], 0, diag);
    else if (c->p.road.p_lane == 0)
      st = busca_sumo_vehicle_set_lane_change_mode(c->handles[i], 0, diag);
  }
  return st;
}

/* pickup = sumo: SUMO's persons and stops; a state file's waiting
 * passengers have no place in it. */
static busca_status create_ptsim(busca_cosim *c, busca_diag *diag) {
  for (int x = 0; x < c->cells; ++x)
    if (c->appeared[x] >= 0)
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "pickup=sumo starts with no waiting passengers (the state has one "
                            "at cell %d)", x);
  busca_ptsim_def d = {&c->net,           c->p.road.stop_spacing, c->p.road.vmax,
                       c->p.road.a_dec,   c->p.road.capacity,     c->p.road.dwell,
                       c->p.transient + c->p.steps};
  c->pt = busca_ptsim_create(&d, diag);
  return c->pt ? BUSCA_OK : (diag ? diag->status : BUSCA_ERR_NOMEM);
}

/* Initial passengers (a state file's) are not spawns of the run. */
static busca_status init_measure(busca_cosim *c, busca_diag *diag) {
  int64_t total = c->p.transient + c->p.steps;
  c->acc = busca_obs_acc_create(c->cells, c->lanes, c->p.transient + 1, total, total + 2, 0,
                                diag);
  if (!c->acc) return diag ? diag->status : BUSCA_ERR_NOMEM;
  busca_step_record r; /* the initial state */
  busca_step_record_clear(&r);
  r.vehicles = c->n;
  r.buses = c->n_bus;
  r.cars = c->n - c->n_bus;
  busca_obs_acc_add(c->acc, &r);
  return BUSCA_OK;
}

busca_cosim *busca_cosim_create(const busca_cosim_def *def, int32_t trial,
                                const busca_state *initial, busca_diag *diag) {
  busca_status st = busca_cosim_def_check(def, diag);
  if (st != BUSCA_OK) return NULL;
  busca_cosim *c = calloc(1, sizeof *c);
  if (!c) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  c->def = *def;
  c->p = def->params;
  c->trial = trial;
  c->cells = c->p.road.cells;
  c->lanes = c->p.road.lanes;
  c->dt = def->step_length;
  c->k = substeps_of(def->step_length);
  c->lazy = busca_cosim_lazy(def);
  c->a_ms = c->p.road.a_dec * BUSCA_CELL_METRES / (BUSCA_STEP_SECONDS * BUSCA_STEP_SECONDS);
  c->net = busca_net_def_default();
  c->net.cells = c->cells;
  c->net.lanes = c->lanes;
  c->net.nowhere = def->pickup == BUSCA_PICKUP_SUMO;
  c->net.edges = def->pickup == BUSCA_PICKUP_SUMO
                    ? busca_ptsim_edge_count(c->cells, c->p.road.vmax, def->edges)
                    : def->edges;
  c->net.vmax = c->p.road.vmax * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS + 0.01;
  c->edges = busca_net_edge_count(&c->net);
  c->ring = busca_net_ring_length(&c->net);
  double vmax_ms = c->p.road.vmax * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS;
  /* the vTypes' maxSpeed (speedFactor 1, speedDev 0) x step, with room for
   * SUMO's rounding of positions */
  c->bound = vmax_ms * c->dt * (1 + 1e-9) + 1e-6;
  double reach = vmax_ms * vmax_ms / (2 * c->a_ms) + vmax_ms * c->dt;
  c->window = (int)ceil(reach / BUSCA_CELL_METRES) + 1;
  if (c->window < 2 * c->p.road.vmax) c->window = 2 * c->p.road.vmax;
  if (c->window > c->cells) c->window = c->cells;
  double run_m = vmax_ms * BUSCA_STEP_SECONDS * (double)(c->p.transient + c->p.steps);
  double laps = ceil(run_m / c->ring) + 3, most = floor(LOOP_EDGES_MAX / (double)c->edges);
  c->laps = (int)(laps < LOOP_LAPS ? LOOP_LAPS : laps > most ? most : laps);
  c->alpha_threshold = busca_rng_threshold(c->p.road.alpha);
  /* the passenger stream: (seed, trial) shifted off the placement stream */
  busca_rng_seed(&c->rng, c->p.seed ^ 0x5eed5eed5eed5eedull, (uint64_t)trial);
  snprintf(c->net_path, sizeof c->net_path, "%s/ring%d_%d.net.xml", def->work_dir, c->cells,
           c->lanes);
  snprintf(c->add_path, sizeof c->add_path, "%s/cosim.add.xml", def->work_dir);
  double tau = c->dt > 1.0 ? c->dt : 1.0;
  st = initial_state(c, initial, diag);
  if (st == BUSCA_OK && def->pickup == BUSCA_PICKUP_SUMO) st = create_ptsim(c, diag);
  if (st == BUSCA_OK) {
    order_buses(c);
    depart_speeds(c, tau);
    st = busca_net_write_cached(&c->net, def->net_cache, c->net_path, NULL, diag);
  }
  if (st == BUSCA_OK) st = write_additional(c, tau, diag);
  if (st == BUSCA_OK) st = write_config(c, diag);
  if (st == BUSCA_OK) st = start_sumo(c, diag);
  if (st == BUSCA_OK) st = setup_vehicles(c, diag);
  if (st == BUSCA_OK) st = init_measure(c, diag);
  if (st != BUSCA_OK) {
    busca_diag keep = diag ? *diag : (busca_diag){0};
    busca_cosim_destroy(c, NULL);
    if (diag) *diag = keep;
    return NULL;
  }
  return c;
}

busca_status busca_cosim_destroy(busca_cosim *c, busca_diag *diag) {
  if (!c) return BUSCA_OK;
  busca_status st = c->running ? busca_sumo_close(diag) : BUSCA_OK;
  busca_ptsim_destroy(c->pt);
  busca_obs_acc_destroy(c->acc);
  void *arrays[] = {c->kind_bus,   c->id,         c->kind,      c->handles,   c->lane,      c->lane_prev,
                    c->s0,         c->dist,      c->dist_prev, c->s,         c->speed,
                    c->refresh_at, c->load,      c->target,    c->bus_order, c->bus_rank,    c->phase,     c->boarded,
                    c->passed,     c->last_passed, c->stop_pos, c->stop_time, c->leave_time,
                    c->appeared,   c->waiting_bits, c->claimed, c->occupied, c->rec_waits,
                    c->rec_crossings, c->seen, c->d_start, c->fresh, c->pick,
                    c->pick_veh,      c->look,    c->drawn_bits, c->drawn, c->lap};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) free(arrays[i]);
  free(c);
  return st;
}

/* ---- one CA step --------------------------------------------------------------- */

/* Grows a record buffer to hold one more item; 0 (rec_nomem set) if it cannot. */
static int grow(busca_cosim *c, void **items, int64_t used, int64_t *cap, size_t size) {
  if (used < *cap) return 1;
  void *g = realloc(*items, (size_t)(2 * *cap) * size);
  if (!g) {
    c->rec_nomem = 1;
    return 0;
  }
  *items = g;
  *cap *= 2;
  return 1;
}

static void record_wait(busca_cosim *c, int64_t wait) {
  void *items = c->rec_waits;
  if (!grow(c, &items, c->rec.boarded, &c->waits_cap, sizeof(int32_t))) return;
  c->rec_waits = items;
  c->rec_waits[c->rec.boarded++] = (int32_t)wait;
}

static void record_crossing(busca_cosim *c, double when) {
  void *items = c->rec_crossings;
  if (!grow(c, &items, c->rec.crossings, &c->crossings_cap, sizeof(double))) return;
  c->rec_crossings = items;
  c->rec_crossings[c->rec.crossings++] = when;
}

/* MODEL.md step 1 at the start of CA step t: a Bernoulli(alpha) draw for
 * every stop cell (always drawn, so the stream does not depend on the
 * traffic); a passenger appears where the cell is empty and no lane-0
 * vehicle has it as its nearest cell. */
static busca_status spawn_ptsim(busca_cosim *c, int64_t t, busca_diag *diag) {
  int d = c->p.road.stop_spacing;
  busca_status st = BUSCA_OK;
  busca_rng rng = c->rng; /* a local copy: its state stays in registers */
  for (int x = 0; x < c->cells && st == BUSCA_OK; x += d) {
    if (!busca_rng_bernoulli(&rng, c->alpha_threshold)) continue;
    st = busca_ptsim_arrive(c->pt, x / d, t, diag);
    c->totals.spawned++;
    c->rec.spawned++;
  }
  c->rng = rng;
  return st;
}

static void spawn(busca_cosim *c, int64_t t) {
  memset(c->occupied, 0, (size_t)c->cells);
  for (int32_t i = 0; i < c->n; ++i)
    if (c->lane[i] == 0) c->occupied[nearest_cell(c, c->s[i])] = 1;
  int d = c->p.road.stop_spacing;
  busca_rng rng = c->rng; /* a local copy: its state stays in registers */
  uint64_t threshold = c->alpha_threshold;
  for (int x = 0; x < c->cells; x += d) {
    if (!busca_rng_bernoulli(&rng, threshold)) continue;
    if (c->appeared[x] >= 0 || c->occupied[x]) continue;
    c->appeared[x] = t;
    set_waiting(c, x, 1);
    c->totals.spawned++;
    c->rec.spawned++;
  }
  c->rng = rng;
}

static busca_status lost_vehicle(busca_cosim *c, const char *what, busca_diag *diag) {
  int missing = 0;
  int *lane = malloc(sizeof *lane * (size_t)(c->n ? c->n : 1));
  if (lane && busca_sumo_read_subset(c->n, c->handles, NULL, lane, &missing, NULL) == BUSCA_OK)
    for (int32_t i = 0; i < c->n; ++i)
      if (lane[i] < 0 || lane[i] >= c->lanes) {
        char name[32];
        free(lane);
        return busca_diag_set(diag, BUSCA_ERR_SUMO, "vehicle %s %s at t=%.2f s",
                              veh_name(c, i, name, sizeof name), what, c->time);
      }
  free(lane);
  return busca_diag_set(diag, BUSCA_ERR_SUMO, "a vehicle %s at t=%.2f s", what, c->time);
}

/* Car-following models that collide at long steps in busca's runs, and the
 * longest step length of 1.65, 0.825, 0.55, 0.33 s at which three check
 * cases ran collision-free (L = 300, 300 + 300 steps, alpha = 0.05: one lane
 * of buses at rho = 0.2 and 0.5, two lanes half buses at 0.3; SUMO 1.15). */
static const struct {
  const char *model;
  double step;
} short_steps[] = {{"W99", 0.825}, {"BKerner", 0.55}, {"CACC", 0.55}, {"PWagner2009", 0.33}};

/* What to try after a collision: a shorter --step-length. */
static void collision_hint(const busca_cosim *c, char *buf, size_t size) {
  for (size_t k = 0; k < sizeof short_steps / sizeof short_steps[0]; ++k)
    if (!strcmp(c->def.car_following, short_steps[k].model) &&
        c->dt > short_steps[k].step + 1e-9) {
      snprintf(buf, size,
               "%s collides at --step-length %g; a shorter step avoids it (%g or less ran "
               "without collisions, see the README's model table)",
               c->def.car_following, c->dt, short_steps[k].step);
      return;
    }
  snprintf(buf, size,
           "with %s at --step-length %g; a shorter step (e.g. --step-length %g) may avoid it",
           c->def.car_following, c->dt, c->dt > 0.56 ? 0.55 : 0.165);
}

static busca_status check_counters(busca_cosim *c, busca_diag *diag) {
  busca_sumo_counters k;
  busca_status st = busca_sumo_counters_read_events(&k, diag);
  if (st != BUSCA_OK) return st;
  if (k.colliding > 0) {
    char ids[256], hint[256];
    collision_hint(c, hint, sizeof hint);
    if (busca_sumo_colliding_ids(ids, sizeof ids, NULL, NULL) == BUSCA_OK && ids[0])
      return busca_diag_set(diag, BUSCA_ERR_SUMO, "vehicles %s collided at t=%.2f s: %s", ids,
                            c->time, hint);
    return busca_diag_set(diag, BUSCA_ERR_SUMO,
                          "SUMO reports a collision of %d vehicles at t=%.2f s: %s", k.colliding,
                          c->time, hint);
  }
  if (k.teleports_starting > 0) return lost_vehicle(c, "teleported", diag);
  if (k.arrived > 0) return lost_vehicle(c, "left the network", diag);
  return BUSCA_OK;
}

/* Positions and speeds from the odometer; lane changes; buses in lane 0. */
static busca_status read_vehicles(busca_cosim *c, busca_diag *diag) {
  int missing = 0, off = 0;
  busca_status st = busca_sumo_read_subset(c->n, c->handles, c->dist, NULL, &missing, diag);
  c->totals.reads += c->n;
  /* lanes from the lanes' vehicle lists: one call per lane, not per vehicle
   * (lanes above 0 only when the registered vehicles are all of the ring's) */
  if (st == BUSCA_OK && c->lanes > 1)
    st = busca_sumo_vehicle_count() == c->n
             ? busca_sumo_read_lanes_fleet(c->lane, &off, diag)
             : busca_sumo_read_lanes(c->n, c->handles, c->lane, &off, diag);
  if (st != BUSCA_OK) return st;
  if (missing || off) return lost_vehicle(c, "left the network", diag);
  for (int32_t i = 0; i < c->n; ++i) {
    c->speed[i] = (c->dist[i] - c->dist_prev[i]) / c->dt;
    c->dist_prev[i] = c->dist[i];
    double s = ring_pos(c, i, c->dist[i]);
    if (c->kind[i] == BUSCA_BUS && s < c->s[i]) {
      /* crossing ring position 0 (the cell boundary L-1 -> 0) */
      double frac = c->speed[i] > 0 ? s / (c->speed[i] * c->dt) : 0;
      record_crossing(c, (c->time - frac * c->dt) / BUSCA_STEP_SECONDS);
    }
    c->s[i] = s;
  }
  if (c->lanes > 1)
    for (int32_t i = 0; i < c->n; ++i) {
      if (c->lane[i] != c->lane_prev[i]) {
        if (c->kind[i] == BUSCA_BUS) {
          char name[32];
          return busca_diag_set(diag, BUSCA_ERR_STATE, "bus %s left lane 0 at t=%.2f s",
                                veh_name(c, i, name, sizeof name), c->time);
        }
        c->rec.lane_changes++;
        c->lane_prev[i] = c->lane[i];
      }
    }
  return BUSCA_OK;
}

/* One substep's speeds (cells per CA step) into the step's record sums. */
static void measure_substep(busca_cosim *c) {
  const double to_cells = BUSCA_STEP_SECONDS / BUSCA_CELL_METRES;
  double lane_sum[BUSCA_MAX_LANES] = {0}, bus = 0, car = 0;
  for (int32_t i = 0; i < c->n; ++i) {
    double v = c->speed[i] * to_cells;
    lane_sum[c->lane[i]] += v;
    if (c->kind[i] == BUSCA_BUS) bus += v;
    else car += v;
  }
  for (int l = 0; l < c->lanes; ++l) c->sub_lane[l] += lane_sum[l];
  c->sub_bus += bus;
  c->sub_car += car;
}

void busca_cosim_log_free(busca_cosim_log *log) {
  if (!log) return;
  free(log->items);
  memset(log, 0, sizeof *log);
}

/* Appends a command to def.record (a no-op without one). */
static void log_command(busca_cosim *c, int kind, int32_t i, int index, double pos,
                        double duration) {
  busca_cosim_log *log = c->def.record;
  if (!log) return;
  if (log->count == log->cap) {
    size_t cap = log->cap ? 2 * log->cap : 1024;
    busca_cosim_command *grown = realloc(log->items, cap * sizeof *grown);
    if (!grown) {
      c->log_failed = 1;
      return;
    }
    log->items = grown;
    log->cap = cap;
  }
  log->items[log->count++] =
      (busca_cosim_command){c->substeps, kind, c->handles[i], index, pos, duration};
}

/* Plain SUMO with a replay log: the commands the controller issued after
 * this SUMO step, in the same order. */
static busca_status replay_commands(busca_cosim *c, busca_diag *diag) {
  const busca_cosim_log *log = c->def.replay;
  busca_status st = BUSCA_OK;
  while (st == BUSCA_OK && c->replay_next < log->count &&
         log->items[c->replay_next].substep == c->substeps) {
    const busca_cosim_command *k = &log->items[c->replay_next++];
    char id[32];
    switch (k->kind) {
    case BUSCA_COSIM_CMD_STOP:
      st = busca_sumo_vehicle_set_stop(k->handle, k->index, k->pos, 0, k->duration,
                                       BUSCA_SUMO_STOP_DEFAULT, NULL);
      break;
    case BUSCA_COSIM_CMD_BUS_STOP:
      snprintf(id, sizeof id, "stop%d", k->index);
      st = busca_sumo_vehicle_set_bus_stop(k->handle, id, k->duration, NULL);
      break;
    case BUSCA_COSIM_CMD_CANCEL:
      st = busca_sumo_vehicle_cancel_stop(k->handle, diag);
      break;
    default:
      snprintf(id, sizeof id, "loop%d", k->index);
      st = busca_sumo_vehicle_set_route_id(k->handle, id, diag);
      break;
    }
    /* a stop SUMO refused was refused in the recorded run too */
    if (st != BUSCA_OK && (k->kind == BUSCA_COSIM_CMD_STOP || k->kind == BUSCA_COSIM_CMD_BUS_STOP))
      st = BUSCA_OK;
  }
  return st;
}

static int bus_full(const busca_cosim *c, int32_t i) {
  return c->p.road.capacity > 0 && c->load[i] >= c->p.road.capacity;
}

/* Gives bus i a SUMO stop at passenger cell x; 0 if SUMO refused it. */
static int give_stop(busca_cosim *c, int32_t i, int x) {
  /* SUMO counts the stop from the step that reaches it: one step more makes
   * T_wait CA steps without motion after the arrival, as in the CA */
  double duration = c->p.road.dwell * BUSCA_STEP_SECONDS + c->dt;
  busca_status st;
  if (c->p.road.stop_spacing > 1) {
    char id[32];
    snprintf(id, sizeof id, "stop%d", x / c->p.road.stop_spacing);
    st = busca_sumo_vehicle_set_bus_stop(c->handles[i], id, duration, NULL);
    log_command(c, BUSCA_COSIM_CMD_BUS_STOP, i, x / c->p.road.stop_spacing, 0, duration);
  } else {
    double pos;
    int e = place_on_edge(c, cell_pos(x), &pos);
    st = busca_sumo_vehicle_set_stop(c->handles[i], e, pos, 0, duration,
                                     BUSCA_SUMO_STOP_DEFAULT, NULL);
    log_command(c, BUSCA_COSIM_CMD_STOP, i, e, pos, duration);
  }
  if (st != BUSCA_OK) {
    c->totals.stops_refused++;
    return 0;
  }
  c->totals.stops++;
  c->phase[i] = BUSCA_COSIM_APPROACH;
  c->target[i] = x;
  c->claimed[x] = i;
  return 1;
}

static void note_passed(busca_cosim *c, int32_t i, int x) {
  if (c->last_passed[i] == x) return;
  c->last_passed[i] = x;
  c->passed[i]++;
  c->totals.passed++;
}

/* A free bus below capacity looks for the nearest unclaimed passenger ahead
 * (within the look-ahead window, and before the next bus: in one lane the
 * first bus to come is the one that boards, as in the CA, and buses never
 * overtake) that it can stop for braking at most a_dec; nearer ones are
 * passed by. */
static busca_status lazy_fresh(busca_cosim *c, int32_t i, busca_diag *diag);

static busca_status bus_look(busca_cosim *c, int32_t i, busca_diag *diag) {
  int x = ceil_pos(c->s[i] / BUSCA_CELL_METRES - 1e-9) % c->cells;
  int d = c->p.road.stop_spacing;
  int r = x % d;
  /* the stop cells are x = 0 mod d below L (MODEL.md): after the last one
   * comes cell 0, also when d does not divide L */
  if (r) x += d - r;
  if (x >= c->cells) x = 0;
  /* the loop below visits cells x .. x + window (mod L) only: with nobody
   * waiting there it would do nothing */
  if (!any_waiting(c, x, c->window + 1)) return BUSCA_OK;
  double v = c->speed[i], brake = v * v / (2 * c->a_ms);
  double before = c->ring; /* the next bus's front */
  if (c->n_bus > 1) {
    int32_t next = c->bus_order[(c->bus_rank[i] + 1) % c->n_bus];
    busca_status st = lazy_fresh(c, next, diag); /* lazy reads: its position now */
    if (st != BUSCA_OK) return st;
    before = ahead(c, c->s[i], c->s[next]);
  }
  for (int k = 0; k <= c->window;
       k += x + d < c->cells ? d : c->cells - x, x = x + d < c->cells ? x + d : 0) {
    if (c->appeared[x] < 0) continue;
    double g = ahead(c, c->s[i], cell_pos(x));
    if (g > c->ring / 2) g -= c->ring; /* just behind the front: passed */
    if (g > c->window * BUSCA_CELL_METRES || g >= before) return BUSCA_OK;
    if (c->claimed[x] >= 0) continue;
    if (g < brake || (g < 0.5 && v >= STANDING) || g < -0.5) {
      if (g >= -0.5) note_passed(c, i, x);
      continue;
    }
    if (give_stop(c, i, x)) return BUSCA_OK;
    note_passed(c, i, x);
  }
  return BUSCA_OK;
}

/* Whether bus i stands at its stop. The odometer tells first: a bus that
 * moved, or is not at its target, is not stopped there; only then SUMO's
 * stop state is asked (one getter, not one per busy bus and step). */
static busca_status at_stop(busca_cosim *c, int32_t i, int *stopped, busca_diag *diag) {
  *stopped = 0;
  if (c->speed[i] >= STANDING) return BUSCA_OK;
  if (c->phase[i] == BUSCA_COSIM_APPROACH &&
      ring_gap(c, c->s[i], cell_pos(c->target[i])) > BUSCA_CELL_METRES)
    return BUSCA_OK;
  return busca_sumo_vehicle_is_stopped(c->handles[i], stopped, diag);
}

static void board(busca_cosim *c, int32_t i, int64_t t) {
  int x = c->target[i];
  record_wait(c, t - c->appeared[x]);
  c->appeared[x] = -1;
  set_waiting(c, x, 0);
  c->claimed[x] = -1;
  c->load[i]++;
  c->boarded[i]++;
  c->totals.boarded++;
  c->phase[i] = BUSCA_COSIM_DWELL;
  c->target[i] = -1;
  c->stop_pos[i] = c->s[i];
  c->stop_time[i] = c->time;
  c->leave_time[i] = NAN;
}

/* With FCD output: the bus's new load as SUMO's personNumber parameter. */
static busca_status report_load(busca_cosim *c, int32_t i, busca_diag *diag) {
  if (!c->def.fcd_output) return BUSCA_OK;
  char load[16];
  snprintf(load, sizeof load, "%d", c->load[i]);
  return busca_sumo_vehicle_set_parameter(c->handles[i], "personNumber", load, diag);
}

static busca_status bus_substep(busca_cosim *c, int32_t i, int64_t t, busca_diag *diag) {
  if (c->phase[i] == BUSCA_COSIM_FREE) return bus_full(c, i) ? BUSCA_OK : bus_look(c, i, diag);
  if (c->phase[i] == BUSCA_COSIM_DWELL) {
    if (c->speed[i] >= STANDING) { /* SUMO ended the stop after T_wait x 1.65 s */
      c->phase[i] = BUSCA_COSIM_FREE;
      c->leave_time[i] = c->time - c->dt;
      if (!bus_full(c, i)) return bus_look(c, i, diag);
    }
    return BUSCA_OK;
  }
  int stopped = 0, x = c->target[i];
  busca_status st = at_stop(c, i, &stopped, diag);
  if (st != BUSCA_OK) return st;
  if (stopped) { /* MODEL.md bus loading: board, stand T_wait steps */
    board(c, i, t);
    st = report_load(c, i, diag);
  } else if (ahead(c, cell_pos(x), c->s[i]) < c->ring / 2 &&
             ahead(c, cell_pos(x), c->s[i]) > BUSCA_CELL_METRES) {
    /* drove past its stop without stopping: give the passenger back */
    st = busca_sumo_vehicle_cancel_stop(c->handles[i], diag);
    log_command(c, BUSCA_COSIM_CMD_CANCEL, i, 0, 0, 0);
    c->claimed[x] = -1;
    c->phase[i] = BUSCA_COSIM_FREE;
    c->target[i] = -1;
    note_passed(c, i, x);
  }
  return st;
}

/* pickup = sumo: SUMO's boardings of this SUMO step, recorded as the
 * controller's are (loads come from SUMO). */
static busca_status ptsim_substep(busca_cosim *c, int64_t t, busca_diag *diag) {
  const int32_t *waits = NULL;
  int32_t m = 0;
  busca_ptsim_buses b = pt_buses(c);
  int64_t loaded = 0;
  for (int32_t i = 0; i < c->n; ++i) loaded += c->kind_bus[i] ? c->load[i] : 0;
  busca_status st = busca_ptsim_substep(c->pt, &b, t, &waits, &m, diag);
  for (int32_t k = 0; st == BUSCA_OK && k < m; ++k) {
    record_wait(c, waits[k]);
    c->totals.boarded++;
  }
  int64_t now = 0;
  for (int32_t i = 0; st == BUSCA_OK && i < c->n; ++i) {
    if (!c->kind_bus[i]) continue;
    now += c->load[i];
    if (c->load[i] != (int)c->boarded[i]) {
      c->boarded[i] = c->load[i];
      st = report_load(c, i, diag);
    }
  }
  if (st == BUSCA_OK && now - loaded != m)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "SUMO's buses took %lld persons on board at t=%.2f s, but %d left "
                          "the stops' queues",
                          (long long)(now - loaded), c->time, (int)m);
  return st;
}

/* Loops last c->laps laps: give a vehicle a fresh one from its current
 * edge when fewer than two are left (buses only while free, so no stop is
 * lost with the old route). */
static busca_status refresh_routes(busca_cosim *c, busca_diag *diag) {
  for (int32_t i = 0; i < c->n; ++i) {
    if (c->dist[i] < c->refresh_at[i]) continue;
    if (c->pt && c->kind[i] == BUSCA_BUS) continue; /* routes pt<f> (busca_ptsim) */
    if (c->kind[i] == BUSCA_BUS && c->phase[i] != BUSCA_COSIM_FREE) continue;
    int e = -1;
    char route[32];
    busca_status st = busca_sumo_vehicle_road(c->handles[i], &e, diag);
    if (st != BUSCA_OK) return st;
    if (e < 0) continue; /* between edges: try again next step */
    snprintf(route, sizeof route, "loop%d", e);
    st = busca_sumo_vehicle_set_route_id(c->handles[i], route, diag);
    if (st != BUSCA_OK) return st;
    log_command(c, BUSCA_COSIM_CMD_ROUTE, i, e, 0, 0);
    c->refresh_at[i] = c->dist[i] + (c->laps - 2) * c->ring;
    c->totals.route_refreshes++;
  }
  return BUSCA_OK;
}

/* ---- lazy reads (busca_cosim_def.lazy) --------------------------------------- */

/* Vehicle i's odometer d, read after now = c->substeps SUMO steps: its
 * speed over the last SUMO step when the read before was one step earlier
 * (NaN otherwise), its position, a bus's crossing of ring position 0 (as
 * read_vehicles has them). */
static busca_status lazy_take(busca_cosim *c, int32_t i, double d, busca_diag *diag) {
  int64_t gap = c->substeps - c->seen[i];
  char name[32];
  if (gap == 0) return BUSCA_OK;
  if (isnan(d)) return lost_vehicle(c, "left the network", diag);
  double moved = d - c->dist[i], most = (double)gap * c->bound;
  if (!(moved <= most && moved >= -1e-6))
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "vehicle %s moved %.17g m in %lld SUMO steps at t=%.2f s, outside "
                          "[0, %.17g] (maxSpeed x step length): lazy reads cannot follow it",
                          veh_name(c, i, name, sizeof name), moved, (long long)gap, c->time, most);
  c->speed[i] = gap == 1 ? moved / c->dt : NAN;
  double s = ring_pos(c, i, d);
  if (c->kind[i] == BUSCA_BUS && s < c->s[i]) {
    if (gap != 1)
      return busca_diag_set(diag, BUSCA_ERR_STATE,
                            "bus %s crossed ring position 0 unseen (reads %lld SUMO steps apart, "
                            "t=%.2f s)",
                            veh_name(c, i, name, sizeof name), (long long)gap, c->time);
    double frac = c->speed[i] > 0 ? s / (c->speed[i] * c->dt) : 0;
    record_crossing(c, (c->time - frac * c->dt) / BUSCA_STEP_SECONDS);
  }
  c->s[i] = s;
  c->dist[i] = c->dist_prev[i] = d;
  c->seen[i] = c->substeps;
  return BUSCA_OK;
}

/* Reads the m vehicles of pick_veh (handles in pick) now. */
static busca_status lazy_read(busca_cosim *c, int m, busca_diag *diag) {
  if (m == 0) return BUSCA_OK;
  busca_status st = busca_sumo_read_subset(m, c->pick, c->fresh, NULL, NULL, diag);
  c->totals.reads += m;
  for (int k = 0; st == BUSCA_OK && k < m; ++k)
    st = lazy_take(c, c->pick_veh[k], c->fresh[c->pick[k]], diag);
  return st;
}

static void lazy_pick(busca_cosim *c, int *m, int32_t i) {
  c->pick[*m] = c->handles[i];
  c->pick_veh[(*m)++] = i;
}

/* Vehicle i read now unless it was (no-op without lazy reads). */
static busca_status lazy_fresh(busca_cosim *c, int32_t i, busca_diag *diag) {
  if (!c->lazy || c->seen[i] == c->substeps) return BUSCA_OK;
  int m = 0;
  lazy_pick(c, &m, i);
  return lazy_read(c, m, diag);
}

/* Whether free bus i could find a waiting passenger in bus_look after
 * `when` SUMO steps: in the cells from its last read position s to the
 * farthest its look-ahead can then reach (window cells past the farthest it
 * can be: bus_look stops at g > window cells), and before the farthest the
 * next bus can be (bus_look stops at g >= the next bus's front). Cells
 * counted from floor(s / 5.5), one more each way for rounding. */
static int lazy_need_look(const busca_cosim *c, int32_t i, int64_t when) {
  const double per_cell = 1 / BUSCA_CELL_METRES;
  /* positions >= 0: truncation is floor; a cell more each way covers rounding */
  double s = c->s[i], far = s + (double)(when - c->seen[i]) * c->bound;
  int64_t from = (int64_t)(s * per_cell);
  int64_t last = (int64_t)(far * per_cell) + c->window + 1; /* farthest cell, unrolled */
  if (c->n_bus > 1) {
    int32_t r = c->bus_rank[i], next = c->bus_order[(r + 1) % c->n_bus];
    /* positions unrolled: the next bus is ahead, less than a lap (no overtaking) */
    double front = s + c->s0[next] + c->dist[next] + (r + 1 == c->n_bus ? c->ring : 0) +
                   (double)(when - c->seen[next]) * c->bound - (c->s0[i] + c->dist[i]);
    int64_t before = front > s ? (int64_t)(front * per_cell) + 1 : from; /* cells below it */
    if (before < last) last = before;
  }
  int64_t len = last - from + 2;
  int x = (int)(from >= c->cells ? from - c->cells : from);
  return any_waiting(c, x, len >= c->cells ? c->cells : (int)len);
}

/* Whether bus i with a stop can be within a cell of its target (where
 * at_stop asks SUMO, and past which it cancels) after `when` SUMO steps. */
static int lazy_near_target(const busca_cosim *c, int32_t i, int64_t when) {
  double g = ahead(c, c->s[i], cell_pos(c->target[i]));
  return g > c->ring / 2 ||
         (double)(when - c->seen[i]) * c->bound + BUSCA_CELL_METRES + 1.0 >= g;
}

/* MODEL.md step 1 as spawn, reading only the vehicles that could have a
 * drawn cell as their nearest one; then the free buses that could see a
 * new passenger in the next SUMO step, so that they have a speed then. */
static busca_status spawn_lazy(busca_cosim *c, int64_t t, busca_diag *diag) {
  int d = c->p.road.stop_spacing, m = 0;
  int32_t drawn = 0, placed = 0;
  busca_rng rng = c->rng; /* a local copy: its state stays in registers */
  uint64_t threshold = c->alpha_threshold;
  for (int x = 0; x < c->cells; x += d) {
    if (!busca_rng_bernoulli(&rng, threshold) || c->appeared[x] >= 0) continue;
    c->drawn[drawn++] = x;
    c->drawn_bits[x >> 6] |= 1ull << (x & 63);
  }
  c->rng = rng;
  int64_t now = c->substeps;
  busca_status st = BUSCA_OK;
  if (drawn == 0) return BUSCA_OK;
  for (int32_t i = 0; i < c->n; ++i) {
    if (c->seen[i] == now) continue;
    /* nearest cells of the positions it can have: round(s / 5.5) and on */
    int from = floor_pos(c->s[i] / BUSCA_CELL_METRES + 0.5);
    double len = ceil_pos((double)(now - c->seen[i]) * c->bound / BUSCA_CELL_METRES) + 2.0;
    if (from >= c->cells) from -= c->cells;
    if (any_bit(c, c->drawn_bits, from, len >= c->cells ? c->cells : (int)len))
      lazy_pick(c, &m, i);
  }
  st = lazy_read(c, m, diag);
  memset(c->occupied, 0, (size_t)c->cells);
  for (int32_t i = 0; i < c->n; ++i)
    if (c->seen[i] == now) c->occupied[nearest_cell(c, c->s[i])] = 1;
  for (int32_t k = 0; k < drawn; ++k) {
    int x = c->drawn[k];
    c->drawn_bits[x >> 6] = 0;
    if (st != BUSCA_OK || c->occupied[x]) continue;
    c->appeared[x] = t;
    set_waiting(c, x, 1);
    c->totals.spawned++;
    c->rec.spawned++;
    placed++;
  }
  if (st != BUSCA_OK || placed == 0) return st;
  m = 0;
  for (int32_t i = 0; i < c->n; ++i)
    if (c->kind[i] == BUSCA_BUS && c->seen[i] != now && c->phase[i] == BUSCA_COSIM_FREE &&
        !bus_full(c, i) && lazy_need_look(c, i, now + 1))
      lazy_pick(c, &m, i);
  return lazy_read(c, m, diag);
}

/* After a SUMO step: reads what this step and the next may need (all
 * vehicles when `all`: the window's edges), then the bus rules for the
 * buses read. */
static busca_status lazy_substep(busca_cosim *c, int64_t t, int all, busca_diag *diag) {
  int64_t now = c->substeps;
  int m = 0;
  for (int32_t i = 0; all && i < c->n; ++i) { /* every vehicle, the rules for every bus */
    lazy_pick(c, &m, i);
    c->look[i] = c->kind[i] == BUSCA_BUS;
  }
  for (int32_t i = 0; !all && i < c->n; ++i) {
    double ext = (double)(now - c->seen[i]) * c->bound;
    int need = all || c->dist[i] + ext >= c->refresh_at[i];
    /* a bus: the rules could act on it now or next (they are no-ops otherwise) */
    c->look[i] = 0;
    if (c->kind[i] == BUSCA_BUS) {
      if (c->phase[i] == BUSCA_COSIM_DWELL) need = c->look[i] = 1;
      else if (c->phase[i] == BUSCA_COSIM_APPROACH) {
        if (lazy_near_target(c, i, now + 1)) need = c->look[i] = 1;
      } else if (!bus_full(c, i) && lazy_need_look(c, i, now + 1)) {
        need = c->look[i] = 1;
      }
      if (c->s[i] + ext + c->bound + 1.0 >= c->ring) need = 1; /* may cross 0 now or next */
    }
    if (need) lazy_pick(c, &m, i);
  }
  busca_status st = lazy_read(c, m, diag);
  /* A bus without a speed (not read a step earlier) is one the rules
   * cannot act on now: it was not due a step ago, when its read was decided */
  for (int32_t i = 0; i < c->n && st == BUSCA_OK; ++i) {
    if (!c->look[i]) continue;
    if (!isnan(c->speed[i])) st = bus_substep(c, i, t, diag);
    else if (c->phase[i] == BUSCA_COSIM_APPROACH ? lazy_near_target(c, i, now)
             : c->phase[i] == BUSCA_COSIM_FREE   ? !bus_full(c, i) && lazy_need_look(c, i, now)
                                                 : 1)
      st = busca_diag_set(diag, BUSCA_ERR_STATE, "lazy reads: bus %d has no speed at t=%.2f s",
                          (int)c->id[i], c->time);
  }
  return st;
}

static busca_status substep(busca_cosim *c, int64_t t, int all, busca_diag *diag) {
  busca_status st = busca_sumo_step(diag);
  c->substeps++;
  c->totals.sumo_steps = c->substeps;
  c->time = (double)(c->substeps - 1) * c->dt;
  if (st != BUSCA_OK) return st;
  if (!c->def.control) return c->def.replay ? replay_commands(c, diag) : BUSCA_OK;
  st = check_counters(c, diag);
  if (st == BUSCA_OK && c->lazy) {
    st = lazy_substep(c, t, all, diag);
    if (st == BUSCA_OK) st = refresh_routes(c, diag);
    if (st == BUSCA_OK && c->log_failed)
      st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory recording SUMO commands");
    return st;
  }
  if (st == BUSCA_OK) st = read_vehicles(c, diag);
  if (st != BUSCA_OK) return st;
  measure_substep(c);
  if (c->pt) st = ptsim_substep(c, t, diag);
  for (int32_t i = 0; i < c->n && st == BUSCA_OK && !c->pt; ++i)
    if (c->kind[i] == BUSCA_BUS) st = bus_substep(c, i, t, diag);
  if (st == BUSCA_OK) st = refresh_routes(c, diag);
  if (st == BUSCA_OK && c->log_failed)
    st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory recording SUMO commands");
  return st;
}

/* A new record for CA step t: events and substep sums start at zero. */
static void record_begin(busca_cosim *c, int64_t t) {
  busca_step_record_clear(&c->rec);
  c->rec.step = t;
  memset(c->sub_lane, 0, sizeof c->sub_lane);
  c->sub_bus = c->sub_car = 0;
}

/* The step's record: mean speeds of its substeps, the state at its end;
 * into the accumulator. */
static busca_status record_end(busca_cosim *c, busca_diag *diag) {
  busca_step_record *r = &c->rec;
  if (c->rec_nomem)
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory recording step %lld",
                          (long long)r->step);
  double k = (double)c->k;
  for (int l = 0; l < c->lanes; ++l) r->rate_lane[l] = c->sub_lane[l] / k;
  r->rate_bus = c->sub_bus / k;
  r->rate_car = c->sub_car / k;
  if (c->lazy && r->step == c->p.transient + c->p.steps) {
    /* the window's speeds: each vehicle's odometer difference over it (the
     * per-step sums telescope), in cells per CA step, over the substeps */
    const double to_cells = BUSCA_STEP_SECONDS / BUSCA_CELL_METRES;
    double lane_sum[BUSCA_MAX_LANES] = {0}, bus = 0, car = 0;
    for (int32_t i = 0; i < c->n; ++i) {
      double v = (c->dist[i] - c->d_start[i]) / c->dt * to_cells;
      lane_sum[c->lane[i]] += v;
      if (c->kind[i] == BUSCA_BUS) bus += v;
      else car += v;
    }
    for (int l = 0; l < c->lanes; ++l) r->rate_lane[l] = lane_sum[l] / k;
    r->rate_bus = bus / k;
    r->rate_car = car / k;
  }
  r->vehicles = c->n;
  r->buses = c->n_bus;
  r->cars = c->n - c->n_bus;
  r->waits = c->rec_waits;
  r->crossing_times = c->rec_crossings;
  int64_t waiting = c->pt ? busca_ptsim_waiting(c->pt) : c->n_waiting, full = 0, load = 0;
  for (int32_t i = 0; i < c->n; ++i)
    if (c->kind[i] == BUSCA_BUS) {
      full += bus_full(c, i);
      load += c->load[i];
    }
  r->waiting = (int32_t)waiting;
  r->full_buses = (int32_t)full;
  r->load_sum = load;
  r->load_count = c->n_bus;
  busca_obs_acc_add(c->acc, r);
  return BUSCA_OK;
}

busca_status busca_cosim_step(busca_cosim *c, busca_diag *diag) {
  int64_t t = c->step + 1;
  busca_status st = BUSCA_OK;
  record_begin(c, t);
  int64_t total = c->p.transient + c->p.steps;
  if (c->def.control && c->pt) st = spawn_ptsim(c, t, diag);
  else if (c->lazy) st = spawn_lazy(c, t, diag);
  else if (c->def.control) spawn(c, t);
  /* lazy reads: every odometer at the window's edges; every vehicle for a
   * while when a CA step needed more than 3/4 of them (picking costs more
   * than it saves then), and on demand again once in LAZY_RETRY steps */
  int edge = c->lazy && ((t == c->p.transient) || t == total);
  int64_t reads = c->totals.reads;
  for (int j = 0; j < c->k && st == BUSCA_OK; ++j)
    st = substep(c, t, c->all_left > 0 || (edge && j == c->k - 1), diag);
  if (st != BUSCA_OK) return st;
  if (c->lazy && c->all_left > 0) c->all_left--;
  else if (c->lazy && 4 * (c->totals.reads - reads) > 3 * (int64_t)c->n * c->k)
    c->all_left = LAZY_RETRY;
  if (c->lazy && t == c->p.transient) memcpy(c->d_start, c->dist, sizeof(double) * (size_t)c->n);
  c->step = t;
  return c->def.control ? record_end(c, diag) : BUSCA_OK; /* plain SUMO: nothing measured */
}

/* ---- views ------------------------------------------------------------------------ */

int64_t busca_cosim_time(const busca_cosim *c) { return c->step; }

struct busca_ptsim *busca_cosim_ptsim(busca_cosim *c) { return c->pt; }

busca_status busca_cosim_odometers(const busca_cosim *c, double *out, busca_diag *diag) {
  int missing = 0;
  return busca_sumo_read_subset(c->n, c->handles, out, NULL, &missing, diag);
}
double busca_cosim_sim_time(const busca_cosim *c) { return c->time; }
int32_t busca_cosim_vehicle_count(const busca_cosim *c) { return c->n; }
const int64_t *busca_cosim_sidewalk(const busca_cosim *c) { return c->appeared; }
void busca_cosim_totals_get(const busca_cosim *c, busca_cosim_totals *out) { *out = c->totals; }

void busca_cosim_vehicle_get(const busca_cosim *c, int32_t i, busca_cosim_vehicle *out) {
  int bus = c->kind[i] == BUSCA_BUS;
  out->id = c->id[i];
  out->kind = bus ? BUSCA_BUS : BUSCA_CAR;
  out->lane = c->lane[i];
  out->pos = c->s[i];
  out->cell = nearest_cell(c, c->s[i]);
  out->speed = c->speed[i];
  out->load = bus ? c->load[i] : 0;
  out->phase = bus ? (busca_cosim_phase)c->phase[i] : BUSCA_COSIM_FREE;
  out->target = bus ? c->target[i] : -1;
  out->boarded = bus ? c->boarded[i] : 0;
  out->passed = bus ? c->passed[i] : 0;
  out->stop_pos = bus ? c->stop_pos[i] : NAN;
  out->stop_time = bus ? c->stop_time[i] : NAN;
  out->leave_time = bus ? c->leave_time[i] : NAN;
}

void busca_cosim_spacetime_record(const busca_cosim *c, busca_spacetime *st) {
  int64_t row = c->step - st->first_step;
  if (row < 0 || row >= st->steps || st->cells != c->cells || st->lanes != c->lanes) return;
  size_t L = (size_t)c->cells;
  uint8_t *road = st->road + (size_t)row * L * (size_t)c->lanes;
  uint8_t *side = st->sidewalk + (size_t)row * L;
  memset(road, BUSCA_ST_EMPTY, L * (size_t)c->lanes);
  for (int32_t i = 0; i < c->n; ++i)
    road[(size_t)c->lane[i] * L + (size_t)nearest_cell(c, c->s[i])] =
        c->kind[i] != BUSCA_BUS ? BUSCA_ST_CAR
        : bus_full(c, i)        ? BUSCA_ST_FULL_BUS
                                : BUSCA_ST_BUS;
  for (size_t x = 0; x < L; ++x) side[x] = c->appeared[x] >= 0 ? BUSCA_ST_PASSENGER : 0;
  for (int x = 0; c->pt && x < c->cells; x += c->p.road.stop_spacing)
    if (busca_ptsim_stop_waiting(c->pt, x / c->p.road.stop_spacing) > 0)
      side[x] = BUSCA_ST_PASSENGER;
  if (row + 1 > st->recorded) st->recorded = row + 1;
}

const busca_step_record *busca_cosim_last_record(const busca_cosim *c) {
  return c->step > 0 && !c->lazy ? &c->rec : NULL;
}

void busca_cosim_result(const busca_cosim *c, busca_observables *o) {
  busca_obs_acc_result(c->acc, o);
}

busca_status busca_cosim_run(const busca_cosim_def *def, int32_t trial,
                             const busca_state *initial, busca_spacetime *st,
                             const busca_cosim_hooks *hooks, busca_observables *out,
                             busca_diag *diag) {
  busca_cosim_def d = *def;
  if (st) d.lazy = 0; /* the space-time diagram needs the state of every step */
  busca_cosim *c = busca_cosim_create(&d, trial, initial, diag);
  if (!c) return diag ? diag->status : BUSCA_ERR_SUMO;
  int64_t total = c->p.transient + c->p.steps;
  busca_status s = BUSCA_OK;
  if (st) busca_cosim_spacetime_record(c, st);
  if (hooks && hooks->on_step) s = hooks->on_step(hooks->user, c, diag);
  while (s == BUSCA_OK && c->step < total) {
    s = busca_cosim_step(c, diag);
    if (s == BUSCA_OK && st) busca_cosim_spacetime_record(c, st);
    if (s == BUSCA_OK && hooks && hooks->on_step) s = hooks->on_step(hooks->user, c, diag);
  }
  if (s == BUSCA_OK && out) busca_cosim_result(c, out);
  busca_status close = busca_cosim_destroy(c, s == BUSCA_OK ? diag : NULL);
  return s != BUSCA_OK ? s : close;
}
