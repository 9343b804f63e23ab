/* test_netsim.c - the CA's pickup rules in a hand-made SUMO scenario: the
 * network of tests/data/netsim (one signalised junction J; lines A W->J->E
 * and B S->J->E share the stop "shared" after J; a1 and b1 before it),
 * built by netconvert at test time (fixture sumo_netsim_network). Each case
 * writes its own routes (buses at known times) and runs one SUMO session:
 * test_netsim <case>. */
#define _POSIX_C_SOURCE 200809L

#include "busca_netsim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../check.h"

#ifndef BUSCA_TEST_TMP
#define BUSCA_TEST_TMP "."
#endif
#ifndef BUSCA_NETSIM_NET
#define BUSCA_NETSIM_NET "cross.net.xml"
#endif

static char case_dir[2048];

/* A bus of line A (W -> J -> E) or B (S -> J -> E) leaving at `depart` s. */
#define BUS_A(id, depart)                                                                     \
  "  <vehicle id=\"" id "\" type=\"bus\" depart=\"" depart "\" line=\"A\" departSpeed=\"max\">" \
  "<route edges=\"WJ JE\"/></vehicle>\n"
#define BUS_B(id, depart)                                                                     \
  "  <vehicle id=\"" id "\" type=\"bus\" depart=\"" depart "\" line=\"B\" departSpeed=\"max\">" \
  "<route edges=\"SJ JE\"/></vehicle>\n"

static const char *const BUS_TYPE =
    "  <vType id=\"bus\" vClass=\"bus\" length=\"12\" minGap=\"1\" accel=\"1.2\" decel=\"4.0\" "
    "maxSpeed=\"13.89\" sigma=\"0\"/>\n"
    "  <vType id=\"car\" vClass=\"passenger\" length=\"5\" minGap=\"2.5\" sigma=\"0\"/>\n";

static const char *const STOPS =
    "<additional>\n"
    "  <busStop id=\"a1\" lane=\"WJ_0\" startPos=\"180\" endPos=\"200\"/>\n"
    "  <busStop id=\"b1\" lane=\"SJ_0\" startPos=\"180\" endPos=\"200\"/>\n"
    "  <busStop id=\"shared\" lane=\"JE_0\" startPos=\"280\" endPos=\"300\"/>\n"
    "</additional>\n";

