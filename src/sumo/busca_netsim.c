/* busca_netsim.c - the CA's pickup rules in a user's SUMO scenario (see
 * busca_netsim.h).
 *
 * Invariants kept between calls: places never move or disappear (indices
 * are stable; `order` lists them in natural id order); a cell holds at
 * most one passenger and a queue any number; a place is claimed by at most
 * one bus (the one approaching or standing at it); every active bus's
 * visits are the places on its route ahead of its front, in route order,
 * with D = the odometer value at which its front gets there; vehicle
 * arrays are indexed by bridge handle and grow with registrations. The
 * rules follow busca_cosim.c step for step (same order of draws, buses,
 * checks and SUMO commands), so that on the generated ring the two agree.
 * Nothing here prints. */
#define _POSIX_C_SOURCE 200809L

#include "busca_netsim.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_cosim.h"
#include "busca_rng.h"
#include "busca_spawn.h"
#include "busca_sumo.h"

/* A vehicle slower than this (m/s) counts as standing (as busca_cosim). */
#define STANDING 0.1
/* A place this little behind a front still counts as ahead: the ring's
 * 1e-9 cell of slack in busca_cosim's look-ahead. */
#define AHEAD_EPS (1e-9 * BUSCA_CELL_METRES)
#define HALF_CELL (0.5 * BUSCA_CELL_METRES)
/* Visits a bus keeps computed ahead of it. */
#define VISITS_MAX 32
/* Lane indices whose flow is summed apart (flow_lane1..4 use the first 4). */
#define LANE_INDICES 16

enum { FREE = 0, APPROACH = 1, DWELL = 2 };
enum { V_OFF = 0, V_NEW = 1, V_ON = 2, V_TELEPORT = 3 };

typedef struct ivec {
  int32_t *v;
  int32_t n, cap;
} ivec;

static int ivec_push(ivec *a, int32_t x) {
  if (a->n == a->cap) {
    int32_t cap = a->cap ? 2 * a->cap : 4;
    int32_t *g = realloc(a->v, (size_t)cap * sizeof *g);
    if (!g) return 0;
    a->v = g;
    a->cap = cap;
  }
  a->v[a->n++] = x;
  return 1;
}

typedef struct lane_rec {
  int32_t edge;
  int index;            /* SUMO lane index on its edge */
  double length;
  uint8_t bus_allowed, counted, internal, links_read;
  ivec succ;            /* lanes it leads to: the internal lane, else the next lane */
  ivec next;            /* normal lanes it leads to (through junctions) */
  ivec pred;            /* lanes leading to it (filled for all lanes at once) */
  ivec places;          /* places on this lane, by position */
  int64_t veh_stamp;    /* CA step of the vehicle cache below */
  int n_veh, veh_cap;
  int *veh_h;
  double *veh_pos;
} lane_rec;

typedef struct place {
  char *id;
  char *lane_id;        /* SUMO lane id */
  int32_t lane;         /* lane slot */
  double pos;           /* where a bus front stops on the lane, m */
  int bus_stop;         /* a <busStop>: SUMO stops by its id */
  double alpha;
  uint64_t threshold;
  int64_t appeared;     /* cell: appearance step, -1 empty */
  int64_t *q;           /* queue: appearance steps, ring buffer */
  int32_t q_head, q_len, q_cap;
  int32_t claimed;      /* bus, -1 */
  uint8_t occupied, on_route;
  int64_t near_stamp;   /* substep of near_bus */
  double near_g;
  int32_t near_bus;
  int64_t spawned, boarded, passed, passings, headways, stop_events;
  double last_crossing, hw_sum, hw_sq, dwell_sum;
  int32_t line;         /* line of the first bus passing, -1 */
  int64_t seq;
} place;

typedef struct visit {
  int32_t place, r;     /* place, and the route index of its edge */
  int32_t stop_edge, stop_lane; /* where SUMO stops the bus (a cell at a lane's */
  double stop_pos;      /* start: the end of the route's previous lane) */
  double D;             /* odometer value with the front at the stop */
  int64_t seq;          /* order among the places of the bus's route */
  uint8_t crossed, scheduled;
} visit;

typedef struct bus {
  int handle;
  int32_t line;
  int32_t *prev_occ;    /* per route index: the edge's previous occurrence, -1 */
  int cur_r, cur_k;     /* next visit to compute: route index, index on its edge */
  int64_t seq;
  visit vis[VISITS_MAX];
  int v_head, v_len;
  int32_t *sched;       /* its own stops at places, in order */
  int n_sched, sched_next;
  double window_m, horizon_m;
  int load, phase, own_stop;
  visit target;
  int32_t dwell_place;
  int64_t boarded, passed;
  int32_t last_passed;
  double stand_time, leave_time;
  int64_t stand_step, next_slot;
  int boardings_here;
  int32_t stand_place;
  int active;
} bus_rec;

typedef struct wait_rec {
  int32_t place;
  int32_t wait;
} wait_rec;

struct busca_netsim {
  busca_netsim_def def;
  int32_t trial;
  int running, k;       /* k = SUMO steps per CA step */
  double dt, a_ms, begin;
  busca_rng rng;
  /* network */
  int n_edges, n_lanes;
  int32_t *lane_base;   /* edge -> first lane slot */
  int32_t *lane_count;
  lane_rec *lanes;
  ivec *edge_places;    /* edge -> places on it, by position */
  double cells_index[LANE_INDICES]; /* lane cells by lane index */
  double cells_total;
  int lane_indices;     /* lane indices that exist (max index + 1) */
  int preds_built;
  /* places */
  place *places;
  int32_t n_places, cap_places;
  int32_t *order;       /* natural order */
  int order_dirty;
  int32_t ref_place;    /* the row's headway place, -1 */
  char **bus_types_found;
  /* lines */
  char **line_names;
  int32_t n_line_names;
  /* vehicles by handle */
  int cap_h;
  uint8_t *kind, *state, *seen;
  int32_t *bus_of;
  double *dist, *dist_prev, *speed;
  int *lane, *lane_prev, *ri, *last_normal_lane, *last_normal_r;
  int32_t **route;
  int32_t *n_route;
  int *active;
  int n_active, cap_active;
  /* buses */
  bus_rec *buses;
  int32_t n_buses, cap_buses;
  /* time */
  int64_t step, substeps;
  double time;
  /* measurement: the CA step's record (busca_observe.h) from its substeps'
   * sums, into the accumulator; vehicles, t_cap and headways are the
   * network's own (seen in the window, active buses, the reference stop) */
  busca_step_record rec;
  double sub_lane[LANE_INDICES], sub_bus, sub_car;
  int64_t sub_count, sub_buses;
  int32_t *rec_waits;
  int64_t rec_waits_cap;
  busca_obs_acc *acc;
  int64_t vehicles_seen, buses_seen;
  int64_t t_cap;
  wait_rec *waits;
  size_t n_waits, cap_waits;
  int waits_sorted;
  int64_t *wait_index;  /* place -> first wait of it in the sorted list */
  busca_netsim_totals totals;
  double dwell_sum;
  int oom;
};

static int in_window(const busca_netsim *n, int64_t t) {
  return t > n->def.transient && t <= n->def.transient + n->def.steps;
}

static char *dup_str(const char *s) {
  size_t len = strlen(s) + 1;
  char *c = malloc(len);
  if (c) memcpy(c, s, len);
  return c;
}

/* ---- definitions ------------------------------------------------------------------- */

busca_netsim_def busca_netsim_def_default(void) {
  busca_netsim_def d;
  memset(&d, 0, sizeof d);
  d.sigma = NAN;
  d.sidewalk = BUSCA_NETSIM_STOPS;
  d.waiting = BUSCA_NETSIM_QUEUE;
  d.bus_lane_changes = 1;
  d.car_lane_changes = 1;
  d.alpha = 0.01;
  d.capacity = 0;
  d.dwell = 1;
  d.a_dec = 2;
  d.transient = 3000;
  d.steps = 3000;
  d.seed = 1;
  return d;
}

busca_status busca_netsim_def_check(const busca_netsim_def *d, busca_diag *diag) {
  if (!d->scenario || !d->scenario->net)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "no scenario: give a .sumocfg or a network");
  if (d->step_length != 0 && busca_cosim_check_step_length(d->step_length, diag) != BUSCA_OK)
    return BUSCA_ERR_RANGE;
  if (!isnan(d->sigma) && !(d->sigma >= 0 && d->sigma <= 1))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad sigma %g: allowed is a number in [0, 1]",
                          d->sigma);
  if (!(d->alpha >= 0 && d->alpha <= 1))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad alpha %g: allowed is a number in [0, 1]",
                          d->alpha);
  for (size_t i = 0; i < d->n_rates; ++i)
    if (!(d->rates[i].alpha >= 0 && d->rates[i].alpha <= 1))
      return busca_diag_set(diag, BUSCA_ERR_RANGE,
                            "stop %s: arrival probability %g per 1.65 s: allowed is [0, 1]",
                            d->rates[i].place, d->rates[i].alpha);
  if (d->capacity < 0 || d->dwell < 1 || !(d->a_dec > 0) || d->transient < 0 || d->steps < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad pickup parameters: capacity >= 0, dwell >= 1, a_dec > 0, "
                          "transient >= 0 and steps >= 1 are allowed");
  if (d->sidewalk == BUSCA_NETSIM_LANES && d->waiting != BUSCA_NETSIM_CELL)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "sidewalk cells along lanes hold one passenger each: the queue "
                          "model is for busStops");
  return BUSCA_OK;
}

/* ---- natural order ----------------------------------------------------------------- */

/* Compares strings with runs of digits taken as numbers ("e2" < "e10"). */
static int natural_cmp(const char *a, const char *b) {
  while (*a && *b) {
    if (isdigit((unsigned char)*a) && isdigit((unsigned char)*b)) {
      while (*a == '0' && isdigit((unsigned char)a[1])) a++;
      while (*b == '0' && isdigit((unsigned char)b[1])) b++;
      size_t la = strspn(a, "0123456789"), lb = strspn(b, "0123456789");
      if (la != lb) return la < lb ? -1 : 1;
      int c = strncmp(a, b, la);
      if (c) return c;
      a += la;
      b += lb;
    } else {
      if (*a != *b) return (unsigned char)*a < (unsigned char)*b ? -1 : 1;
      a++;
      b++;
    }
  }
  return *a ? 1 : *b ? -1 : 0;
}

static const busca_netsim *sort_ctx;

static const char *lane_id_of(const busca_netsim *n, int32_t slot, char *buf, size_t size) {
  const lane_rec *l = &n->lanes[slot];
  snprintf(buf, size, "%s_%d", busca_sumo_edge_id(l->edge), l->index);
  return buf;
}

