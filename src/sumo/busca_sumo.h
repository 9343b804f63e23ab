/* busca_sumo.h - C interface to SUMO (libsumo in-process, or libtraci).
 *
 * The same API is built twice: busca_sumo_bridge runs SUMO inside the process
 * (libsumo); busca_sumo_bridge_traci drives a sumo / sumo-gui child over a
 * socket (libtraci), for live viewing. Only one SUMO session can exist per
 * process (a libsumo limit, enforced here for both); after busca_sumo_close a
 * new session may be started. Every call returns a busca_status; on failure
 * it fills the optional caller diag and keeps the message for
 * busca_sumo_last_error(). No C++ exception crosses this interface, nothing
 * aborts. Not thread-safe: call from one thread.
 *
 * Vehicles are addressed by integer handles 0..n-1, registered once (by
 * busca_sumo_vehicle_add or busca_sumo_vehicle_register); edges by their index
 * in the list given to busca_sumo_edges_register. The bulk read fills caller
 * arrays indexed by handle. */
#ifndef BUSCA_SUMO_H
#define BUSCA_SUMO_H

#include <stddef.h>

#include "busca_status.h"

#ifdef __cplusplus
#define BUSCA_SUMO_NOEXCEPT noexcept /* the C++ definitions never throw */
extern "C" {
#else
#define BUSCA_SUMO_NOEXCEPT
#endif

/* Stop flags for busca_sumo_vehicle_set_stop (SUMO's STOP_* bits). */
#define BUSCA_SUMO_STOP_DEFAULT 0
#define BUSCA_SUMO_STOP_PARKING 1
/* Stop-state bit meaning "currently stopped" (Vehicle::getStopState). */
#define BUSCA_SUMO_STOPSTATE_STOPPED 1

/* How busca_sumo_read gets vehicle variables. */
typedef enum busca_sumo_read_mode {
  BUSCA_SUMO_READ_GETTERS,      /* one getter per value over cached ids */
  BUSCA_SUMO_READ_SUBSCRIPTIONS /* SUMO variable subscriptions */
} busca_sumo_read_mode;

/* A vehicle type copied from a base type; negative numbers and NULL strings
 * keep the base type's value. */
typedef struct busca_sumo_vtype {
  const char *id;
  const char *base;                     /* type to copy; NULL = "DEFAULT_VEHTYPE" */
  double length, min_gap;               /* m */
  double max_speed;                     /* m/s */
  double accel, decel, emergency_decel; /* m/s^2 */
  double tau;                           /* s; keep >= step length */
  double sigma;                         /* driver imperfection, 0..1 */
  double speed_factor;                  /* SUMO's default type draws it per vehicle */
  double speed_dev;                     /* 0 makes every vehicle use speed_factor */
  const char *vclass;                   /* "passenger", "bus", ... */
  const char *car_follow_model;         /* must be NULL: see busca_sumo_vtype_add */
  int color_rgb;                        /* 0xRRGGBB for sumo-gui; -1 keeps */
} busca_sumo_vtype;

/* A vehicle to insert; negative depart values select SUMO's defaults. */
typedef struct busca_sumo_vehicle {
  const char *id;
  const char *route;
  const char *type;    /* NULL = "DEFAULT_VEHTYPE" */
  int depart_lane;     /* lane index; < 0: "first" */
  double depart_pos;   /* m on the route's first edge; < 0: "base" */
  double depart_speed; /* m/s; < 0: 0 */
  double depart;       /* s; < 0: now */
} busca_sumo_vehicle;

/* Caller arrays for busca_sumo_read, each of busca_sumo_vehicle_count()
 * entries, indexed by handle; NULL arrays are not read. A vehicle that is not
 * on a registered edge (not inserted yet, teleporting, removed) gets edge -1,
 * lane -1 and NaN position; speed and distance are NaN if it is unknown. */
typedef struct busca_sumo_state {
  int *edge;        /* index in the registered edge list */
  int *lane;        /* lane index, 0 = rightmost */
  double *pos;      /* position of the front on the lane, m */
  double *speed;    /* m/s */
  double *distance; /* odometer since insertion, m (Vehicle::getDistance) */
} busca_sumo_state;

/* Simulation-wide counters for the last step. */
typedef struct busca_sumo_counters {
  int teleports_starting; /* vehicles that started a teleport */
  int colliding;          /* vehicles involved in collisions */
  int in_network;         /* vehicles in the network (Vehicle::getIDCount) */
  int arrived;            /* vehicles that arrived */
} busca_sumo_counters;

/* ---- session ---------------------------------------------------------- */

/* "libsumo" or "libtraci": the backend this library was built for. */
const char *busca_sumo_backend(void) BUSCA_SUMO_NOEXCEPT;

/* Starts SUMO with the options argv[0..argc-1], e.g. {"-n", "ring.net.xml",
 * "--step-length", "1.65"}; program NULL means "sumo" ("sumo-gui" works with
 * libtraci only: libsumo gives BUSCA_ERR_UNSUPPORTED). Fails if a session is
 * running. SUMO's "Error:" lines go into the message: libsumo redirects fd 2
 * during start (and passes SUMO's output on to stderr if the start succeeds),
 * libtraci reads the child's --error-log. The libtraci child inherits stdout
 * and stderr, and runs with --remote-port on a free loopback port. */
busca_status busca_sumo_start(const char *program, int argc, const char *const *argv,
                              busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Advances the simulation by one step. */
busca_status busca_sumo_step(busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Ends the session and forgets handles and edges; a no-op if none runs. */
busca_status busca_sumo_close(busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Non-zero while a session is running. */
int busca_sumo_running(void) BUSCA_SUMO_NOEXCEPT;

/* Current simulation time in seconds. */
busca_status busca_sumo_time(double *time, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Options appended to the command line of every later busca_sumo_start
 * (replacing any earlier list; argc 0 clears it), e.g. {"--quit-on-end",
 * "true"} for sumo-gui. With libtraci, a sumo-gui started without
 * --quit-on-end stays open after the run: busca_sumo_close then waits until
 * the user closes its window. */
busca_status busca_sumo_set_extra_options(int argc, const char *const *argv,
                                          busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Message of the most recent failed call ("" if none failed yet). */
const char *busca_sumo_last_error(void) BUSCA_SUMO_NOEXCEPT;

/* ---- network ---------------------------------------------------------- */

/* Registers the edge list used for edge indices (replaces any earlier one);
 * every id must exist in the network. */
busca_status busca_sumo_edges_register(int n, const char *const *edge_ids,
                                       busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Number of registered edges. */
int busca_sumo_edge_count(void) BUSCA_SUMO_NOEXCEPT;

/* Number of lanes of an edge. */
busca_status busca_sumo_edge_lane_count(const char *edge_id, int *lanes,
                                        busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Length (m) of a lane and whether vClass "bus" may use it (either may be
 * NULL). */
busca_status busca_sumo_lane_info(const char *lane_id, double *length, int *bus_allowed,
                                  busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Whether vehicles of class vclass ("passenger", "bus", ...) may use the
 * lane. */
busca_status busca_sumo_lane_allows(const char *lane_id, const char *vclass, int *allowed,
                                    busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Vehicles on a lane and their mean speed (m/s) in the last step. */
busca_status busca_sumo_lane_stats(const char *lane_id, int *vehicles, double *mean_speed,
                                   busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* ---- setup ------------------------------------------------------------ */

/* Adds a route from an edge id list. */
busca_status busca_sumo_route_add(const char *route_id, int n, const char *const *edge_ids,
                                  busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* All numbers negative, strings NULL, color -1: a plain copy of the base. */
busca_sumo_vtype busca_sumo_vtype_default(void) BUSCA_SUMO_NOEXCEPT;

/* Adds a type by VehicleType::copy and setters. SUMO 1.15 cannot change a
 * type's car-following model at run time: a non-empty car_follow_model gives
 * BUSCA_ERR_UNSUPPORTED; define such types in an additional file (-a). */
busca_status busca_sumo_vtype_add(const busca_sumo_vtype *type,
                                  busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Vehicle with id, route and type NULL, and all depart values negative. */
busca_sumo_vehicle busca_sumo_vehicle_default(void) BUSCA_SUMO_NOEXCEPT;

/* Adds a vehicle (inserted at the next step) and registers it: *handle may be
 * NULL. */
busca_status busca_sumo_vehicle_add(const busca_sumo_vehicle *vehicle, int *handle,
                                    busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Registers an existing vehicle id (e.g. from a route file); returns the
 * existing handle if already registered. */
busca_status busca_sumo_vehicle_register(const char *vehicle_id, int *handle,
                                         busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Number of registered vehicles (handles are 0..count-1). */
int busca_sumo_vehicle_count(void) BUSCA_SUMO_NOEXCEPT;

/* Id of a registered vehicle, or NULL for a bad handle; valid until the next
 * registration or close. */
const char *busca_sumo_vehicle_id(int handle) BUSCA_SUMO_NOEXCEPT;

/* ---- per step --------------------------------------------------------- */

/* Vehicles still waiting for insertion (Simulation::getPendingVehicles);
 * after the first step a non-zero count means insertions failed. */
busca_status busca_sumo_pending_count(int *pending, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Reads every registered vehicle into the non-NULL arrays of *out; *missing
 * (may be NULL) receives how many were not on a registered edge. */
busca_status busca_sumo_read(const busca_sumo_state *out, int *missing,
                             busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Reads only the vehicles handles[0..n-1]: distance[h] (odometer, m) and
 * lane[h] (lane index) for each listed handle h, into arrays indexed by
 * handle (either may be NULL). A vehicle not in the simulation gets NaN and
 * -1; *missing (may be NULL) counts them. Cheaper than busca_sumo_read when
 * positions can be kept from the odometer: no edge lookup. In getter mode
 * one getter per value; in subscription mode (libtraci's default) the
 * values come from subscriptions, delivered with each step's answer (a
 * vehicle is read with getters in the call that subscribes it). */
busca_status busca_sumo_read_subset(int n, const int *handles, double *distance, int *lane,
                                    int *missing, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Lane index of the vehicles handles[0..n-1] into lane[h], as
 * busca_sumo_read_subset reads it, for vehicles that are on registered
 * edges (all of them on a ring without internal lanes): in getter mode from
 * each registered lane's vehicle list (Lane::getLastStepVehicleIDs: one call
 * per lane instead of one per vehicle), in subscription mode as
 * busca_sumo_read_subset. A listed vehicle on no registered lane gets -1;
 * *missing (may be NULL) counts them. */
busca_status busca_sumo_read_lanes(int n, const int *handles, int *lane, int *missing,
                                   busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* busca_sumo_read_lanes for every registered vehicle (lane[h] for handles
 * 0..busca_sumo_vehicle_count()-1) of a simulation that runs registered
 * vehicles only (the ring). In getter mode from the vehicle lists of lanes
 * 1, 2, ... of every registered edge and the vehicle count of each lane 0
 * (one call per lane; the vehicles of lane 0, most of them on a ring with
 * buses, are not listed), the unlisted vehicles in lane 0; when the counts
 * do not add up to the registered vehicles, or a listed vehicle is not
 * registered, exactly as busca_sumo_read_lanes. In subscription mode as
 * busca_sumo_read_lanes. */
busca_status busca_sumo_read_lanes_fleet(int *lane, int *missing,
                                         busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Selects how busca_sumo_read gets values, a busca_sumo_read_mode (default:
 * getters for libsumo, subscriptions for libtraci). */
busca_status busca_sumo_set_read_mode(int mode, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Simulation-wide counters of the last step. */
busca_status busca_sumo_counters_read(busca_sumo_counters *out,
                                      busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The same without in_network (set to -1): in libsumo the vehicle count
 * copies every vehicle id, so per-step checks should count missing vehicles
 * in their reads instead. */
busca_status busca_sumo_counters_read_events(busca_sumo_counters *out,
                                             busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Ids of the vehicles involved in collisions in the last step
 * (Simulation::getCollidingVehiclesIDList), as "car3, bus7" in buf (cut
 * with "..." when it does not fit), and their number in *count (may be
 * NULL). */
busca_status busca_sumo_colliding_ids(char *buf, size_t size, int *count,
                                      busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* ---- one vehicle ------------------------------------------------------ */

/* Adds a stop with the front at pos (m) on registered edge `edge`, lane
 * `lane`, for duration s (>= 0), flags BUSCA_SUMO_STOP_*. Setting a stop
 * the vehicle already has (same place) changes its duration instead; while
 * the vehicle stands there SUMO counts the new duration from now (see
 * busca_sumo_vehicle_extend_stop). */
busca_status busca_sumo_vehicle_set_stop(int handle, int edge, double pos, int lane,
                                         double duration, int flags,
                                         busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Adds a stop at the additional file's <busStop id="stop_id"> for
 * duration s (>= 0): the vehicle stops with its front at the stop's end.
 * As above, setting it again changes the duration of that stop. */
busca_status busca_sumo_vehicle_set_bus_stop(int handle, const char *stop_id, double duration,
                                             busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Cancels the next stop: resumes if stopped there, else removes it (a no-op
 * if the vehicle has no stop). */
busca_status busca_sumo_vehicle_cancel_stop(int handle, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Resumes a vehicle that is stopped (an error if it is not). */
busca_status busca_sumo_vehicle_resume(int handle, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* SUMO's stop-state bits (BUSCA_SUMO_STOPSTATE_STOPPED, ...). */
busca_status busca_sumo_vehicle_stop_state(int handle, int *state,
                                           busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* *stopped = 1 if the vehicle is currently stopped, else 0. */
busca_status busca_sumo_vehicle_is_stopped(int handle, int *stopped,
                                           busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Sets the speed (m/s) the vehicle follows; negative gives control back. */
busca_status busca_sumo_vehicle_set_speed(int handle, double speed,
                                          busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Sets a generic parameter of the vehicle (SUMO's Vehicle::setParameter);
 * SUMO's --fcd-output.params KEY writes it as attribute KEY of the
 * vehicle's FCD records. */
busca_status busca_sumo_vehicle_set_parameter(int handle, const char *key, const char *value,
                                              busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Sets SUMO's speed-mode bits (safety checks honoured by set_speed). */
busca_status busca_sumo_vehicle_set_speed_mode(int handle, int mode,
                                               busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Sets SUMO's lane-change-mode bits (0 forbids own lane changes). */
busca_status busca_sumo_vehicle_set_lane_change_mode(int handle, int mode,
                                                     busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Replaces the whole route by a route id whose first edge is the current one;
 * the route index becomes 0. Use it to refresh loops: add one route per start
 * edge once (e.g. "loop<i>", some laps from edge i) and reuse them. */
busca_status busca_sumo_vehicle_set_route_id(int handle, const char *route_id,
                                             busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Replaces the rest of the route by an edge list starting with the current
 * edge. SUMO keeps the edges already passed (index unchanged): the route grows
 * with each call, so prefer set_route_id for periodic refreshes. */
busca_status busca_sumo_vehicle_set_route(int handle, int n, const char *const *edge_ids,
                                          busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Registered index of the vehicle's current edge, -1 if none. */
busca_status busca_sumo_vehicle_road(int handle, int *edge, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Index of the current edge within the vehicle's route. */
busca_status busca_sumo_vehicle_route_index(int handle, int *index,
                                            busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Drawn position (m) and angle (degrees, 0 = north, clockwise); outputs may
 * be NULL. */
busca_status busca_sumo_vehicle_xy(int handle, double *x, double *y, double *angle,
                                   busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* ---- any scenario: network, stops, types, events ------------------------
 * For controllers of a user's scenario (busca_netsim): edges, lanes and
 * vehicles are addressed by the same integer indices as above. Strings
 * returned as const char * stay valid until busca_sumo_close. */

/* Registers every edge of the network (internal junction edges ":..."
 * included) in SUMO's list order, replacing any earlier list. */
busca_status busca_sumo_edges_register_all(busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Id of registered edge e, or NULL. */
const char *busca_sumo_edge_id(int edge) BUSCA_SUMO_NOEXCEPT;

/* Registered index of an edge id, -1 if unknown. */
int busca_sumo_edge_find(const char *edge_id) BUSCA_SUMO_NOEXCEPT;

/* Lanes that lane (edge, lane) leads to, at most cap: the lane after the
 * junction (to_edge, to_lane) and the internal lane on the way (via_edge,
 * via_lane; -1 when the connection has none). Arrays may be NULL when cap
 * is 0 (then *n is the count). */
busca_status busca_sumo_lane_links(int edge, int lane, int cap, int *to_edge, int *to_lane,
                                   int *via_edge, int *via_lane, int *n,
                                   busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Vehicles on lane (edge, lane) in the last step, at most cap: their
 * handles (-1 for a vehicle never registered) and positions of the front
 * on the lane (m); *n is the number on the lane. */
busca_status busca_sumo_lane_vehicles(int edge, int lane, int cap, int *handles, double *pos,
                                      int *n, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The step length of the running simulation, s. */
busca_status busca_sumo_delta_t(double *dt, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The scenario's <busStop>s: their number, then each one's id, registered
 * edge, lane index and extent (m). */
busca_status busca_sumo_bus_stop_count(int *n, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;
busca_status busca_sumo_bus_stop_get(int k, const char **id, int *edge, int *lane,
                                     double *start_pos, double *end_pos,
                                     busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The vehicle types loaded so far: their number, then each one's id,
 * vClass and maximum speed (m/s). */
busca_status busca_sumo_vtype_count(int *n, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;
busca_status busca_sumo_vtype_get(int k, const char **id, const char **vclass,
                                  double *max_speed, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Sets a type's driver imperfection (sigma, 0..1). */
busca_status busca_sumo_vtype_set_sigma(const char *type_id, double sigma,
                                        busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* What happened in the last step. Departed vehicles are registered by
 * this call (handles in SUMO's insertion order); the other lists hold
 * registered handles only. The arrays stay valid until the next call. */
typedef struct busca_sumo_events {
  int departed_count;
  const int *departed;
  int arrived_count;
  const int *arrived;
  int teleport_start_count; /* vehicles that began a teleport */
  const int *teleport_start;
  int teleport_end_count; /* vehicles that came back */
  const int *teleport_end;
  int colliding; /* vehicles in collisions */
} busca_sumo_events;
busca_status busca_sumo_events_read(busca_sumo_events *out, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* A registered vehicle's type id, vClass, line ("" if none) and maximum
 * speed (m/s); any output may be NULL. Strings stay valid until close. */
busca_status busca_sumo_vehicle_info(int handle, const char **type_id, const char **vclass,
                                     const char **line, double *max_speed,
                                     busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The vehicle's route as registered edge indices (at most cap; *n is its
 * length) and its current index in it. */
busca_status busca_sumo_vehicle_route_edges(int handle, int cap, int *edges, int *n,
                                            busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Route indices (Vehicle::getRouteIndex; on a junction's internal lane the
 * index of the edge before it) of handles[0..n-1] into index[h]; -1 for a
 * vehicle not in the network. One getter per vehicle. */
busca_status busca_sumo_read_route_index(int n, const int *handles, int *index,
                                         busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Registered edge (-1 off the network), lane index and lane position (m)
 * of one vehicle; outputs may be NULL. */
busca_status busca_sumo_vehicle_where(int handle, int *edge, int *lane, double *pos,
                                      busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Distance (m) the vehicle's front drives along its route to position pos
 * on lane `lane` of registered edge `edge` (the first time its route gets
 * there), NaN if its route does not get there. */
busca_status busca_sumo_vehicle_driving_distance(int handle, int edge, double pos, int lane,
                                                 double *distance,
                                                 busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* A stop still ahead of (or being made by) a vehicle. */
typedef struct busca_sumo_stop {
  char place[128];  /* busStop id, "" for a stop at a lane position */
  int edge, lane;   /* registered edge index (-1 if unknown), lane index */
  double end_pos;   /* m */
  double duration;  /* s, NaN if none */
  double until;     /* s, NaN if none */
  int flags;        /* SUMO's stop flags */
} busca_sumo_stop;

/* The vehicle's next stops (at most cap; *n is how many it has). */
busca_status busca_sumo_vehicle_stops(int handle, int cap, busca_sumo_stop *stops, int *n,
                                      busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Removes every stop ahead at a <busStop> (those of the scenario's
 * routes); *removed (may be NULL) counts them. */
busca_status busca_sumo_vehicle_remove_bus_stops(int handle, int *removed,
                                                 busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Cancels the vehicle's stop at <busStop> bus_stop (or, with bus_stop
 * NULL, its stop at lane position pos of edge `edge`): resumes it if it is
 * stopped there, else removes that stop. A no-op if it has none there. */
busca_status busca_sumo_vehicle_cancel_stop_at(int handle, const char *bus_stop, int edge,
                                               double pos, busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Makes the vehicle's stop at <busStop> bus_stop (or, with bus_stop NULL,
 * at lane position pos of edge `edge`), where it stands, end `duration` s
 * after its arrival, keeping its other settings (until, flags). Never
 * shortens it (its until, duration or an earlier extension); a no-op if it
 * has no such stop, has not arrived, or that time has passed. (SUMO takes a
 * duration set during a stop as the time left from now.) */
busca_status busca_sumo_vehicle_extend_stop(int handle, const char *bus_stop, int edge,
                                            double pos, double duration,
                                            busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* ---- SUMO's own persons (busca_ptsim) -------------------------------------
 * Persons of SUMO's public transport: they wait at a <busStop>, board a
 * vehicle of their line that stops there (vType boardingDuration each, up
 * to its personCapacity) and ride it to a destination busStop. */

/* Adds a person now (inserted at the next step) waiting at <busStop>
 * stop_id for a vehicle of `lines`, riding to <busStop> destination_stop:
 * Person::add at the stop's middle, a waiting stage at the stop, a driving
 * stage to the destination. */
busca_status busca_sumo_person_add(const char *person_id, const char *stop_id, const char *lines,
                                   const char *destination_stop,
                                   busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Persons waiting at a busStop (BusStop::getPersonCount). */
busca_status busca_sumo_bus_stop_person_count(const char *stop_id, int *n,
                                              busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Their ids (at most cap into ids; *n is their number); the strings stay
 * valid until the next call. */
busca_status busca_sumo_bus_stop_person_ids(const char *stop_id, int cap, const char **ids, int *n,
                                            busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* The ids of the persons on board of a vehicle (at most cap into ids; *n
 * is their number); the strings stay valid until the next call. */
busca_status busca_sumo_vehicle_person_ids(int handle, int cap, const char **ids, int *n,
                                           busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

/* Persons on board of handles[0..n-1] into persons[h] (-1 for a vehicle not
 * in the simulation). One getter per vehicle. */
busca_status busca_sumo_read_person_number(int n, const int *handles, int *persons,
                                           busca_diag *diag) BUSCA_SUMO_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif
