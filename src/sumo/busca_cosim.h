/* busca_cosim.h - the CA's passenger and pickup rules driving SUMO vehicles.
 *
 * A co-simulation runs one realisation of a scenario in SUMO: the ring of
 * L cells x N lanes (busca_net.h, cell k's front at 5.5 k m), the same n
 * vehicles as the CA (random placement from the CA's stream (seed, trial),
 * or an explicit busca_state), vTypes `car` and `bus` in MODEL.md's units,
 * closed-loop routes refreshed before they run out, no arrivals, no
 * teleports. The controller keeps the CA's sidewalk (one cell per 5.5 m
 * beside lane 0, stops every d cells), spawns passengers once per CA step
 * (1.65 s of simulated time) and gives each bus below capacity a SUMO stop
 * at the nearest waiting passenger ahead that it can reach braking no harder
 * than a_dec (closer ones are passed by); at the stop the passenger boards
 * and the bus stands T_wait CA steps. It measures the CA's observables
 * (busca_observables) over the same window of CA steps, through the same
 * path: one busca_step_record per CA step into a busca_obs_acc.
 *
 * One CA step is step_length_ms / 1650 SUMO steps (the step length must
 * divide 1.65 s into whole milliseconds). Vehicle positions come from SUMO's
 * odometer (position = initial position + distance driven), speeds from its
 * increments over a SUMO step (SUMO's default Euler update moves a vehicle
 * speed x step length per step), so each SUMO step costs one getter per
 * vehicle, plus its lane index when N > 1.
 *
 * Files (network, additional file with vTypes, bus stops, routes and
 * vehicles) are written into the caller's work_dir. Only one co-simulation
 * can exist at a time (one SUMO session per process). Nothing is printed:
 * errors come back as a status and a one-line diag ("vehicle bus3 teleported
 * at t=99.00 s", "unknown car-following model 'Foo': allowed are ...").
 *
 * With pickup = sumo (busca_ptsim.h) the passengers are SUMO's persons and
 * SUMO's buses pick them up at onDemand stops; the ring, the vehicles, the
 * passenger stream and the measurement stay the same. */
#ifndef BUSCA_COSIM_H
#define BUSCA_COSIM_H

#include <stdint.h>

#include "busca_measure.h"
#include "busca_params.h"
#include "busca_run.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most substeps per CA step (1.65 s / 1 ms). */
#define BUSCA_COSIM_MAX_SUBSTEPS 1650

/* The controller's commands to SUMO, as a log (for the overhead benchmark:
 * a plain SUMO run that replays the log drives the same vehicles the same
 * way, without the controller's reads and rules). */
typedef enum busca_cosim_command_kind {
  BUSCA_COSIM_CMD_STOP = 0,     /* set_stop: edge, pos, duration */
  BUSCA_COSIM_CMD_BUS_STOP = 1, /* set_bus_stop "stop<index>", duration */
  BUSCA_COSIM_CMD_CANCEL = 2,   /* cancel_stop */
  BUSCA_COSIM_CMD_ROUTE = 3     /* set_route_id "loop<index>" */
} busca_cosim_command_kind;

typedef struct busca_cosim_command {
  int64_t substep; /* issued after this many SUMO steps (the t = 0 one included) */
  int kind;        /* busca_cosim_command_kind */
  int handle;      /* vehicle */
  int index;       /* edge (STOP), stop number (BUS_STOP), loop edge (ROUTE) */
  double pos, duration;
} busca_cosim_command;

typedef struct busca_cosim_log {
  busca_cosim_command *items;
  size_t count, cap;
} busca_cosim_log;

/* Frees the log's items and empties it. */
void busca_cosim_log_free(busca_cosim_log *log);

