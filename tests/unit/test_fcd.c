/* test_fcd.c - unit tests of the FCD reader and analysis (busca_fcd_read.h)
 * against hand-written files and against the CA's own FCD (busca_fcd.h).
 *
 * Usage: test_fcd CASE (one ctest entry per case) or test_fcd all. Files
 * are written in the working directory under names starting with "fcd_". */
#define _GNU_SOURCE /* mallinfo2 */

#include <malloc.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_fcd.h"
#include "busca_fcd_read.h"
#include "busca_outputs.h"
#include "busca_params.h"
#include "busca_run.h"

#include "../check.h"

/* Under AddressSanitizer malloc is ASan's, which mallinfo2 does not see:
 * ask ASan's allocator (declared here: its header is not always installed). */
#if defined(__SANITIZE_ADDRESS__)
#define BUSCA_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BUSCA_TEST_ASAN 1
#endif
#endif
#ifdef BUSCA_TEST_ASAN
size_t __sanitizer_get_current_allocated_bytes(void);
#endif

#ifndef BUSCA_TEST_DATA
#define BUSCA_TEST_DATA "tests/data"
#endif

/* Helpers ------------------------------------------------------------------ */

#define HEAD                                        \
  "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" \
  "<fcd-export>\n"

/* A vehicle record on lane e<edge>_<lane> at pos with speed (m/s). */
#define VEH(id, type, speed, pos, lane)                                            \
  "  <vehicle id=\"" id "\" x=\"1.00\" y=\"2.00\" angle=\"90.00\" type=\"" type \
  "\" speed=\"" speed "\" pos=\"" pos "\" lane=\"" lane "\" slope=\"0.00\"/>\n"

/* The ring of tests/data/fcd/ring12.xml: 12 cells, 2 lanes, 3 edges. */
static busca_net_def ring12(void) {
  busca_net_def net = busca_net_def_default();
  net.cells = 12;
  net.lanes = 2;
  net.cell_length = BUSCA_CELL_METRES;
  return net;
}

/* Analyses an in-memory document; returns the status, fills res and diag. */
static busca_status analyse_text(const char *xml, const busca_net_def *net,
                                 const busca_fcd_opts *opts, busca_fcd_result *res,
                                 busca_diag *diag) {
  busca_diag_clear(diag);
  busca_fcd_reader *r = busca_fcd_reader_open_memory(xml, strlen(xml), "mem.xml", diag);
  if (!r) return diag->status;
  busca_fcd_opts plain = busca_fcd_opts_default();
  plain.check_geometry = 0; /* the texts here do not bother with x,y */
  busca_status st = busca_fcd_analyse_reader(r, net, opts ? opts : &plain, res, diag);
  busca_fcd_reader_close(r);
  return st;
}

/* Expects analysing xml on ring12 to fail with status st and a message
 * containing `needle` (e.g. "mem.xml:4:"). */
static void expect_error(const char *xml, busca_status st, const char *needle) {
  busca_net_def net = ring12();
  busca_fcd_result res;
  busca_diag diag;
  busca_status got = analyse_text(xml, &net, NULL, &res, &diag);
  if (got != st) {
    fprintf(stderr, "expected status %s, got %s (%s) for needle '%s'\n",
            busca_status_str(st), busca_status_str(got), diag.message, needle);
    failures++;
  }
  CHECK_HAS(diag.message, needle);
  CHECK(strchr(diag.message, '\n') == NULL);
}

/* Reader ------------------------------------------------------------------- */

/* Events, values and lines of a small document; <person> and extra
 * attributes skipped; the reader keeps reporting the end. */
