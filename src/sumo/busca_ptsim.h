/* busca_ptsim.h - pickup = sumo: the CA's designated-stop problem in SUMO's
 * own public transport (persons, busStops, onDemand stops, personCapacity,
 * boardingDuration), on the ring of busca_cosim.
 *
 * busca_cosim runs it when its def says pickup = BUSCA_PICKUP_SUMO: the
 * ring, the vehicles, their motion and the measurement are the
 * co-simulation's; what busca_cosim's controller does for pickup = busca
 * (claims, SUMO stops at passengers, boardings) SUMO does itself here:
 *
 * - Stops: a <busStop id="stop<k>"> one cell long ending at cell k d, for
 *   k = 0 .. L/d - 1 (the busStops the ring has for d > 1; d = 1 is refused:
 *   a busStop at every cell has no SUMO counterpart, see the README).
 * - Arrivals: at the start of CA step t, the co-simulation's passenger
 *   stream draws Bernoulli(alpha) per stop (the same draws as pickup =
 *   busca); each success is a SUMO person added at that stop now (SUMO
 *   inserts it in the step's first SUMO step), stamped t, waiting for line
 *   "bus" and riding to the busStop "nowhere" on the network's edge
 *   "nowhere", joined to nothing (busca_net_def.nowhere): as in the CA,
 *   nobody alights (SUMO lets a person alight at any stop on its
 *   destination edge, whichever busStop it rides to). Arrivals do not depend on the traffic, and a
 *   stop holds a queue (SUMO's persons), not one passenger.
 * - Buses: vType bus with personCapacity c (unlimited: 10^9) and
 *   boardingDuration T_wait x 1.65 s; line "bus"; an onDemand stop of
 *   duration 0 at every busStop on every lap. SUMO 1.15 cannot make a stop
 *   onDemand at run time (setStopParameter refuses "onDemand"), and loop
 *   routes that repeat their stops for the whole run cost memory (100 buses x
 *   60 laps of 50 stops: 514 MB, 6.3 s to load), so the stops come with short
 *   routes "pt<f>" from edge f whose stops are those on edges f+W .. f+W+S-1
 *   (setRouteID adds a route's stops and keeps those a vehicle has): a bus
 *   on edge f gets pt<f> when its stops reach only to the start of edge
 *   f+W. Every edge is at least vmax+1 cells long (the ring's automatic edge
 *   count is lowered for it), so a bus is seen on every edge it passes.
 * - Boardings: SUMO's. After every SUMO step the controller reads each
 *   bus's person number; where it grew, the persons gone from that stop's
 *   queue boarded in this CA step: wait = t - appearance step (CA steps).
 *
 * Nothing is printed. One SUMO session per process (busca_sumo.h). */
#ifndef BUSCA_PTSIM_H
#define BUSCA_PTSIM_H

#include <stdint.h>
#include <stdio.h>

#include "busca_net.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Who picks passengers up: the value of the `pickup` parameter. */
typedef enum busca_pickup {
  BUSCA_PICKUP_BUSCA = 0, /* busca's controller, the CA's rules (default) */
  BUSCA_PICKUP_SUMO = 1   /* SUMO's own persons and onDemand stops */
} busca_pickup;

/* "busca" / "sumo"; NULL for another value. */
const char *busca_pickup_name(int pickup);

/* Parses "busca" or "sumo": BUSCA_ERR_INVALID "unknown pickup 'X': allowed
 * are busca, sumo". */
busca_status busca_pickup_parse(const char *name, int *pickup, busca_diag *diag);

/* The line of the buses and the persons' ride, and the busStop where the
 * rides end (no bus stops there). */
#define BUSCA_PTSIM_LINE "bus"
#define BUSCA_PTSIM_NOWHERE "nowhere"
/* personCapacity written for an unlimited capacity (c = 0). */
#define BUSCA_PTSIM_UNLIMITED 1000000000

