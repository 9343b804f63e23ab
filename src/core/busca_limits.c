/* busca_limits.c - the road settings' ranges (see busca_limits.h). */
#include "busca_limits.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "busca_road.h"

static const busca_limit limits[BUSCA_LIMIT_COUNT] = {
    [BUSCA_LIMIT_CELLS] = {"cells", 2, 1e8, 0, 0, 1, "an integer in [2, 100000000]"},
    [BUSCA_LIMIT_LANES] = {"lanes", 1, BUSCA_MAX_LANES, 0, 0, 1, "an integer in [1, 4]"},
    [BUSCA_LIMIT_VMAX] = {"vmax", 1, 31, 0, 0, 1, "an integer in [1, 31]"},
    [BUSCA_LIMIT_P_SLOW] = {"p_slow", 0, 1, 0, 0, 0, "a number in [0, 1]"},
    [BUSCA_LIMIT_A_DEC] = {"a_dec", 1, 31, 0, 0, 1, "an integer in [1, 31]"},
    [BUSCA_LIMIT_DENSITY] = {"density", 0, 1, 1, 0, 0, "a number in (0, 1]"},
    [BUSCA_LIMIT_BUS_FRACTION] = {"bus_fraction", 0, 1, 0, 0, 0, "a number in [0, 1/lanes]"},
    [BUSCA_LIMIT_ALPHA] = {"alpha", 0, 1, 0, 0, 0, "a number in [0, 1]"},
    [BUSCA_LIMIT_STOP_SPACING] = {"stop_spacing", 1, 1e8, 0, 0, 1, "an integer in [1, cells]"},
    [BUSCA_LIMIT_CAPACITY] = {"capacity", 1, 2147483647.0, 0, 0, 1, "an integer >= 1, or inf"},
    [BUSCA_LIMIT_DWELL] = {"dwell", 1, 1e6, 0, 0, 1, "an integer in [1, 1000000]"},
    [BUSCA_LIMIT_P_LANE] = {"p_lane", 0, 1, 0, 0, 0, "a number in [0, 1]"},
};

const busca_limit *busca_limit_get(busca_limit_id id) {
  if ((int)id < 0 || id >= BUSCA_LIMIT_COUNT) return NULL;
  return &limits[id];
}

int busca_limit_ok(const busca_limit *l, double x) {
  if (isnan(x)) return 0;
  if (l->min_open ? !(x > l->min) : !(x >= l->min)) return 0;
  if (l->max_open ? !(x < l->max) : !(x <= l->max)) return 0;
  if (l->integer && x != floor(x)) return 0;
  return 1;
}

busca_status busca_limit_check(const busca_limit *l, double x, busca_diag *diag) {
  if (busca_limit_ok(l, x)) return BUSCA_OK;
  char v[32];
  if (x == floor(x) && fabs(x) < 1e15) {
    snprintf(v, sizeof v, "%.0f", x);
  } else {
    for (int prec = 1; prec <= 17; ++prec) {
      snprintf(v, sizeof v, "%.*g", prec, x);
      if (strtod(v, NULL) == x) break;
    }
  }
  return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad value %s for %s: allowed is %s", v, l->key,
                        l->allowed);
}
