/* busca_ptsim.c - pickup = sumo: SUMO's own persons and stops on the ring
 * (see busca_ptsim.h).
 *
 * Coordinates: "unwrapped" cells and edges count on from one lap ahead
 * (cell L + x is cell x of the first lap, edge E + i is edge i), so that
 * every bus's start and everything after it is positive. A bus's stops
 * reach to the start of unwrapped edge horizon[b]: its stops are those
 * ahead of it up to there. It gets route pt<f> on unwrapped edge f =
 * horizon - W, which adds the stops of edges f+W .. f+W+S-1. Per stop, the
 * queue holds the persons added there that SUMO has not yet seen board,
 * in order of arrival. Nothing here prints. */
#define _POSIX_C_SOURCE 200809L

#include "busca_ptsim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "busca_measure.h"
#include "busca_sumo.h"

/* A person of the queues: serial number (its id "p<serial>") and step. */
typedef struct person {
  int64_t serial, appeared;
} person;

typedef struct queue {
  person *items;
  int64_t count, cap;
} queue;

struct busca_ptsim {
  busca_ptsim_def def;
  int cells, edges, stops, w, s; /* L, E, L/d stops, look-ahead W, span S */
  queue *q;                       /* per stop */
  int64_t serial;                 /* persons added */
  int32_t *stop_of;               /* per serial: its stop while waiting, else -1 */
  int64_t stop_of_cap;
  /* buses, by vehicle index (n entries; unused for cars) */
  int32_t n;
  int64_t *cur, *horizon; /* unwrapped edge now, and where its stops end */
  double *next_at;        /* odometer at which the front passes onto cur + 1 */
  int *seen;              /* persons on board at the last read */
  int *persons;           /* read buffer, by handle */
  int *bus_handles;       /* the buses' handles */
  int n_bus;
  int32_t *waits;         /* boardings of the last SUMO step */
  int64_t waits_cap;
  int64_t boarded, refreshes;
  char id[64];
};

const char *busca_pickup_name(int pickup) {
  return pickup == BUSCA_PICKUP_BUSCA ? "busca" : pickup == BUSCA_PICKUP_SUMO ? "sumo" : NULL;
}

busca_status busca_pickup_parse(const char *name, int *pickup, busca_diag *diag) {
  for (int k = BUSCA_PICKUP_BUSCA; k <= BUSCA_PICKUP_SUMO; ++k)
    if (name && !strcmp(name, busca_pickup_name(k))) {
      *pickup = k;
      return BUSCA_OK;
    }
  return busca_diag_set(diag, BUSCA_ERR_INVALID, "unknown pickup '%s': allowed are busca, sumo",
                        name ? name : "(null)");
}

busca_status busca_ptsim_check(int cells, int stop_spacing, int vmax, busca_diag *diag) {
  if (stop_spacing < 2)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "pickup=sumo needs a stop spacing d >= 2: d = %d (a stop at every "
                          "cell) has no SUMO counterpart, whose buses brake on the way to every "
                          "busStop of their route",
                          stop_spacing);
  if (cells < 3 * (vmax + 1))
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "pickup=sumo needs a ring of at least 3 (vmax + 1) = %d cells, not %d",
                          3 * (vmax + 1), cells);
  return BUSCA_OK;
}

int busca_ptsim_edge_count(int cells, int vmax, int edges) {
  if (edges > 0) return edges;
  int e = cells / (vmax + 1);
  if (e > BUSCA_NET_MAX_AUTO_EDGES) e = BUSCA_NET_MAX_AUTO_EDGES;
  return e < 3 ? 3 : e;
}

/* ---- geometry ------------------------------------------------------------- */

/* First cell of unwrapped edge g (>= 0). */
static int64_t edge_cell(const busca_ptsim *pt, int64_t g) {
  return (g / pt->edges) * pt->cells + busca_net_edge_first_cell(pt->def.net, (int)(g % pt->edges));
}