static void test_parse_memory(void) {
  const char *xml = HEAD
      "  <timestep time=\"0.50\">\n"                                   /* line 3 */
      "    <vehicle id=\"v&amp;1\" x=\"-1.5\" y=\"2e1\" angle=\"359.99\" type=\"car\" "
      "speed=\"3.25\" pos=\"10\" lane=\"e2_1\" acceleration=\"0.1\" signals=\"8\"/>\n"
      "    <person id=\"p\" x=\"0\" y=\"0\" angle=\"0\" speed=\"0\" pos=\"0\" edge=\"e0\"/>\n"
      "    <!-- a comment -->\n"
      "    <vehicle lane=\"e0_0\" pos=\"0.00\" speed=\"0.00\" type=\"bus\" angle=\"0\" "
      "y=\"0\" x=\"0\" id=\"b\"/>\n"                                    /* line 7 */
      "  </timestep>\n"
      "  <timestep time=\"1.5\"/>\n"                                   /* line 9 */
      "</fcd-export>\n";
  busca_diag diag;
  busca_fcd_reader *r = busca_fcd_reader_open_memory(xml, strlen(xml), "mem.xml", &diag);
  CHECK(r != NULL);
  if (!r) return;
  CHECK(isnan(busca_fcd_reader_time(r)));
  busca_fcd_event ev;
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_TIMESTEP);
  CHECK(busca_fcd_reader_time(r) == 0.5);
  CHECK(busca_fcd_reader_line(r) == 3);
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_VEHICLE);
  const busca_fcd_vehicle *v = busca_fcd_reader_vehicle(r);
  CHECK(!strcmp(v->id, "v&1"));
  CHECK(!strcmp(v->type, "car"));
  CHECK(!strcmp(v->lane, "e2_1"));
  CHECK(v->edge == 2 && v->lane_index == 1);
  CHECK(v->x == -1.5 && v->y == 20.0 && v->angle == 359.99);
  CHECK(v->speed == 3.25 && v->pos == 10.0 && v->time == 0.5);
  CHECK(v->line == 4);
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_VEHICLE);
  v = busca_fcd_reader_vehicle(r);
  CHECK(!strcmp(v->id, "b") && !strcmp(v->type, "bus") && v->edge == 0 && v->lane_index == 0);
  CHECK(v->line == 7);
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_TIMESTEP);
  CHECK(busca_fcd_reader_time(r) == 1.5 && busca_fcd_reader_line(r) == 9);
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_END);
  CHECK(busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_END);
  CHECK(busca_fcd_reader_timesteps(r) == 2);
  CHECK(busca_fcd_reader_records(r) == 2);
  CHECK(busca_fcd_reader_bytes(r) == (int64_t)strlen(xml));
  CHECK(busca_fcd_reader_size(r) == (int64_t)strlen(xml));
  CHECK(!strcmp(busca_fcd_reader_name(r), "mem.xml"));
  busca_fcd_reader_close(r);

  /* an empty export is a document without timesteps */
  r = busca_fcd_reader_open_memory(HEAD "</fcd-export>", strlen(HEAD "</fcd-export>"), "e",
                                   &diag);
  CHECK(r && busca_fcd_reader_next(r, &ev, &diag) == BUSCA_OK && ev == BUSCA_FCD_END);
  busca_fcd_reader_close(r);
  /* and after an error the reader refuses to go on */
  const char *bad = HEAD "<timestep time=\"x\"/></fcd-export>";
  r = busca_fcd_reader_open_memory(bad, strlen(bad), "bad", &diag);
  CHECK(r && busca_fcd_reader_next(r, &ev, &diag) == BUSCA_ERR_PARSE);
  CHECK(r && busca_fcd_reader_next(r, &ev, &diag) == BUSCA_ERR_STATE && ev == BUSCA_FCD_END);
  busca_fcd_reader_close(r);
}

/* Keeps the CA step records handed to on_record. */
typedef struct series {
  int n;
  busca_step_record ts[4];
} series;

static busca_status keep_record(void *user, const busca_step_record *r, busca_diag *diag) {
  series *s = user;
  if (s->n == 4) return busca_diag_set(diag, BUSCA_ERR_IO, "cannot keep more");
  s->ts[s->n++] = *r;
  return BUSCA_OK;
}

static double obs_value(const busca_observables *o, const char *column) {
  return busca_obs_double(busca_obs_find(column), o, 4);
}

