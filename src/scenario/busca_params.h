/* busca_params.h - every run parameter, declared once.
 *
 * One key -> field table drives scenario files (key), command-line flags
 * (flag) and sweep axes (key), with MODEL.md's defaults and allowed ranges.
 * Keys use underscores ("p_slow"), flags dashes ("--p-slow"). */
#ifndef BUSCA_PARAMS_H
#define BUSCA_PARAMS_H

#include <stddef.h>
#include <stdint.h>

#include "busca_road.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_params {
  busca_road_def road; /* road.alpha and road.bus_fraction are NaN until
                          resolved when unset */
  double arrivals;     /* A = alpha L / d per step; NaN when unset */
  int64_t transient;   /* T_tau, steps before measuring (default 3000) */
  int64_t steps;       /* T, measured steps (default 3000) */
  int32_t trials;      /* realisations (default 1) */
  uint64_t seed;       /* scenario seed (default 1) */
} busca_params;

/* MODEL.md defaults; alpha, arrivals and bus_fraction unset (alpha resolves
 * to 0.01, bus_fraction to min(1, 1/lanes): all buses on one lane, the
 * most that fits in lane 1). */
busca_params busca_params_default(void);

typedef enum busca_param_type {
  BUSCA_PARAM_INT,      /* int field */
  BUSCA_PARAM_INT64,    /* int64_t field */
  BUSCA_PARAM_U64,      /* uint64_t field */
  BUSCA_PARAM_DOUBLE,   /* double field */
  BUSCA_PARAM_UPDATE,   /* busca_update: "parallel" | "sequential" */
  BUSCA_PARAM_FULL_BUS, /* busca_full_bus: "ignore" | "brake" */
  BUSCA_PARAM_CAPACITY  /* int field, 0 = unlimited: "inf" accepted/printed */
} busca_param_type;

typedef struct busca_param_info {
  const char *key;     /* scenario key and CSV column: "p_slow" */
  const char *flag;    /* command-line flag: "--p-slow" */
  const char *column;  /* CSV column: the key, but "density_requested" for
                          density (the CSV's "density" is the realised one) */
  const char *help;    /* one line for --help */
  const char *allowed; /* "a number in [0, 1]", used in error messages */
  busca_param_type type;
  size_t offset;       /* into busca_params */
  double min, max;     /* allowed range (inclusive unless *_open) */
  int min_open, max_open;
} busca_param_info;

/* The table, in CSV column order. */
const busca_param_info *busca_params_table(size_t *count);

/* Finds a parameter by key ("p_slow") or flag ("--p-slow"); NULL if none. */
const busca_param_info *busca_params_find(const char *name);

/* Parses `value` into the field `key` names, checking type and range:
 * "bad value '1.5' for density: allowed is a number in (0, 1]". */
busca_status busca_params_set(busca_params *p, const char *key, const char *value,
                              busca_diag *diag);

/* Formats one field as it appears in CSV (shortest exact decimal for
 * doubles, "inf" for unlimited capacity, "" for unset). */
void busca_params_format(const busca_params *p, const busca_param_info *info,
                         char *buf, size_t size);

/* Resolves alpha from arrivals (alpha = A d / L) or the default, an unset
 * bus_fraction to min(1, 1/lanes), and checks
 * every field and cross-field rule (f_B <= 1/N, alpha <= 1, not both alpha
 * and arrivals). After success road.alpha and arrivals are both set. */
busca_status busca_params_resolve(busca_params *p, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