/* Places by id; cells by lane id, then position. */
static int cmp_places(const void *x, const void *y) {
  const place *a = &sort_ctx->places[*(const int32_t *)x];
  const place *b = &sort_ctx->places[*(const int32_t *)y];
  if (a->bus_stop && b->bus_stop) return natural_cmp(a->id, b->id);
  if (a->lane != b->lane) {
    int c = natural_cmp(a->lane_id, b->lane_id);
    if (c) return c;
  }
  return (a->pos > b->pos) - (a->pos < b->pos);
}

static void sort_order(busca_netsim *n) {
  if (!n->order_dirty) return;
  for (int32_t i = 0; i < n->n_places; ++i) n->order[i] = i;
  sort_ctx = n;
  qsort(n->order, (size_t)n->n_places, sizeof *n->order, cmp_places);
  n->order_dirty = 0;
}

/* ---- network ----------------------------------------------------------------------- */

static busca_status read_network(busca_netsim *n, busca_diag *diag) {
  busca_status st = busca_sumo_edges_register_all(diag);
  if (st != BUSCA_OK) return st;
  n->n_edges = busca_sumo_edge_count();
  size_t E = (size_t)(n->n_edges ? n->n_edges : 1);
  n->lane_base = calloc(E, sizeof *n->lane_base);
  n->lane_count = calloc(E, sizeof *n->lane_count);
  n->edge_places = calloc(E, sizeof *n->edge_places);
  if (!n->lane_base || !n->lane_count || !n->edge_places)
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %d edges", n->n_edges);
  int total = 0;
  for (int e = 0; e < n->n_edges; ++e) {
    int k = 0;
    st = busca_sumo_edge_lane_count(busca_sumo_edge_id(e), &k, diag);
    if (st != BUSCA_OK) return st;
    n->lane_base[e] = total;
    n->lane_count[e] = k;
    total += k;
  }
  n->n_lanes = total;
  n->lanes = calloc((size_t)(total ? total : 1), sizeof *n->lanes);
  if (!n->lanes) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %d lanes", total);
  for (int e = 0; e < n->n_edges && st == BUSCA_OK; ++e) {
    const char *eid = busca_sumo_edge_id(e);
    for (int k = 0; k < n->lane_count[e] && st == BUSCA_OK; ++k) {
      lane_rec *l = &n->lanes[n->lane_base[e] + k];
      char id[512];
      snprintf(id, sizeof id, "%s_%d", eid, k);
      int bus = 0, car = 0;
      st = busca_sumo_lane_info(id, &l->length, &bus, diag);
      if (st == BUSCA_OK) st = busca_sumo_lane_allows(id, "passenger", &car, diag);
      l->edge = e;
      l->index = k;
      l->bus_allowed = (uint8_t)bus;
      l->counted = (uint8_t)(bus || car);
      l->internal = eid[0] == ':';
      l->veh_stamp = -1;
      if (st == BUSCA_OK && l->counted) {
        double cells = l->length / BUSCA_CELL_METRES;
        n->cells_total += cells;
        if (k < LANE_INDICES) n->cells_index[k] += cells;
        if (k + 1 > n->lane_indices) n->lane_indices = k + 1;
      }
    }
  }
  return st;
}

static int32_t lane_slot(const busca_netsim *n, int edge, int index) {
  if (edge < 0 || edge >= n->n_edges || index < 0 || index >= n->lane_count[edge]) return -1;
  return n->lane_base[edge] + index;
}

/* A lane's links (lazily): succ = the internal lane of each connection, or
 * the next lane when there is none; next = the normal lanes reached. */
static busca_status read_links(busca_netsim *n, int32_t slot, busca_diag *diag) {
  lane_rec *l = &n->lanes[slot];
  if (l->links_read) return BUSCA_OK;
  int count = 0;
  busca_status st = busca_sumo_lane_links(l->edge, l->index, 0, NULL, NULL, NULL, NULL, &count,
                                          diag);
  if (st != BUSCA_OK) return st;
  int cap = count ? count : 1;
  int *buf = malloc(sizeof *buf * 4 * (size_t)cap);
  if (!buf) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  st = busca_sumo_lane_links(l->edge, l->index, cap, buf, buf + cap, buf + 2 * cap, buf + 3 * cap,
                             &count, diag);
  for (int j = 0; st == BUSCA_OK && j < count && j < cap; ++j) {
    int32_t to = lane_slot(n, buf[j], buf[cap + j]);
    int32_t via = lane_slot(n, buf[2 * cap + j], buf[3 * cap + j]);
    if (to >= 0 && !ivec_push(&l->next, to)) n->oom = 1;
    int32_t s = via >= 0 ? via : to;
    if (s >= 0 && !ivec_push(&l->succ, s)) n->oom = 1;
  }
  free(buf);
  l->links_read = 1;
  return st;
}

/* Predecessors of every lane, from all lanes' links (once). An internal
 * lane is the predecessor of the lane it leads to and the successor of the
 * lane it comes from. */
static busca_status build_preds(busca_netsim *n, busca_diag *diag) {
  if (n->preds_built) return BUSCA_OK;
  busca_status st = BUSCA_OK;
  for (int32_t s = 0; s < n->n_lanes && st == BUSCA_OK; ++s) {
    if (n->lanes[s].internal) continue;
    st = read_links(n, s, diag);
    const lane_rec *l = &n->lanes[s];
    for (int32_t j = 0; st == BUSCA_OK && j < l->succ.n; ++j) {
      int32_t v = l->succ.v[j];
      if (!ivec_push(&n->lanes[v].pred, s)) n->oom = 1;
      if (n->lanes[v].internal) {
        st = read_links(n, v, diag);
        for (int32_t m = 0; st == BUSCA_OK && m < n->lanes[v].succ.n; ++m)
          if (!ivec_push(&n->lanes[n->lanes[v].succ.v[m]].pred, v)) n->oom = 1;
      }
    }
  }
  n->preds_built = 1;
  if (n->oom) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  return st;
}

/* ---- places ------------------------------------------------------------------------ */

static double alpha_of(const busca_netsim *n, const char *id) {
  for (size_t i = 0; i < n->def.n_rates; ++i)
    if (!strcmp(n->def.rates[i].place, id)) return n->def.rates[i].alpha;
  return n->def.alpha;
}

/* Inserts place p into list l, kept sorted by position. */
static int insert_by_pos(busca_netsim *n, ivec *l, int32_t p) {
  if (!ivec_push(l, p)) return 0;
  int32_t j = l->n - 1;
  while (j > 0 && n->places[l->v[j - 1]].pos > n->places[p].pos) {
    l->v[j] = l->v[j - 1];
    j--;
  }
  l->v[j] = p;
  return 1;
}

static int32_t add_place(busca_netsim *n, const char *id, int32_t slot, double pos, int bus_stop) {
  if (n->n_places == n->cap_places) {
    int32_t cap = n->cap_places ? 2 * n->cap_places : 64;
    place *g = realloc(n->places, (size_t)cap * sizeof *g);
    int32_t *o = g ? realloc(n->order, (size_t)cap * sizeof *o) : NULL;
    if (g) n->places = g;
    if (!g || !o) {
      n->oom = 1;
      return -1;
    }
    n->order = o;
    n->cap_places = cap;
  }
  int32_t i = n->n_places;
  place *p = &n->places[i];
  memset(p, 0, sizeof *p);
  char lane_id[512];
  p->id = dup_str(id);
  p->lane_id = dup_str(lane_id_of(n, slot, lane_id, sizeof lane_id));
  if (!p->id || !p->lane_id) {
    free(p->id);
    free(p->lane_id);
    n->oom = 1;
    return -1;
  }
  p->lane = slot;
  p->pos = pos;
  p->bus_stop = bus_stop;
  p->alpha = alpha_of(n, id);
  p->threshold = busca_rng_threshold(p->alpha);
  p->appeared = -1;
  p->claimed = -1;
  p->near_stamp = -1;
  p->near_bus = -1;
  p->last_crossing = -1;
  p->line = -1;
  p->seq = -1;
  n->n_places++;
  n->order_dirty = 1;
  if (!insert_by_pos(n, &n->edge_places[n->lanes[slot].edge], i) ||
      !insert_by_pos(n, &n->lanes[slot].places, i))
    n->oom = 1;
  return i;
}

/* The scenario's busStops as places; one on a lane buses may not use is
 * an error naming it. */
static busca_status read_bus_stops(busca_netsim *n, busca_diag *diag) {
  int count = 0;
  busca_status st = busca_sumo_bus_stop_count(&count, diag);
  for (int k = 0; st == BUSCA_OK && k < count; ++k) {
    const char *id = NULL;
    int e = -1, l = -1;
    double start = 0, end = 0;
    st = busca_sumo_bus_stop_get(k, &id, &e, &l, &start, &end, diag);
    if (st != BUSCA_OK) break;
    int32_t slot = lane_slot(n, e, l);
    if (slot < 0) return busca_diag_set(diag, BUSCA_ERR_SUMO, "busStop %s: unknown lane", id);
    if (!n->lanes[slot].bus_allowed)
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "busStop %s is on lane %s_%d, which buses may not use", id,
                            busca_sumo_edge_id(e), l);
    if (add_place(n, id, slot, end, 1) < 0) break;
  }
  if (st == BUSCA_OK && n->oom) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  if (st == BUSCA_OK && count == 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "the scenario has no <busStop> for passengers to wait at: add some "
                          "to an additional file, or use --sidewalk lanes");
  return st;
}

/* Lanes mode: the cells of the kerb-side bus lane of edge e (once). */
static void add_cells(busca_netsim *n, int e) {
  if (e < 0 || n->edge_places[e].n > 0) return;
  int32_t slot = -1;
  for (int k = 0; k < n->lane_count[e] && slot < 0; ++k)
    if (n->lanes[n->lane_base[e] + k].bus_allowed) slot = n->lane_base[e] + k;
  if (slot < 0 || n->lanes[slot].internal) return;
  char lane_id[512], id[600];
  lane_id_of(n, slot, lane_id, sizeof lane_id);
  for (int j = 0; BUSCA_CELL_METRES * j < n->lanes[slot].length - 1e-9; ++j) {
    double pos = BUSCA_CELL_METRES * j;
    char num[32];
    snprintf(num, sizeof num, "%.15g", pos);
    snprintf(id, sizeof id, "%s@%s", lane_id, num);
    if (add_place(n, id, slot, pos, 0) < 0) return;
  }
}

/* ---- vehicles ---------------------------------------------------------------------- */

static void *grow(void *p, size_t count, size_t size, int *ok) {
  void *g = realloc(p, count * size);
  if (!g) *ok = 0;
  return g ? g : p;
}