/* The hand-computed results of tests/data/fcd/ring12.xml. */
static void test_parse_file(void) {
  busca_net_def net = ring12();
  busca_fcd_result res;
  busca_diag diag;
  busca_spacetime *st = NULL;
  series ser = {0};
  busca_fcd_opts opts = busca_fcd_opts_default();
  opts.spacetime_out = &st;
  opts.on_record = keep_record;
  opts.record_user = &ser;
  opts.from_step = 0; /* the initial state too: the whole file */
  const char *path = BUSCA_TEST_DATA "/fcd/ring12.xml";
  busca_status s = busca_fcd_analyse(path, &net, &opts, &res, &diag);
  CHECK(s == BUSCA_OK);
  if (s != BUSCA_OK) {
    fprintf(stderr, "%s\n", diag.message);
    return;
  }
  /* speeds (m/s) 0 and 10 at t = 0, 5 (bus) and 20 (car) at 1.65, none at
   * 3.3; m/s -> cells/step is x 1.65 / 5.5 = 0.3; L N = 24 */
  const busca_observables *o = &res.obs;
  CHECK(res.timesteps == 3 && res.steps == 3);
  CHECK(res.first_time == 0.0 && res.last_time == 3.3);
  CHECK_NEAR(res.dt, 1.65, 1e-12);
  CHECK(res.records == 4);
  CHECK(o->vehicles == 2 && res.vehicles_min == 0 && !res.vehicles_constant);
  CHECK(o->buses == 1);
  CHECK_NEAR(o->density, 4.0 / 3.0 / 24.0, 1e-12);
  CHECK_NEAR(o->flow, 35.0 * 0.3 / (3.0 * 24.0), 1e-12);
  CHECK_NEAR(o->flow_lane[0], 5.0 * 0.3 / (3.0 * 12.0), 1e-12);
  CHECK_NEAR(o->flow_lane[1], 30.0 * 0.3 / (3.0 * 12.0), 1e-12);
  CHECK(isnan(o->flow_lane[2]) && isnan(o->flow_lane[3]));
  CHECK_NEAR(obs_value(o, "flow_veh_h_lane"), 35.0 / 3.0 / (66.0 * 2.0) * 3600.0, 1e-9);
  CHECK_NEAR(obs_value(o, "speed_ms"), 8.75, 1e-12);
  CHECK_NEAR(obs_value(o, "speed_bus_ms"), 2.5, 1e-12);
  CHECK_NEAR(obs_value(o, "speed_car_ms"), 15.0, 1e-12);
  CHECK_NEAR(o->speed, 2.625, 1e-12);
  CHECK_NEAR(o->speed_bus, 0.75, 1e-12);
  CHECK_NEAR(o->speed_car, 4.5, 1e-12);
  /* what an FCD cannot know is missing */
  CHECK(o->boarded == -1 && o->spawned == -1 && o->still_waiting == -1 && isnan(o->wait_mean));
  CHECK(o->full_buses == -1 && o->t_cap == -1 && o->bus_headways == -1);
  CHECK(o->lane_changes == 0); /* followed by id: a and b keep their lanes */
  CHECK(isnan(o->load_bus)); /* no personNumber in the file */
  /* the time series: one record per CA step (one timestep each here) */
  CHECK(ser.n == 3);
  CHECK(ser.ts[0].step == 0 && ser.ts[1].step == 1 && ser.ts[2].step == 2);
  CHECK(ser.ts[0].vehicles == 2 && ser.ts[0].buses == 1 && ser.ts[0].cars == 1);
  CHECK_NEAR(ser.ts[0].rate_lane[0] + ser.ts[0].rate_lane[1], 10.0 * 0.3, 1e-12);
  CHECK_NEAR(ser.ts[1].rate_lane[0], 5.0 * 0.3, 1e-12);
  CHECK_NEAR(ser.ts[1].rate_lane[1], 20.0 * 0.3, 1e-12);
  CHECK(ser.ts[1].rate_lane[2] == 0.0);
  CHECK_NEAR(ser.ts[1].rate_bus, 1.5, 1e-12);
  CHECK_NEAR(ser.ts[1].rate_car, 6.0, 1e-12);
  CHECK(ser.ts[1].unknown & BUSCA_REC_NO_PASSENGERS);
  CHECK(ser.ts[2].vehicles == 0 && ser.ts[2].rate_lane[0] == 0.0 && ser.ts[2].rate_car == 0.0);
  CHECK(st != NULL);
  if (!st) return;
  /* bus: lane 0 cell 0, then pos 8.25 -> cell 1; car: e1 pos 11 = ring 33 m
   * -> lane 1 cell 6, then pos 22 = the end of e1 = ring 44 m -> cell 8 */
  CHECK(st->cells == 12 && st->lanes == 2 && st->first_step == 0 && st->steps == 3);
  CHECK(st->recorded == 3);
  uint8_t want[3][24];
  memset(want, BUSCA_ST_EMPTY, sizeof want);
  want[0][0] = BUSCA_ST_BUS;
  want[0][12 + 6] = BUSCA_ST_CAR;
  want[1][1] = BUSCA_ST_BUS;
  want[1][12 + 8] = BUSCA_ST_CAR;
  CHECK(memcmp(st->road, want, sizeof want) == 0);
  busca_spacetime_destroy(st);
}

/* Each error: status, file:line, the bad value. */
static void test_errors(void) {
  expect_error(HEAD "  <timestep time=\"0\">\n    <vehicle id=\"a\"\n  </timestep>\n",
               BUSCA_ERR_PARSE, "mem.xml:5: malformed XML");
  expect_error("<fcd-export>\n<timestep time=\"0\">\n", BUSCA_ERR_PARSE, "mem.xml:");
  expect_error("<?xml version=\"1.0\"?>\n<net version=\"1.9\"/>\n", BUSCA_ERR_PARSE,
               "mem.xml:2: root element <net> is not <fcd-export>");
  expect_error("", BUSCA_ERR_PARSE, "mem.xml");
  expect_error(HEAD VEH("a", "car", "0", "0", "e0_0") "</fcd-export>\n", BUSCA_ERR_PARSE,
               "mem.xml:3: <vehicle> outside a <timestep>");
  expect_error(HEAD "<timestep time=\"0\"/>\n" VEH("a", "car", "0", "0", "e0_0")
                   "</fcd-export>\n",
               BUSCA_ERR_PARSE, "mem.xml:4: <vehicle> outside a <timestep>");
  expect_error(HEAD "<timestep time=\"0\"><timestep time=\"1\"/></timestep></fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:3: <timestep> inside another element");
  expect_error(HEAD "<timestep/></fcd-export>", BUSCA_ERR_PARSE,
               "mem.xml:3: <timestep> has no time attribute");
  expect_error(HEAD "<timestep time=\"1,5\"/></fcd-export>", BUSCA_ERR_PARSE,
               "mem.xml:3: <timestep> time=\"1,5\" is not a finite number");
  expect_error(HEAD "<timestep time=\"0\">\n<vehicle id=\"a\" x=\"1\" y=\"2\" angle=\"0\" "
                   "type=\"car\" pos=\"0\" lane=\"e0_0\"/>\n</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:4: <vehicle id=\"a\"> has no speed attribute");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "fast", "0", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:4: <vehicle> attribute speed=\"fast\" is not a finite");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "nan", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "pos=\"nan\"");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "1e400", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "pos=\"1e400\"");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "pos=\"\"");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "0", ":n0_0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:4: vehicle 'a' on lane ':n0_0_0': unknown lane id");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "0", "e1_")
                   "</timestep></fcd-export>",
               BUSCA_ERR_PARSE, "lane 'e1_'");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "0", "e3_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_RANGE, "mem.xml:4: vehicle 'a' on lane 'e3_0': not in the ring of 3 edges");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "0", "e0_2")
                   "</timestep></fcd-export>",
               BUSCA_ERR_RANGE, "and 2 lanes (index 0..1)");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "22.10", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_RANGE, "mem.xml:4: vehicle 'a' at pos 22.10 on lane 'e0_0', outside its "
                                "edge of 22.00 m");
  expect_error(HEAD "<timestep time=\"0\">\n" VEH("a", "car", "1", "-0.5", "e0_0")
                   "</timestep></fcd-export>",
               BUSCA_ERR_RANGE, "at pos -0.50");
  expect_error(HEAD "<timestep time=\"0\"/>\n<timestep time=\"1\"/>\n<timestep time=\"2\"/>\n"
                   "<timestep time=\"3.5\"/>\n</fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:6: timestep time 3.5 follows 2: spacing 1.5 s differs");
  expect_error(HEAD "<timestep time=\"1\"/>\n<timestep time=\"1\"/>\n</fcd-export>",
               BUSCA_ERR_PARSE, "mem.xml:4: timestep time 1 after 1: times must increase");
  expect_error(HEAD "</fcd-export>", BUSCA_ERR_RANGE, "mem.xml: no timesteps in the file");
}

