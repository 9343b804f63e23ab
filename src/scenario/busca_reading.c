/* busca_reading.c - free flow, platoon or congested (busca_reading.h). */
#include "busca_reading.h"

#include <math.h>

busca_reading busca_reading_of(const busca_params *p, const busca_observables *o) {
  if (o->vehicles <= 0) return BUSCA_READING_EMPTY;
  double v_free = (double)p->road.vmax - p->road.p_slow;
  if (o->speed >= BUSCA_READING_FREE_SHARE * v_free) return BUSCA_READING_FREE_FLOW;
  if (o->buses >= 2 && o->bus_headways >= BUSCA_READING_MIN_HEADWAYS &&
      o->headway_cv > BUSCA_READING_PLATOON_CV)
    return BUSCA_READING_PLATOON;
  return BUSCA_READING_CONGESTED;
}

const char *busca_reading_name(busca_reading r) {
  switch (r) {
    case BUSCA_READING_EMPTY: return "empty";
    case BUSCA_READING_FREE_FLOW: return "free flow";
    case BUSCA_READING_PLATOON: return "platoon";
    case BUSCA_READING_CONGESTED: return "congested";
    case BUSCA_READING_COUNT: break;
  }
  return "?";
}

const char *busca_reading_meaning(busca_reading r) {
  switch (r) {
    case BUSCA_READING_EMPTY: return "no vehicles on the road";
    case BUSCA_READING_FREE_FLOW: return "vehicles run at nearly the free speed vmax - p_slow";
    case BUSCA_READING_PLATOON:
      return "buses travel bunched (bus headway CV > 1), held up behind a loading bus";
    case BUSCA_READING_CONGESTED:
      return "slower than free flow without bus bunching (stop-and-go jams)";
    case BUSCA_READING_COUNT: break;
  }
  return "";
}
