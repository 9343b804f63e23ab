/* busca_limits.h - the allowed range of every road setting, written once.
 *
 * busca_road_def_validate checks a def against this table, and the
 * parameter table (src/scenario/busca_params.c) points at its entries for
 * flags, scenario keys and error messages, so a range and its message exist
 * in one place (tests/unit/test_core.c probes both at every bound). */
#ifndef BUSCA_LIMITS_H
#define BUSCA_LIMITS_H

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_limit {
  const char *key;     /* parameter key: "a_dec" */
  double min, max;     /* allowed range (inclusive unless *_open) */
  int min_open, max_open;
  int integer;         /* 1: whole numbers only */
  const char *allowed; /* "an integer in [1, 31]": the message's wording */
} busca_limit;

typedef enum busca_limit_id {
  BUSCA_LIMIT_CELLS = 0,
  BUSCA_LIMIT_LANES,
  BUSCA_LIMIT_VMAX,
  BUSCA_LIMIT_P_SLOW,
  BUSCA_LIMIT_A_DEC,
  BUSCA_LIMIT_DENSITY,
  BUSCA_LIMIT_BUS_FRACTION,
  BUSCA_LIMIT_ALPHA,
  BUSCA_LIMIT_STOP_SPACING, /* also at most cells (busca_road_def_validate) */
  BUSCA_LIMIT_CAPACITY,     /* 0 = unlimited is allowed besides the range */
  BUSCA_LIMIT_DWELL,
  BUSCA_LIMIT_P_LANE,
  BUSCA_LIMIT_COUNT
} busca_limit_id;

/* Entry `id` of the table (NULL for an id out of range). */
const busca_limit *busca_limit_get(busca_limit_id id);

/* 1 when x lies in the range (and is whole for an integer limit). */
int busca_limit_ok(const busca_limit *l, double x);

/* BUSCA_OK, or BUSCA_ERR_RANGE "bad value X for KEY: allowed is ALLOWED". */
busca_status busca_limit_check(const busca_limit *l, double x, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