/* Writes the stops whose unwrapped cells lie in (a, b], in order. */
static void write_stops_between(const busca_ptsim *pt, int64_t a, int64_t b, FILE *fp) {
  int64_t d = pt->def.stop_spacing, L = pt->cells;
  for (int64_t lap = a / L; lap * L <= b; ++lap)
    for (int64_t x = 0; x < L; x += d) {
      int64_t c = lap * L + x;
      if (c > a && c <= b)
        fprintf(fp, "    <stop busStop=\"stop%lld\" duration=\"0\" onDemand=\"true\"/>\n",
                (long long)(x / d));
    }
}

/* Unwrapped edge (>= E) on which SUMO puts a front at ring cell x: a front
 * at an edge's start is at the end of the previous edge (busca_cosim). */
static int64_t start_edge(const busca_ptsim *pt, int64_t x) {
  int64_t c = pt->cells + x;
  int64_t g = pt->edges;
  while (edge_cell(pt, g + 1) < c) ++g;
  return g;
}

/* ---- set-up ------------------------------------------------------------------ */

busca_ptsim *busca_ptsim_create(const busca_ptsim_def *def, busca_diag *diag) {
  if (busca_ptsim_check(def->net->cells, def->stop_spacing, def->vmax, diag) != BUSCA_OK)
    return NULL;
  busca_ptsim *pt = calloc(1, sizeof *pt);
  if (!pt) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  pt->def = *def;
  pt->cells = def->net->cells;
  pt->edges = busca_net_edge_count(def->net);
  pt->stops = (pt->cells + def->stop_spacing - 1) / def->stop_spacing;
  /* W - 1 whole edges (>= vmax + 1 cells each) ahead of a bus cover its
   * braking distance at vmax and one step's travel */
  double reach = def->vmax * def->vmax / (2 * (def->a_dec > 0 ? def->a_dec : 1)) + def->vmax;
  pt->w = 2 + (int)ceil(reach / (def->vmax + 1));
  pt->s = pt->edges / 8 > 0 ? pt->edges / 8 : 1;
  pt->q = calloc((size_t)pt->stops, sizeof *pt->q);
  if (!pt->q) {
    busca_ptsim_destroy(pt);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  return pt;
}

void busca_ptsim_destroy(busca_ptsim *pt) {
  if (!pt) return;
  for (int k = 0; pt->q && k < pt->stops; ++k) free(pt->q[k].items);
  void *arrays[] = {pt->q,    pt->cur,     pt->horizon,     pt->next_at,
                    pt->seen, pt->persons, pt->bus_handles, pt->waits, pt->stop_of};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) free(arrays[i]);
  free(pt);
}

void busca_ptsim_write_vtype_attributes(const busca_ptsim *pt, FILE *fp) {
  fprintf(fp, " personCapacity=\"%d\" boardingDuration=\"%.17g\"",
          pt->def.capacity > 0 ? pt->def.capacity : BUSCA_PTSIM_UNLIMITED,
          pt->def.dwell * BUSCA_STEP_SECONDS);
}

void busca_ptsim_write_bus_line(FILE *fp) { fputs(" line=\"" BUSCA_PTSIM_LINE "\"", fp); }

void busca_ptsim_write_routes(const busca_ptsim *pt, FILE *fp) {
  /* on the network's edge "nowhere", joined to nothing: SUMO lets a
   * person alight at any stop on its destination edge, whichever busStop
   * it rides to */
  fputs("  <busStop id=\"" BUSCA_PTSIM_NOWHERE "\" lane=\"nowhere_0\" startPos=\"1\" "
        "endPos=\"5\"/>\n", fp);
  for (int f = 0; f < pt->edges; ++f) {
    fprintf(fp, "  <route id=\"pt%d\" edges=\"", f);
    for (int k = 0; k <= pt->w + pt->s; ++k) fprintf(fp, k ? " e%d" : "e%d", (f + k) % pt->edges);
    fputs("\">\n", fp);
    int64_t g = pt->edges + f;
    write_stops_between(pt, edge_cell(pt, g + pt->w), edge_cell(pt, g + pt->w + pt->s), fp);
    fputs("  </route>\n", fp);
  }
}

