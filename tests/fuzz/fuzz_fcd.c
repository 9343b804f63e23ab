/* fuzz_fcd.c - the FCD reader and its analysis (busca_fcd_read.h) on a
 * 50-cell, 2-lane ring: each event stream ends at the document's end or at
 * an error with a one-line message; a successful analysis gives counts and
 * a space-time diagram that fit the ring. */
#include <math.h>
#include <string.h>

#include "busca_fcd_read.h"
#include "fuzz.h"

static void read_events(const uint8_t *data, size_t size) {
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_fcd_reader *r = busca_fcd_reader_open_memory((const char *)data, size, "fuzz.fcd.xml",
                                                     &diag);
  FUZZ_REQUIRE(r != NULL);
  for (;;) {
    busca_fcd_event ev;
    memset(&diag, 0, sizeof diag);
    busca_status st = busca_fcd_reader_next(r, &ev, &diag);
    FUZZ_REQUIRE_MESSAGE(st, diag);
    if (st != BUSCA_OK || ev == BUSCA_FCD_END) break;
    if (ev == BUSCA_FCD_VEHICLE) {
      const busca_fcd_vehicle *v = busca_fcd_reader_vehicle(r);
      FUZZ_REQUIRE(v && v->id && v->type && v->lane);
      FUZZ_REQUIRE(isfinite(v->x) && isfinite(v->speed) && isfinite(v->pos));
    }
  }
  busca_fcd_reader_close(r);
}

static void analyse(const uint8_t *data, size_t size) {
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_fcd_reader *r = busca_fcd_reader_open_memory((const char *)data, size, "fuzz.fcd.xml",
                                                     &diag);
  FUZZ_REQUIRE(r != NULL);
  busca_net_def net = busca_net_def_default();
  net.cells = 50;
  net.lanes = 2;
  busca_fcd_opts opts = busca_fcd_opts_default();
  busca_spacetime *st_out = NULL;
  opts.spacetime_out = &st_out;
  opts.spacetime_max_bytes = 1 << 20;
  busca_fcd_result res;
  busca_status st = busca_fcd_analyse_reader(r, &net, &opts, &res, &diag);
  FUZZ_REQUIRE_MESSAGE(st, diag);
  if (st == BUSCA_OK) {
    FUZZ_REQUIRE(res.timesteps >= 1 && res.obs.vehicles >= res.vehicles_min);
    FUZZ_REQUIRE(st_out != NULL);
  }
  busca_spacetime_destroy(st_out);
  busca_fcd_reader_close(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  read_events(data, size);
  analyse(data, size);
  return 0;
}