/* x,y against the ring: a wrong L or N that keeps every lane id and pos
 * valid is still caught; the check can be turned off. */
static void test_geometry(void) {
  const char *path = BUSCA_TEST_DATA "/fcd/ring12.xml";
  busca_fcd_result res;
  busca_diag diag;
  busca_net_def net = ring12();
  net.cells = 13; /* edges of 4, 4, 5 cells: every pos still fits */
  CHECK(busca_fcd_analyse(path, &net, NULL, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "ring12.xml:10: vehicle 'bus0' at x,y 15.30,0.00 is 0.88 m from "
                          "lane 'e0_0' pos 0.00 on a ring of 13 cells, 2 lanes, 3 edges");
  net = ring12();
  net.lanes = 3;
  CHECK(busca_fcd_analyse(path, &net, NULL, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "is 3.20 m from lane 'e0_0'");
  busca_fcd_opts o = busca_fcd_opts_default();
  o.check_geometry = 0;
  o.from_step = 0;
  CHECK(busca_fcd_analyse(path, &net, &o, &res, &diag) == BUSCA_OK && res.records == 4);
  CHECK(isnan(res.obs.flow_lane[3]) && res.obs.flow_lane[2] == 0.0);
  net = ring12();
  CHECK(busca_fcd_analyse(path, &net, NULL, &res, &diag) == BUSCA_OK);
}

/* Line numbers past 65535 (libxml2 keeps 16 bits unless told otherwise),
 * for records and for malformed XML. */
static void test_big_lines(void) {
  const int n = 70000;
  size_t cap = (size_t)n * 32 + 1024, len = 0;
  char *xml = malloc(cap);
  CHECK(xml != NULL);
  if (!xml) return;
  len += (size_t)snprintf(xml + len, cap - len, HEAD); /* 2 lines */
  for (int k = 0; k < n; ++k)
    len += (size_t)snprintf(xml + len, cap - len, "<timestep time=\"%d\"/>\n", k);
  size_t body = len; /* next line is n + 3 */
  snprintf(xml + body, cap - body,
           "<timestep time=\"%d\">\n" VEH("a", "car", "1", "0", "x0_0") "</timestep>\n"
           "</fcd-export>\n",
           n);
  char needle[64];
  snprintf(needle, sizeof needle, "mem.xml:%d: vehicle 'a' on lane 'x0_0'", n + 4);
  expect_error(xml, BUSCA_ERR_PARSE, needle);
  snprintf(xml + body, cap - body, "<timestep time=\"%d\">\n<vehicle\n", n);
  snprintf(needle, sizeof needle, "mem.xml:%d: malformed XML", n + 5);
  expect_error(xml, BUSCA_ERR_PARSE, needle);
  free(xml);
}

/* Every prefix of a valid file is an error naming the file (a line when the
 * XML is cut, except the empty prefix), never a crash. */
static void test_truncated(void) {
  const char *xml = HEAD "  <timestep time=\"0.00\">\n" VEH("a", "car", "1.00", "0.00", "e0_0")
      VEH("b", "bus", "2.00", "5.50", "e1_1") "  </timestep>\n  <timestep time=\"1.65\">\n"
      VEH("a", "car", "1.00", "1.00", "e0_0") "  </timestep>\n</fcd-export>\n";
  size_t n = strlen(xml);
  busca_net_def net = ring12();
  int bad = 0;
  for (size_t k = 0; k < n - 1; ++k) {
    char *cut = malloc(k + 1);
    memcpy(cut, xml, k);
    cut[k] = '\0';
    busca_diag diag;
    busca_fcd_result res;
    busca_fcd_reader *r = busca_fcd_reader_open_memory(cut, k, "cut.xml", &diag);
    busca_fcd_opts o = busca_fcd_opts_default();
    o.check_geometry = 0;
    busca_status st = r ? busca_fcd_analyse_reader(r, &net, &o, &res, &diag) : diag.status;
    busca_fcd_reader_close(r);
    if (st == BUSCA_OK || !strstr(diag.message, "cut.xml")) {
      if (!bad++) fprintf(stderr, "prefix of %zu bytes: %s\n", k, diag.message);
    }
    free(cut);
  }
  CHECK(bad == 0);
  busca_fcd_result res;
  busca_diag diag;
  CHECK(analyse_text(xml, &net, NULL, &res, &diag) == BUSCA_OK && res.records == 1);
  busca_fcd_opts whole = busca_fcd_opts_default();
  whole.from_step = 0; /* timestep 0 too */
  whole.check_geometry = 0;
  CHECK(analyse_text(xml, &net, &whole, &res, &diag) == BUSCA_OK);
  CHECK(res.records == 3);
}

/* Time window (from, to]: from exclusive, to inclusive, bounds within
 * BUSCA_FCD_TIME_EPS of a time equal to it; reading stops past `to`. */
static void test_window(void) {
  const char *xml = HEAD "<timestep time=\"0.00\">" VEH("a", "car", "1", "0", "e0_0")
      "</timestep>\n<timestep time=\"1.65\">" VEH("a", "car", "2", "0", "e0_0")
      "</timestep>\n<timestep time=\"3.30\">" VEH("a", "car", "4", "0", "e0_0")
      "</timestep>\n<timestep time=\"4.95\">" VEH("a", "car", "8", "0", "e0_0")
      "</timestep>\n<timestep time=\"6.60\"><vehicle/></timestep>\n</fcd-export>";
  busca_net_def net = ring12();
  busca_fcd_result res;
  busca_diag diag;
  busca_fcd_opts o = busca_fcd_opts_default();
  o.check_geometry = 0;
  o.from_time = 0.0;
  o.to_time = 4.95;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_OK); /* stops before line 7 */
  CHECK(res.timesteps == 3 && res.first_time == 1.65 && res.last_time == 4.95);
  CHECK_NEAR(obs_value(&res.obs, "speed_ms"), 14.0 / 3.0, 1e-12);
  o.from_time = 1.6502; /* within eps of 1.65: excluded */
  o.to_time = 3.2999;   /* within eps of 3.30: included */
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_OK);
  CHECK(res.timesteps == 1 && res.first_time == 3.3 && isnan(res.dt));
  CHECK_NEAR(obs_value(&res.obs, "speed_ms"), 4.0, 1e-12);
  o.from_time = 1.66; /* (1.66, 3.2999]: just 3.30 again */
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_OK && res.timesteps == 1);
  o.from_time = 1.7;
  o.to_time = 3.0;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "no timestep in the window (1.7, 3] s");
  o.from_time = 3.0;
  o.to_time = 3.0;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "bad time window");
  o.from_time = NAN;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_ERR_RANGE);
  /* the step window: CA step k is (1.65 (k-1), 1.65 k]; from and to inclusive */
  o = busca_fcd_opts_default();
  o.check_geometry = 0;
  o.from_step = 2;
  o.to_step = 3;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_OK); /* stops before line 7 */
  CHECK(res.steps == 2 && res.first_time == 3.3 && res.last_time == 4.95);
  CHECK_NEAR(obs_value(&res.obs, "speed_ms"), 6.0, 1e-12);
  o.from_step = 0; /* timestep 0 (the initial state) is step 0 */
  o.to_step = 0;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_OK);
  CHECK(res.steps == 1 && res.first_time == 0.0 && res.obs.speed * 5.5 / 1.65 == 1.0);
  o.from_step = 5;
  o.to_step = 4;
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "bad step window 5..4");
  o.to_step = 9;
  /* before the window, records are still read (and checked): 6.60 s is step 4 */
  CHECK(analyse_text(xml, &net, &o, &res, &diag) == BUSCA_ERR_PARSE);
  o.from_step = 6;
  const char *three = HEAD "<timestep time=\"0\"/>\n<timestep time=\"1.65\"/>\n</fcd-export>";
  CHECK(analyse_text(three, &net, &o, &res, &diag) == BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "no timestep in the window steps 6..9");
  /* the whole file includes the malformed last timestep */
  CHECK(analyse_text(xml, &net, NULL, &res, &diag) == BUSCA_ERR_PARSE);
  CHECK_HAS(diag.message, "mem.xml:11: <vehicle> has no id attribute");
  /* a non-uniform spacing outside the window does not matter */
  const char *gaps = HEAD "<timestep time=\"0\"/>\n<timestep time=\"5\"/>\n"
      "<timestep time=\"6\"/>\n<timestep time=\"7\"/>\n</fcd-export>";
  o = busca_fcd_opts_default();
  o.from_step = 0;
  CHECK(analyse_text(gaps, &net, &o, &res, &diag) == BUSCA_ERR_PARSE);
  o = busca_fcd_opts_default();
  o.check_geometry = 0;
  o.from_time = 0.0;
  CHECK(analyse_text(gaps, &net, &o, &res, &diag) == BUSCA_OK);
  /* 5 and 6 s are both in CA step 4 (4.95, 6.6], 7 s in step 5 */
  CHECK(res.timesteps == 3 && res.steps == 2 && res.dt == 1.0);
  CHECK(res.obs.density == 0.0 && res.obs.flow == 0.0 && isnan(res.obs.speed));
}

