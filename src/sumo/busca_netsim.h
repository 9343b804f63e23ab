/* busca_netsim.h - the CA's passenger and pickup rules in any SUMO scenario.
 *
 * A netsim runs one realisation of a user's scenario (a .sumocfg, or a
 * network with route and additional files): SUMO moves every vehicle as
 * the scenario says (departures, routes, signals, arrivals at route ends);
 * the controller adds the CA's passengers and makes the scenario's buses
 * pick them up by the ring controller's rules (busca_cosim.h):
 *
 * - Places where passengers wait: the scenario's <busStop>s (a bus front
 *   stops at the stop's end), or with BUSCA_NETSIM_LANES 5.5 m cells along
 *   the lane beside the kerb (the rightmost lane that buses may use) of
 *   every edge a bus route uses, fronts at 0, 5.5, 11, ... m from the
 *   lane's start (a lane joins when the first bus whose route uses it
 *   departs). Places are ordered by id in natural order (busStop ids; cells
 *   "LANE@POS" by lane id, then position), which fixes the random draws.
 * - Arrivals: once per CA step (1.65 s of simulated time), at its start,
 *   one Bernoulli(alpha) draw per place in that order, always drawn (alpha
 *   per place from `rates`, else def.alpha); a success is a passenger only
 *   at a place on the route of a bus that has departed (a busStop no bus
 *   passes stays empty). BUSCA_NETSIM_CELL (the CA's
 *   sidewalk cell, and the only model of lane cells): a place holds at most
 *   one passenger, and none appears while a vehicle stands beside it (its
 *   front within half a cell, 2.75 m, of the place on the place's lane or
 *   the lanes just before or after it). BUSCA_NETSIM_QUEUE (the default at
 *   busStops): an unbounded queue; arrivals regardless of traffic.
 * - Pickup: a bus below capacity claims the nearest place ahead on its
 *   route, within its look-ahead (max(2 vmax, v^2/(2 a_dec) + v dt) of the
 *   bus type's maximum speed, in whole cells), that holds unclaimed
 *   passengers and for which it is the nearest bus (the first bus to come
 *   serves a stop); it stops there if it can brake at most a_dec
 *   (v^2 / (2 a_dec) <= distance), else it passes the place (counted). At
 *   the place it boards one passenger per dwell period of T_wait CA steps:
 *   the cell's one passenger, or the queue head and then whoever waits when
 *   the period ends (also people who came meanwhile) until the queue is
 *   empty or the bus full. A full bus treats places as empty. Passengers do
 *   not alight (as in the CA); a bus's load counts its boardings.
 * - Scheduled <stop>s of the scenario's buses are kept (SUMO makes them);
 *   one at a busStop that is a place counts as a claim that needs no
 *   braking check: the bus boards there as at its own stops, and stays
 *   longer than scheduled when boarding takes longer. With replace_stops
 *   the buses' stops at busStops are removed when they depart.
 *
 * The measurement is the ring controller's over CA steps
 * transient+1 .. transient+steps (busca_observables), generalised: flow and
 * density per lane cell over every lane that passenger cars or buses may
 * use (internal junction lanes included), by lane index for flow_laneK;
 * vehicles and buses count those seen in the window; speeds are means over
 * vehicles and SUMO steps (a vehicle counts in a step it was in the network
 * for from start to end); lane_changes are cars' changes of lane within an
 * edge or onto a lane their previous one does not lead to; the row's
 * headways are those of the reference place (the first place, or
 * headway_stop). Per place: arrivals, boardings, waits, bus passings and
 * headways, dwell events (busca_netsim_place_stats).
 *
 * On the ring that busca_cosim generates, with its kept ring.sumocfg, a
 * netsim with the ring's parameters (LANES for d = 1, CELL at the ring's
 * busStops for d > 1) takes the same decisions in the same order, from
 * the same random streams, and gives the ring controller's row.
 *
 * One SUMO session per process (busca_sumo.h). Nothing is printed. */
#ifndef BUSCA_NETSIM_H
#define BUSCA_NETSIM_H

#include <stddef.h>
#include <stdint.h>