/* Per-handle arrays for handles 0..need-1. */
static int ensure_handles(busca_netsim *n, int need) {
  if (need <= n->cap_h) return 1;
  int cap = n->cap_h ? n->cap_h : 256;
  while (cap < need) cap *= 2;
  int ok = 1;
  size_t c = (size_t)cap;
  n->kind = grow(n->kind, c, 1, &ok);
  n->state = grow(n->state, c, 1, &ok);
  n->seen = grow(n->seen, c, 1, &ok);
  n->bus_of = grow(n->bus_of, c, sizeof *n->bus_of, &ok);
  n->dist = grow(n->dist, c, sizeof(double), &ok);
  n->dist_prev = grow(n->dist_prev, c, sizeof(double), &ok);
  n->speed = grow(n->speed, c, sizeof(double), &ok);
  n->lane = grow(n->lane, c, sizeof(int), &ok);
  n->lane_prev = grow(n->lane_prev, c, sizeof(int), &ok);
  n->ri = grow(n->ri, c, sizeof(int), &ok);
  n->last_normal_lane = grow(n->last_normal_lane, c, sizeof(int), &ok);
  n->last_normal_r = grow(n->last_normal_r, c, sizeof(int), &ok);
  n->route = grow(n->route, c, sizeof(int32_t *), &ok);
  n->n_route = grow(n->n_route, c, sizeof(int32_t), &ok);
  if (!ok) return 0;
  for (int h = n->cap_h; h < cap; ++h) {
    n->kind[h] = BUSCA_CAR;
    n->state[h] = V_OFF;
    n->seen[h] = 0;
    n->bus_of[h] = -1;
    n->dist[h] = n->dist_prev[h] = n->speed[h] = NAN;
    n->lane[h] = n->lane_prev[h] = n->ri[h] = -1;
    n->last_normal_lane[h] = n->last_normal_r[h] = -1;
    n->route[h] = NULL;
    n->n_route[h] = 0;
  }
  n->cap_h = cap;
  return 1;
}

static int in_list(const char *s, const char *const *list, size_t count) {
  for (size_t i = 0; i < count; ++i)
    if (!strcmp(s, list[i])) return 1;
  return 0;
}

static int32_t line_index(busca_netsim *n, const char *line) {
  for (int32_t i = 0; i < n->n_line_names; ++i)
    if (!strcmp(n->line_names[i], line)) return i;
  char **g = realloc(n->line_names, (size_t)(n->n_line_names + 1) * sizeof *g);
  if (!g || !(g[n->n_line_names] = dup_str(line))) {
    if (g) n->line_names = g;
    n->oom = 1;
    return -1;
  }
  n->line_names = g;
  return n->n_line_names++;
}