typedef struct busca_cosim_def {
  busca_params params;       /* resolved CA parameters (busca_params_resolve) */
  const char *car_following; /* SUMO carFollowModel, "Krauss" by default */
  double step_length;        /* SUMO step, s: 1.65 / k in whole ms (default 1.65) */
  double sigma;              /* SUMO driver imperfection in [0, 1] (default 0.5) */
  const char *work_dir;      /* existing directory for the generated files */
  const char *net_cache;     /* network cache directory (busca_net_cache.h): the ring
                                is built once there and copied into work_dir; NULL
                                (default) runs netconvert into work_dir every time */
  const char *fcd_output;    /* SUMO --fcd-output path, or NULL */
  const char *program;       /* "sumo" (NULL) or "sumo-gui" (libtraci builds) */
  int control;               /* 1: the controller (default); 0: plain SUMO
                                stepping with the same set-up (benchmarks) */
  int edges;                 /* ring edges; 0 = busca_net's automatic count */
  busca_cosim_log *record;   /* controller: append every command issued (or NULL) */
  const busca_cosim_log *replay; /* control = 0: issue these commands (or NULL) */
  int pickup;                /* busca_pickup (busca_ptsim.h): BUSCA_PICKUP_BUSCA, the
                                controller above (default), or BUSCA_PICKUP_SUMO,
                                SUMO's own persons and onDemand stops (d >= 2) */
  int lazy;                  /* 1: read a vehicle only when the rules or the window's
                                rows need it (see below); 0 (default): every vehicle
                                after every SUMO step */
} busca_cosim_def;

/* Lazy reads (def.lazy = 1; used on one lane with pickup = busca, the
 * controller and no FCD output, else ignored). SUMO moves a vehicle at most
 * maxSpeed x step length per SUMO step, so from its last read the
 * controller knows an interval for its position, and reads it only when
 * that interval could matter this SUMO step or the next: a bus with a stop
 * or standing at one; a free bus below capacity with a waiting passenger
 * between it and the next bus within its look-ahead; a bus that could cross
 * ring position 0 (headways); a vehicle due for a route refresh; a vehicle
 * that could stand in a cell where a passenger is drawn; and every vehicle
 * at the two edges of the window. Speeds of the window come from odometers
 * at its edges (their differences telescope), so a row's speeds and flows
 * are the same sums added in another order: they may differ from the
 * per-step path's in the last bits (the other columns are equal). The views
 * (busca_cosim_vehicle_get, the sidewalk, busca_cosim_spacetime_record) and
 * busca_cosim_last_record are not kept per step: busca_cosim_run turns lazy
 * off when it records a space-time diagram. A vehicle moving faster than
 * the bound fails the run (BUSCA_ERR_STATE) rather than giving wrong rows. */
int busca_cosim_lazy(const busca_cosim_def *def);

/* Defaults above, params = busca_params_default() (resolve before use),
 * work_dir NULL (must be set). */
busca_cosim_def busca_cosim_def_default(void);

/* Car-following models accepted (NULL-terminated list, SUMO 1.15 names). */
const char *const *busca_cosim_car_following_models(void);

/* Checks a car-following name: BUSCA_ERR_INVALID "unknown car-following
 * model 'X': allowed are Krauss, IDM, ...". */
busca_status busca_cosim_check_car_following(const char *name, busca_diag *diag);

/* Checks a step length: BUSCA_ERR_RANGE unless 1.65 s / step is a whole
 * number of steps of whole milliseconds (1.65, 0.825, 0.55, 0.33, 0.275,
 * 0.165, 0.15, 0.11, 0.075, 0.066, 0.055, 0.05, ..., 0.001). */
busca_status busca_cosim_check_step_length(double step_length, busca_diag *diag);

/* SUMO's --seed for realisation `trial` of a scenario with seed `seed`
 * (drawn from the stream (seed, trial), a positive int). */
int busca_cosim_sumo_seed(uint64_t seed, int32_t trial);

/* Checks every field (parameters resolved, model, step, sigma, work_dir). */
busca_status busca_cosim_def_check(const busca_cosim_def *def, busca_diag *diag);

typedef struct busca_cosim busca_cosim;

/* Writes the files, starts SUMO, inserts realisation `trial`'s vehicles
 * (random placement, or `initial`) and runs SUMO's first step (t = 0, the
 * initial state, CA step 0); fails naming any vehicle not inserted. */
busca_cosim *busca_cosim_create(const busca_cosim_def *def, int32_t trial,
                                const busca_state *initial, busca_diag *diag);

/* Advances one CA step: passengers spawn, then step_length substeps of SUMO
 * with the bus rules and the checks after each. */
busca_status busca_cosim_step(busca_cosim *c, busca_diag *diag);

/* Closes SUMO (which completes its FCD output) and frees c; NULL is a no-op.
 * Returns SUMO's close status. */
busca_status busca_cosim_destroy(busca_cosim *c, busca_diag *diag);

/* CA steps done so far. */
int64_t busca_cosim_time(const busca_cosim *c);