static void write_file(const char *name, const char *text, char *path, size_t size) {
  snprintf(path, size, "%s/%s", case_dir, name);
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

/* A scenario of the test network with these vehicles (inside <routes>). */
typedef struct scenario {
  char routes[4096], stops[4096], config[4096];
  busca_sumocfg cfg;
} scenario;

static int scenario_make(scenario *s, const char *vehicles, const char *config_extra) {
  static char text[16384];
  int before = failures;
  snprintf(text, sizeof text, "<routes>\n%s%s</routes>\n", BUS_TYPE, vehicles);
  write_file("test.rou.xml", text, s->routes, sizeof s->routes);
  write_file("test.add.xml", STOPS, s->stops, sizeof s->stops);
  s->config[0] = '\0';
  busca_diag diag;
  if (config_extra) {
    snprintf(text, sizeof text,
             "<configuration>\n  <input>\n    <net-file value=\"%s\"/>\n"
             "    <route-files value=\"%s\"/>\n    <additional-files value=\"%s\"/>\n"
             "  </input>\n  %s\n</configuration>\n",
             BUSCA_NETSIM_NET, s->routes, s->stops, config_extra);
    write_file("test.sumocfg", text, s->config, sizeof s->config);
    CHECK_OK(busca_sumocfg_read(s->config, &s->cfg, &diag), &diag);
    return failures == before;
  }
  CHECK_OK(busca_sumocfg_from_files(BUSCA_NETSIM_NET, s->routes, s->stops, &s->cfg, &diag),
           &diag);
  return failures == before;
}

static busca_netsim_def def_for(const scenario *s) {
  busca_netsim_def d = busca_netsim_def_default();
  d.scenario = &s->cfg;
  d.config = s->config[0] ? s->config : NULL;
  d.step_length = 0.165;
  d.alpha = 0;
  d.transient = 0;
  d.steps = 300;
  return d;
}

static long place(const busca_netsim *n, const char *id) {
  long p = busca_netsim_place_find(n, id);
  CHECK(p >= 0);
  return p;
}

/* Bus by SUMO id; *out is zeroed (id NULL) if it never departed. */
static int bus_by_id(const busca_netsim *n, const char *id, busca_netsim_bus *out) {
  memset(out, 0, sizeof *out);
  out->stand_place = out->target = out->next_place = -1;
  for (size_t i = 0; i < busca_netsim_bus_count(n); ++i) {
    busca_netsim_bus b;
    busca_netsim_bus_get(n, i, &b);
    if (b.id && !strcmp(b.id, id)) {
      *out = b;
      return 1;
    }
  }
  return 0;
}

typedef busca_status (*step_hook)(busca_netsim *n, void *user);

/* Runs the def's steps, calling hook after each CA step; NULL (and the
 * scenario freed) if SUMO did not start. */
static busca_netsim *run(scenario *s, const busca_netsim_def *d, step_hook hook, void *user,
                         void (*before)(busca_netsim *)) {
  busca_diag diag;
  busca_netsim *n = busca_netsim_create(d, 0, &diag);
  CHECK(n != NULL);
  if (!n) {
    fprintf(stderr, "create: %s\n", diag.message);
    busca_sumocfg_free(&s->cfg);
    return NULL;
  }
  if (before) before(n);
  while (busca_netsim_time(n) < d->transient + d->steps) {
    busca_status st = busca_netsim_step(n, &diag);
    CHECK_OK(st, &diag);
    if (st != BUSCA_OK) break;
    if (hook && hook(n, user) != BUSCA_OK) break;
  }
  return n;
}

static void finish(busca_netsim *n, scenario *s) {
  busca_diag diag;
  if (n) CHECK_OK(busca_netsim_destroy(n, &diag), &diag);
  busca_sumocfg_free(&s->cfg);
}

static void print_bus(const char *what, const busca_netsim_bus *b) {
  printf("%s %s: load %d boarded %lld passed %lld stood at place %ld from %.2f to %.2f s\n",
         what, b->id ? b->id : "?", b->load, (long long)b->boarded, (long long)b->passed,
         b->stand_place, b->stand_time, b->leave_time);
}

/* ---- the shared stop: the first bus to come serves it ------------------------------ */

typedef struct shared_ctx {
  int added;
} shared_ctx;

static void one_at_shared(busca_netsim *n) {
  busca_netsim_place_add_passenger(n, (size_t)place(n, "shared"));
}

/* Once A1 has served `shared` and B1 still heads for it, a second
 * passenger comes: B1 (the next bus to come) serves it. */
static busca_status second_passenger(busca_netsim *n, void *user) {
  shared_ctx *c = user;
  busca_netsim_bus a, b;
  if (c->added || !bus_by_id(n, "A1", &a) || !bus_by_id(n, "B1", &b)) return BUSCA_OK;
  long s = place(n, "shared");
  if (a.stand_place == s && a.phase == 0 && b.next_place == s && b.next_gap > 40) {
    busca_netsim_place_add_passenger(n, (size_t)s);
    c->added = 1;
  }
  return BUSCA_OK;
}

static void test_first_bus(void) {
  scenario s;
  /* both leave at t = 0, 400 m before J; east-west has green first, so A1
   * comes to "shared" first and B1 (from the south, red until 33 s) second */
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     BUS_B("B1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.steps = 150;
  shared_ctx ctx = {0};
  busca_netsim *n = run(&s, &d, second_passenger, &ctx, one_at_shared);
  if (!n) return;
  busca_netsim_bus a, b;
  bus_by_id(n, "A1", &a);
  bus_by_id(n, "B1", &b);
  print_bus("line A", &a);
  print_bus("line B", &b);
  long sh = place(n, "shared");
  CHECK(a.boarded == 1 && a.stand_place == sh);
  CHECK(ctx.added == 1);
  CHECK(b.boarded == 1 && b.stand_place == sh);
  CHECK(a.stand_time < b.stand_time);
  CHECK(busca_netsim_place_waiting(n, (size_t)sh) == 0);
  busca_netsim_place_stats ps;
  busca_netsim_place_get(n, (size_t)sh, &ps);
  CHECK(ps.boarded == 2 && ps.stop_events == 2 && ps.bus_passings == 2 && ps.headways == 1);
  CHECK(strcmp(ps.line, "A") == 0);
  finish(n, &s);
}

/* ---- a full bus passes ------------------------------------------------------------- */

static void a1_and_shared(busca_netsim *n) {
  busca_netsim_place_add_passenger(n, (size_t)place(n, "a1"));
  busca_netsim_place_add_passenger(n, (size_t)place(n, "shared"));
}

static void test_full_bus(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     BUS_A("A2", "40"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.capacity = 1;
  d.steps = 150;
  busca_netsim *n = run(&s, &d, NULL, NULL, a1_and_shared);
  if (!n) return;
  busca_netsim_bus a1, a2;
  bus_by_id(n, "A1", &a1);
  bus_by_id(n, "A2", &a2);
  print_bus("first", &a1);
  print_bus("second", &a2);
  CHECK(a1.boarded == 1 && a1.load == 1 && a1.stand_place == place(n, "a1"));
  CHECK(a1.passed == 0); /* a full bus treats the stops as empty */
  CHECK(a2.boarded == 1 && a2.stand_place == place(n, "shared"));
  busca_netsim_totals t;
  busca_netsim_totals_get(n, &t);
  CHECK(t.passed == 0 && t.stop_events == 2);
  finish(n, &s);
}

/* ---- a bus that cannot brake in time passes ---------------------------------------- */

typedef struct late_ctx {
  double gap, brake;
  int added;
} late_ctx;

/* A passenger appears at "shared" when A1 is nearer than its braking
 * distance v^2 / (2 a_dec). */
static busca_status late_passenger(busca_netsim *n, void *user) {
  late_ctx *c = user;
  busca_netsim_bus a;
  if (c->added || !bus_by_id(n, "A1", &a)) return BUSCA_OK;
  double a_ms = 1 * 5.5 / (1.65 * 1.65), brake = a.speed * a.speed / (2 * a_ms);
  if (a.next_place == place(n, "shared") && a.next_gap > 2 && a.next_gap < brake - 2) {
    busca_netsim_place_add_passenger(n, (size_t)a.next_place);
    c->added = 1;
    c->gap = a.next_gap;
    c->brake = brake;
  }
  return BUSCA_OK;
}

static void test_too_late(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.a_dec = 1; /* 2.02 m/s^2: a braking distance of 48 m at 13.89 m/s */
  d.steps = 80;
  late_ctx ctx = {NAN, NAN, 0};
  busca_netsim *n = run(&s, &d, late_passenger, &ctx, NULL);
  if (!n) return;
  busca_netsim_bus a;
  bus_by_id(n, "A1", &a);
  print_bus("bus", &a);
  printf("passenger appeared %.1f m ahead, braking needs %.1f m\n", ctx.gap, ctx.brake);
  long sh = place(n, "shared");
  CHECK(ctx.added == 1);
  CHECK(a.passed == 1 && a.boarded == 0 && a.stand_place == -1);
  CHECK(busca_netsim_place_waiting(n, (size_t)sh) == 1);
  busca_netsim_place_stats ps;
  busca_netsim_place_get(n, (size_t)sh, &ps);
  CHECK(ps.passed == 1 && ps.bus_passings == 1 && ps.stop_events == 0);
  finish(n, &s);
}

/* ---- dwell: T_wait CA steps per boarding ------------------------------------------- */

typedef struct dwell_ctx {
  int added;
} dwell_ctx;

static void three_at_a1(busca_netsim *n) {
  for (int k = 0; k < 3; ++k) busca_netsim_place_add_passenger(n, (size_t)place(n, "a1"));
}

/* One more passenger comes while the bus boards. */
static busca_status latecomer(busca_netsim *n, void *user) {
  dwell_ctx *c = user;
  busca_netsim_bus a;
  if (!c->added && bus_by_id(n, "A1", &a) && a.phase == 2) {
    busca_netsim_place_add_passenger(n, (size_t)place(n, "a1"));
    c->added = 1;
  }
  return BUSCA_OK;
}

static void dwell_case(int waiting, int dwell, int boardings) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.waiting = waiting;
  d.dwell = dwell;
  d.steps = 80;
  dwell_ctx ctx = {0};
  busca_netsim *n = run(&s, &d, latecomer, &ctx, three_at_a1);
  if (!n) return;
  busca_netsim_bus a;
  bus_by_id(n, "A1", &a);
  print_bus("bus", &a);
  double want = boardings * dwell * 1.65, stood = a.leave_time - a.stand_time;
  printf("stood %.3f s for %d boardings of %d CA steps (%.3f s)\n", stood, boardings, dwell,
         want);
  CHECK(a.boarded == boardings && a.stand_place == place(n, "a1"));
  CHECK(stood >= want - d.step_length - 1e-6 && stood <= want + 2 * d.step_length + 1e-6);
  busca_netsim_place_stats ps;
  busca_netsim_place_get(n, (size_t)place(n, "a1"), &ps);
  CHECK(ps.stop_events == 1 && fabs(ps.dwell_mean * 1.65 - stood) < 1e-9);
  finish(n, &s);
}

/* A queue: three waiting, a fourth who comes during the boarding also
 * boards: 4 x 2 CA steps. */
static void test_dwell(void) { dwell_case(BUSCA_NETSIM_QUEUE, 2, 4); }

/* The CA's cell holds one passenger (the others are refused): 3 CA steps. */
static void test_dwell_cell(void) { dwell_case(BUSCA_NETSIM_CELL, 3, 1); }

/* ---- buses arrive at their route's end --------------------------------------------- */

static void test_route_end(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     BUS_B("B1", "10")
                     "  <flow id=\"cars\" type=\"car\" from=\"WJ\" to=\"JE\" begin=\"0\" "
                     "end=\"60\" period=\"6\"/>\n",
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.alpha = 0.1;
  d.steps = 200; /* 330 s: every trip ends at E */
  busca_netsim *n = run(&s, &d, NULL, NULL, NULL);
  if (!n) return;
  busca_netsim_totals t;
  busca_observables o;
  busca_netsim_totals_get(n, &t);
  busca_netsim_result(n, &o, NULL);
  printf("%lld buses departed, %lld arrived; %lld vehicles; boarded %lld, waiting %lld\n",
         (long long)t.buses_departed, (long long)t.buses_arrived, (long long)o.vehicles,
         (long long)o.boarded, (long long)o.still_waiting);
  CHECK(t.buses_departed == 2 && t.buses_arrived == 2);
  CHECK(o.buses == 2 && o.vehicles == 12);
  busca_netsim_bus a;
  bus_by_id(n, "A1", &a);
  CHECK(!a.active && a.phase == 0);
  CHECK(o.boarded > 0 && o.still_waiting > 0 && t.teleports == 0);
  busca_diag diag;
  CHECK_OK(busca_netsim_check_served(n, &diag), &diag);
  finish(n, &s);
}

/* ---- the scenario's own stops ------------------------------------------------------ */

typedef struct stand_ctx {
  int standing; /* CA steps A1 stood within a cell of a1 */
} stand_ctx;

static busca_status count_standing(busca_netsim *n, void *user) {
  stand_ctx *c = user;
  busca_netsim_bus a;
  if (bus_by_id(n, "A1", &a) && a.active && a.speed < 0.1 && a.next_place == place(n, "a1") &&
      a.next_gap < 5.5)
    c->standing++;
  return BUSCA_OK;
}

static void two_at_a1(busca_netsim *n) {
  for (int k = 0; k < 2; ++k) busca_netsim_place_add_passenger(n, (size_t)place(n, "a1"));
}

static void one_at_a1(busca_netsim *n);

static int scheduled_case(int replace, int dwell, void (*before)(busca_netsim *),
                          busca_netsim_bus *out) {
  scenario s;
  if (!scenario_make(&s,
                     "  <vehicle id=\"A1\" type=\"bus\" depart=\"0\" line=\"A\" "
                     "departSpeed=\"max\"><route edges=\"WJ JE\"/>"
                     "<stop busStop=\"a1\" duration=\"20\"/></vehicle>\n",
                     NULL))
    return -1;
  busca_netsim_def d = def_for(&s);
  d.replace_stops = replace;
  d.dwell = dwell;
  d.steps = 80;
  stand_ctx ctx = {0};
  busca_netsim *n = run(&s, &d, count_standing, &ctx, before);
  if (!n) return -1;
  bus_by_id(n, "A1", out);
  finish(n, &s);
  return ctx.standing;
}

static void test_scheduled(void) {
  busca_netsim_bus a;
  /* nobody waits: the scheduled 20 s (12 CA steps) are kept */
  int kept = scheduled_case(0, 1, NULL, &a);
  printf("no passengers: stood %d CA steps at a1, boarded %lld\n", kept, (long long)a.boarded);
  CHECK(kept >= 12 && kept <= 13 && a.boarded == 0);
  /* two passengers of 10 CA steps each (33 s): the stop lasts longer */
  int longer = scheduled_case(0, 10, two_at_a1, &a);
  print_bus("two passengers", &a);
  printf("two passengers: stood %d CA steps\n", longer);
  CHECK(a.boarded == 2 && longer >= 19 && longer <= 21);
  CHECK(fabs(a.leave_time - a.stand_time - 33) < 1);
  /* one passenger of 1 CA step: boarded, and the bus still keeps its 20 s */
  int one = scheduled_case(0, 1, one_at_a1, &a);
  printf("one passenger: stood %d CA steps, boarded %lld\n", one, (long long)a.boarded);
  CHECK(a.boarded == 1 && one >= 12 && one <= 13);
  /* --replace-stops: nobody waits, the bus does not stop */
  int replaced = scheduled_case(1, 1, NULL, &a);
  printf("replaced: stood %d CA steps\n", replaced);
  CHECK(replaced == 0);
  /* --replace-stops with two passengers of 1 CA step each: it stands for
   * them (2 CA steps), not for the scheduled 20 s */
  int replaced2 = scheduled_case(1, 1, two_at_a1, &a);
  printf("replaced, two passengers: stood %d CA steps, boarded %lld\n", replaced2,
         (long long)a.boarded);
  CHECK(a.boarded == 2 && replaced2 >= 2 && replaced2 <= 3);
  CHECK(fabs(a.leave_time - a.stand_time - 2 * 1.65) < 0.5);
}

/* ---- teleports are counted, not errors --------------------------------------------- */

static void one_at_a1(busca_netsim *n) {
  busca_netsim_place_add_passenger(n, (size_t)place(n, "a1"));
}

static void test_teleports(void) {
  scenario s;
  /* a bus standing 40 CA steps (66 s) at a1 on the one-lane WJ; the cars
   * behind it wait longer than the scenario's time-to-teleport of 20 s */
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     "  <flow id=\"cars\" type=\"car\" from=\"WJ\" to=\"JE\" begin=\"2\" "
                     "end=\"40\" period=\"4\"/>\n",
                     "<processing><time-to-teleport value=\"20\"/></processing>"))
    return;
  busca_netsim_def d = def_for(&s);
  d.dwell = 40;
  d.steps = 120;
  busca_netsim *n = run(&s, &d, NULL, NULL, one_at_a1);
  if (!n) return;
  busca_netsim_totals t;
  busca_netsim_totals_get(n, &t);
  printf("%lld teleports\n", (long long)t.teleports);
  CHECK(t.teleports > 0);
  finish(n, &s);
}

