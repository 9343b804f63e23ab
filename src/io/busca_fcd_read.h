/* busca_fcd_read.h - streaming reader of SUMO FCD files, and the analysis
 * of an FCD run on a busca ring: flow, speeds, space-time diagram.
 *
 * Reader: a pull parser over libxml2's xmlTextReader (no DOM, constant
 * memory for files of any size; network access disabled; libxml2 never
 * prints: its errors become a busca_diag with the file and line). The
 * document is <fcd-export> holding <timestep time="..."> elements, each
 * holding <vehicle id x y angle type speed pos lane .../> records, as
 * `sumo --fcd-output` and busca_fcd.h write them. An optional
 * personNumber="K" (a bus's passengers on board, as busca writes it) is
 * read into the record's load. Other elements inside a timestep (<person>,
 * <container>) and extra vehicle attributes (slope, acceleration, ...) are
 * skipped. Errors (BUSCA_ERR_PARSE, message
 * "file:line: ..."): malformed XML, a root that is not <fcd-export>, a
 * <vehicle> outside a <timestep>, a nested <timestep>, a missing attribute
 * of those eight, a non-numeric or non-finite number, a lane id not of the
 * ring's form "e<edge>_<index>". Plain XML only (decompress .gz first; "-"
 * reads standard input). Lines are those of the tag's end (the start tag's
 * line for one-line tags); past line 65535 libxml2 no longer stores element
 * lines, so there they are the line of the whitespace before the tag: exact
 * for files with one element per line, as SUMO and busca_fcd.h write them.
 *
 * Analysis, through the one observation path (busca_observe.h): the
 * timesteps of each CA step k, the times (1.65 (k-1), 1.65 k] s (within
 * BUSCA_FCD_TIME_EPS), become one busca_step_record (means over those
 * timesteps: one for a CA file or SUMO at 1.65 s steps, k for SUMO at
 * 1.65 / k s), and one busca_obs_acc gives the observables of the window of
 * CA steps from_step .. to_step (inclusive; default 1 .. the end: step 0, a
 * CA file's initial state with no motion, is in no window). A timestep's
 * speeds describe the motion of the interval that ends at it, so the CA's
 * steps T_tau+1 .. T_tau+T, written at times 1.65 k, are exactly the steps
 * from_step = T_tau+1 of its FCD: `busca run --transient A --steps B --fcd
 * F` is measured by the window A+1 .. A+B (to the 2-decimal rounding of the
 * FCD's speeds). An optional window in seconds (from_time exclusive, to_time
 * inclusive) narrows it further. An FCD has no passengers, capacity or
 * headways: those observables are missing; lane changes follow each vehicle
 * id from one timestep to the next (memory: the vehicles of two timesteps). */
#ifndef BUSCA_FCD_READ_H
#define BUSCA_FCD_READ_H

#include <stddef.h>
#include <stdint.h>

#include "busca_measure.h"
#include "busca_net.h"
#include "busca_observe.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reader ------------------------------------------------------------------ */

typedef struct busca_fcd_reader busca_fcd_reader;

typedef enum busca_fcd_event {
  BUSCA_FCD_END = 0,      /* end of the document (well-formed, root closed) */
  BUSCA_FCD_TIMESTEP = 1, /* a <timestep> starts: busca_fcd_reader_time */
  BUSCA_FCD_VEHICLE = 2   /* a <vehicle> of the current timestep */
} busca_fcd_event;

/* One vehicle record. Strings are valid until the next call to
 * busca_fcd_reader_next. */
typedef struct busca_fcd_vehicle {
  const char *id, *type, *lane; /* lane id "e<edge>_<lane_index>" */
  int edge, lane_index;         /* parsed from the lane id */
  double x, y, angle;           /* m, m, degrees (SUMO's convention) */
  double speed;                 /* m/s */
  double pos;                   /* m, front position on the lane */
  double time;                  /* s, of the enclosing timestep */
  long line;                    /* line of the <vehicle> tag */
  int load;                     /* personNumber: passengers on board (busca's buses,
                                   SUMO's --fcd-output.params personNumber); -1 absent */
} busca_fcd_vehicle;

/* Opens path ("-" = standard input) for reading; NULL and diag on failure. */
busca_fcd_reader *busca_fcd_reader_open(const char *path, busca_diag *diag);

/* Reads from memory (not copied: must outlive the reader); `name` is used in
 * messages. For tests and fuzz drivers. */
busca_fcd_reader *busca_fcd_reader_open_memory(const char *data, size_t size,
                                               const char *name, busca_diag *diag);

/* Frees the reader (NULL is a no-op); closes the file it opened. */
void busca_fcd_reader_close(busca_fcd_reader *r);

/* Advances to the next timestep or vehicle, or to the end (*event
 * BUSCA_FCD_END, then again on every call). BUSCA_ERR_PARSE or BUSCA_ERR_IO
 * with "file:line: ..." in diag; the reader is then unusable. */
busca_status busca_fcd_reader_next(busca_fcd_reader *r, busca_fcd_event *event,
                                   busca_diag *diag);

/* Time (s) of the current timestep; NaN before the first. */
double busca_fcd_reader_time(const busca_fcd_reader *r);

/* The current record (after BUSCA_FCD_VEHICLE). */
const busca_fcd_vehicle *busca_fcd_reader_vehicle(const busca_fcd_reader *r);