/* The caller's space-time buffer: rows in window order, extra rows dropped;
 * a buffer of the wrong shape is refused; the size limit. */
static void test_spacetime_buffer(void) {
  busca_net_def net = ring12();
  busca_diag diag;
  busca_fcd_result res;
  busca_spacetime *st = busca_spacetime_create(12, 2, 0, 1, &diag);
  CHECK(st != NULL);
  if (!st) return;
  memset(st->road, 7, 24);
  busca_fcd_opts o = busca_fcd_opts_default();
  o.from_time = 0.0;
  o.spacetime = st;
  CHECK(busca_fcd_analyse(BUSCA_TEST_DATA "/fcd/ring12.xml", &net, &o, &res, &diag) ==
        BUSCA_OK);
  CHECK(res.timesteps == 2 && res.spacetime_rows == 1 && st->recorded == 1);
  for (int k = 0; k < 24; ++k)
    CHECK(st->road[k] == (k == 1 ? BUSCA_ST_BUS : k == 20 ? BUSCA_ST_CAR : BUSCA_ST_EMPTY));
  busca_spacetime_destroy(st);
  st = busca_spacetime_create(13, 2, 0, 1, &diag);
  o.spacetime = st;
  CHECK(busca_fcd_analyse(BUSCA_TEST_DATA "/fcd/ring12.xml", &net, &o, &res, &diag) ==
        BUSCA_ERR_INVALID);
  CHECK_HAS(diag.message, "13 cells x 2 lanes for a ring of 12 x 2");
  busca_spacetime_destroy(st);
  busca_spacetime *grown = NULL;
  o = busca_fcd_opts_default();
  o.spacetime_out = &grown;
  o.spacetime_max_bytes = 2 * 24;
  o.from_step = 0;
  CHECK(busca_fcd_analyse(BUSCA_TEST_DATA "/fcd/ring12.xml", &net, &o, &res, &diag) ==
        BUSCA_ERR_RANGE);
  CHECK_HAS(diag.message, "ring12.xml:18: the space-time diagram of more than 2 timesteps");
  CHECK(grown == NULL);
  series full;
  memset(&full, 0, sizeof full);
  full.n = 4;
  o = busca_fcd_opts_default();
  o.on_record = keep_record;
  o.record_user = &full;
  CHECK(busca_fcd_analyse(BUSCA_TEST_DATA "/fcd/ring12.xml", &net, &o, &res, &diag) ==
        BUSCA_ERR_IO);
  CHECK_HAS(diag.message, "cannot keep more");
  CHECK(busca_fcd_analyse("fcd_missing.xml", &net, NULL, &res, &diag) == BUSCA_ERR_IO);
  CHECK_HAS(diag.message, "cannot open 'fcd_missing.xml'");
}