static busca_status read_route(busca_netsim *n, int h, busca_diag *diag) {
  int count = 0;
  busca_status st = busca_sumo_vehicle_route_edges(h, 0, NULL, &count, diag);
  if (st != BUSCA_OK) return st;
  int32_t *r = malloc(sizeof *r * (size_t)(count ? count : 1));
  int *tmp = malloc(sizeof *tmp * (size_t)(count ? count : 1));
  if (!r || !tmp) {
    free(r);
    free(tmp);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  st = busca_sumo_vehicle_route_edges(h, count, tmp, &count, diag);
  for (int j = 0; j < count; ++j) r[j] = tmp[j];
  free(tmp);
  free(n->route[h]);
  n->route[h] = r;
  n->n_route[h] = count;
  return st;
}

/* Look-ahead of a bus of maximum speed vmax (m/s), as busca_cosim's window:
 * max(2 vmax, ceil(reach / cell) + 1) cells, reach = vmax^2 / 2a + vmax dt. */
static double window_of(const busca_netsim *n, double vmax) {
  double reach = vmax * vmax / (2 * n->a_ms) + vmax * n->dt;
  int w = (int)ceil(reach / BUSCA_CELL_METRES) + 1;
  int two_vmax = 2 * (int)floor(vmax * BUSCA_STEP_SECONDS / BUSCA_CELL_METRES + 1e-9);
  if (w < two_vmax) w = two_vmax;
  return w * BUSCA_CELL_METRES;
}

/* The bus's own stops at places, in order; removed with replace_stops. */
static busca_status read_schedule(busca_netsim *n, bus_rec *b, busca_diag *diag) {
  if (n->def.replace_stops) return busca_sumo_vehicle_remove_bus_stops(b->handle, NULL, diag);
  int count = 0;
  busca_status st = busca_sumo_vehicle_stops(b->handle, 0, NULL, &count, diag);
  if (st != BUSCA_OK || count == 0) return st;
  busca_sumo_stop *s = malloc(sizeof *s * (size_t)count);
  b->sched = malloc(sizeof *b->sched * (size_t)count);
  if (!s || !b->sched) {
    free(s);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  st = busca_sumo_vehicle_stops(b->handle, count, s, &count, diag);
  for (int j = 0; st == BUSCA_OK && j < count; ++j) {
    if (!s[j].place[0]) continue;
    for (int32_t p = 0; p < n->n_places; ++p)
      if (n->places[p].bus_stop && !strcmp(n->places[p].id, s[j].place)) {
        b->sched[b->n_sched++] = p;
        break;
      }
  }
  free(s);
  return st;
}

/* Route bookkeeping of a new bus: each edge's previous occurrence, the
 * places on its route (cells first created in lanes mode). */
static busca_status route_places(busca_netsim *n, bus_rec *b, busca_diag *diag) {
  int32_t len = n->n_route[b->handle], *r = n->route[b->handle];
  b->prev_occ = malloc(sizeof *b->prev_occ * (size_t)(len ? len : 1));
  int32_t *last = malloc(sizeof *last * (size_t)(n->n_edges ? n->n_edges : 1));
  if (!b->prev_occ || !last) {
    free(last);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  for (int e = 0; e < n->n_edges; ++e) last[e] = -1;
  for (int32_t j = 0; j < len; ++j) {
    b->prev_occ[j] = r[j] >= 0 ? last[r[j]] : -1;
    if (r[j] < 0) continue;
    last[r[j]] = j;
    if (n->def.sidewalk == BUSCA_NETSIM_LANES) add_cells(n, r[j]);
    const ivec *ep = &n->edge_places[r[j]];
    for (int32_t m = 0; m < ep->n; ++m) n->places[ep->v[m]].on_route = 1;
  }
  free(last);
  if (n->oom) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  return BUSCA_OK;
}

/* With FCD output: a bus's load as SUMO's personNumber parameter (SUMO
 * writes it through --fcd-output.params), as busca_cosim does. */
static busca_status report_load(busca_netsim *n, const bus_rec *b, busca_diag *diag) {
  if (!n->def.fcd_output) return BUSCA_OK;
  char load[16];
  snprintf(load, sizeof load, "%d", b->load);
  return busca_sumo_vehicle_set_parameter(b->handle, "personNumber", load, diag);
}

static busca_status add_bus(busca_netsim *n, int h, const char *line, double vmax,
                            busca_diag *diag) {
  if (n->n_buses == n->cap_buses) {
    int32_t cap = n->cap_buses ? 2 * n->cap_buses : 16;
    bus_rec *g = realloc(n->buses, (size_t)cap * sizeof *g);
    if (!g) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    n->buses = g;
    n->cap_buses = cap;
  }
  int32_t i = n->n_buses++;
  bus_rec *b = &n->buses[i];
  memset(b, 0, sizeof *b);
  b->handle = h;
  b->line = line_index(n, line);
  b->target.place = b->dwell_place = b->last_passed = b->stand_place = -1;
  b->stand_time = b->leave_time = NAN;
  b->window_m = window_of(n, vmax);
  b->horizon_m = b->window_m + vmax * n->dt + BUSCA_CELL_METRES;
  b->active = 1;
  n->bus_of[h] = i;
  n->kind[h] = BUSCA_BUS;
  n->totals.buses_departed++;
  busca_status st = route_places(n, b, diag);
  if (st == BUSCA_OK) st = read_schedule(n, b, diag);
  if (st == BUSCA_OK) st = report_load(n, b, diag);
  if (st == BUSCA_OK && !n->def.bus_lane_changes)
    st = busca_sumo_vehicle_set_lane_change_mode(h, 0, diag);
  return st;
}

/* A vehicle that departed in the last step: classified, its route read;
 * measured from the next step on. */
static busca_status add_vehicle(busca_netsim *n, int h, busca_diag *diag) {
  if (!ensure_handles(n, h + 1)) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  const char *type = NULL, *vclass = NULL, *line = NULL;
  double vmax = 0;
  busca_status st = busca_sumo_vehicle_info(h, &type, &vclass, &line, &vmax, diag);
  if (st == BUSCA_OK) st = read_route(n, h, diag);
  if (st != BUSCA_OK) return st;
  int is_bus = n->def.n_bus_types ? in_list(type, n->def.bus_types, n->def.n_bus_types)
               : n->def.n_lines   ? 1
                                  : !strcmp(vclass, "bus");
  if (n->def.n_lines && !in_list(line, n->def.lines, n->def.n_lines)) is_bus = 0;
  n->state[h] = V_NEW;
  n->kind[h] = BUSCA_CAR;
  if (n->n_active == n->cap_active) {
    int cap = n->cap_active ? 2 * n->cap_active : 256;
    int *g = realloc(n->active, (size_t)cap * sizeof *g);
    if (!g) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    n->active = g;
    n->cap_active = cap;
  }
  n->active[n->n_active++] = h;
  if (is_bus) return add_bus(n, h, line, vmax, diag);
  if (!n->def.car_lane_changes) return busca_sumo_vehicle_set_lane_change_mode(h, 0, diag);
  return BUSCA_OK;
}

/* ---- a bus's visits: the places ahead on its route --------------------------------- */

static visit *vis_at(bus_rec *b, int j) { return &b->vis[(b->v_head + j) % VISITS_MAX]; }

/* Where SUMO stops a bus for place p reached at route index r: the place
 * itself, or for a cell at a lane's very start (no room for the body) the
 * end of the lane before it on the route; 0 if there is none. */
static int stop_location(busca_netsim *n, const bus_rec *b, const place *p, int32_t r, visit *v,
                         busca_diag *diag, busca_status *st) {
  const lane_rec *l = &n->lanes[p->lane];
  v->stop_edge = l->edge;
  v->stop_lane = l->index;
  v->stop_pos = p->pos;
  if (p->bus_stop || p->pos > 1e-9) return 1;
  if (r == 0) return 0;
  int32_t prev = n->route[b->handle][r - 1];
  for (int k = 0; prev >= 0 && k < n->lane_count[prev]; ++k) {
    int32_t s = n->lane_base[prev] + k;
    *st = read_links(n, s, diag);
    if (*st != BUSCA_OK) return 0;
    for (int32_t j = 0; j < n->lanes[s].next.n; ++j)
      if (n->lanes[s].next.v[j] == p->lane) {
        v->stop_edge = prev;
        v->stop_lane = k;
        v->stop_pos = n->lanes[s].length;
        return 1;
      }
  }
  return 0;
}

/* Computes visits until one lies beyond the horizon (or the route ends).
 * A visit on an edge the route runs through again before it waits until
 * the bus is past that earlier occurrence (SUMO's driving distance goes to
 * the first one ahead). */
static busca_status extend_visits(busca_netsim *n, bus_rec *b, int h, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  int where_read = 0, w_edge = -1;
  double w_pos = NAN;
  int32_t len = n->n_route[h], *route = n->route[h];
  int cur = -2; /* the bus's route index, read when a visit is computed */
  while (b->v_len < VISITS_MAX && st == BUSCA_OK) {
    if (b->v_len > 0 && vis_at(b, b->v_len - 1)->D - n->dist[h] > b->horizon_m) break;
    while (b->cur_r < len &&
           (route[b->cur_r] < 0 || b->cur_k >= n->edge_places[route[b->cur_r]].n)) {
      b->cur_r++;
      b->cur_k = 0;
    }
    if (b->cur_r >= len) break;
    if (cur == -2) {
      st = busca_sumo_read_route_index(1, &h, n->ri, diag);
      cur = n->ri[h];
    }
    if (st != BUSCA_OK || cur < 0 || b->prev_occ[b->cur_r] >= cur) break;
    int32_t pi = n->edge_places[route[b->cur_r]].v[b->cur_k];
    place *p = &n->places[pi];
    visit v;
    memset(&v, 0, sizeof v);
    v.place = pi;
    v.r = b->cur_r;
    b->cur_k++;
    int sched = b->sched_next < b->n_sched && b->sched[b->sched_next] == pi;
    if (sched) b->sched_next++;
    if (!stop_location(n, b, p, v.r, &v, diag, &st)) continue;
    int32_t rs = v.stop_edge == route[v.r] ? v.r : v.r - 1;
    if (rs < cur) continue; /* behind the bus_rec */
    if (rs == cur) {
      if (!where_read) {
        st = busca_sumo_vehicle_where(h, &w_edge, NULL, &w_pos, diag);
        where_read = 1;
      }
      if (st != BUSCA_OK) break;
      if (w_edge != v.stop_edge || !(w_pos <= v.stop_pos + AHEAD_EPS)) continue;
    }
    double dd = NAN;
    st = busca_sumo_vehicle_driving_distance(h, v.stop_edge, v.stop_pos, v.stop_lane, &dd, diag);
    if (st != BUSCA_OK || isnan(dd)) continue;
    v.D = n->dist[h] + dd;
    v.seq = b->seq++;
    v.scheduled = (uint8_t)sched;
    *vis_at(b, b->v_len++) = v;
  }
  return st;
}

/* A bus front passing place p at this substep: its headway (the crossing
 * time interpolated within the SUMO step, in CA steps, as busca_cosim). */
static void record_passing(busca_netsim *n, bus_rec *b, int h, const visit *v, int64_t t) {
  place *p = &n->places[v->place];
  if (b->line >= 0 && (p->line < 0 || natural_cmp(n->line_names[b->line],
                                                  n->line_names[p->line]) < 0)) {
    p->line = b->line; /* the first line (natural order) serving it */
    p->seq = v->seq;
  }
  if (!in_window(n, t)) return;
  double past = n->dist[h] - v->D, sp = n->speed[h];
  double frac = sp > 0 ? past / (sp * n->dt) : 0;
  double when = (n->time - frac * n->dt) / BUSCA_STEP_SECONDS;
  p->passings++;
  if (p->last_crossing >= 0) {
    double hw = when - p->last_crossing;
    p->headways++;
    p->hw_sum += hw;
    p->hw_sq += hw * hw;
  }
  p->last_crossing = when;
}

/* After a read: passings, visits left behind, new visits. */
static busca_status update_visits(busca_netsim *n, bus_rec *b, int64_t t, busca_diag *diag) {
  int h = b->handle;
  for (int j = 0; j < b->v_len; ++j) {
    visit *v = vis_at(b, j);
    if (v->crossed || v->D - n->dist[h] > 0) break;
    v->crossed = 1;
    record_passing(n, b, h, v, t);
  }
  while (b->v_len > 0 && vis_at(b, 0)->D - n->dist[h] < -AHEAD_EPS) {
    b->v_head = (b->v_head + 1) % VISITS_MAX;
    b->v_len--;
  }
  return extend_visits(n, b, h, diag);
}

/* Marks, for each place within some bus's look-ahead, the nearest bus. */
static void mark_nearest(busca_netsim *n) {
  for (int32_t i = 0; i < n->n_buses; ++i) {
    bus_rec *b = &n->buses[i];
    if (!b->active || n->state[b->handle] != V_ON) continue;
    for (int j = 0; j < b->v_len; ++j) {
      const visit *v = vis_at(b, j);
      double g = v->D - n->dist[b->handle];
      if (g > b->window_m) break;
      place *p = &n->places[v->place];
      if (p->near_stamp != n->substeps || g < p->near_g) {
        p->near_stamp = n->substeps;
        p->near_g = g;
        p->near_bus = i;
      }
    }
  }
}

/* ---- passengers -------------------------------------------------------------------- */

static int cell_model(const busca_netsim *n, const place *p) {
  return !p->bus_stop || n->def.waiting == BUSCA_NETSIM_CELL;
}

static int64_t waiting(const busca_netsim *n, const place *p) {
  return cell_model(n, p) ? p->appeared >= 0 : p->q_len;
}

/* A passenger appears at p, stamped t (a cell that holds one keeps it). */
static void arrive(busca_netsim *n, place *p, int64_t t) {
  if (cell_model(n, p)) {
    if (p->appeared >= 0) return;
    p->appeared = t;
  } else {
    if (p->q_len == p->q_cap) {
      int32_t cap = p->q_cap ? 2 * p->q_cap : 8;
      int64_t *g = malloc((size_t)cap * sizeof *g);
      if (!g) {
        n->oom = 1;
        return;
      }
      for (int32_t j = 0; j < p->q_len; ++j) g[j] = p->q[(p->q_head + j) % p->q_cap];
      free(p->q);
      p->q = g;
      p->q_head = 0;
      p->q_cap = cap;
    }
    p->q[(p->q_head + p->q_len++) % p->q_cap] = t;
  }
  n->rec.spawned++;
  if (in_window(n, t)) p->spawned++;
}

/* The next passenger to board at p: its appearance step (removed). */
static int64_t take(busca_netsim *n, place *p) {
  if (cell_model(n, p)) {
    int64_t a = p->appeared;
    p->appeared = -1;
    return a;
  }
  int64_t a = p->q[p->q_head];
  p->q_head = (p->q_head + 1) % p->q_cap;
  p->q_len--;
  return a;
}

/* Vehicles on lane slot s now (cached for the CA step t). */
static busca_status lane_vehicles(busca_netsim *n, int32_t s, int64_t t, busca_diag *diag) {
  lane_rec *l = &n->lanes[s];
  if (l->veh_stamp == t) return BUSCA_OK;
  int count = 0;
  busca_status st =
      busca_sumo_lane_vehicles(l->edge, l->index, l->veh_cap, l->veh_h, l->veh_pos, &count, diag);
  if (st == BUSCA_OK && count > l->veh_cap) {
    int cap = count * 2;
    int *hh = realloc(l->veh_h, sizeof *hh * (size_t)cap);
    if (hh) l->veh_h = hh;
    double *pp = hh ? realloc(l->veh_pos, sizeof *pp * (size_t)cap) : NULL;
    if (!hh || !pp) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    l->veh_pos = pp;
    l->veh_cap = cap;
    st = busca_sumo_lane_vehicles(l->edge, l->index, cap, l->veh_h, l->veh_pos, &count, diag);
  }
  l->n_veh = count < l->veh_cap ? count : l->veh_cap;
  l->veh_stamp = t;
  return st;
}

/* Whether any vehicle on lane s has its front in [lo, hi). */
static busca_status any_front(busca_netsim *n, int32_t s, double lo, double hi, int64_t t,
                              int *found, busca_diag *diag) {
  busca_status st = lane_vehicles(n, s, t, diag);
  const lane_rec *l = &n->lanes[s];
  for (int j = 0; st == BUSCA_OK && j < l->n_veh && !*found; ++j)
    if (l->veh_pos[j] >= lo && l->veh_pos[j] < hi) *found = 1;
  return st;
}

/* Cell model: a vehicle stands beside p (its front within half a cell of
 * the place, on its lane or the lanes just before or after). */
static busca_status occupied(busca_netsim *n, const place *p, int64_t t, int *found,
                             busca_diag *diag) {
  *found = 0;
  const lane_rec *l = &n->lanes[p->lane];
  busca_status st = any_front(n, p->lane, p->pos - HALF_CELL, p->pos + HALF_CELL, t, found, diag);
  if (st == BUSCA_OK && p->pos - HALF_CELL < 0) st = build_preds(n, diag);
  for (int32_t j = 0; st == BUSCA_OK && p->pos - HALF_CELL < 0 && j < l->pred.n && !*found; ++j) {
    int32_t q = l->pred.v[j];
    double len = n->lanes[q].length;
    st = any_front(n, q, len - (HALF_CELL - p->pos), len + 1, t, found, diag);
  }
  if (st == BUSCA_OK && p->pos + HALF_CELL > l->length) st = read_links(n, p->lane, diag);
  for (int32_t j = 0; st == BUSCA_OK && p->pos + HALF_CELL > l->length && j < l->succ.n && !*found;
       ++j)
    st = any_front(n, l->succ.v[j], -1, p->pos + HALF_CELL - l->length, t, found, diag);
  return st;
}

/* MODEL.md step 1 at the start of CA step t, as busca_cosim's spawn: one
 * Bernoulli draw per place in natural order, always drawn; a success is a
 * passenger only at a place on the route of a bus that has departed (a
 * busStop no bus of the run passes, or none yet, stays empty). */
static busca_status spawn(busca_netsim *n, int64_t t, busca_diag *diag) {
  sort_order(n);
  busca_status st = BUSCA_OK;
  for (int32_t k = 0; k < n->n_places && st == BUSCA_OK; ++k) {
    place *p = &n->places[n->order[k]];
    if (!busca_rng_bernoulli(&n->rng, p->threshold) || !p->on_route) continue;
    if (cell_model(n, p)) {
      if (p->appeared >= 0) continue;
      int busy = 0;
      st = occupied(n, p, t, &busy, diag);
      if (busy) continue;
    }
    arrive(n, p, t);
  }
  if (st == BUSCA_OK && n->oom) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  return st;
}

/* ---- the bus rules (busca_cosim's, place by place) --------------------------------- */

static int bus_full(const busca_netsim *n, const bus_rec *b) {
  return n->def.capacity > 0 && b->load >= n->def.capacity;
}

static void note_passed(busca_netsim *n, bus_rec *b, int32_t pi, int64_t t) {
  if (b->last_passed == pi) return;
  b->last_passed = pi;
  b->passed++;
  if (in_window(n, t)) {
    n->totals.passed++;
    n->places[pi].passed++;
  }
}

/* The SUMO stop for visit v, for T_wait CA steps (busca_cosim's duration:
 * SUMO counts the stop from the step that reaches it). */
static int give_stop(busca_netsim *n, int32_t i, const visit *v) {
  bus_rec *b = &n->buses[i];
  const place *p = &n->places[v->place];
  double duration = n->def.dwell * BUSCA_STEP_SECONDS + n->dt;
  busca_status st =
      p->bus_stop
          ? busca_sumo_vehicle_set_bus_stop(b->handle, p->id, duration, NULL)
          : busca_sumo_vehicle_set_stop(b->handle, v->stop_edge, v->stop_pos, v->stop_lane,
                                        duration, BUSCA_SUMO_STOP_DEFAULT, NULL);
  if (st != BUSCA_OK) {
    n->totals.stops_refused++;
    return 0;
  }
  n->totals.stops_given++;
  b->phase = APPROACH;
  b->target = *v;
  b->own_stop = 1;
  n->places[v->place].claimed = i;
  return 1;
}

/* A free bus below capacity claims the nearest place ahead with
 * passengers that no other bus claimed and no other bus reaches first; it
 * passes those it cannot stop for braking at most a_dec (its own
 * scheduled stops need no braking check: SUMO makes them anyway). */
static void bus_look(busca_netsim *n, int32_t i, int64_t t) {
  bus_rec *b = &n->buses[i];
  int h = b->handle;
  double v = n->speed[h], brake = v * v / (2 * n->a_ms);
  for (int j = 0; j < b->v_len; ++j) {
    const visit *vi = vis_at(b, j);
    place *p = &n->places[vi->place];
    double g = vi->D - n->dist[h];
    if (g > b->window_m) return;
    if (!waiting(n, p)) continue;
    if (p->near_stamp == n->substeps && p->near_bus != i) continue;
    if (p->claimed >= 0) continue;
    if (vi->scheduled) {
      b->phase = APPROACH;
      b->target = *vi;
      b->own_stop = 0;
      p->claimed = i;
      return;
    }
    if (g < brake || (g < 0.5 && v >= STANDING) || g < -0.5) {
      if (g >= -0.5) note_passed(n, b, vi->place, t);
      continue;
    }
    if (give_stop(n, i, vi)) return;
    note_passed(n, b, vi->place, t);
  }
}

/* Boards the next passenger of the place the bus stands at. */
static void board(busca_netsim *n, bus_rec *b, place *p, int64_t t) {
  int64_t wait = t - take(n, p);
  if (n->rec.boarded == n->rec_waits_cap) {
    int64_t cap = n->rec_waits_cap ? 2 * n->rec_waits_cap : 64;
    int32_t *g = realloc(n->rec_waits, (size_t)cap * sizeof *g);
    if (!g) {
      n->oom = 1;
      return;
    }
    n->rec_waits = g;
    n->rec_waits_cap = cap;
  }
  n->rec_waits[n->rec.boarded++] = (int32_t)wait;
  if (in_window(n, t)) {
    p->boarded++;
    if (n->n_waits == n->cap_waits) {
      size_t cap = n->cap_waits ? 2 * n->cap_waits : 1024;
      wait_rec *g = realloc(n->waits, cap * sizeof *g);
      if (!g) {
        n->oom = 1;
        return;
      }
      n->waits = g;
      n->cap_waits = cap;
    }
    n->waits[n->n_waits++] = (wait_rec){(int32_t)(p - n->places), (int32_t)wait};
    n->waits_sorted = 0;
  }
  b->load++;
  b->boarded++;
  b->boardings_here++;
}

/* The bus stands at its target: the first boarding; it stays T_wait CA
 * steps per boarding. A cell's claim ends here (its one passenger is on
 * board); a queue's when the bus leaves. */
static busca_status arrive_at(busca_netsim *n, int32_t i, int64_t t, busca_diag *diag) {
  bus_rec *b = &n->buses[i];
  place *p = &n->places[b->target.place];
  b->boardings_here = 0;
  if (waiting(n, p) && !bus_full(n, b)) board(n, b, p, t);
  if (cell_model(n, p)) p->claimed = -1;
  b->phase = DWELL;
  b->dwell_place = b->target.place;
  b->stand_place = b->target.place;
  b->target.place = -1;
  b->stand_time = n->time;
  b->stand_step = t;
  b->leave_time = NAN;
  b->next_slot = t + n->def.dwell;
  return b->boardings_here ? report_load(n, b, diag) : BUSCA_OK;
}

/* Leaving a place: its claim ends, the stop event is counted. */
static void leave(busca_netsim *n, bus_rec *b, int32_t i, double when) {
  place *p = &n->places[b->dwell_place];
  if (p->claimed == i) p->claimed = -1;
  b->leave_time = when;
  if (in_window(n, b->stand_step) && b->boardings_here > 0) {
    double steps = (when - b->stand_time) / BUSCA_STEP_SECONDS;
    p->stop_events++;
    p->dwell_sum += steps;
    n->totals.stop_events++;
    n->dwell_sum += steps;
  }
  b->phase = FREE;
  b->dwell_place = -1;
}

/* Whether bus i stands at its target: the odometer tells first, then SUMO's
 * stop state (one getter), as busca_cosim's at_stop. */
static busca_status at_target(busca_netsim *n, bus_rec *b, int *stopped, busca_diag *diag) {
  int h = b->handle;
  *stopped = 0;
  if (n->speed[h] >= STANDING || fabs(b->target.D - n->dist[h]) > BUSCA_CELL_METRES)
    return BUSCA_OK;
  return busca_sumo_vehicle_is_stopped(h, stopped, diag);
}

/* A free bus standing at one of its own scheduled stops that is a place
 * with passengers no other bus claimed boards there. */
static busca_status scheduled_stand(busca_netsim *n, int32_t i, int64_t t, int *done,
                                    busca_diag *diag) {
  bus_rec *b = &n->buses[i];
  int h = b->handle;
  *done = 0;
  if (n->speed[h] >= STANDING) return BUSCA_OK;
  for (int j = 0; j < b->v_len; ++j) {
    const visit *v = vis_at(b, j);
    if (fabs(v->D - n->dist[h]) > BUSCA_CELL_METRES) break;
    if (!v->scheduled) continue;
    place *p = &n->places[v->place];
    if (!waiting(n, p) || (p->claimed >= 0 && p->claimed != i) || bus_full(n, b)) return BUSCA_OK;
    int stopped = 0;
    busca_status st = busca_sumo_vehicle_is_stopped(h, &stopped, diag);
    if (st != BUSCA_OK || !stopped) return st;
    b->target = *v;
    b->own_stop = 0;
    p->claimed = i;
    *done = 1;
    return arrive_at(n, i, t, diag);
  }
  return BUSCA_OK;
}

static busca_status bus_substep(busca_netsim *n, int32_t i, int64_t t, busca_diag *diag) {
  bus_rec *b = &n->buses[i];
  int h = b->handle;
  busca_status st = BUSCA_OK;
  if (b->phase == FREE) {
    int done = 0;
    if (b->n_sched) st = scheduled_stand(n, i, t, &done, diag);
    if (st == BUSCA_OK && !done && !bus_full(n, b)) bus_look(n, i, t);
    return st;
  }
  if (b->phase == DWELL) {
    if (n->speed[h] >= STANDING) { /* SUMO ended the stop */
      leave(n, b, i, n->time - n->dt);
      if (!bus_full(n, b)) bus_look(n, i, t);
    }
    return BUSCA_OK;
  }
  int stopped = 0;
  st = at_target(n, b, &stopped, diag);
  if (st != BUSCA_OK) return st;
  if (stopped) {
    st = arrive_at(n, i, t, diag);
  } else if (n->dist[h] - b->target.D > BUSCA_CELL_METRES) {
    /* drove past its place without stopping: give the passengers back */
    place *p = &n->places[b->target.place];
    if (b->own_stop)
      st = busca_sumo_vehicle_cancel_stop_at(h, p->bus_stop ? p->id : NULL, b->target.stop_edge,
                                             b->target.stop_pos, diag);
    p->claimed = -1;
    b->phase = FREE;
    note_passed(n, b, b->target.place, t);
    b->target.place = -1;
  }
  return st;
}

/* At the start of CA step t: buses standing at a queue board the next
 * passenger when a dwell period ends, and their SUMO stop grows by T_wait
 * CA steps (a cell never has one: none appears beside a standing bus). */
static busca_status board_due(busca_netsim *n, int64_t t, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  for (int32_t i = 0; i < n->n_buses && st == BUSCA_OK; ++i) {
    bus_rec *b = &n->buses[i];
    if (!b->active || b->phase != DWELL || b->next_slot > t) continue;
    place *p = &n->places[b->dwell_place];
    if (cell_model(n, p) || !waiting(n, p) || bus_full(n, b)) continue;
    if (p->claimed >= 0 && p->claimed != i) continue;
    p->claimed = i;
    board(n, b, p, t);
    st = report_load(n, b, diag);
    b->next_slot = t + n->def.dwell;
    double duration = (double)b->boardings_here * n->def.dwell * BUSCA_STEP_SECONDS + n->dt;
    if (st == BUSCA_OK)
      st = busca_sumo_vehicle_extend_stop(b->handle, p->bus_stop ? p->id : NULL,
                                          b->target.stop_edge, b->target.stop_pos, duration,
                                          diag);
  }
  return st;
}

/* ---- events: departures, arrivals, teleports --------------------------------------- */

/* A bus that leaves the network (arrival, teleport): its claims end and
 * its visits are dropped. */
static void bus_off(busca_netsim *n, int32_t i) {
  bus_rec *b = &n->buses[i];
  if (b->phase == DWELL) leave(n, b, i, n->time);
  if (b->phase == APPROACH && b->target.place >= 0 &&
      n->places[b->target.place].claimed == i)
    n->places[b->target.place].claimed = -1;
  b->phase = FREE;
  b->target.place = -1;
  b->v_len = 0;
}

static busca_status read_events(busca_netsim *n, busca_diag *diag) {
  busca_sumo_events ev;
  busca_status st = busca_sumo_events_read(&ev, diag);
  if (st != BUSCA_OK) return st;
  n->totals.collisions += ev.colliding;
  for (int j = 0; j < ev.departed_count && st == BUSCA_OK; ++j)
    st = add_vehicle(n, ev.departed[j], diag);
  for (int j = 0; j < ev.teleport_start_count; ++j) {
    int h = ev.teleport_start[j];
    if (h >= n->cap_h || n->state[h] == V_OFF) continue;
    n->state[h] = V_TELEPORT;
    n->totals.teleports++;
    if (n->bus_of[h] >= 0) {
      int32_t i = n->bus_of[h];
      if (n->buses[i].own_stop && n->buses[i].phase == APPROACH) {
        const place *p = &n->places[n->buses[i].target.place];
        busca_sumo_vehicle_cancel_stop_at(h, p->bus_stop ? p->id : NULL,
                                          n->buses[i].target.stop_edge,
                                          n->buses[i].target.stop_pos, NULL);
      }
      bus_off(n, i);
    }
  }
  for (int j = 0; j < ev.teleport_end_count; ++j) {
    int h = ev.teleport_end[j];
    if (h >= n->cap_h || n->state[h] != V_TELEPORT) continue;
    n->state[h] = V_NEW; /* measured again from the next step */
    if (n->bus_of[h] >= 0) n->buses[n->bus_of[h]].cur_k = 0;
  }
  for (int j = 0; j < ev.arrived_count; ++j) {
    int h = ev.arrived[j];
    if (h >= n->cap_h || n->state[h] == V_OFF) continue;
    n->state[h] = V_OFF;
    if (n->bus_of[h] >= 0) {
      bus_off(n, n->bus_of[h]);
      n->buses[n->bus_of[h]].active = 0;
      n->totals.buses_arrived++;
    }
  }
  if (ev.arrived_count) { /* drop them from the active list, keeping the order */
    int m = 0;
    for (int j = 0; j < n->n_active; ++j)
      if (n->state[n->active[j]] != V_OFF) n->active[m++] = n->active[j];
    n->n_active = m;
  }
  return st;
}

/* ---- reading and measuring --------------------------------------------------------- */

/* Whether normal lane `from` leads to lane `to` through a junction. */
static busca_status leads_to(busca_netsim *n, int32_t from, int32_t to, int *yes,
                             busca_diag *diag) {
  *yes = 0;
  busca_status st = read_links(n, from, diag);
  const ivec *next = &n->lanes[from].next;
  for (int32_t j = 0; j < next->n; ++j) *yes |= next->v[j] == to;
  return st;
}

/* Route index of edge e at or after `from` (vehicles move forward along
 * their routes), -1 if none. */
static int route_find(const busca_netsim *n, int h, int e, int from) {
  for (int r = from < 0 ? 0 : from; r < n->n_route[h]; ++r)
    if (n->route[h][r] == e) return r;
  return -1;
}

/* A car's lane index changed. It changed lanes if it is on the same edge
 * as on its last normal lane (not on a junction's internal lane), or on a
 * lane that the lane it came from (the route's previous edge, at the last
 * index seen on a normal lane) does not lead to. */
static busca_status car_lanes(busca_netsim *n, int h, int64_t t, busca_diag *diag) {
  int e = -1;
  busca_status st = busca_sumo_vehicle_where(h, &e, NULL, NULL, diag);
  if (st != BUSCA_OK || e < 0 || n->lanes[n->lane_base[e]].internal) return st;
  int changed = 1, r = route_find(n, h, e, n->last_normal_r[h]);
  if (r > 0 && r != n->last_normal_r[h]) { /* on a new edge, through a junction */
    int32_t from = lane_slot(n, n->route[h][r - 1], n->last_normal_lane[h]);
    int32_t to = lane_slot(n, e, n->lane[h]);
    int yes = 0;
    if (from >= 0 && to >= 0) st = leads_to(n, from, to, &yes, diag);
    changed = !yes;
  }
  (void)t;
  if (changed) n->rec.lane_changes++;
  n->last_normal_lane[h] = n->lane[h];
  if (r >= 0) n->last_normal_r[h] = r;
  return st;
}

/* Odometers (and lane indices when the network has several) of the
 * vehicles in the network; speeds over the last SUMO step (NaN in a
 * vehicle's first one); cars' lane changes. One getter per vehicle on a
 * network of one lane index, two otherwise. */
static busca_status read_vehicles(busca_netsim *n, int64_t t, busca_diag *diag) {
  int missing = 0, lanes = n->lane_indices > 1;
  busca_status st = busca_sumo_read_subset(n->n_active, n->active, n->dist,
                                           lanes ? n->lane : NULL, &missing, diag);
  for (int j = 0; j < n->n_active && st == BUSCA_OK; ++j) {
    int h = n->active[j];
    if (!lanes) n->lane[h] = isnan(n->dist[h]) ? -1 : 0;
    if (n->state[h] == V_TELEPORT || isnan(n->dist[h]) || n->lane[h] < 0) {
      n->speed[h] = NAN;
      continue;
    }
    if (n->state[h] == V_NEW) {
      n->state[h] = V_ON;
      n->dist_prev[h] = n->dist[h];
      n->speed[h] = NAN;
      n->lane_prev[h] = n->last_normal_lane[h] = n->lane[h];
      n->last_normal_r[h] = -1; /* found on the route at its first lane change */
      continue;
    }
    n->speed[h] = (n->dist[h] - n->dist_prev[h]) / n->dt;
    n->dist_prev[h] = n->dist[h];
    if (lanes && n->kind[h] != BUSCA_BUS && n->lane[h] != n->lane_prev[h])
      st = car_lanes(n, h, t, diag);
    n->lane_prev[h] = n->lane[h];
  }
  return st;
}

/* Flow and speeds of one SUMO step, as busca_cosim's measure_substep, over
 * the vehicles in the network for the whole step, into the step's sums. */
static void measure_substep(busca_netsim *n, int64_t t) {
  const double to_cells = BUSCA_STEP_SECONDS / BUSCA_CELL_METRES;
  double lane_sum[LANE_INDICES] = {0}, bus = 0, car = 0;
  int64_t count = 0, buses = 0;
  for (int j = 0; j < n->n_active; ++j) {
    int h = n->active[j];
    if (n->state[h] != V_ON || isnan(n->speed[h])) continue;
    double v = n->speed[h] * to_cells;
    int l = n->lane[h] < LANE_INDICES ? n->lane[h] : LANE_INDICES - 1;
    lane_sum[l] += v;
    if (n->kind[h] == BUSCA_BUS) {
      bus += v;
      buses++;
    } else {
      car += v;
    }
    count++;
    if (in_window(n, t) && !n->seen[h]) {
      n->seen[h] = 1;
      n->vehicles_seen++;
      if (n->kind[h] == BUSCA_BUS) n->buses_seen++;
    }
  }
  for (int l = 0; l < n->lane_indices && l < LANE_INDICES; ++l) n->sub_lane[l] += lane_sum[l];
  n->sub_bus += bus;
  n->sub_car += car;
  n->sub_count += count;
  n->sub_buses += buses;
}

static void record_begin(busca_netsim *n, int64_t t) {
  busca_step_record_clear(&n->rec);
  n->rec.step = t;
  memset(n->sub_lane, 0, sizeof n->sub_lane);
  n->sub_bus = n->sub_car = 0;
  n->sub_count = n->sub_buses = 0;
}

/* The CA step's record: means over its substeps, the state at its end. */
static void record_end(busca_netsim *n) {
  busca_step_record *r = &n->rec;
  double k = (double)n->k;
  for (int l = 0; l < n->lane_indices && l < LANE_INDICES; ++l) {
    if (l < BUSCA_MAX_LANES) r->rate_lane[l] = n->sub_lane[l] / k;
    else r->rate_more += n->sub_lane[l] / k;
  }
  r->rate_bus = n->sub_bus / k;
  r->rate_car = n->sub_car / k;
  r->vehicles = (double)n->sub_count / k;
  r->buses = (double)n->sub_buses / k;
  r->cars = (double)(n->sub_count - n->sub_buses) / k;
  r->waits = n->rec_waits;
  int64_t still = 0, full = 0, load = 0, on = 0;
  for (int32_t i = 0; i < n->n_places; ++i) still += waiting(n, &n->places[i]);
  for (int32_t i = 0; i < n->n_buses; ++i) {
    if (!n->buses[i].active) continue;
    on++;
    full += bus_full(n, &n->buses[i]);
    load += n->buses[i].load;
  }
  r->waiting = (int32_t)still;
  r->full_buses = (int32_t)full;
  r->load_sum = load;
  r->load_count = on;
  r->unknown = BUSCA_REC_NO_HEADWAYS | BUSCA_REC_NO_FULL; /* the network's own */
  busca_obs_acc_add(n->acc, r);
}

/* ---- one SUMO step, one CA step ---------------------------------------------------- */

static busca_status substep(busca_netsim *n, int64_t t, busca_diag *diag) {
  busca_status st = busca_sumo_step(diag);
  n->substeps++;
  n->totals.sumo_steps = n->substeps;
  n->time = (double)(n->substeps - 1) * n->dt;
  if (st == BUSCA_OK) st = read_events(n, diag);
  if (st == BUSCA_OK) st = read_vehicles(n, t, diag);
  if (st != BUSCA_OK) return st;
  measure_substep(n, t);
  for (int32_t i = 0; i < n->n_buses && st == BUSCA_OK; ++i) {
    bus_rec *b = &n->buses[i];
    if (b->active && n->state[b->handle] == V_ON && !isnan(n->speed[b->handle]))
      st = update_visits(n, b, t, diag);
  }
  mark_nearest(n);
  for (int32_t i = 0; i < n->n_buses && st == BUSCA_OK; ++i) {
    bus_rec *b = &n->buses[i];
    if (b->active && n->state[b->handle] == V_ON && !isnan(n->speed[b->handle]))
      st = bus_substep(n, i, t, diag);
  }
  if (st == BUSCA_OK && n->oom) st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  return st;
}

busca_status busca_netsim_step(busca_netsim *n, busca_diag *diag) {
  int64_t t = n->step + 1;
  record_begin(n, t);
  busca_status st = spawn(n, t, diag);
  if (st == BUSCA_OK) st = board_due(n, t, diag);
  for (int j = 0; j < n->k && st == BUSCA_OK; ++j) st = substep(n, t, diag);
  if (st != BUSCA_OK) return st;
  n->step = t;
  record_end(n);
  if (n->t_cap < 0 && n->def.capacity > 0) {
    int32_t on = 0, full = 0;
    for (int32_t i = 0; i < n->n_buses; ++i) {
      if (!n->buses[i].active) continue;
      on++;
      full += bus_full(n, &n->buses[i]);
    }
    if (on > 0 && full == on) n->t_cap = t;
  }
  return BUSCA_OK;
}

/* ---- set-up ------------------------------------------------------------------------ */

static char *join(char *const *items, size_t count) {
  size_t len = 1;
  for (size_t i = 0; i < count; ++i) len += strlen(items[i]) + 1;
  char *s = malloc(len);
  if (!s) return NULL;
  s[0] = '\0';
  for (size_t i = 0; i < count; ++i) {
    if (i) strcat(s, ",");
    strcat(s, items[i]);
  }
  return s;
}

/* SUMO's command line for a realisation (without the program name). */
typedef struct sumo_args {
  const char *v[40];
  int n;
  char step[32], seed[32], end[64];
  char *routes, *adds;
} sumo_args;

static void args_add(sumo_args *a, const char *name, const char *value) {
  a->v[a->n++] = name;
  a->v[a->n++] = value;
}

static busca_status make_args(const busca_netsim_def *def, int32_t trial, int outputs,
                              sumo_args *a, busca_diag *diag) {
  const busca_sumocfg *sc = def->scenario;
  memset(a, 0, sizeof *a);
  a->routes = join(sc->routes, sc->n_routes);
  a->adds = join(sc->additional, sc->n_additional);
  if (!a->routes || !a->adds) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  if (def->config) {
    args_add(a, "-c", def->config);
  } else {
    args_add(a, "-n", sc->net);
    if (sc->n_routes) args_add(a, "-r", a->routes);
    if (sc->n_additional) args_add(a, "-a", a->adds);
  }
  /* the scenario's step, or the CA step when it sets none (SUMO's default
   * of 1 s does not divide 1.65 s) */
  if (def->step_length > 0 || isnan(sc->step_length)) {
    snprintf(a->step, sizeof a->step, "%.3f", def->step_length > 0 ? def->step_length
                                                                   : BUSCA_STEP_SECONDS);
    args_add(a, "--step-length", a->step);
  }
  snprintf(a->seed, sizeof a->seed, "%d", busca_cosim_sumo_seed(def->seed, trial));
  double begin = isnan(sc->begin) ? 0 : sc->begin;
  double run = (double)(def->transient + def->steps + 1) * BUSCA_STEP_SECONDS;
  snprintf(a->end, sizeof a->end, "%.3f", begin + run);
  args_add(a, "--seed", a->seed);
  args_add(a, "--end", a->end);
  if (!outputs) return BUSCA_OK;
  args_add(a, "--no-step-log", "true");
  args_add(a, "--no-warnings", "true");
  if (def->fcd_output) {
    args_add(a, "--fcd-output", def->fcd_output);
    args_add(a, "--fcd-output.params", "personNumber");
  }
  if (def->program && strstr(def->program, "gui")) args_add(a, "--start", "true");
  return BUSCA_OK;
}

static void args_free(sumo_args *a) {
  free(a->routes);
  free(a->adds);
}

static busca_status start_sumo(busca_netsim *n, busca_diag *diag) {
  sumo_args a;
  busca_status st = make_args(&n->def, n->trial, 1, &a, diag);
  if (st == BUSCA_OK) st = busca_sumo_start(n->def.program, a.n, a.v, diag);
  args_free(&a);
  if (st == BUSCA_OK) n->running = 1;
  return st;
}

busca_status busca_netsim_save_config(const busca_netsim_def *def, int32_t trial,
                                      const char *path, busca_diag *diag) {
  sumo_args a;
  busca_status st = make_args(def, trial, 0, &a, diag);
  if (st == BUSCA_OK) {
    char *argv[48];
    int m = 0;
    argv[m++] = "sumo";
    for (int j = 0; j < a.n; ++j) argv[m++] = (char *)a.v[j];
    argv[m++] = "--save-configuration";
    argv[m++] = (char *)path;
    argv[m] = NULL;
    st = busca_spawn_run(argv, diag);
  }
  args_free(&a);
  return st;
}

/* The step length SUMO runs, which must divide 1.65 s. */
static busca_status check_step(busca_netsim *n, busca_diag *diag) {
  busca_status st = busca_sumo_delta_t(&n->dt, diag);
  if (st != BUSCA_OK) return st;
  if (busca_cosim_check_step_length(n->dt, NULL) == BUSCA_OK)
    n->k = (int)lround(BUSCA_STEP_SECONDS / n->dt);
  if (!n->k)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "the scenario's step length %g s does not divide a CA step (1.65 s) "
                          "into whole milliseconds: give --step-length (1.65, 0.825, 0.55, 0.33, "
                          "0.275, 0.165, 0.15, 0.11, ..., 0.05, ...)",
                          n->dt);
  return BUSCA_OK;
}

/* Buses must exist: the named types, or some type of vClass bus; sigma
 * set on every type when asked. */
static busca_status check_types(busca_netsim *n, busca_diag *diag) {
  int count = 0, buses = 0;
  busca_status st = busca_sumo_vtype_count(&count, diag);
  char list[400] = "";
  for (int k = 0; st == BUSCA_OK && k < count; ++k) {
    const char *id = NULL, *vclass = NULL;
    st = busca_sumo_vtype_get(k, &id, &vclass, NULL, diag);
    if (st != BUSCA_OK) break;
    if (!strcmp(vclass, "bus")) buses++;
    if (strncmp(id, "DEFAULT_", 8) != 0 && strlen(list) + strlen(id) + 3 < sizeof list) {
      if (list[0]) strcat(list, ", ");
      strcat(list, id);
    }
    if (!isnan(n->def.sigma)) st = busca_sumo_vtype_set_sigma(id, n->def.sigma, diag);
  }
  for (size_t j = 0; st == BUSCA_OK && j < n->def.n_bus_types; ++j) {
    int found = 0;
    for (int k = 0; k < count && !found; ++k) {
      const char *id = NULL;
      busca_sumo_vtype_get(k, &id, NULL, NULL, NULL);
      found = id && !strcmp(id, n->def.bus_types[j]);
    }
    if (!found)
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "bus type '%s' does not exist in the scenario (its types: %s)",
                            n->def.bus_types[j], list[0] ? list : "none");
  }
  if (st == BUSCA_OK && !n->def.n_bus_types && !n->def.n_lines && buses == 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "no buses: the scenario has no vehicle type of vClass bus (its types: "
                          "%s); name the bus types with --bus-types or the lines with --lines",
                          list[0] ? list : "none");
  return st;
}

static busca_status reference_place(busca_netsim *n, busca_diag *diag) {
  n->ref_place = -1;
  if (!n->def.headway_stop) return BUSCA_OK;
  for (int32_t i = 0; i < n->n_places; ++i)
    if (!strcmp(n->places[i].id, n->def.headway_stop)) n->ref_place = i;
  if (n->ref_place < 0 && n->def.sidewalk == BUSCA_NETSIM_STOPS)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "--headway-stop %s: no such busStop",
                          n->def.headway_stop);
  return BUSCA_OK;
}