void busca_ptsim_write_bus_stops(const busca_ptsim *pt, double s0, FILE *fp) {
  int64_t x = lround(s0 / BUSCA_CELL_METRES) % pt->cells;
  int64_t g = start_edge(pt, x);
  write_stops_between(pt, pt->cells + x, edge_cell(pt, g + pt->w + 1), fp);
}

static void *grow(void *p, int64_t *cap, int64_t need, size_t size) {
  if (need <= *cap) return p;
  int64_t c = *cap ? 2 * *cap : 16;
  while (c < need) c *= 2;
  void *q = realloc(p, (size_t)c * size);
  if (q) *cap = c;
  return q;
}

busca_status busca_ptsim_start(busca_ptsim *pt, const busca_ptsim_buses *buses, busca_diag *diag) {
  size_t n = (size_t)(buses->n ? buses->n : 1);
  pt->n = buses->n;
  pt->cur = calloc(n, sizeof *pt->cur);
  pt->horizon = calloc(n, sizeof *pt->horizon);
  pt->next_at = calloc(n, sizeof *pt->next_at);
  pt->seen = calloc(n, sizeof *pt->seen);
  pt->persons = calloc(n, sizeof *pt->persons);
  pt->bus_handles = calloc(n, sizeof *pt->bus_handles);
  if (!pt->cur || !pt->horizon || !pt->next_at || !pt->seen || !pt->persons || !pt->bus_handles)
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %d buses", (int)buses->n);
  for (int32_t i = 0; i < buses->n; ++i) {
    if (!buses->is_bus[i]) continue;
    if (buses->handles[i] < 0 || buses->handles[i] >= buses->n)
      return busca_diag_set(diag, BUSCA_ERR_STATE, "bus handle %d not in 0..%d",
                            buses->handles[i], (int)buses->n - 1);
    pt->bus_handles[pt->n_bus++] = buses->handles[i];
    int64_t x = lround(buses->s0[i] / BUSCA_CELL_METRES) % pt->cells;
    int64_t g = start_edge(pt, x);
    pt->cur[i] = g;
    pt->horizon[i] = g + pt->w + 1;
    pt->next_at[i] = BUSCA_CELL_METRES * (double)(edge_cell(pt, g + 1) - (pt->cells + x));
  }
  return BUSCA_OK;
}

/* ---- arrivals --------------------------------------------------------------- */

busca_status busca_ptsim_arrive(busca_ptsim *pt, int stop, int64_t t, busca_diag *diag) {
  queue *q = &pt->q[stop];
  person *items = grow(q->items, &q->cap, q->count + 1, sizeof *items);
  if (!items) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for persons");
  q->items = items;
  int32_t *of = grow(pt->stop_of, &pt->stop_of_cap, pt->serial + 1, sizeof *of);
  if (!of) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for persons");
  pt->stop_of = of;
  char stop_id[32];
  snprintf(pt->id, sizeof pt->id, "p%lld", (long long)pt->serial);
  snprintf(stop_id, sizeof stop_id, "stop%d", stop);
  busca_status st =
      busca_sumo_person_add(pt->id, stop_id, BUSCA_PTSIM_LINE, BUSCA_PTSIM_NOWHERE, diag);
  if (st != BUSCA_OK) return st;
  pt->stop_of[pt->serial] = stop;
  q->items[q->count++] = (person){pt->serial++, t};
  return BUSCA_OK;
}

/* ---- after every SUMO step ---------------------------------------------------- */

/* Bus i's count of persons on board grew: the persons on board that were
 * still waiting boarded in CA step t; their waits into pt->waits from
 * index *m on, and they leave their stop's queue. (A stop's own list is no
 * guide: SUMO takes every person it will board off it when the bus
 * arrives, and boards them one boardingDuration apart.) */
