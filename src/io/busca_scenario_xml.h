/* busca_scenario_xml.h - scenario files: fixed parameters, sweep axes and
 * SUMO settings, in XML read with libxml2.
 *
 *   <busca-scenario name="fd-single-lane" seed="1" trials="50">
 *     <param key="cells" value="500"/>
 *     <sweep key="bus_fraction" values="0 1"/>
 *     <sweep key="density" from="0.02" to="0.98" step="0.02"/>
 *     <sweep key="alpha" log10-from="-3" log10-to="-1" count="21"/>
 *     <sumo car_following="IDM" sigma="0.5" step_length="0.55"/>
 *   </busca-scenario>
 *
 * Root attributes: `name`, and any parameter key as a shortcut for <param>
 * (seed and trials are the usual ones). <param key value>: a fixed value.
 * <sweep key ...>: one axis, with `values` (separated by spaces or commas),
 * or `from to step` (inclusive end, from + i step, up to a 1e-9 step
 * tolerance), or `log10-from log10-to count` (10^(from + i (to-from) /
 * (count-1))); computed values are rounded to 12 significant digits. <sumo>:
 * free attributes kept as (name, value) strings for the SUMO side. Keys are
 * checked with busca_params_find and every value (each sweep value too) with
 * busca_params_set at read time; a key may be set once (root attribute or
 * <param>) and swept once (a sweep value overrides the fixed one). Errors
 * name file, line, key, value and what is allowed. Comments are allowed;
 * other elements or text are errors. No network access, no DTD loading,
 * nothing printed.
 *
 * Grid: the product of the axes in file order, row-major (the last axis
 * varies fastest). No <sweep> means one point. */
#ifndef BUSCA_SCENARIO_XML_H
#define BUSCA_SCENARIO_XML_H

#include <stddef.h>

#include "busca_params.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { BUSCA_SCENARIO_NAME_MAX = 128, BUSCA_SCENARIO_KEY_MAX = 64 };

/* Largest number of values an axis, and points a grid, may have. */
#define BUSCA_SCENARIO_MAX_VALUES 1000000u
#define BUSCA_SCENARIO_MAX_POINTS 100000000u

typedef struct busca_scenario_axis {
  char key[BUSCA_SCENARIO_KEY_MAX]; /* parameter key, as in busca_params_table */
  size_t n_values;
  char **values; /* strings for busca_params_set */
  int line;      /* of the <sweep> element */
} busca_scenario_axis;

typedef struct busca_scenario_attr {
  char *name;
  char *value;
} busca_scenario_attr;

typedef struct busca_scenario {
  char name[BUSCA_SCENARIO_NAME_MAX]; /* root `name`, "" when absent */
  char source[256];                   /* file name, for messages */
  busca_params base;                  /* defaults + root attributes + <param>s */
  size_t n_axes;
  busca_scenario_axis *axes;
  int has_sumo;                       /* a <sumo> element was given */
  size_t n_sumo;
  busca_scenario_attr *sumo;          /* its attributes, in file order */
} busca_scenario;

/* Reads and checks a scenario file. On error *out is empty (safe to free). */
busca_status busca_scenario_read(const char *path, busca_scenario *out, busca_diag *diag);

/* Same, from memory; `name` stands for the file name (tests, fuzzing). */
busca_status busca_scenario_parse(const char *data, size_t size, const char *name,
                                  busca_scenario *out, busca_diag *diag);

/* Frees the axes and SUMO attributes and empties *sc. */
void busca_scenario_free(busca_scenario *sc);

/* Number of grid points: the product of the axis sizes (1 with no axes). */
size_t busca_scenario_points(const busca_scenario *sc);

/* Value index on each axis (indices[n_axes]) of grid point k. */
void busca_scenario_point_indices(const busca_scenario *sc, size_t k, size_t *indices);

/* Fills *out with base plus the axis values of grid point k (k <
 * busca_scenario_points); not resolved (call busca_params_resolve). */
busca_status busca_scenario_point_params(const busca_scenario *sc, size_t k,
                                         busca_params *out, busca_diag *diag);

/* Value of SUMO attribute `name`, or NULL when absent. */
const char *busca_scenario_sumo_get(const busca_scenario *sc, const char *name);

#ifdef __cplusplus
}
#endif
#endif