static busca_status check_rates(const busca_netsim *n, busca_diag *diag) {
  if (n->def.sidewalk != BUSCA_NETSIM_STOPS) return BUSCA_OK;
  for (size_t j = 0; j < n->def.n_rates; ++j) {
    int found = 0;
    for (int32_t i = 0; i < n->n_places && !found; ++i)
      found = !strcmp(n->places[i].id, n->def.rates[j].place);
    if (!found)
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "arrival rates: no busStop '%s' in the scenario",
                            n->def.rates[j].place);
  }
  return BUSCA_OK;
}

static busca_status setup(busca_netsim *n, busca_diag *diag) {
  busca_status st = start_sumo(n, diag);
  if (st == BUSCA_OK) st = check_step(n, diag);
  if (st == BUSCA_OK) st = read_network(n, diag);
  if (st == BUSCA_OK) st = check_types(n, diag);
  if (st == BUSCA_OK && n->def.sidewalk == BUSCA_NETSIM_STOPS) st = read_bus_stops(n, diag);
  if (st == BUSCA_OK) st = check_rates(n, diag);
  if (st == BUSCA_OK) st = reference_place(n, diag);
  /* CA step 0: SUMO's first step inserts the vehicles of t = begin */
  if (st == BUSCA_OK) st = busca_sumo_step(diag);
  n->substeps = 1;
  n->time = 0;
  if (st == BUSCA_OK) st = read_events(n, diag);
  if (st == BUSCA_OK) st = read_vehicles(n, 0, diag);
  return st;
}