/* ---- sidewalk cells along the bus lanes -------------------------------------------- */

static void test_lanes(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.sidewalk = BUSCA_NETSIM_LANES;
  d.waiting = BUSCA_NETSIM_CELL;
  d.alpha = 0.02;
  d.steps = 60;
  busca_netsim *n = run(&s, &d, NULL, NULL, NULL);
  if (!n) return;
  busca_netsim_totals t;
  busca_observables o;
  busca_netsim_totals_get(n, &t);
  busca_netsim_result(n, &o, NULL);
  busca_netsim_place_stats first;
  busca_netsim_place_get(n, 0, &first);
  printf("%lld cells, first %s; boarded %lld, passed %lld\n", (long long)t.places, first.id,
         (long long)o.boarded, (long long)t.passed);
  /* WJ (392.8 m) and JE (592.8 m) lanes 0: 72 + 108 cells, fronts 0, 5.5, ... */
  CHECK(t.places == 72 + 108);
  CHECK(strcmp(first.id, "JE_0@0") == 0 && first.pos == 0);
  CHECK(busca_netsim_place_find(n, "WJ_0@390.5") >= 0);
  CHECK(o.boarded > 0);
  finish(n, &s);
}

/* ---- --lines: only the chosen line's buses are buses --------------------------------- */