static busca_status collect_boarded(busca_ptsim *pt, int handle, int64_t t, int32_t *m,
                                    busca_diag *diag) {
  int n = 0;
  busca_status st = busca_sumo_vehicle_person_ids(handle, 0, NULL, &n, diag);
  if (st != BUSCA_OK) return st;
  const char **ids = malloc(sizeof *ids * (size_t)(n ? n : 1));
  if (!ids) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  st = busca_sumo_vehicle_person_ids(handle, n, ids, &n, diag);
  for (int i = 0; st == BUSCA_OK && i < n; ++i) {
    int64_t serial = ids[i][0] == 'p' ? strtoll(ids[i] + 1, NULL, 10) : -1;
    if (serial < 0 || serial >= pt->serial || pt->stop_of[serial] < 0) continue;
    int32_t *w = grow(pt->waits, &pt->waits_cap, *m + 1, sizeof *w);
    if (!w) {
      st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
      break;
    }
    pt->waits = w;
    queue *q = &pt->q[pt->stop_of[serial]];
    int64_t kept = 0;
    for (int64_t j = 0; j < q->count; ++j) {
      person p = q->items[j];
      if (p.serial == serial) pt->waits[(*m)++] = (int32_t)(t - p.appeared);
      else q->items[kept++] = p;
    }
    q->count = kept;
    pt->stop_of[serial] = -1;
    pt->boarded++;
  }
  free(ids);
  return st;
}

static busca_status refresh(busca_ptsim *pt, const busca_ptsim_buses *b, int32_t i,
                            busca_diag *diag) {
  while (b->dist[i] > pt->next_at[i] + 1e-9) {
    pt->cur[i]++;
    pt->next_at[i] += busca_net_edge_length(pt->def.net, (int)(pt->cur[i] % pt->edges));
  }
  int64_t ahead = pt->horizon[i] - pt->cur[i];
  if (ahead > pt->w) return BUSCA_OK;
  int e = -1, f = (int)(pt->cur[i] % pt->edges);
  busca_status st = busca_sumo_vehicle_road(b->handles[i], &e, diag);
  if (st != BUSCA_OK) return st;
  if (ahead < pt->w || e != f)
    return busca_diag_set(diag, BUSCA_ERR_STATE,
                          "bus handle %d is on edge e%d, not e%d, where its onDemand stops "
                          "were to be renewed (is every edge at least vmax + 1 cells long?)",
                          b->handles[i], e, f);
  char route[32];
  snprintf(route, sizeof route, "pt%d", f);
  st = busca_sumo_vehicle_set_route_id(b->handles[i], route, diag);
  if (st != BUSCA_OK) return st;
  pt->horizon[i] += pt->s;
  pt->refreshes++;
  return BUSCA_OK;
}

busca_status busca_ptsim_substep(busca_ptsim *pt, const busca_ptsim_buses *b, int64_t t,
                                 const int32_t **waits, int32_t *boarded, busca_diag *diag) {
  *boarded = 0;
  *waits = pt->waits;
  int32_t m = 0;
  busca_status st =
      busca_sumo_read_person_number(pt->n_bus, pt->bus_handles, pt->persons, diag);
  for (int32_t i = 0; i < b->n && st == BUSCA_OK; ++i) {
    if (!b->is_bus[i]) continue;
    int now = pt->persons[b->handles[i]];
    if (now > pt->seen[i]) {
      st = collect_boarded(pt, b->handles[i], t, &m, diag);
      pt->seen[i] = now;
      b->load[i] = now;
    }
    if (st == BUSCA_OK) st = refresh(pt, b, i, diag);
  }
  *waits = pt->waits;
  *boarded = m;
  return st;
}

/* ---- views --------------------------------------------------------------------- */

int64_t busca_ptsim_waiting(const busca_ptsim *pt) {
  int64_t n = 0;
  for (int k = 0; k < pt->stops; ++k) n += pt->q[k].count;
  return n;
}

int64_t busca_ptsim_stop_waiting(const busca_ptsim *pt, int stop) {
  return stop >= 0 && stop < pt->stops ? pt->q[stop].count : 0;
}

int64_t busca_ptsim_stop_appeared(const busca_ptsim *pt, int stop, int64_t i) {
  if (stop < 0 || stop >= pt->stops || i < 0 || i >= pt->q[stop].count) return -1;
  return pt->q[stop].items[i].appeared;
}

void busca_ptsim_totals_get(const busca_ptsim *pt, busca_ptsim_totals *out) {
  out->persons = pt->serial;
  out->boarded = pt->boarded;
  out->refreshes = pt->refreshes;
}