busca_netsim *busca_netsim_create(const busca_netsim_def *def, int32_t trial, busca_diag *diag) {
  if (busca_netsim_def_check(def, diag) != BUSCA_OK) return NULL;
  busca_netsim *n = calloc(1, sizeof *n);
  if (!n) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  n->def = *def;
  n->trial = trial;
  n->a_ms = def->a_dec * BUSCA_CELL_METRES / (BUSCA_STEP_SECONDS * BUSCA_STEP_SECONDS);
  n->t_cap = -1;
  int64_t total = def->transient + def->steps;
  n->acc = busca_obs_acc_create(1, 1, def->transient + 1, total, total + 2, 0, NULL);
  /* the passenger stream: (seed, trial) shifted off the placement stream */
  busca_rng_seed(&n->rng, def->seed ^ 0x5eed5eed5eed5eedull, (uint64_t)trial);
  busca_status st = n->acc ? setup(n, diag)
                           : busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  if (st == BUSCA_OK) {
    double cells[BUSCA_MAX_LANES] = {0};
    for (int l = 0; l < BUSCA_MAX_LANES && l < LANE_INDICES; ++l) cells[l] = n->cells_index[l];
    busca_obs_acc_set_lanes(n->acc, n->lane_indices, cells, n->cells_total);
  }
  if (st != BUSCA_OK) {
    busca_diag keep = diag ? *diag : (busca_diag){0};
    busca_netsim_destroy(n, NULL);
    if (diag) *diag = keep;
    return NULL;
  }
  return n;
}

