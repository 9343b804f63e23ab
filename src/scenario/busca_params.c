/* busca_params.c - the parameter table: parsing, range checks, formatting
 * and the arrivals/alpha resolution. Each parameter is declared once. */
#include "busca_params.h"

#include "busca_limits.h"
#include "busca_measure.h"
#include "busca_number.h"

#include <errno.h>
#include <pthread.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

busca_params busca_params_default(void) {
  busca_params p;
  memset(&p, 0, sizeof p);
  p.road = busca_road_def_default();
  p.road.alpha = NAN;
  p.road.bus_fraction = NAN; /* unset: min(1, 1/lanes), so any --lanes runs */
  p.arrivals = NAN;
  p.transient = 3000;
  p.steps = 3000;
  p.trials = 1;
  p.seed = 1;
  p.model = 0;
  p.step_length = BUSCA_STEP_SECONDS;
  p.sigma = 0.5;
  p.pickup = 0;
  p.given = 0;
  return p;
}

#define ROAD(field) (offsetof(busca_params, road) + offsetof(busca_road_def, field))
#define TOP(field) offsetof(busca_params, field)

/* Road settings take their range and message from busca_limits.c (LIM):
 * filled in once by table_init, so each is written in one place. */
#define LIM(id) NULL, BUSCA_PARAM_INT, 0, 0, 0, 0, 0
enum { NO_LIMIT = -1 };

typedef struct entry {
  busca_param_info info;
  int limit; /* busca_limit_id, or NO_LIMIT: the range below is the entry's own */
} entry;

static const char *const ca_only = "the CA";