#include "busca_measure.h"
#include "busca_status.h"
#include "busca_sumocfg.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum busca_netsim_sidewalk {
  BUSCA_NETSIM_STOPS = 0, /* the scenario's <busStop>s */
  BUSCA_NETSIM_LANES = 1  /* 5.5 m cells along the bus lanes of bus routes */
} busca_netsim_sidewalk;

typedef enum busca_netsim_waiting {
  BUSCA_NETSIM_QUEUE = 0, /* unbounded queue, one boarding per T_wait */
  BUSCA_NETSIM_CELL = 1   /* the CA's cell: one passenger, blocked beside vehicles */
} busca_netsim_waiting;

/* An arrival probability for one place (per CA step). */
typedef struct busca_netsim_rate {
  const char *place;
  double alpha;
} busca_netsim_rate;

typedef struct busca_netsim_def {
  const busca_sumocfg *scenario; /* the files (their existence checked) */
  const char *config;            /* the .sumocfg SUMO loads (-c), or NULL: -n/-r/-a */
  double step_length;            /* SUMO step, s; 0: the scenario's, or 1.65 s
                                    if it sets none. Must divide 1.65 s into
                                    whole milliseconds */
  double sigma;                  /* NaN: the vTypes' own; else set on every type */
  const char *const *bus_types;  /* buses are vehicles of these types ... */
  size_t n_bus_types;            /* (0: of vClass bus) */
  const char *const *lines;      /* ... and of these lines (0: any line) */
  size_t n_lines;
  int sidewalk;                  /* busca_netsim_sidewalk */
  int waiting;                   /* busca_netsim_waiting (LANES: CELL only) */
  int replace_stops;             /* remove the buses' own stops at busStops */
  int bus_lane_changes;          /* 1: as the scenario; 0: never (mode 0, the CA's) */
  int car_lane_changes;          /* the same for the other vehicles */
  double alpha;                  /* per place and CA step, in [0, 1] */
  const busca_netsim_rate *rates; /* per-place alpha overriding it */
  size_t n_rates;
  int capacity;                  /* passengers per bus; 0 = unlimited */
  int dwell;                     /* T_wait, CA steps per boarding (>= 1) */
  double a_dec;                  /* the most a bus brakes for a stop, cells/step^2 */
  int64_t transient, steps;      /* CA steps */
  uint64_t seed;                 /* streams (seed, trial), as the ring's */
  const char *headway_stop;      /* the row's headway place; NULL: the first */
  const char *fcd_output;        /* SUMO --fcd-output, or NULL */
  const char *program;           /* "sumo" (NULL) or "sumo-gui" (libtraci) */
} busca_netsim_def;

/* alpha 0.01, c unlimited, T_wait 1, a_dec 2, 3000 + 3000 steps, seed 1,
 * STOPS with QUEUE, lane changes as the scenario, sigma NaN. */
busca_netsim_def busca_netsim_def_default(void);

/* Checks the fields that need no SUMO (ranges, combinations). */
busca_status busca_netsim_def_check(const busca_netsim_def *def, busca_diag *diag);

typedef struct busca_netsim busca_netsim;

/* Starts SUMO on the scenario, checks it (buses, stops, types), and runs
 * its first step (CA step 0). trial selects the streams (seed, trial). */
busca_netsim *busca_netsim_create(const busca_netsim_def *def, int32_t trial, busca_diag *diag);

/* Writes the .sumocfg of realisation `trial` (`sumo --save-configuration`:
 * the scenario's options plus this run's seed, end and step length, paths
 * relative to the new file) that plain sumo / sumo-gui run as it stands. */
busca_status busca_netsim_save_config(const busca_netsim_def *def, int32_t trial,
                                      const char *path, busca_diag *diag);

/* One CA step: arrivals, boardings due, then 1.65 s / dt SUMO steps. */
busca_status busca_netsim_step(busca_netsim *n, busca_diag *diag);

/* Closes SUMO (completing its outputs) and frees n; NULL is a no-op. */
busca_status busca_netsim_destroy(busca_netsim *n, busca_diag *diag);

/* CA steps done; the SUMO step length (s). */
int64_t busca_netsim_time(const busca_netsim *n);
double busca_netsim_step_length(const busca_netsim *n);

/* Checks at the end of a run: headway_stop and the rates' places exist
 * (lane cells exist only once a bus route made them), a bus departed, and
 * (unless bus_types or lines choose the buses) every busStop place lies on
 * the route of some bus that departed. */