/* Round trip with the CA ------------------------------------------------------ */

/* Largest error of a speed read back from the FCD: the writer prints m/s
 * with 2 decimals (busca_fcd.c), so each record is off by at most half a
 * unit of the last place, 0.005 m/s; in cells/step that is 0.005 x 1.65 /
 * 5.5. Means of records keep that bound; 1e-12 covers double rounding. */
static const double SPEED_ROUNDING = 0.005 * BUSCA_STEP_SECONDS / BUSCA_CELL_METRES;
static const double SUM_EPS = 1e-12;

typedef struct roundtrip {
  busca_observables obs;
  busca_spacetime *st; /* the CA's own, steps T_tau+1 .. T_tau+T */
  int64_t records;
} roundtrip;

/* Runs realisation 0 of p writing its whole run as FCD to path and
 * recording its own space-time buffer of the measurement window. */
static int run_ca(const busca_params *p, const char *path, roundtrip *out) {
  busca_diag diag;
  memset(out, 0, sizeof *out);
  busca_fcd_writer *w = busca_fcd_writer_open(path, &p->road, 0, -1, &diag);
  out->st = busca_spacetime_create(p->road.cells, p->road.lanes, p->transient + 1, p->steps,
                                   &diag);
  CHECK(w && out->st);
  if (!w || !out->st) return 0;
  busca_hook_list list;
  busca_hook_list_init(&list);
  busca_hook_list_add(&list, busca_fcd_writer_hooks(w), &diag);
  busca_hook_list_add(&list, busca_spacetime_hooks(out->st), &diag);
  busca_run_hooks hooks = busca_hook_list_hooks(&list);
  busca_status s = busca_run_realisation(p, 0, NULL, &hooks, 0, &out->obs, &diag);
  if (s != BUSCA_OK) {
    fprintf(stderr, "run: %s\n", diag.message);
    busca_fcd_writer_abort(w);
    failures++;
    return 0;
  }
  out->records = busca_fcd_writer_records(w);
  s = busca_fcd_writer_finish(w, &diag);
  CHECK(s == BUSCA_OK);
  return s == BUSCA_OK;
}

