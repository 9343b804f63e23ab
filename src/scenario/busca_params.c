/* busca_params.c - the parameter table: parsing, range checks, formatting
 * and the arrivals/alpha resolution. Each parameter is declared once. */
#include "busca_params.h"

#include "busca_number.h"

#include <errno.h>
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
  return p;
}

#define ROAD(field) (offsetof(busca_params, road) + offsetof(busca_road_def, field))
#define TOP(field) offsetof(busca_params, field)

static const busca_param_info table[] = {
    {"cells", "--cells", "cells", "cells per lane, L (one cell is 5.5 m)",
     "an integer in [2, 100000000]", BUSCA_PARAM_INT, ROAD(cells), 2, 1e8, 0, 0},
    {"lanes", "--lanes", "lanes", "lanes, N (lane 1 is beside the sidewalk)",
     "an integer in [1, 4]", BUSCA_PARAM_INT, ROAD(lanes), 1, 4, 0, 0},
    {"vmax", "--vmax", "vmax", "maximum speed, cells/step (5 = 60 km/h)",
     "an integer in [1, 31]", BUSCA_PARAM_INT, ROAD(vmax), 1, 31, 0, 0},
    {"p_slow", "--p-slow", "p_slow", "random slowdown probability",
     "a number in [0, 1]", BUSCA_PARAM_DOUBLE, ROAD(p_slow), 0, 1, 0, 0},
    {"a_dec", "--a-dec", "a_dec", "most a bus brakes for a passenger, cells/step^2",
     "an integer in [1, 31]", BUSCA_PARAM_INT, ROAD(a_dec), 1, 31, 0, 0},
    {"density", "--density", "density_requested", "vehicle density rho, vehicles per cell",
     "a number in (0, 1]", BUSCA_PARAM_DOUBLE, ROAD(density), 0, 1, 1, 0},
    {"bus_fraction", "--bus-fraction", "bus_fraction", "fraction of vehicles that are buses, f_B",
     "a number in [0, 1/lanes]", BUSCA_PARAM_DOUBLE, ROAD(bus_fraction), 0, 1, 0, 0},
    {"alpha", "--alpha", "alpha", "passenger arrival probability per stop cell per step",
     "a number in [0, 1]", BUSCA_PARAM_DOUBLE, ROAD(alpha), 0, 1, 0, 0},
    {"arrivals", "--arrivals", "arrivals",
     "system-wide arrivals per step A = alpha L / d (instead of alpha)",
     "a number >= 0 with A d / L <= 1", BUSCA_PARAM_DOUBLE, TOP(arrivals), 0, INFINITY, 0, 0},
    {"stop_spacing", "--stop-spacing", "stop_spacing",
     "stop spacing d: stops at cells x = 0 mod d (1 = load anywhere)",
     "an integer in [1, cells]", BUSCA_PARAM_INT, ROAD(stop_spacing), 1, 1e8, 0, 0},
    {"capacity", "--capacity", "capacity", "bus capacity c (inf = unlimited)",
     "an integer >= 1, or inf", BUSCA_PARAM_CAPACITY, ROAD(capacity), 1, 2147483647.0, 0, 0},
    {"dwell", "--dwell", "dwell", "T_wait: steps a bus stands per boarding",
     "an integer in [1, 1000000]", BUSCA_PARAM_INT, ROAD(dwell), 1, 1e6, 0, 0},
    {"p_lane", "--p-lane", "p_lane", "lane-change probability of cars (buses never change)",
     "a number in [0, 1]", BUSCA_PARAM_DOUBLE, ROAD(p_lane), 0, 1, 0, 0},
    {"update", "--update", "update", "update scheme", "parallel or sequential",
     BUSCA_PARAM_UPDATE, ROAD(update), 0, 1, 0, 0},
    {"full_bus", "--full-bus", "full_bus",
     "a full bus ignores waiting passengers (MODEL.md) or brakes for them (authors' code; CA "
     "only)",
     "ignore or brake", BUSCA_PARAM_FULL_BUS, ROAD(full_bus), 0, 1, 0, 0},
    {"transient", "--transient", "transient", "transient steps T_tau before measuring",
     "an integer in [0, 1000000000]", BUSCA_PARAM_INT64, TOP(transient), 0, 1e9, 0, 0},
    {"steps", "--steps", "steps", "measured steps T", "an integer in [1, 1000000000]",
     BUSCA_PARAM_INT64, TOP(steps), 1, 1e9, 0, 0},
    {"trials", "--trials", "trials", "realisations (each its own random stream)",
     "an integer in [1, 1000000000]", BUSCA_PARAM_INT, TOP(trials), 1, 1e9, 0, 0},
    {"seed", "--seed", "seed", "scenario seed", "an integer in [0, 2^64 - 1]",
     BUSCA_PARAM_U64, TOP(seed), 0, 0, 0, 0},
};

const busca_param_info *busca_params_table(size_t *count) {
  if (count) *count = sizeof table / sizeof table[0];
  return table;
}

const busca_param_info *busca_params_find(const char *name) {
  for (size_t k = 0; k < sizeof table / sizeof table[0]; ++k)
    if (!strcmp(name, table[k].key) || !strcmp(name, table[k].flag)) return &table[k];
  return NULL;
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

busca_status busca_params_set(busca_params *p, const char *key, const char *value,
                              busca_diag *diag) {
  const busca_param_info *info = busca_params_find(key);
  if (!info) return busca_diag_set(diag, BUSCA_ERR_INVALID, "unknown parameter '%s'", key);
  char *field = (char *)p + info->offset;
  double x;
  switch (info->type) {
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
  if (p->trials < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad value %d for trials: allowed is an integer >= 1", p->trials);
  if (p->steps < 1 || p->transient < 0)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad transient %lld / steps %lld",
                          (long long)p->transient, (long long)p->steps);
  return busca_road_def_validate(d, diag);
}
