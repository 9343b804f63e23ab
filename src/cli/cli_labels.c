/* cli_labels.c - symbols, axis labels and values of busca's result columns
 * in figures (see cli_labels.h). One table: a column is described once. */
#include "cli_labels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct column_text {
  const char *column;
  const char *symbol; /* legend: "symbol = value"; "" = the value alone */
  const char *axis;   /* axis label */
  int log_values;     /* values shown as 10^{e} when e is a multiple of 0.05 */
} column_text;

static const column_text columns[] = {
    {"density_requested", "\xcf\x81", "density \xcf\x81 (vehicles/cell)", 0},
    {"density", "\xcf\x81", "density \xcf\x81 (vehicles/cell)", 0},
    {"alpha", "\xce\xb1", "arrival rate \xce\xb1 (passengers/cell/step)", 1},
    {"arrivals", "A", "arrivals A (passengers/step)", 0},
    {"bus_fraction", "f_{B}", "bus fraction f_{B}", 0},
    {"stop_spacing", "d", "stop spacing d (cells)", 0},
    {"capacity", "c", "bus capacity c (passengers)", 0},
    {"dwell", "T_{wait}", "dwell time T_{wait} (steps)", 0},
    {"lanes", "N", "lanes N", 0},
    {"cells", "L", "ring length L (cells)", 0},
    {"vmax", "v_{max}", "v_{max} (cells/step)", 0},
    {"p_slow", "p_{slow}", "slowdown probability p_{slow}", 0},
    {"p_lane", "p_{l}", "lane-change probability p_{l}", 0},
    {"a_dec", "a_{dec}", "bus deceleration a_{dec} (cells/step\xc2\xb2)", 0},
    {"step_length", "\xce\x94t", "SUMO step \xce\x94t (s)", 0},
    {"model", "", NULL, 0},
    {"car_following", "", NULL, 0},
    {"update", "", NULL, 0},
    {"flow", NULL, "flow q (vehicles/cell/step)", 0},
    {"speed", NULL, "mean speed (cells/step)", 0},
    {"speed_bus", NULL, "mean bus speed (cells/step)", 0},
    {"speed_car", NULL, "mean car speed (cells/step)", 0},
    {"wait_mean", NULL, "mean waiting time (steps)", 0},
    {"wait_median", NULL, "median waiting time (steps)", 0},
    {"wait_mean_min", NULL, "mean waiting time (min)", 0},
    {"wait_median_min", NULL, "median waiting time (min)", 0},
    {"t_cap", NULL, "time to fill T_{cap} (steps)", 0},
    {"headway_cv", NULL, "bus headway CV", 0},
    {"headway_mean", NULL, "mean bus headway (steps)", 0},
};

static const column_text *find(const char *column) {
  for (size_t k = 0; k < sizeof columns / sizeof columns[0]; ++k)
    if (!strcmp(columns[k].column, column)) return &columns[k];
  return NULL;
}

const char *cli_label_symbol(const char *column) {
  const column_text *c = find(column);
  return c ? c->symbol : NULL;
}

const char *cli_label_axis(const char *column) {
  const column_text *c = find(column);
  return c ? c->axis : NULL;
}

/* Values that read better spelt out. */
static const char *const named_values[][2] = {
    {"ca", "CA"}, {"sumo", "SUMO"}, {"nasch", "NaSch"}, {"inf", "\xe2\x88\x9e"}};

void cli_label_value(const char *column, const char *value, char *buf, size_t size) {
  for (size_t k = 0; k < sizeof named_values / sizeof named_values[0]; ++k)
    if (!strcmp(value, named_values[k][0])) {
      snprintf(buf, size, "%s", named_values[k][1]);
      return;
    }
  char *end;
  double v = strtod(value, &end);
  if (!*value || *end || !isfinite(v)) {
    snprintf(buf, size, "%s", value);
    return;
  }
  const column_text *c = find(column);
  double e = v > 0 ? log10(v) : NAN;
  if (c && c->log_values && isfinite(e) && fabs(e * 20 - round(e * 20)) < 1e-6 && e < 0) {
    double r = round(e * 20) / 20;
    snprintf(buf, size, "10^{\xe2\x88\x92%g}", -r);
    return;
  }
  char num[64];
  snprintf(num, sizeof num, "%.6g", v);
  if (num[0] == '-')
    snprintf(buf, size, "\xe2\x88\x92%s", num + 1);
  else
    snprintf(buf, size, "%s", num);
}
