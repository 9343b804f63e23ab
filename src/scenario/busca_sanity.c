/* busca_sanity.c - refusals and warnings before a run (busca_sanity.h). */
#include "busca_sanity.h"

#include <stdio.h>
#include <string.h>

static void add(char *warn, size_t size, const char *text) {
  size_t len = strlen(warn);
  if (len + 1 >= size) return;
  snprintf(warn + len, size - len, "%s%s", len ? "; " : "", text);
}

busca_status busca_params_sanity(const busca_params *p, int with_state, char *warn,
                                 size_t warn_size, busca_diag *diag) {
  const busca_road_def *d = &p->road;
  if (warn_size) warn[0] = '\0';
  char text[256];
  if (!with_state) {
    int64_t n = busca_road_def_vehicles(d);
    double cells = (double)d->cells * (double)d->lanes;
    if (n == 0)
      return busca_diag_set(diag, BUSCA_ERR_RANGE,
                            "density %g on %d cells x %d lane%s gives 0 vehicles: allowed is a "
                            "density >= 1/(L N) = %g",
                            d->density, d->cells, d->lanes, d->lanes == 1 ? "" : "s",
                            1.0 / cells);
    if (d->bus_fraction > 0 && busca_road_def_buses(d) == 0) {
      snprintf(text, sizeof text,
               "bus_fraction %g of %lld vehicles gives 0 buses (floor(n f_B)); at least "
               "1/%lld gives one",
               d->bus_fraction, (long long)n, (long long)n);
      add(warn, warn_size, text);
    }
  }
  if (d->stop_spacing > 1 && d->cells % d->stop_spacing != 0) {
    int stops = (d->cells + d->stop_spacing - 1) / d->stop_spacing;
    snprintf(text, sizeof text,
             "stop_spacing %d does not divide cells %d: %d stops, the last gap %d cells, "
             "arrivals A = alpha L / d = %g but alpha x %d stops = %g per step",
             d->stop_spacing, d->cells, stops, d->cells - (stops - 1) * d->stop_spacing,
             p->arrivals, stops, d->alpha * stops);
    add(warn, warn_size, text);
  }
  return BUSCA_OK;
}