/* Checks that pickup = sumo can run a ring: d >= 2 ("pickup=sumo needs a
 * stop spacing d >= 2: d = 1 ..."), L >= 3 (vmax + 1). */
busca_status busca_ptsim_check(int cells, int stop_spacing, int vmax, busca_diag *diag);

/* Ring edge count for pickup = sumo: `edges` if set (> 0), else the
 * automatic count lowered so that every edge has at least vmax + 1 cells. */
int busca_ptsim_edge_count(int cells, int vmax, int edges);

/* What the controller needs of the ring and the run. */
typedef struct busca_ptsim_def {
  const busca_net_def *net; /* the ring (cells, lanes, edges) */
  int stop_spacing;         /* d >= 2 */
  int vmax;                 /* cells per step */
  double a_dec;             /* the buses' decel, cells/step^2 (the route look-ahead) */
  int capacity;             /* c, 0 = unlimited */
  int dwell;                /* T_wait, CA steps per boarding */
  int64_t total_steps;      /* transient + steps (the wait histogram's reach) */
} busca_ptsim_def;

typedef struct busca_ptsim busca_ptsim;

/* The buses of the co-simulation, by vehicle index. */
typedef struct busca_ptsim_buses {
  int32_t n;               /* vehicles */
  const uint8_t *is_bus;   /* 1 for a bus */
  const int *handles;      /* SUMO handles */
  const double *s0;        /* start ring position of the front, m */
  const double *dist;      /* odometer, m (SUMO's getDistance) */
  int *load;               /* persons on board: written after every SUMO step */
} busca_ptsim_buses;

/* State for one realisation; NULL and diag on failure. */
busca_ptsim *busca_ptsim_create(const busca_ptsim_def *def, busca_diag *diag);
void busca_ptsim_destroy(busca_ptsim *pt);

/* The bus vType's extra attributes (personCapacity, boardingDuration). */
void busca_ptsim_write_vtype_attributes(const busca_ptsim *pt, FILE *fp);
/* The busStop "nowhere" and the routes pt<f> (inside <additional>). */
void busca_ptsim_write_routes(const busca_ptsim *pt, FILE *fp);
/* A bus's line attribute (` line="bus"`). */
void busca_ptsim_write_bus_line(FILE *fp);
/* The <stop> children of a bus starting with its front at ring position
 * s0: every stop ahead up to the first refresh's. */
void busca_ptsim_write_bus_stops(const busca_ptsim *pt, double s0, FILE *fp);

/* A person arrives at stop k (0 .. L/d - 1) now, stamped CA step t. */
busca_status busca_ptsim_arrive(busca_ptsim *pt, int stop, int64_t t, busca_diag *diag);

/* Sets up the buses' refresh state (after SUMO's first step). */
busca_status busca_ptsim_start(busca_ptsim *pt, const busca_ptsim_buses *buses, busca_diag *diag);

/* After a SUMO step of CA step t: loads and boardings (their waits, CA
 * steps, in (*waits)[0 .. *boarded - 1], owned by pt until the next call),
 * and route refreshes. */
busca_status busca_ptsim_substep(busca_ptsim *pt, const busca_ptsim_buses *buses, int64_t t,
                                 const int32_t **waits, int32_t *boarded, busca_diag *diag);

/* Persons waiting at stops now (censored at the end of a run). */
int64_t busca_ptsim_waiting(const busca_ptsim *pt);
/* Waiting at stop k; the appearance step of the i-th of them (queue
 * order, -1 if none). For tests and the space-time diagram. */
int64_t busca_ptsim_stop_waiting(const busca_ptsim *pt, int stop);
int64_t busca_ptsim_stop_appeared(const busca_ptsim *pt, int stop, int64_t i);
/* Totals: persons added, boarded, route refreshes given. */
typedef struct busca_ptsim_totals {
  int64_t persons, boarded, refreshes;
} busca_ptsim_totals;
void busca_ptsim_totals_get(const busca_ptsim *pt, busca_ptsim_totals *out);

#ifdef __cplusplus
}
#endif
#endif