static void free_ivec(ivec *a) { free(a->v); }

busca_status busca_netsim_destroy(busca_netsim *n, busca_diag *diag) {
  if (!n) return BUSCA_OK;
  busca_status st = n->running ? busca_sumo_close(diag) : BUSCA_OK;
  for (int32_t s = 0; n->lanes && s < n->n_lanes; ++s) {
    lane_rec *l = &n->lanes[s];
    free_ivec(&l->succ);
    free_ivec(&l->next);
    free_ivec(&l->pred);
    free_ivec(&l->places);
    free(l->veh_h);
    free(l->veh_pos);
  }
  for (int e = 0; n->edge_places && e < n->n_edges; ++e) free_ivec(&n->edge_places[e]);
  for (int32_t i = 0; i < n->n_places; ++i) {
    free(n->places[i].id);
    free(n->places[i].lane_id);
    free(n->places[i].q);
  }
  for (int32_t i = 0; i < n->n_buses; ++i) {
    free(n->buses[i].prev_occ);
    free(n->buses[i].sched);
  }
  for (int h = 0; h < n->cap_h; ++h) free(n->route[h]);
  for (int32_t i = 0; i < n->n_line_names; ++i) free(n->line_names[i]);
  void *arrays[] = {n->lanes, n->lane_base, n->lane_count, n->edge_places, n->places, n->order,
                    n->line_names, n->kind, n->state, n->seen, n->bus_of, n->dist, n->dist_prev,
                    n->speed, n->lane, n->lane_prev, n->ri, n->last_normal_lane,
                    n->last_normal_r, n->route, n->n_route, n->active, n->buses, n->rec_waits,
                    n->waits, n->wait_index};
  busca_obs_acc_destroy(n->acc);
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) free(arrays[i]);
  free(n);
  return st;
}