static entry table_src[] = {
    {{"model", "--model", NULL,
      "model: ca (the cellular automaton) or a SUMO car-following model (Krauss, IDM, ...)",
      "ca or a SUMO car-following model", BUSCA_PARAM_MODEL, TOP(model), 0, 0, 0, 0,
      BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
    {{"step_length", "--step-length", NULL,
      "SUMO step, s: 1.65 divided by a whole number, in whole ms (1.65, 0.825, 0.55, ...)",
      "1.65 s divided by a whole number, in whole milliseconds (1.65, 0.825, 0.55, 0.33, "
      "0.275, 0.165, 0.15, 0.11, 0.075, 0.066, 0.055, 0.05, ..., 0.001)",
      BUSCA_PARAM_STEP, TOP(step_length), 0.001, 1.65, 0, 0, BUSCA_FAMILY_SUMO,
      "the CA's step is 1.65 s"},
     NO_LIMIT},
    {{"cells", "--cells", "cells", "cells per lane, L (one cell is 5.5 m)", LIM(cells),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_CELLS},
    {{"lanes", "--lanes", "lanes", "lanes, N (lane 1 is beside the sidewalk)", LIM(lanes),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_LANES},
    {{"vmax", "--vmax", "vmax", "maximum speed, cells/step (5 = 60 km/h)", LIM(vmax),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_VMAX},
    {{"p_slow", "--p-slow", "p_slow", "random slowdown probability (CA only)", LIM(p_slow),
      BUSCA_FAMILY_CA, "SUMO's randomness is --sigma"},
     BUSCA_LIMIT_P_SLOW},
    {{"a_dec", "--a-dec", "a_dec", "most a bus brakes for a passenger, cells/step^2",
      LIM(a_dec), BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_A_DEC},
    {{"density", "--density", "density_requested", "vehicle density rho, vehicles per cell",
      LIM(density), BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_DENSITY},
    {{"bus_fraction", "--bus-fraction", "bus_fraction",
      "fraction of vehicles that are buses, f_B", LIM(bus_fraction), BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_BUS_FRACTION},
    {{"alpha", "--alpha", "alpha", "passenger arrival probability per stop cell per step",
      LIM(alpha), BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_ALPHA},
    {{"arrivals", "--arrivals", "arrivals",
      "system-wide arrivals per step A = alpha L / d (instead of alpha)",
      "a number >= 0 with A d / L <= 1", BUSCA_PARAM_DOUBLE, TOP(arrivals), 0, INFINITY, 0, 0,
      BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
    {{"stop_spacing", "--stop-spacing", "stop_spacing",
      "stop spacing d: stops at cells x = 0 mod d (1 = load anywhere)", LIM(stop_spacing),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_STOP_SPACING},
    {{"capacity", "--capacity", "capacity", "bus capacity c (inf = unlimited)", LIM(capacity),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_CAPACITY},
    {{"dwell", "--dwell", "dwell", "T_wait: steps a bus stands per boarding", LIM(dwell),
      BUSCA_FAMILY_BOTH, NULL},
     BUSCA_LIMIT_DWELL},
    {{"p_lane", "--p-lane", "p_lane",
      "lane-change probability of cars (buses never change; SUMO: 0 or 1)", LIM(p_lane),
      BUSCA_FAMILY_CA,
      "SUMO takes p_lane 0 (no lane changes) or 1 (its own lane-change model)"},
     BUSCA_LIMIT_P_LANE},
    {{"update", "--update", "update", "update scheme (CA only)", "parallel or sequential",
      BUSCA_PARAM_UPDATE, ROAD(update), 0, 1, 0, 0, BUSCA_FAMILY_CA,
      "SUMO moves every vehicle in each of its steps (see --step-length)"},
     NO_LIMIT},
    {{"full_bus", "--full-bus", "full_bus",
      "a full bus ignores waiting passengers (MODEL.md) or brakes for them (authors' code; CA "
      "only)",
      "ignore or brake", BUSCA_PARAM_FULL_BUS, ROAD(full_bus), 0, 1, 0, 0, BUSCA_FAMILY_BOTH,
      "the SUMO controller implements full_bus ignore (MODEL.md)"},
     NO_LIMIT},
    {{"sigma", "--sigma", "sigma", "SUMO driver imperfection (SUMO only)", "a number in [0, 1]",
      BUSCA_PARAM_DOUBLE, TOP(sigma), 0, 1, 0, 0, BUSCA_FAMILY_SUMO,
      "the CA's randomness is --p-slow"},
     NO_LIMIT},
    {{"pickup", "--pickup", "pickup",
      "who picks passengers up in SUMO: busca (its controller, the CA's rules) or sumo (SUMO's "
      "persons and onDemand stops; d >= 2)",
      "busca or sumo", BUSCA_PARAM_PICKUP, TOP(pickup), 0, 1, 0, 0, BUSCA_FAMILY_SUMO,
      "the CA picks passengers up by its own rules (MODEL.md)"},
     NO_LIMIT},
    {{"transient", "--transient", "transient", "transient steps T_tau before measuring",
      "an integer in [0, 1000000000]", BUSCA_PARAM_INT64, TOP(transient), 0, 1e9, 0, 0,
      BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
    {{"steps", "--steps", "steps", "measured steps T", "an integer in [1, 1000000000]",
      BUSCA_PARAM_INT64, TOP(steps), 1, 1e9, 0, 0, BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
    {{"trials", "--trials", "trials", "realisations (each its own random stream)",
      "an integer in [1, 1000000000]", BUSCA_PARAM_INT, TOP(trials), 1, 1e9, 0, 0,
      BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
    {{"seed", "--seed", "seed", "scenario seed", "an integer in [0, 2^64 - 1]",
      BUSCA_PARAM_U64, TOP(seed), 0, 0, 0, 0, BUSCA_FAMILY_BOTH, NULL},
     NO_LIMIT},
};

#define N_ENTRIES (sizeof table_src / sizeof table_src[0])

/* The road fields of LIM entries, by limit. */
static const size_t limit_offset[BUSCA_LIMIT_COUNT] = {
    [BUSCA_LIMIT_CELLS] = ROAD(cells),         [BUSCA_LIMIT_LANES] = ROAD(lanes),
    [BUSCA_LIMIT_VMAX] = ROAD(vmax),           [BUSCA_LIMIT_P_SLOW] = ROAD(p_slow),
    [BUSCA_LIMIT_A_DEC] = ROAD(a_dec),         [BUSCA_LIMIT_DENSITY] = ROAD(density),
    [BUSCA_LIMIT_BUS_FRACTION] = ROAD(bus_fraction), [BUSCA_LIMIT_ALPHA] = ROAD(alpha),
    [BUSCA_LIMIT_STOP_SPACING] = ROAD(stop_spacing), [BUSCA_LIMIT_CAPACITY] = ROAD(capacity),
    [BUSCA_LIMIT_DWELL] = ROAD(dwell),         [BUSCA_LIMIT_P_LANE] = ROAD(p_lane),
};

static busca_param_info table[N_ENTRIES];
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static void table_init(void) {
  for (size_t k = 0; k < N_ENTRIES; ++k) {
    busca_param_info info = table_src[k].info;
    const busca_limit *l = table_src[k].limit == NO_LIMIT
                               ? NULL
                               : busca_limit_get((busca_limit_id)table_src[k].limit);
    if (l) {
      info.allowed = l->allowed;
      info.min = l->min;
      info.max = l->max;
      info.min_open = l->min_open;
      info.max_open = l->max_open;
      info.offset = limit_offset[table_src[k].limit];
      info.type = table_src[k].limit == BUSCA_LIMIT_CAPACITY ? BUSCA_PARAM_CAPACITY
                  : l->integer                               ? BUSCA_PARAM_INT
                                                             : BUSCA_PARAM_DOUBLE;
    }
    table[k] = info;
  }
}

static const busca_param_info *get_table(void) {
  pthread_once(&table_once, table_init);
  return table;
}

const busca_param_info *busca_params_table(size_t *count) {
  if (count) *count = N_ENTRIES;
  return get_table();
}

size_t busca_params_column_count(void) {
  const busca_param_info *t = get_table();
  size_t n = 0;
  for (size_t k = 0; k < N_ENTRIES; ++k) n += t[k].column != NULL;
  return n;
}

const busca_param_info *busca_params_find(const char *name) {
  const busca_param_info *t = get_table();
  for (size_t k = 0; k < N_ENTRIES; ++k)
    if (!strcmp(name, t[k].key) || !strcmp(name, t[k].flag)) return &t[k];
  return NULL;
}

/* SUMO 1.15's car-following models (busca_cosim passes the name to SUMO). */
static const char *const models[] = {"ca",      "Krauss",    "KraussOrig1", "KraussPS",
                                     "KraussX", "SmartSK",   "Daniel1",     "IDM",
                                     "IDMM",    "EIDM",      "PWagner2009", "BKerner",
                                     "Wiedemann", "W99",     "ACC",         "CACC"};

const char *const *busca_params_models(size_t *count) {
  if (count) *count = sizeof models / sizeof models[0];
  return models;
}

busca_family busca_params_family(const busca_params *p) {
  return p->model == 0 ? BUSCA_FAMILY_CA : BUSCA_FAMILY_SUMO;
}

int busca_params_applies(const busca_params *p, const busca_param_info *info) {
  busca_family f = busca_params_family(p);
  if (!strcmp(info->key, "p_lane"))
    return f == BUSCA_FAMILY_CA || p->road.p_lane == 0 || p->road.p_lane == 1;
  if (!strcmp(info->key, "full_bus"))
    return f == BUSCA_FAMILY_CA || p->road.full_bus == BUSCA_FULL_BUS_IGNORE;
  if (!strcmp(info->key, "step_length"))
    return f == BUSCA_FAMILY_SUMO || p->step_length == BUSCA_STEP_SECONDS;
  if (!strcmp(info->key, "pickup")) return f == BUSCA_FAMILY_SUMO || p->pickup == 0;
  return info->family == BUSCA_FAMILY_BOTH || info->family == f;
}

int busca_params_shown(const busca_params *p, const busca_param_info *info) {
  if (!strcmp(info->key, "pickup") && busca_params_family(p) == BUSCA_FAMILY_CA) return 0;
  return busca_params_applies(p, info);
}

busca_status busca_params_check_family(const busca_params *p, busca_diag *diag) {
  const busca_param_info *t = get_table();
  for (size_t k = 0; k < N_ENTRIES; ++k) {
    if (!(p->given >> k & 1u) || busca_params_applies(p, &t[k])) continue;
    char value[64];
    busca_params_format(p, &t[k], value, sizeof value);
    int sumo = busca_params_family(p) == BUSCA_FAMILY_SUMO;
    return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED, "%s %s applies to %s only; %s",
                          t[k].flag, value, sumo ? ca_only : "SUMO", t[k].instead);
  }
  return BUSCA_OK;
}

static int in_range(const busca_param_info *info, double x);
static void format_double(double x, char *buf, size_t size);
#define format_value format_double

busca_status busca_params_check_value(const char *key, double x, busca_diag *diag) {
  const busca_param_info *info = busca_params_find(key);
  if (!info)
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "unknown parameter '%s'", key);
  if (in_range(info, x)) return BUSCA_OK;
  char v[40];
  format_value(x, v, sizeof v);
  return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad value %s for %s: allowed is %s", v,
                        info->key, info->allowed);
}

busca_status busca_params_check_step_length(double step_length, busca_diag *diag) {
  double ms = step_length * 1000.0;
  long ims = lround(ms);
  if (step_length > 0 && step_length <= BUSCA_STEP_SECONDS + 1e-9 && ims >= 1 &&
      fabs(ms - (double)ims) <= 1e-6 && 1650 % ims == 0)
    return BUSCA_OK;
  const busca_param_info *info = busca_params_find("step_length");
  return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad value %g for step_length: allowed is %s",
                        step_length, info->allowed);
}

static busca_status bad_value(busca_diag *diag, const busca_param_info *info,
                              const char *value) {
  return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad value '%s' for %s: allowed is %s", value,
                        info->key, info->allowed);
}

static int in_range(const busca_param_info *info, double x) {
  if (isnan(x)) return 0;
  if (info->min_open ? !(x > info->min) : !(x >= info->min)) return 0;
  if (info->max_open ? !(x < info->max) : !(x <= info->max)) return 0;
  return 1;
}

/* Parses a whole string as a finite number (busca_number.h: also 10^E, A/B). */
static int parse_double(const char *s, double *out) { return busca_number_parse(s, out); }

/* Parses an integer, also written as an integral number like 1e4. */
static int parse_integer(const char *s, double *out) {
  double x;
  if (!parse_double(s, &x) || x != floor(x) || fabs(x) > 9007199254740992.0) return 0;
  *out = x;
  return 1;
}

static busca_status set_u64(busca_params *p, const busca_param_info *info, const char *value,
                            busca_diag *diag) {
  char *end;
  errno = 0;
  if (value[0] == '-' || !value[0]) return bad_value(diag, info, value);
  unsigned long long x = strtoull(value, &end, 0);
  if (*end || errno == ERANGE) return bad_value(diag, info, value);
  uint64_t v = (uint64_t)x;
  memcpy((char *)p + info->offset, &v, sizeof v);
  return BUSCA_OK;
}

static busca_status set_value(busca_params *p, const busca_param_info *info, const char *value,
                              busca_diag *diag);

busca_status busca_params_set(busca_params *p, const char *key, const char *value,
                              busca_diag *diag) {
  const busca_param_info *info = busca_params_find(key);
  if (!info) return busca_diag_set(diag, BUSCA_ERR_INVALID, "unknown parameter '%s'", key);
  busca_status st = set_value(p, info, value, diag);
  if (st == BUSCA_OK) p->given |= (uint64_t)1 << (info - get_table());
  return st;
}

static busca_status set_value(busca_params *p, const busca_param_info *info, const char *value,
                              busca_diag *diag) {
  char *field = (char *)p + info->offset;
  double x;
  switch (info->type) {
    case BUSCA_PARAM_MODEL: {
      size_t n;
      const char *const *names = busca_params_models(&n);
      for (size_t k = 0; k < n; ++k)
        if (!strcmp(value, names[k])) {
          int v = (int)k;
          memcpy(field, &v, sizeof v);
          return BUSCA_OK;
        }
      char list[400];
      size_t len = 0;
      list[0] = '\0';
      for (size_t k = 0; k < n && len < sizeof list; ++k)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", names[k]);
      return busca_diag_set(diag, BUSCA_ERR_RANGE,
                            "bad value '%s' for model: allowed is ca or a SUMO car-following "
                            "model (%s)",
                            value, list);
    }
    case BUSCA_PARAM_STEP:
      if (!parse_double(value, &x)) return bad_value(diag, info, value);
      if (busca_params_check_step_length(x, NULL) != BUSCA_OK)
        return bad_value(diag, info, value);
      memcpy(field, &x, sizeof x);
      return BUSCA_OK;
    case BUSCA_PARAM_UPDATE: {
      busca_update u;
      if (!strcmp(value, "parallel")) u = BUSCA_UPDATE_PARALLEL;
      else if (!strcmp(value, "sequential")) u = BUSCA_UPDATE_SEQUENTIAL;
      else return bad_value(diag, info, value);
      memcpy(field, &u, sizeof u);
      return BUSCA_OK;
    }
    case BUSCA_PARAM_FULL_BUS: {
      busca_full_bus f;
      if (!strcmp(value, "ignore")) f = BUSCA_FULL_BUS_IGNORE;
      else if (!strcmp(value, "brake")) f = BUSCA_FULL_BUS_BRAKE;
      else return bad_value(diag, info, value);
      memcpy(field, &f, sizeof f);
      return BUSCA_OK;
    }
    case BUSCA_PARAM_PICKUP: {
      int v;
      if (!strcmp(value, "busca")) v = 0;
      else if (!strcmp(value, "sumo")) v = 1;
      else return bad_value(diag, info, value);
      memcpy(field, &v, sizeof v);
      return BUSCA_OK;
    }
    case BUSCA_PARAM_U64:
      return set_u64(p, info, value, diag);
    case BUSCA_PARAM_CAPACITY:
      if (!strcmp(value, "inf") || !strcmp(value, "unlimited")) {
        int zero = 0;
        memcpy(field, &zero, sizeof zero);
        return BUSCA_OK;
      }
      /* fall through */
    case BUSCA_PARAM_INT:
      if (!parse_integer(value, &x) || !in_range(info, x)) return bad_value(diag, info, value);
      {
        int v = (int)x;
        memcpy(field, &v, sizeof v);
      }
      return BUSCA_OK;
    case BUSCA_PARAM_INT64:
      if (!parse_integer(value, &x) || !in_range(info, x)) return bad_value(diag, info, value);
      {
        int64_t v = (int64_t)x;
        memcpy(field, &v, sizeof v);
      }
      return BUSCA_OK;
    case BUSCA_PARAM_DOUBLE:
      if (!parse_double(value, &x) || !in_range(info, x)) return bad_value(diag, info, value);
      memcpy(field, &x, sizeof x);
      return BUSCA_OK;
  }
  return bad_value(diag, info, value);
}

/* Shortest decimal that reads back as exactly x. */
static void format_double(double x, char *buf, size_t size) {
  if (x == floor(x) && fabs(x) < 1e15) {
    snprintf(buf, size, "%.0f", x);
    return;
  }
  for (int prec = 1; prec <= 17; ++prec) {
    snprintf(buf, size, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) return;
  }
}

void busca_params_format(const busca_params *p, const busca_param_info *info, char *buf,
                         size_t size) {
  const char *field = (const char *)p + info->offset;
  switch (info->type) {
    case BUSCA_PARAM_INT: {
      int v;
      memcpy(&v, field, sizeof v);
      snprintf(buf, size, "%d", v);
      return;
    }
    case BUSCA_PARAM_CAPACITY: {
      int v;
      memcpy(&v, field, sizeof v);
      if (v == 0) snprintf(buf, size, "inf");
      else snprintf(buf, size, "%d", v);
      return;
    }
    case BUSCA_PARAM_INT64: {
      int64_t v;
      memcpy(&v, field, sizeof v);
      snprintf(buf, size, "%lld", (long long)v);
      return;
    }
    case BUSCA_PARAM_U64: {
      uint64_t v;
      memcpy(&v, field, sizeof v);
      snprintf(buf, size, "%llu", (unsigned long long)v);
      return;
    }
    case BUSCA_PARAM_MODEL: {
      int v;
      size_t n;
      const char *const *names = busca_params_models(&n);
      memcpy(&v, field, sizeof v);
      snprintf(buf, size, "%s", v >= 0 && (size_t)v < n ? names[v] : "");
      return;
    }
    case BUSCA_PARAM_STEP:
    case BUSCA_PARAM_DOUBLE: {
      double v;
      memcpy(&v, field, sizeof v);
      if (isnan(v)) buf[0] = '\0';
      else format_double(v, buf, size);
      return;
    }
    case BUSCA_PARAM_UPDATE: {
      busca_update u;
      memcpy(&u, field, sizeof u);
      snprintf(buf, size, "%s", u == BUSCA_UPDATE_SEQUENTIAL ? "sequential" : "parallel");
      return;
    }
    case BUSCA_PARAM_FULL_BUS: {
      busca_full_bus f;
      memcpy(&f, field, sizeof f);
      snprintf(buf, size, "%s", f == BUSCA_FULL_BUS_BRAKE ? "brake" : "ignore");
      return;
    }
    case BUSCA_PARAM_PICKUP: {
      int v;
      memcpy(&v, field, sizeof v);
      snprintf(buf, size, "%s", v == 1 ? "sumo" : "busca");
      return;
    }
  }
  buf[0] = '\0';
}

busca_status busca_params_resolve(busca_params *p, busca_diag *diag) {
  busca_road_def *d = &p->road;
  if (!isnan(p->arrivals) && !isnan(d->alpha))
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "both alpha (%g) and arrivals (%g) given: give one of them",
                          d->alpha, p->arrivals);
  if (d->stop_spacing < 1 || d->stop_spacing > d->cells)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad value %d for stop_spacing: allowed is an integer in [1, cells=%d]",
                          d->stop_spacing, d->cells);
  /* pickup = sumo: SUMO's busStops every d cells (busca_ptsim_check says the same) */
  if (busca_params_family(p) == BUSCA_FAMILY_SUMO && p->pickup == 1 && d->stop_spacing < 2)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "pickup=sumo needs a stop spacing d >= 2: d = %d (a stop at every "
                          "cell) has no SUMO counterpart, whose buses brake on the way to every "
                          "busStop of their route",
                          d->stop_spacing);
  if (!isnan(p->arrivals)) {
    /* A is per step over the n_stops = ceil(L / d) stop cells; the paper
     * writes A = alpha L / d with L a multiple of d. */
    double alpha = p->arrivals * (double)d->stop_spacing / (double)d->cells;
    if (alpha > 1.0)
      return busca_diag_set(diag, BUSCA_ERR_RANGE,
                            "bad value %g for arrivals: with cells %d and stop_spacing %d it "
                            "gives alpha = %g; allowed is alpha <= 1",
                            p->arrivals, d->cells, d->stop_spacing, alpha);
    d->alpha = alpha;
  } else {
    if (isnan(d->alpha)) d->alpha = busca_road_def_default().alpha;
    p->arrivals = d->alpha * (double)d->cells / (double)d->stop_spacing;
  }
  if (isnan(d->bus_fraction)) d->bus_fraction = d->lanes > 1 ? 1.0 / d->lanes : 1.0;
  busca_status st;
  if ((st = busca_params_check_value("trials", (double)p->trials, diag)) != BUSCA_OK ||
      (st = busca_params_check_value("steps", (double)p->steps, diag)) != BUSCA_OK ||
      (st = busca_params_check_value("transient", (double)p->transient, diag)) != BUSCA_OK ||
      (st = busca_params_check_value("sigma", p->sigma, diag)) != BUSCA_OK ||
      (st = busca_params_check_step_length(p->step_length, diag)) != BUSCA_OK)
    return st;
  return busca_road_def_validate(d, diag);
}