/* Line of the current <timestep> or <vehicle> tag (1-based). */
long busca_fcd_reader_line(const busca_fcd_reader *r);

/* Bytes consumed from the input so far, and its size (-1 when unknown:
 * pipes, standard input). */
int64_t busca_fcd_reader_bytes(const busca_fcd_reader *r);
int64_t busca_fcd_reader_size(const busca_fcd_reader *r);

/* Timesteps and vehicle records read so far. */
int64_t busca_fcd_reader_timesteps(const busca_fcd_reader *r);
int64_t busca_fcd_reader_records(const busca_fcd_reader *r);

/* The name used in messages (the path, "stdin", or the memory name). */
const char *busca_fcd_reader_name(const busca_fcd_reader *r);

/* Analysis ---------------------------------------------------------------- */

/* Window bounds closer than this (s) to a timestep's time count as equal to
 * it (SUMO's time resolution is 1 ms). */
#define BUSCA_FCD_TIME_EPS 5e-4

typedef struct busca_fcd_opts {
  int64_t from_step; /* window: CA steps from_step .. to_step (inclusive; default 1;
                        0 includes timestep 0, the initial state: no motion) */
  int64_t to_step;   /* INT64_MAX = to the end */
  double from_time;  /* and times from_time < t <= to_time (s); -INFINITY, INFINITY */
  double to_time;
  /* Space-time diagram, two ways (either or both may be NULL):
   * - spacetime: a caller's buffer (busca_spacetime_create with the ring's
   *   cells and lanes); the k-th timestep of the window fills row k, rows
   *   past its `steps` are not recorded; the sidewalk rows stay empty.
   * - spacetime_out: receives a new buffer (free with
   *   busca_spacetime_destroy) with one row per timestep of the window and
   *   first_step = round(t_first / dt) (0 with a single timestep): for a CA
   *   file analysed from 1.65 T_tau that is T_tau + 1, as the CA's own
   *   buffer of steps T_tau+1 .. T_tau+T. Needs about twice its size while
   *   growing; over spacetime_max_bytes (0 = no limit) is BUSCA_ERR_RANGE. */
  busca_spacetime *spacetime;
  busca_spacetime **spacetime_out;
  int64_t spacetime_max_bytes;
  /* Called once per timestep read and at the end with bytes consumed and
   * input size (-1 unknown); may be NULL. */
  void (*progress)(void *user, int64_t bytes, int64_t size);
  void *progress_user;
  /* Called with each CA step's record of the window once its timesteps are
   * read (for time series; waits and crossings NULL); may be NULL. A non-OK
   * status stops the analysis and is returned (set diag). */
  busca_status (*on_record)(void *user, const busca_step_record *r, busca_diag *diag);
  void *record_user;
  /* 1 (default): every record's x,y must lie within BUSCA_FCD_XY_TOLERANCE
   * of where its lane and pos are on the ring (busca_net_xy), which catches
   * a wrong L, N or E that positions alone cannot; 0 for files with other
   * coordinates (a shifted network, --fcd-output.geo). */
  int check_geometry;
} busca_fcd_opts;

/* Largest distance (m) allowed between a record's x,y and the ring's
 * geometry: SUMO's x,y agree with busca_net_xy within 0.1 m, and printing
 * rounds to 0.01 m; one cell more or less on the ring moves a lane's
 * radius by 5.5 / (2 pi) = 0.88 m. */
#define BUSCA_FCD_XY_TOLERANCE 0.5


/* The whole file, no space-time diagram, no progress, geometry checked. */
busca_fcd_opts busca_fcd_opts_default(void);

/* Results over the window. */
typedef struct busca_fcd_result {
  int64_t steps;                 /* CA steps in the window (records) */
  int64_t timesteps;             /* timesteps in the window */
  double first_time, last_time;  /* s */
  double dt;                     /* spacing (s), uniform (checked); NaN for one */
  int64_t records;               /* vehicle records in the window */
  int64_t vehicles_min;          /* fewest vehicles in one timestep */
  int vehicles_constant;         /* 1 when every timestep has as many */
  busca_observables obs;         /* the table's observables (busca_observe.h): speeds
                                    in cells/step from m/s with the ring's cell length
                                    and 1.65 s; passengers etc. missing */
  int64_t spacetime_rows;        /* rows written to opts->spacetime */
  int64_t bytes;                 /* input bytes read (reading stops at the
                                    first timestep after the window) */
} busca_fcd_result;

/* Reads the FCD at path for the ring `net` (cells L, lanes N <= 4, edges as
 * `busca net` makes them, cell_length) and fills out. Errors besides the
 * reader's (message "file:line: ..."): a lane whose edge index is >= E or
 * whose lane index is >= N, a pos outside its edge (wrong --cells/--edges),
 * x,y off the ring's geometry (when opts->check_geometry),
 * non-increasing or non-uniform timesteps in the window, no timestep in the
 * window, a bad net definition or window, no memory. */
busca_status busca_fcd_analyse(const char *path, const busca_net_def *net,
                               const busca_fcd_opts *opts, busca_fcd_result *out,
                               busca_diag *diag);

/* Same on an open reader (read to its end or to the window's end; the
 * caller still closes it). */
busca_status busca_fcd_analyse_reader(busca_fcd_reader *r, const busca_net_def *net,
                                      const busca_fcd_opts *opts, busca_fcd_result *out,
                                      busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