/* ---- results ----------------------------------------------------------------------- */

int64_t busca_netsim_time(const busca_netsim *n) { return n->step; }
double busca_netsim_step_length(const busca_netsim *n) { return n->dt; }

/* The row's headway place (slot): --headway-stop's (lane cells exist only
 * once a bus's route has made them, so it is looked up again), else the
 * first in natural order; -1 if none. */
static int32_t headway_place(const busca_netsim *n) {
  if (n->ref_place >= 0) return n->ref_place;
  if (n->def.headway_stop) {
    for (int32_t i = 0; i < n->n_places; ++i)
      if (!strcmp(n->places[i].id, n->def.headway_stop)) return i;
    return -1;
  }
  if (n->n_places == 0) return -1;
  sort_order((busca_netsim *)n);
  return n->order[0];
}

busca_status busca_netsim_check_served(const busca_netsim *n, busca_diag *diag) {
  if (n->def.headway_stop && headway_place(n) < 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "--headway-stop %s: no such place: with --sidewalk lanes a cell is "
                          "LANE@POS on a lane of a bus route, POS a multiple of 5.5 m (as in "
                          "--stops)",
                          n->def.headway_stop);
  /* lane cells named in the rates (busStops are checked at set-up) */
  for (size_t j = 0; n->def.sidewalk == BUSCA_NETSIM_LANES && j < n->def.n_rates; ++j) {
    int found = 0;
    for (int32_t i = 0; i < n->n_places && !found; ++i)
      found = !strcmp(n->places[i].id, n->def.rates[j].place);
    if (!found)
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "arrival rates: no place '%s': with --sidewalk lanes a cell is "
                            "LANE@POS on a lane of a bus route, POS a multiple of 5.5 m (as in "
                            "--stops)",
                            n->def.rates[j].place);
  }
  if (n->totals.buses_departed == 0 && (n->def.n_bus_types || n->def.n_lines)) {
    /* name the choice: --lines A,B [of --bus-types T] */
    char what[256] = "";
    size_t len = 0;
    for (int pass = 0; pass < 2; ++pass) {
      const char *const *names = pass ? n->def.bus_types : n->def.lines;
      size_t count = pass ? n->def.n_bus_types : n->def.n_lines;
      if (!count) continue;
      len += (size_t)snprintf(what + len, sizeof what - len, "%s%s ",
                              len ? " of " : "", pass ? "--bus-types" : "--lines");
      for (size_t j = 0; j < count && len < sizeof what; ++j)
        len += (size_t)snprintf(what + len, sizeof what - len, "%s%s", j ? "," : "", names[j]);
      if (len >= sizeof what) len = sizeof what - 1;
    }
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "no buses: no vehicle of %s departed in the %.0f s run (%d vehicles "
                          "did)",
                          what, (double)n->step * BUSCA_STEP_SECONDS, busca_sumo_vehicle_count());
  }
  if (n->totals.buses_departed == 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "no buses: none of the scenario's buses departed in the %.0f s run "
                          "(%d vehicles did)",
                          (double)n->step * BUSCA_STEP_SECONDS, busca_sumo_vehicle_count());
  /* with --bus-types / --lines the other buses' stops are expected */
  int chosen = n->def.n_bus_types > 0 || n->def.n_lines > 0;
  for (int32_t k = 0; k < n->n_places && !chosen; ++k) {
    const place *p = &n->places[n->order[k]];
    if (!p->on_route) {
      return busca_diag_set(diag, BUSCA_ERR_INVALID,
                            "busStop %s (lane %s) is on no bus's route: no bus of the %.0f s "
                            "run passed it",
                            p->id, p->lane_id,
                            (double)n->step * BUSCA_STEP_SECONDS);
    }
  }
  return BUSCA_OK;
}

static void headway_stats(const place *p, int64_t *count, double *mean, double *cv) {
  *count = p->headways;
  busca_headway_stats(p->headways, p->hw_sum, p->hw_sq, mean, cv);
}

void busca_netsim_result(const busca_netsim *n, busca_observables *o, int *lanes) {
  busca_obs_acc_result(n->acc, o);
  /* the network's own: vehicles seen in the window, every active bus full,
   * headways at the reference stop */
  o->vehicles = n->vehicles_seen;
  o->buses = n->buses_seen;
  int64_t full = 0;
  for (int32_t i = 0; i < n->n_buses; ++i)
    full += n->buses[i].active && bus_full(n, &n->buses[i]);
  o->full_buses = full;
  o->t_cap = n->t_cap;
  int32_t ref = headway_place(n);
  if (ref >= 0) {
    headway_stats(&n->places[ref], &o->bus_headways, &o->headway_mean, &o->headway_cv);
  } else {
    o->bus_headways = 0;
    o->headway_mean = o->headway_cv = NAN;
  }
  if (lanes) *lanes = n->lane_indices < BUSCA_MAX_LANES ? n->lane_indices : BUSCA_MAX_LANES;
}

void busca_netsim_totals_get(const busca_netsim *n, busca_netsim_totals *out) {
  *out = n->totals;
  out->places = n->n_places;
  out->dwell_mean = n->totals.stop_events ? n->dwell_sum / (double)n->totals.stop_events : NAN;
}

static int cmp_waits(const void *x, const void *y) {
  const wait_rec *a = x, *b = y;
  if (a->place != b->place) return a->place < b->place ? -1 : 1;
  return (a->wait > b->wait) - (a->wait < b->wait);
}

/* Waits sorted by (place, wait), with each place's first index. */
static void sort_waits(busca_netsim *n) {
  if (n->waits_sorted && n->wait_index) return;
  if (n->n_waits) qsort(n->waits, n->n_waits, sizeof *n->waits, cmp_waits);
  free(n->wait_index);
  n->wait_index = malloc(sizeof *n->wait_index * (size_t)(n->n_places + 1));
  if (!n->wait_index) return;
  size_t j = 0;
  for (int32_t p = 0; p <= n->n_places; ++p) {
    while (j < n->n_waits && n->waits[j].place < p) j++;
    n->wait_index[p] = (int64_t)j;
  }
  n->waits_sorted = 1;
}

/* Quantile (type 7) of sorted values w[0..count-1]. */
static double quantile(const wait_rec *w, int64_t count, double q) {
  if (count <= 0) return NAN;
  double h = (double)(count - 1) * q;
  int64_t lo = (int64_t)floor(h);
  int64_t hi = lo + 1 < count ? lo + 1 : lo;
  return w[lo].wait + (h - (double)lo) * (w[hi].wait - w[lo].wait);
}

size_t busca_netsim_place_count(const busca_netsim *n) { return (size_t)n->n_places; }

void busca_netsim_place_get(const busca_netsim *n, size_t i, busca_netsim_place_stats *out) {
  busca_netsim *m = (busca_netsim *)n; /* lazily sorted caches */
  sort_order(m);
  sort_waits(m);
  int32_t pi = n->order[i];
  const place *p = &n->places[pi];
  memset(out, 0, sizeof *out);
  out->id = p->id;
  out->lane = p->lane_id;
  out->pos = p->pos;
  out->alpha = p->alpha;
  out->line = p->line >= 0 ? n->line_names[p->line] : "";
  out->seq = p->seq;
  out->spawned = p->spawned;
  out->boarded = p->boarded;
  out->still_waiting = waiting(n, p);
  out->passed = p->passed;
  int64_t first = n->wait_index ? n->wait_index[pi] : 0;
  int64_t count = n->wait_index ? n->wait_index[pi + 1] - first : 0;
  const wait_rec *w = n->waits + first;
  double sum = 0;
  for (int64_t j = 0; j < count; ++j) sum += w[j].wait;
  out->wait_mean = count ? sum / (double)count : NAN;
  out->wait_median = quantile(w, count, 0.5);
  out->wait_q1 = quantile(w, count, 0.25);
  out->wait_q3 = quantile(w, count, 0.75);
  out->wait_max = count ? w[count - 1].wait : -1;
  out->bus_passings = p->passings;
  headway_stats(p, &out->headways, &out->headway_mean, &out->headway_cv);
  out->stop_events = p->stop_events;
  out->dwell_mean = p->stop_events ? p->dwell_sum / (double)p->stop_events : NAN;
}

/* ---- test views -------------------------------------------------------------------- */

int64_t busca_netsim_place_waiting(const busca_netsim *n, size_t i) {
  sort_order((busca_netsim *)n);
  return waiting(n, &n->places[n->order[i]]);
}

long busca_netsim_place_find(const busca_netsim *n, const char *id) {
  sort_order((busca_netsim *)n);
  for (int32_t k = 0; k < n->n_places; ++k)
    if (!strcmp(n->places[n->order[k]].id, id)) return k;
  return -1;
}

void busca_netsim_place_add_passenger(busca_netsim *n, size_t i) {
  sort_order(n);
  arrive(n, &n->places[n->order[i]], n->step);
}

/* Natural-order index of place index pi. */
static long order_of(const busca_netsim *n, int32_t pi) {
  for (int32_t k = 0; pi >= 0 && k < n->n_places; ++k)
    if (n->order[k] == pi) return k;
  return -1;
}

size_t busca_netsim_bus_count(const busca_netsim *n) { return (size_t)n->n_buses; }

void busca_netsim_bus_get(const busca_netsim *n, size_t i, busca_netsim_bus *out) {
  const bus_rec *b = &n->buses[i];
  sort_order((busca_netsim *)n);
  out->id = busca_sumo_vehicle_id(b->handle);
  out->line = b->line >= 0 ? n->line_names[b->line] : "";
  out->active = b->active;
  out->load = b->load;
  out->phase = b->phase;
  out->target = b->phase == APPROACH ? order_of(n, b->target.place) : -1;
  out->boarded = b->boarded;
  out->passed = b->passed;
  out->stand_time = b->stand_time;
  out->leave_time = b->leave_time;
  out->stand_place = order_of(n, b->stand_place);
  out->speed = n->speed[b->handle];
  out->next_place = -1;
  out->next_gap = NAN;
  for (int j = 0; b->active && j < b->v_len; ++j) {
    const visit *v = &b->vis[(b->v_head + j) % VISITS_MAX];
    if (v->D - n->dist[b->handle] < -AHEAD_EPS) continue;
    out->next_place = order_of(n, v->place);
    out->next_gap = v->D - n->dist[b->handle];
    break;
  }
}