/* Observables so far (complete after transient + steps): the window's
 * records through busca_obs_acc (busca_observe.h), as the CA's. */
void busca_cosim_result(const busca_cosim *c, busca_observables *out);

/* The record of the last CA step (busca_observe.h: speeds averaged over its
 * substeps, bus crossings at their interpolated times, the state at its
 * end), valid until the next busca_cosim_step; NULL before the first. For
 * time series; NULL with lazy reads (busca_cosim_def.lazy). */
const busca_step_record *busca_cosim_last_record(const busca_cosim *c);

/* Bus phases. */
typedef enum busca_cosim_phase {
  BUSCA_COSIM_FREE = 0,     /* no stop assigned */
  BUSCA_COSIM_APPROACH = 1, /* has a SUMO stop at its target passenger */
  BUSCA_COSIM_DWELL = 2     /* stopped, passenger boarded, standing */
} busca_cosim_phase;

/* One vehicle as the controller sees it after the last SUMO step. */
typedef struct busca_cosim_vehicle {
  int32_t id;          /* the CA's stable id ("car<id>" / "bus<id>" in SUMO) */
  busca_kind kind;
  int lane;            /* SUMO lane index (0 = beside the sidewalk) */
  double pos;          /* ring position of the front, m, in [0, ring) */
  int cell;            /* nearest cell: round(pos / 5.5) mod L */
  double speed;        /* m/s over the last SUMO step */
  /* buses only (0 / -1 / NaN for cars): */
  int load;            /* passengers on board */
  busca_cosim_phase phase;
  int target;          /* passenger cell of the assigned stop, -1 if none */
  int64_t boarded;     /* passengers boarded so far */
  int64_t passed;      /* passengers passed by (too close to stop for) */
  double stop_pos;     /* ring position where it last stood to board, m */
  double stop_time;    /* s, first SUMO step end seen stopped there */
  double leave_time;   /* s, first SUMO step end seen moving again */
} busca_cosim_vehicle;

/* Number of vehicles, and vehicle i (0 <= i < n) into *out. */
int32_t busca_cosim_vehicle_count(const busca_cosim *c);
void busca_cosim_vehicle_get(const busca_cosim *c, int32_t i, busca_cosim_vehicle *out);

/* Sidewalk: appearance CA step of the passenger at each cell, -1 if empty
 * (L entries). */
const int64_t *busca_cosim_sidewalk(const busca_cosim *c);

/* Totals since creation. */
typedef struct busca_cosim_totals {
  int64_t spawned, boarded, passed;
  int64_t stops;          /* SUMO stops given to buses */
  int64_t stops_refused;  /* stops SUMO refused (counted as passed) */
  int64_t route_refreshes;
  int64_t sumo_steps;     /* SUMO steps done, the first (t = 0) included */
  int64_t reads;          /* odometers read after SUMO steps (one getter each) */
} busca_cosim_totals;
void busca_cosim_totals_get(const busca_cosim *c, busca_cosim_totals *out);

/* SUMO's odometer of every vehicle now (out[i], m; NaN if not on the ring),
 * read afresh: lets a benchmark check that two runs drove the same. */
busca_status busca_cosim_odometers(const busca_cosim *c, double *out, busca_diag *diag);

/* Simulated time, s (CA step t ends at 1.65 t). */
double busca_cosim_sim_time(const busca_cosim *c);

/* Records CA step time's state into st if it falls in st's window: a
 * vehicle in its nearest cell and lane, waiting passengers. */
void busca_cosim_spacetime_record(const busca_cosim *c, busca_spacetime *st);

/* pickup = sumo: the SUMO persons' side (busca_ptsim.h), NULL for pickup
 * = busca. */
struct busca_ptsim *busca_cosim_ptsim(busca_cosim *c);

/* Called after set-up (CA step 0) and after every CA step (with lazy
 * reads the views and records are not per step: see busca_cosim_def). */
typedef struct busca_cosim_hooks {
  void *user;
  busca_status (*on_step)(void *user, const busca_cosim *c, busca_diag *diag);
} busca_cosim_hooks;

/* The whole realisation: create, transient + steps CA steps (hooks after
 * each, st recorded when non-NULL: then with per-step reads), result,
 * destroy. */
busca_status busca_cosim_run(const busca_cosim_def *def, int32_t trial,
                             const busca_state *initial, busca_spacetime *st,
                             const busca_cosim_hooks *hooks, busca_observables *out,
                             busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
