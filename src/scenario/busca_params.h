/* busca_params.h - every run parameter of both model families, declared once.
 *
 * One key -> field table drives scenario files (key), command-line flags
 * (flag), sweep axes (key), CSV columns and the resume identity, with
 * MODEL.md's defaults and allowed ranges (road ranges and their messages
 * live in src/core/busca_limits.c, which the table points at). Keys use
 * underscores ("p_slow"), flags dashes ("--p-slow").
 *
 * Families: `model` is "ca" (the cellular automaton) or the name of a SUMO
 * car-following model ("Krauss", "IDM", ...: busca_params_models). Each
 * entry says which family it applies to: CA only (p_slow, update, p_lane
 * other than 0 or 1, full_bus brake), SUMO only (sigma, step_length,
 * pickup), or both. A row leaves the columns that do not apply to its family empty; a
 * single-family run given a setting it cannot honour refuses it
 * (busca_params_check_family), while a grid with a `model` axis applies
 * CA-only keys to its CA points and SUMO-only keys to its SUMO points.
 *
 * CSV: `model` has no column of its own: it is the lead columns `model`
 * ("ca" or "sumo") and `car_following` ("nasch" for the CA, the SUMO model
 * otherwise); `step_length` is the lead column `step_length` (1.65 for the
 * CA, whose step is 1.65 s); `sigma` and `pickup` are parameter columns
 * (empty for CA rows). `pickup` is "busca" (busca's controller applies the
 * CA's pickup rules to SUMO's buses, the default) or "sumo" (SUMO's own
 * persons, busStops and onDemand stops, busca_ptsim.h); a CA run accepts
 * `pickup busca` (what the CA does) and refuses `pickup sumo`. */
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
  int model;           /* 0 = the CA; k >= 1 = SUMO model busca_params_models()[k] */
  double step_length;  /* SUMO step, s: 1.65 / k in whole ms (default 1.65) */
  double sigma;        /* SUMO driver imperfection in [0, 1] (default 0.5) */
  int pickup;          /* SUMO: busca_pickup (busca_ptsim.h), 0 = busca's controller
                          (default), 1 = SUMO's own persons and onDemand stops */
  uint64_t given;      /* bit k: table entry k was set by busca_params_set */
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
  BUSCA_PARAM_CAPACITY, /* int field, 0 = unlimited: "inf" accepted/printed */
  BUSCA_PARAM_MODEL,    /* int field: index into busca_params_models() */
  BUSCA_PARAM_STEP,     /* double field: a SUMO step length (1.65 / k, whole ms) */
  BUSCA_PARAM_PICKUP    /* int field: "busca" (0) | "sumo" (1), who picks passengers up */
} busca_param_type;

/* Which model family a setting applies to. */
typedef enum busca_family {
  BUSCA_FAMILY_BOTH = 0,
  BUSCA_FAMILY_CA = 1,  /* the cellular automaton only */
  BUSCA_FAMILY_SUMO = 2 /* SUMO only */
} busca_family;

typedef struct busca_param_info {
  const char *key;     /* scenario key and CSV column: "p_slow" */
  const char *flag;    /* command-line flag: "--p-slow" */
  const char *column;  /* CSV column: the key, but "density_requested" for
                          density (the CSV's "density" is the realised one);
                          NULL for model and step_length (lead columns) */
  const char *help;    /* one line for --help */
  const char *allowed; /* "a number in [0, 1]", used in error messages */
  busca_param_type type;
  size_t offset;       /* into busca_params */
  double min, max;     /* allowed range (inclusive unless *_open) */
  int min_open, max_open;
  busca_family family; /* where it applies (see busca_params_applies) */
  const char *instead; /* what the other family uses instead, for refusals:
                          "SUMO's randomness is --sigma" */
} busca_param_info;

/* Model names: [0] "ca", then SUMO's car-following models (the list
 * busca_cosim_car_following_models() accepts); *count entries. */
const char *const *busca_params_models(size_t *count);

/* Family of a model index (0 = CA, else SUMO). */
busca_family busca_params_family(const busca_params *p);

/* 1 when setting `info` takes effect in a run of p's family with p's
 * values: p_lane applies to SUMO when 0 (no lane changes) or 1 (SUMO's own
 * lane changing), full_bus when ignore; sigma and step_length to SUMO
 * only (step_length to the CA when 1.65, pickup when busca); p_slow and
 * update to the CA only. */
int busca_params_applies(const busca_params *p, const busca_param_info *info);

/* 1 when the CSV row of p shows setting `info`: it applies to p's family
 * (busca_params_applies) and is not pickup on a CA row (the CA has no
 * pickup choice: the column stays empty there). */
int busca_params_shown(const busca_params *p, const busca_param_info *info);

/* Refuses a setting that was given (p->given) and does not apply to p's
 * family: BUSCA_ERR_UNSUPPORTED "--p-slow applies to the CA only; SUMO's
 * randomness is --sigma". */
busca_status busca_params_check_family(const busca_params *p, busca_diag *diag);

/* Number of CSV parameter columns (table entries with a column). */
size_t busca_params_column_count(void);

/* Checks x against the range of table entry `key` (the table's message:
 * "bad value 2 for sigma: allowed is a number in [0, 1]"). */
busca_status busca_params_check_value(const char *key, double x, busca_diag *diag);

/* Checks a SUMO step length: 1.65 s divided by a whole number, in whole
 * milliseconds (BUSCA_ERR_RANGE with the allowed values otherwise). */
busca_status busca_params_check_step_length(double step_length, busca_diag *diag);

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