busca_status busca_netsim_check_served(const busca_netsim *n, busca_diag *diag);

/* The row's observables so far; lanes (may be NULL) receives the number of
 * lane indices the network has (at most BUSCA_MAX_LANES counted). */
void busca_netsim_result(const busca_netsim *n, busca_observables *out, int *lanes);

/* Totals beyond busca_observables, over the window unless noted. */
typedef struct busca_netsim_totals {
  int64_t places;         /* passenger places (at the end) */
  int64_t passed;         /* passengers passed by a bus too fast to stop */
  int64_t stop_events;    /* a bus stood at a place and boarded */
  double dwell_mean;      /* CA steps per stop event, NaN if none */
  int64_t teleports;      /* vehicles that began a teleport (whole run) */
  int64_t collisions;     /* vehicles in collisions (whole run) */
  int64_t buses_departed; /* whole run */
  int64_t buses_arrived;  /* whole run */
  int64_t stops_given;    /* SUMO stops the controller gave (whole run) */
  int64_t stops_refused;  /* ... and SUMO refused (counted as passes) */
  int64_t sumo_steps;     /* SUMO steps, the first included */
} busca_netsim_totals;
void busca_netsim_totals_get(const busca_netsim *n, busca_netsim_totals *out);

/* One place's results over the window. */
typedef struct busca_netsim_place_stats {
  const char *id;       /* busStop id or "LANE@POS" */
  const char *lane;     /* SUMO lane id */
  double pos;           /* where a bus front stops, m on the lane */
  double alpha;         /* arrival probability per CA step */
  const char *line;     /* the first line (natural order) whose buses passed it, "" */
  int64_t seq;          /* its order among the places of that line's route, 0-based; -1 */
  int64_t spawned, boarded, still_waiting, passed;
  double wait_mean, wait_median, wait_q1, wait_q3; /* CA steps, NaN if no boarding */
  int64_t wait_max;     /* -1 if none */
  int64_t bus_passings; /* bus fronts passing the place */
  int64_t headways;     /* intervals between passings */
  double headway_mean, headway_cv; /* CA steps; CV = sd / mean */
  int64_t stop_events;
  double dwell_mean;    /* CA steps standing per stop event */
} busca_netsim_place_stats;

/* Number of places, and place i in natural order (0 <= i < count). The
 * strings stay valid until destroy. */
size_t busca_netsim_place_count(const busca_netsim *n);
void busca_netsim_place_get(const busca_netsim *n, size_t i, busca_netsim_place_stats *out);

/* For tests: waiting passengers at place i (natural order), and the place
 * index of an id (-1 if none); adds a passenger at place i now (stamped
 * with the current CA step; a cell that holds one is left as it is). */
int64_t busca_netsim_place_waiting(const busca_netsim *n, size_t i);
long busca_netsim_place_find(const busca_netsim *n, const char *id);
void busca_netsim_place_add_passenger(busca_netsim *n, size_t i);

/* For tests: one bus as the controller sees it (by departure order). */
typedef struct busca_netsim_bus {
  const char *id;      /* SUMO id */
  const char *line;
  int active;          /* in the network now */
  int load;
  int phase;           /* 0 free, 1 approaching a place, 2 standing there */
  long target;         /* place (natural order) it heads for, -1 */
  int64_t boarded, passed;
  double stand_time, leave_time; /* s, of its last stop event (NaN before) */
  long stand_place;    /* place of its last stop event, -1 */
  double speed;        /* m/s over the last SUMO step (NaN if unknown) */
  long next_place;     /* the first place ahead on its route, -1 */
  double next_gap;     /* m from its front to there, NaN */
} busca_netsim_bus;
size_t busca_netsim_bus_count(const busca_netsim *n);
void busca_netsim_bus_get(const busca_netsim *n, size_t i, busca_netsim_bus *out);

/* Called after set-up (CA step 0) and after every CA step. */
typedef struct busca_netsim_hooks {
  void *user;
  busca_status (*on_step)(void *user, busca_netsim *n, busca_diag *diag);
} busca_netsim_hooks;

#ifdef __cplusplus
}
#endif
#endif
