/* fuzz_statefile.c - state files (busca_statefile_parse) and loading them
 * onto a road (busca_state_apply): either an error with a one-line message,
 * or a state whose road passes busca_road_check, stepped a few times. */
#include <string.h>

#include "busca_road.h"
#include "busca_run.h"
#include "busca_statefile.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  busca_state state;
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_status st = busca_statefile_parse((const char *)data, size, "fuzz.csv", &state, &diag);
  FUZZ_REQUIRE_MESSAGE(st, diag);
  if (st != BUSCA_OK) {
    FUZZ_REQUIRE(state.count == 0);
    busca_state_free(&state);
    return 0;
  }
  for (size_t k = 0; k < state.count; ++k) {
    const busca_state_item *it = &state.items[k];
    FUZZ_REQUIRE(it->kind == BUSCA_ITEM_CAR || it->kind == BUSCA_ITEM_BUS ||
                 it->kind == BUSCA_ITEM_PASSENGER);
  }
  busca_road_def def = busca_road_def_default();
  def.cells = 40;
  def.lanes = 2;
  def.bus_fraction = 0.5;
  def.alpha = 0.2;
  def.stop_spacing = 2;
  busca_road *road = busca_road_create(&def, &diag);
  FUZZ_REQUIRE(road != NULL);
  busca_road_seed(road, 1, 0);
  busca_road_clear(road);
  memset(&diag, 0, sizeof diag);
  st = busca_state_apply(&state, road, &diag);
  FUZZ_REQUIRE_MESSAGE(st, diag);
  if (st == BUSCA_OK) {
    for (int t = 0; t < 8; ++t) {
      busca_road_step(road);
      FUZZ_REQUIRE(busca_road_check(road, &diag) == BUSCA_OK);
    }
  }
  busca_road_destroy(road);
  busca_state_free(&state);
  return 0;
}
