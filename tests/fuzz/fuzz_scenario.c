/* fuzz_scenario.c - scenario files (busca_scenario_parse): an error with a
 * one-line message, or a scenario whose first grid points give parameters
 * that either resolve or fail with a message. */
#include <string.h>

#include "busca_scenario_xml.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  busca_scenario sc;
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_status st = busca_scenario_parse((const char *)data, size, "fuzz.xml", &sc, &diag);
  FUZZ_REQUIRE_MESSAGE(st, diag);
  if (st == BUSCA_OK) {
    size_t points = busca_scenario_points(&sc);
    FUZZ_REQUIRE(points >= 1 && points <= BUSCA_SCENARIO_MAX_POINTS);
    for (size_t k = 0; k < points && k < 4; ++k) {
      busca_params p;
      memset(&diag, 0, sizeof diag);
      st = busca_scenario_point_params(&sc, k, &p, &diag);
      FUZZ_REQUIRE_MESSAGE(st, diag);
      if (st != BUSCA_OK) continue;
      memset(&diag, 0, sizeof diag);
      st = busca_params_resolve(&p, &diag);
      FUZZ_REQUIRE_MESSAGE(st, diag);
    }
  }
  busca_scenario_free(&sc);
  return 0;
}