/* The FCD of a CA run, analysed over its measurement window, gives the
 * flow, flow per lane and speeds the CA measured (to the FCD's rounding)
 * and the CA's space-time diagram cell for cell. */
static void check_roundtrip(const busca_params *p, const char *path) {
  roundtrip ca;
  if (!run_ca(p, path, &ca)) {
    busca_spacetime_destroy(ca.st);
    return;
  }
  int64_t total = p->transient + p->steps;
  CHECK(ca.records == (total + 1) * ca.obs.vehicles); /* timestep 0 is the initial state */
  busca_net_def net = busca_net_def_default();
  net.cells = p->road.cells;
  net.lanes = p->road.lanes;
  net.cell_length = BUSCA_CELL_METRES;
  busca_spacetime *st = NULL;
  busca_fcd_opts o = busca_fcd_opts_default();
  o.from_step = p->transient + 1; /* the CA's window, in its steps */
  o.to_step = p->transient + p->steps;
  o.spacetime_out = &st;
  busca_fcd_result res;
  busca_diag diag;
  busca_status s = busca_fcd_analyse(path, &net, &o, &res, &diag);
  CHECK(s == BUSCA_OK);
  if (s != BUSCA_OK) {
    fprintf(stderr, "%s\n", diag.message);
    busca_spacetime_destroy(ca.st);
    return;
  }
  const busca_observables *f = &res.obs;
  CHECK(res.timesteps == p->steps && res.steps == p->steps);
  CHECK_NEAR(res.first_time, (double)(p->transient + 1) * BUSCA_STEP_SECONDS, 0.005);
  CHECK_NEAR(res.dt, BUSCA_STEP_SECONDS, 1e-9);
  /* exact: vehicles, buses, density (counts), load_bus (personNumber) */
  CHECK(f->vehicles == ca.obs.vehicles && res.vehicles_constant);
  CHECK(f->buses == ca.obs.buses);
  CHECK(f->density == ca.obs.density);
  if (ca.obs.buses > 0) CHECK(f->load_bus == ca.obs.load_bus);
  else CHECK(isnan(f->load_bus) && isnan(ca.obs.load_bus));
  /* flow = mean over steps of sum(v) / (L N): n records of error <= SPEED_ROUNDING */
  double n = (double)ca.obs.vehicles, L = (double)p->road.cells;
  CHECK_NEAR(f->flow, ca.obs.flow, SPEED_ROUNDING * ca.obs.density + SUM_EPS);
  for (int k = 0; k < p->road.lanes; ++k) /* at most n records in a lane, over L */
    CHECK_NEAR(f->flow_lane[k], ca.obs.flow_lane[k], SPEED_ROUNDING * n / L + SUM_EPS);
  CHECK_NEAR(f->speed, ca.obs.speed, SPEED_ROUNDING + SUM_EPS);
  if (ca.obs.buses > 0) CHECK_NEAR(f->speed_bus, ca.obs.speed_bus, SPEED_ROUNDING + SUM_EPS);
  else CHECK(isnan(f->speed_bus) && isnan(ca.obs.speed_bus));
  if (ca.obs.buses < ca.obs.vehicles)
    CHECK_NEAR(f->speed_car, ca.obs.speed_car, SPEED_ROUNDING + SUM_EPS);
  else CHECK(isnan(f->speed_car) && isnan(ca.obs.speed_car));
  CHECK_NEAR(obs_value(f, "speed_ms"), f->speed * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS, 1e-9);
  CHECK_NEAR(obs_value(f, "flow_veh_h_lane"), f->flow * 3600.0 / BUSCA_STEP_SECONDS,
             1e-9); /* per cell per step -> veh/h */
  /* not in an FCD: passengers, capacity, vehicle identity */
  CHECK(f->boarded == -1 && f->t_cap == -1 && f->bus_headways == -1);
  /* lane changes: each vehicle followed by its id from timestep to timestep */
  CHECK(f->lane_changes == ca.obs.lane_changes);
  CHECK(ca.obs.flow > 0.05); /* the comparison above is not between zeros */
  CHECK(st != NULL);
  if (st) {
    CHECK(st->first_step == ca.st->first_step && st->steps == ca.st->steps);
    CHECK(st->cells == ca.st->cells && st->lanes == ca.st->lanes);
    CHECK(st->recorded == p->steps && ca.st->recorded == p->steps);
    size_t bytes = (size_t)p->steps * (size_t)p->road.lanes * (size_t)p->road.cells;
    CHECK(memcmp(st->road, ca.st->road, bytes) == 0);
    size_t occupied = 0;
    for (size_t k = 0; k < bytes; ++k) occupied += st->road[k] != BUSCA_ST_EMPTY;
    CHECK(occupied == (size_t)p->steps * (size_t)ca.obs.vehicles);
  }
  busca_spacetime_destroy(st);
  busca_spacetime_destroy(ca.st);
  remove(path);
}