static void at_b1_and_shared(busca_netsim *n) {
  busca_netsim_place_add_passenger(n, (size_t)place(n, "b1"));
  busca_netsim_place_add_passenger(n, (size_t)place(n, "shared"));
}

static void test_lines(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     BUS_B("B1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  static const char *const only_a[] = {"A"};
  d.lines = only_a;
  d.n_lines = 1;
  d.alpha = 0.05;
  d.steps = 150;
  busca_netsim *n = run(&s, &d, NULL, NULL, at_b1_and_shared);
  if (!n) return;
  /* B1 is a car now: one bus, A1 */
  CHECK_EQ(busca_netsim_bus_count(n), 1);
  busca_netsim_bus a;
  CHECK(bus_by_id(n, "A1", &a));
  CHECK(!bus_by_id(n, "B1", &a));
  bus_by_id(n, "A1", &a);
  print_bus("line A", &a);
  busca_netsim_place_stats b1, sh;
  busca_netsim_place_get(n, (size_t)place(n, "b1"), &b1);
  busca_netsim_place_get(n, (size_t)place(n, "shared"), &sh);
  printf("b1: spawned %lld waiting %lld passings %lld; shared: boarded %lld passings %lld\n",
         (long long)b1.spawned, (long long)b1.still_waiting, (long long)b1.bus_passings,
         (long long)sh.boarded, (long long)sh.bus_passings);
  /* b1 is on no chosen bus's route: nobody appears there, nobody is served
   * (B1 passes it as a car), and that is no error with --lines */
  CHECK_EQ(b1.spawned, 0);
  CHECK_EQ(b1.bus_passings, 0);
  CHECK_EQ(busca_netsim_place_waiting(n, (size_t)place(n, "b1")), 1);
  CHECK(sh.boarded >= 1 && sh.bus_passings == 1 && strcmp(sh.line, "A") == 0);
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK_EQ(o.buses, 1);
  busca_diag diag;
  CHECK_OK(busca_netsim_check_served(n, &diag), &diag);
  finish(n, &s);
}

/* ---- --bus-types: the named types are the buses ------------------------------------ */

static void test_bus_types(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     "  <flow id=\"cars\" type=\"car\" from=\"WJ\" to=\"JE\" begin=\"0\" "
                     "end=\"30\" period=\"10\"/>\n",
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  static const char *const cars[] = {"car"};
  d.bus_types = cars;
  d.n_bus_types = 1;
  d.alpha = 0.05;
  d.steps = 150;
  busca_netsim *n = run(&s, &d, NULL, NULL, one_at_shared);
  if (!n) return;
  busca_netsim_totals t;
  busca_netsim_totals_get(n, &t);
  busca_netsim_bus a;
  printf("%lld buses departed (of type car)\n", (long long)t.buses_departed);
  /* the three cars (0, 10, 20 s) are the buses, the vClass-bus A1 is not */
  CHECK_EQ(t.buses_departed, 3);
  CHECK_EQ(busca_netsim_bus_count(n), 3);
  CHECK(!bus_by_id(n, "A1", &a));
  CHECK(bus_by_id(n, "cars.0", &a));
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK(o.boarded >= 1);
  finish(n, &s);
}

/* ---- --sigma overrides the scenario's vTypes ------------------------------------------ */

typedef struct speed_ctx {
  double lo, hi;
} speed_ctx;

/* A1's speed over CA steps 2..12 (on WJ, at most 160 m before J's signal). */
static busca_status track_speed(busca_netsim *n, void *user) {
  speed_ctx *c = user;
  busca_netsim_bus a;
  int64_t t = busca_netsim_time(n);
  if (t < 2 || t > 12 || !bus_by_id(n, "A1", &a) || isnan(a.speed)) return BUSCA_OK;
  if (a.speed < c->lo) c->lo = a.speed;
  if (a.speed > c->hi) c->hi = a.speed;
  return BUSCA_OK;
}

static void sigma_case(double sigma, speed_ctx *c) {
  scenario s;
  c->lo = INFINITY;
  c->hi = -INFINITY;
  /* a dawdling bus type (sigma 1), alone on the road */
  if (!scenario_make(&s,
                     "  <vType id=\"dawdler\" vClass=\"bus\" length=\"12\" minGap=\"1\" "
                     "accel=\"1.2\" decel=\"4.0\" maxSpeed=\"13.89\" sigma=\"1\"/>\n"
                     "  <vehicle id=\"A1\" type=\"dawdler\" depart=\"0\" line=\"A\" "
                     "departSpeed=\"max\"><route edges=\"WJ JE\"/></vehicle>\n",
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.sigma = sigma;
  d.steps = 13;
  busca_netsim *n = run(&s, &d, track_speed, c, NULL);
  if (!n) return;
  printf("sigma %g: A1's speed %.3f .. %.3f m/s in CA steps 2..12\n", sigma, c->lo, c->hi);
  finish(n, &s);
}

static void test_sigma(void) {
  speed_ctx own, zero;
  sigma_case(NAN, &own); /* the vType's sigma = 1: it dawdles */
  sigma_case(0, &zero);  /* --sigma 0: it keeps its speed */
  CHECK(own.hi - own.lo > 0.05);
  CHECK(zero.hi - zero.lo < 1e-6 && zero.lo > 10);
}

/* ---- insertion delays are normal events ---------------------------------------------- */

typedef struct insert_ctx {
  size_t after_first; /* buses registered after CA step 1 */
} insert_ctx;

static busca_status count_buses(busca_netsim *n, void *user) {
  insert_ctx *c = user;
  if (busca_netsim_time(n) == 1) c->after_first = busca_netsim_bus_count(n);
  return BUSCA_OK;
}

static void test_insertion_delay(void) {
  scenario s;
  /* four buses due at t = 0 at the start of the one-lane WJ: SUMO inserts
   * one when the one before has moved off its 13 m (length + minGap) */
  if (!scenario_make(&s,
                     BUS_A("A1", "0")
                     BUS_A("A2", "0")
                     BUS_A("A3", "0")
                     BUS_A("A4", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.alpha = 0.1;
  d.steps = 200;
  insert_ctx ctx = {0};
  busca_netsim *n = run(&s, &d, count_buses, &ctx, NULL);
  if (!n) return;
  busca_netsim_totals t;
  busca_netsim_totals_get(n, &t);
  printf("after CA step 1: %zu buses in; at the end %lld departed, %lld arrived\n",
         ctx.after_first, (long long)t.buses_departed, (long long)t.buses_arrived);
  CHECK(ctx.after_first < 4);
  CHECK_EQ(t.buses_departed, 4);
  CHECK_EQ(t.buses_arrived, 4);
  CHECK_EQ(t.teleports, 0);
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK(o.boarded > 0);
  finish(n, &s);
}

/* ---- headways and the CV at a stop ---------------------------------------------------- */

static void test_headways(void) {
  scenario s;
  /* a bus every 33 s (200 SUMO steps: departures fall on the step grid) on
   * line A, exact speeds (no dawdling, speedFactor 1), nobody waiting:
   * headway 33 / 1.65 = 20 CA steps at a1, before the signal, CV 0 */
  if (!scenario_make(&s,
                     "  <vType id=\"exact\" vClass=\"bus\" length=\"12\" minGap=\"1\" "
                     "accel=\"1.2\" decel=\"4.0\" maxSpeed=\"13.89\" sigma=\"0\" "
                     "speedFactor=\"1\" speedDev=\"0\"/>\n"
                     "  <route id=\"rA\" edges=\"WJ JE\"/>\n"
                     "  <flow id=\"A\" type=\"exact\" line=\"A\" route=\"rA\" begin=\"0\" "
                     "end=\"400\" period=\"33\" departSpeed=\"max\"/>\n",
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.steps = 300;
  busca_netsim *n = run(&s, &d, NULL, NULL, NULL);
  if (!n) return;
  busca_netsim_place_stats a1, sh;
  busca_netsim_place_get(n, (size_t)place(n, "a1"), &a1);
  busca_netsim_place_get(n, (size_t)place(n, "shared"), &sh);
  printf("a1: %lld passings, headway %.6f CV %.3g; shared (after the signal): %lld, %.4f CV %.3g\n",
         (long long)a1.bus_passings, a1.headway_mean, a1.headway_cv, (long long)sh.bus_passings,
         sh.headway_mean, sh.headway_cv);
  CHECK(a1.bus_passings >= 13);
  CHECK_EQ(a1.headways, a1.bus_passings - 1);
  CHECK_NEAR(a1.headway_mean, 20, 1e-6);
  CHECK(a1.headway_cv < 1e-6);
  CHECK(sh.headway_cv > a1.headway_cv); /* the signal at J spreads them */
  /* the row's headways are the first place's (a1) */
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK_EQ(o.bus_headways, a1.headways);
  CHECK(o.headway_mean == a1.headway_mean && o.headway_cv == a1.headway_cv);
  finish(n, &s);
}

/* ---- arrivals: Bernoulli(alpha) per place and CA step, only on bus routes ------------- */

static void test_arrivals(void) {
  scenario s;
  /* line A only: b1 is on no bus's route */
  if (!scenario_make(&s,
                     BUS_A("A1", "400"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.alpha = 0.3;
  d.steps = 400; /* 660 s: A1 departs at 400 s, so nobody boards before */
  busca_netsim *n = run(&s, &d, NULL, NULL, NULL);
  if (!n) return;
  busca_netsim_place_stats a1, b1;
  busca_netsim_place_get(n, (size_t)place(n, "a1"), &a1);
  busca_netsim_place_get(n, (size_t)place(n, "b1"), &b1);
  /* a1 is open from A1's departure, CA step 243 (400 s): 157 steps of 0.3 */
  long from = (long)ceil(400 / 1.65);
  double mean = (double)(d.steps - from + 1) * 0.3, sd = sqrt(mean * 0.7);
  printf("a1: %lld arrivals (%.1f +- %.1f expected), b1: %lld\n", (long long)a1.spawned, mean,
         sd, (long long)b1.spawned);
  CHECK(fabs((double)a1.spawned - mean) < 5 * sd);
  CHECK_EQ(b1.spawned, 0);
  busca_diag diag;
  busca_status st = busca_netsim_check_served(n, &diag);
  CHECK(st != BUSCA_OK);
  if (st != BUSCA_OK) CHECK_HAS(diag.message, "busStop b1 (lane SJ_0) is on no bus's route");
  finish(n, &s);
}

/* ---- the CA's cell: nobody appears beside a standing bus ------------------------------ */

static void test_cell_blocked(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.waiting = BUSCA_NETSIM_CELL;
  d.alpha = 1; /* a passenger at every free cell and step */
  d.dwell = 5;
  d.steps = 150;
  busca_netsim *n = run(&s, &d, NULL, NULL, NULL);
  if (!n) return;
  busca_netsim_bus a;
  bus_by_id(n, "A1", &a);
  print_bus("bus", &a);
  busca_netsim_place_stats a1, sh;
  busca_netsim_place_get(n, (size_t)place(n, "a1"), &a1);
  busca_netsim_place_get(n, (size_t)place(n, "shared"), &sh);
  /* one boarding at each stop: while the bus stands 5 CA steps beside the
   * cell, nobody new appears there (a queue would keep it forever) */
  CHECK_EQ(a1.boarded, 1);
  CHECK_EQ(sh.boarded, 1);
  CHECK_EQ(a.boarded, 2);
  CHECK(fabs(a1.dwell_mean - 5) <= 0.5);
  finish(n, &s);
}

/* ---- waits: mean, median and quartiles (type 7) of a stop's boardings ---------------- */

static void test_waits(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.dwell = 2;
  d.steps = 80;
  busca_netsim *n = run(&s, &d, NULL, NULL, three_at_a1);
  if (!n) return;
  busca_netsim_place_stats a1;
  busca_netsim_place_get(n, (size_t)place(n, "a1"), &a1);
  /* three waiting from CA step 0, boarded in steps b, b + 2, b + 4 */
  printf("a1: boarded %lld, waits mean %g median %g q1 %g q3 %g max %lld\n",
         (long long)a1.boarded, a1.wait_mean, a1.wait_median, a1.wait_q1, a1.wait_q3,
         (long long)a1.wait_max);
  CHECK_EQ(a1.boarded, 3);
  double b = (double)a1.wait_max - 4;
  CHECK(b >= 1);
  CHECK_NEAR(a1.wait_mean, b + 2, 1e-12);
  CHECK_NEAR(a1.wait_median, b + 2, 1e-12);
  CHECK_NEAR(a1.wait_q1, b + 1, 1e-12);
  CHECK_NEAR(a1.wait_q3, b + 3, 1e-12);
  /* the row's waits are the same three */
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK_EQ(o.boarded, 3);
  CHECK_NEAR(o.wait_mean, b + 2, 1e-12);
  finish(n, &s);
}

/* ---- a queue and a bus that fills up: it leaves the rest waiting ---------------------- */

static void test_full_queue(void) {
  scenario s;
  if (!scenario_make(&s,
                     BUS_A("A1", "0"),
                     NULL))
    return;
  busca_netsim_def d = def_for(&s);
  d.capacity = 2;
  d.dwell = 2;
  d.steps = 80;
  busca_netsim *n = run(&s, &d, NULL, NULL, three_at_a1);
  if (!n) return;
  busca_netsim_bus a;
  bus_by_id(n, "A1", &a);
  print_bus("bus", &a);
  long a1 = place(n, "a1");
  /* two boardings of 2 CA steps, then full: it leaves the third waiting and
   * passes shared without stopping (not counted as passing) */
  CHECK(a.boarded == 2 && a.load == 2 && a.stand_place == a1 && a.passed == 0);
  CHECK(fabs(a.leave_time - a.stand_time - 2 * 2 * 1.65) <= 2 * d.step_length + 1e-6);
  CHECK_EQ(busca_netsim_place_waiting(n, (size_t)a1), 1);
  busca_observables o;
  busca_netsim_result(n, &o, NULL);
  CHECK_EQ(o.still_waiting, 1);
  CHECK(!a.active);
  CHECK_EQ(o.full_buses, 0); /* A1 has arrived at E: no bus in the network */
  finish(n, &s);
}

int main(int argc, char **argv) {
  static const check_case cases[] = {
      {"first_bus", test_first_bus},   {"full_bus", test_full_bus},
      {"too_late", test_too_late},     {"dwell", test_dwell},
      {"dwell_cell", test_dwell_cell}, {"route_end", test_route_end},
      {"scheduled", test_scheduled},   {"teleports", test_teleports},
      {"lanes", test_lanes},           {"lines", test_lines},
      {"bus_types", test_bus_types},   {"sigma", test_sigma},
      {"insertion_delay", test_insertion_delay}, {"headways", test_headways},
      {"arrivals", test_arrivals},     {"cell_blocked", test_cell_blocked},
      {"waits", test_waits},           {"full_queue", test_full_queue}};
  if (argc == 2) {
    snprintf(case_dir, sizeof case_dir, "%s/netsim_%s", BUSCA_TEST_TMP, argv[1]);
    if (mkdir(case_dir, 0777) != 0 && errno != EEXIST) {
      perror(case_dir);
      return 1;
    }
  }
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