/* One lane, buses only, passengers: the MODEL.md default road, shorter. */
static void test_roundtrip_one_lane(void) {
  busca_params p = busca_params_default();
  p.road.cells = 300;
  p.road.density = 0.2;
  p.transient = 60;
  p.steps = 150;
  busca_diag diag;
  CHECK(busca_params_resolve(&p, &diag) == BUSCA_OK);
  check_roundtrip(&p, "fcd_roundtrip_one_lane.xml");
}

/* Two lanes, half buses (all in lane 1), lane changes: per-lane flow. */
static void test_roundtrip_two_lanes(void) {
  busca_params p = busca_params_default();
  p.road.cells = 250;
  p.road.lanes = 2;
  p.road.density = 0.25;
  p.road.bus_fraction = 0.5;
  p.road.alpha = 0.05;
  p.transient = 50;
  p.steps = 120;
  p.seed = 7;
  busca_diag diag;
  CHECK(busca_params_resolve(&p, &diag) == BUSCA_OK);
  check_roundtrip(&p, "fcd_roundtrip_two_lanes.xml");
}

/* Constant memory ---------------------------------------------------------- */

/* Bytes the allocator has handed out and not yet taken back. */
static size_t heap_in_use(void) {
#ifdef BUSCA_TEST_ASAN
  return __sanitizer_get_current_allocated_bytes();
#else
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
#endif
}

typedef struct heap_probe {
  size_t base, peak, at_100;
  int64_t calls;
} heap_probe;

static void probe_heap(void *user, int64_t bytes, int64_t size) {
  (void)bytes;
  (void)size;
  heap_probe *h = user;
  size_t now = heap_in_use();
  if (now > h->peak) h->peak = now;
  if (++h->calls == 100) h->at_100 = now;
}

/* Writes a synthetic FCD of `steps` timesteps x `n` vehicles on a ring of
 * 1000 cells x 2 lanes; returns its size. */
static long write_big(const char *path, int steps, int n) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  fputs(HEAD, f);
  for (int t = 0; t < steps; ++t) {
    fprintf(f, "    <timestep time=\"%.2f\">\n", t * 1.65);
    for (int i = 0; i < n; ++i)
      fprintf(f,
              "        <vehicle id=\"car%d\" x=\"%.2f\" y=\"%.2f\" angle=\"%.2f\" "
              "type=\"car\" speed=\"%.2f\" pos=\"%.2f\" lane=\"e%d_%d\" slope=\"0.00\"/>\n",
              i, 100.0 + i, -50.0 + t, (i * 7) % 360 + 0.5, (double)((i + t) % 6) * 10 / 3,
              (double)((i * 3 + t) % 15) * 5.5, (i + t) % 64, i % 2);
    fputs("    </timestep>\n", f);
  }
  fputs("</fcd-export>\n", f);
  long size = ftell(f);
  return fclose(f) == 0 ? size : -1;
}

/* Reading ~20 MB (2000 timesteps) holds no more heap after timestep 100
 * than at its start, and stays within a small bound of it throughout. */
static void test_constant_memory(void) {
  const char *path = "fcd_constant_memory.xml";
  const int steps = 2000, n = 80;
  long size = write_big(path, steps, n);
  CHECK(size > 15 * 1000 * 1000);
  if (size < 0) return;
  busca_net_def net = busca_net_def_default();
  net.cells = 1000;
  net.lanes = 2;
  net.cell_length = BUSCA_CELL_METRES;
  heap_probe h = {0};
  busca_fcd_opts o = busca_fcd_opts_default();
  o.check_geometry = 0; /* synthetic x,y */
  o.from_step = 0;       /* from its first timestep, t = 0 */
  o.progress = probe_heap;
  o.progress_user = &h;
  h.base = h.peak = heap_in_use();
  busca_fcd_result res;
  busca_diag diag;
  busca_status s = busca_fcd_analyse(path, &net, &o, &res, &diag);
  CHECK(s == BUSCA_OK);
  if (s != BUSCA_OK) fprintf(stderr, "%s\n", diag.message);
  CHECK(res.timesteps == steps && res.records == (int64_t)steps * n);
  CHECK(res.bytes == size);
  CHECK(h.calls >= steps);
  /* the reader's buffers, parser and node caches: well under 1 MiB; what
   * grew with the file would be ~10 KB a timestep, 20 MB in all */
  size_t growth = h.peak - h.base;
  CHECK(growth < (size_t)1 << 20);
  CHECK(h.peak < h.at_100 + ((size_t)64 << 10));
  if (failures)
    fprintf(stderr, "heap: base %zu, after 100 timesteps %zu, peak +%zu bytes\n", h.base,
            h.at_100, growth);
  remove(path);
}

/* Driver ---------------------------------------------------------------------------- */

static const check_case cases[] = {
    {"parse_memory", test_parse_memory},
    {"parse_file", test_parse_file},
    {"errors", test_errors},
    {"geometry", test_geometry},
    {"big_lines", test_big_lines},
    {"truncated", test_truncated},
    {"window", test_window},
    {"spacetime_buffer", test_spacetime_buffer},
    {"roundtrip_one_lane", test_roundtrip_one_lane},
    {"roundtrip_two_lanes", test_roundtrip_two_lanes},
    {"constant_memory", test_constant_memory},
};

int main(int argc, char **argv) {
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
