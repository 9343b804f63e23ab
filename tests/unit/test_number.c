/* test_number.c - what a user types and what busca tells back: numbers
 * (busca_number_parse), the summary's reading of a state (busca_reading),
 * refusals and warnings before a run (busca_params_sanity), "did you mean"
 * (cli_suggest_flag), the default bus fraction. test_number <case>. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "busca_number.h"
#include "busca_params.h"
#include "busca_reading.h"
#include "busca_sanity.h"
#include "cli.h"

static int parses(const char *text, double want) {
  double x = -12345;
  if (!busca_number_parse(text, &x)) {
    fprintf(stderr, "'%s' refused\n", text);
    return 0;
  }
  if (x != want) fprintf(stderr, "'%s' gave %.17g, want %.17g\n", text, x, want);
  return x == want;
}

static void test_number(void) {
  CHECK(parses("0.3", 0.3));
  CHECK(parses("  -2 ", -2));
  CHECK(parses("1e-4", 1e-4));
  CHECK(parses(".5", 0.5));
  CHECK(parses("+7", 7));
  CHECK(parses("10^-1.6", pow(10.0, -1.6)));
  CHECK(parses("10^2", 100));
  CHECK(parses("10^-2", 0.01)); /* glibc's pow is correctly rounded */
  CHECK(parses("-10^-3", -0.001));
  CHECK(parses("1/3", 1.0 / 3.0));
  CHECK(parses("-1/4", -0.25));
  CHECK(parses("1/10^2", 0.01));
  CHECK(parses("10^-1/2", 0.05));
  const char *bad[] = {"",    " ",     "abc",    "1/0",   "1/",     "/3",  "10^",
                       "10^x", "1//3", "0x10",   "inf",   "nan",    "1e999", "10^400",
                       "1/3/4", "1 /3", "2^3",   "1,5",   "10^-1.6x", "- 1", NULL};
  for (int i = 0; bad[i]; ++i) {
    double x = 42;
    int ok = busca_number_parse(bad[i], &x);
    if (ok) fprintf(stderr, "'%s' accepted as %g\n", bad[i], x);
    CHECK(!ok && x == 42);
  }
  CHECK(!busca_number_parse(NULL, &(double){0}));
}

/* params through the parameter table: 10^E and A/B wherever a number is */
static void test_params(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  CHECK(busca_params_set(&p, "alpha", "10^-1.6", &d) == BUSCA_OK);
  CHECK(p.road.alpha == pow(10.0, -1.6));
  CHECK(busca_params_set(&p, "--bus-fraction", "1/3", &d) == BUSCA_OK);
  CHECK(p.road.bus_fraction == 1.0 / 3.0);
  CHECK(busca_params_set(&p, "cells", "10^3", &d) == BUSCA_OK);
  CHECK_EQ(p.road.cells, 1000);
  CHECK(busca_params_set(&p, "cells", "1000/3", &d) != BUSCA_OK); /* not an integer */
  CHECK(busca_params_set(&p, "density", "3/2", &d) != BUSCA_OK);  /* out of range */
  CHECK(strstr(d.message, "'3/2'"));

  /* the default bus fraction: all buses that fit, min(1, 1/N) */
  for (int lanes = 1; lanes <= 4; ++lanes) {
    busca_params q = busca_params_default();
    q.road.lanes = lanes;
    CHECK(busca_params_resolve(&q, &d) == BUSCA_OK);
    CHECK(q.road.bus_fraction == (lanes == 1 ? 1.0 : 1.0 / lanes));
  }
  busca_params q = busca_params_default();
  q.road.lanes = 3;
  q.road.bus_fraction = 1; /* given: still an error (MODEL.md) */
  CHECK(busca_params_resolve(&q, &d) == BUSCA_ERR_RANGE);
  CHECK(strstr(d.message, "at most 1/3"));
}

static busca_observables obs(double speed, int64_t buses, int64_t headways, double cv) {
  busca_observables o;
  memset(&o, 0, sizeof o);
  o.vehicles = 100;
  o.buses = buses;
  o.speed = speed;
  o.bus_headways = headways;
  o.headway_cv = cv;
  o.headway_mean = headways ? 5 : NAN;
  return o;
}

static void test_reading(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  /* free speed vmax - p_slow = 4.9; free flow from 0.9 x 4.9 = 4.41 */
  busca_observables o = obs(4.5, 100, 500, 3.0);
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_FREE_FLOW);
  o = obs(4.4, 100, 500, 3.0);
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_PLATOON);
  o = obs(0.5, 100, 299, 6.07); /* the default scenario's numbers */
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_PLATOON);
  o = obs(0.5, 100, 299, 1.0); /* CV 1 (random arrivals) is not bunched */
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_CONGESTED);
  o = obs(0.5, 100, 9, 6.0); /* too few headways to tell */
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_CONGESTED);
  o = obs(0.5, 1, 300, 6.0); /* one bus cannot bunch */
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_CONGESTED);
  o = obs(0.5, 0, 0, NAN); /* cars only, jammed */
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_CONGESTED);
  o = obs(0, 0, 0, NAN);
  o.vehicles = 0;
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_EMPTY);
  p.road.vmax = 2; /* free speed 1.9 */
  o = obs(1.8, 0, 0, NAN);
  CHECK_EQ(busca_reading_of(&p, &o), BUSCA_READING_FREE_FLOW);
  CHECK(!strcmp(busca_reading_name(BUSCA_READING_PLATOON), "platoon"));
  CHECK(!strcmp(busca_reading_name(BUSCA_READING_FREE_FLOW), "free flow"));
  CHECK(!strcmp(busca_reading_name(BUSCA_READING_CONGESTED), "congested"));
}

static void test_sanity(void) {
  busca_diag d;
  char warn[512];
  busca_params p = busca_params_default();
  CHECK(busca_params_set(&p, "density", "0.001", &d) == BUSCA_OK);
  CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  CHECK(busca_params_sanity(&p, 0, warn, sizeof warn, &d) == BUSCA_ERR_RANGE);
  CHECK(strstr(d.message, "0 vehicles") && strstr(d.message, "0.002"));
  /* with a state file the density does not place vehicles */
  CHECK(busca_params_sanity(&p, 1, warn, sizeof warn, &d) == BUSCA_OK && !warn[0]);
  p.road.density = 0.002; /* one vehicle */
  CHECK(busca_params_sanity(&p, 0, warn, sizeof warn, &d) == BUSCA_OK && !warn[0]);

  p = busca_params_default();
  p.road.stop_spacing = 7;
  CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  CHECK(busca_params_sanity(&p, 0, warn, sizeof warn, &d) == BUSCA_OK);
  CHECK(strstr(warn, "stop_spacing 7 does not divide cells 500") && strstr(warn, "72 stops") &&
        strstr(warn, "last gap 3 cells"));
  p.road.stop_spacing = 5;
  CHECK(busca_params_sanity(&p, 0, warn, sizeof warn, &d) == BUSCA_OK && !warn[0]);

  p = busca_params_default();
  p.road.bus_fraction = 0.005; /* 100 vehicles: floor(0.5) = 0 buses */
  CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  CHECK(busca_params_sanity(&p, 0, warn, sizeof warn, &d) == BUSCA_OK);
  CHECK(strstr(warn, "0 buses") && strstr(warn, "1/100"));
}

static int suggests(const char *command, const char *typed, const char *want) {
  const char *got = cli_suggest_flag(command, typed);
  if (!want) {
    if (got) fprintf(stderr, "%s %s: suggested %s\n", command, typed, got);
    return got == NULL;
  }
  if (!got || strcmp(got, want))
    fprintf(stderr, "%s %s: suggested %s, want %s\n", command, typed, got ? got : "none", want);
  return got && !strcmp(got, want);
}

static void test_suggest(void) {
  CHECK(suggests("run", "--densty", "--density"));
  CHECK(suggests("run", "--bus_fraction", "--bus-fraction"));
  CHECK(suggests("run", "--bus_fraction=0.5", "--bus-fraction"));
  CHECK(suggests("run", "-density", "--density"));
  CHECK(suggests("run", "--Density", "--density"));
  CHECK(suggests("run", "--timesries", "--timeseries"));
  CHECK(suggests("run", "--trails", "--trials"));
  CHECK(suggests("run", "--spacetim", "--spacetime"));
  CHECK(suggests("run", "--frobnicate", NULL));
  CHECK(suggests("sweep", "--dryrun", "--dry-run"));
  CHECK(suggests("sweep", "--thread", "--threads"));
  CHECK(suggests("sweep", "--densty", "--density")); /* parameter flags override the file */
  CHECK(suggests("bench", "--densty", NULL));         /* not an option of bench */
  CHECK(suggests("bench", "--secs", NULL));
  CHECK(suggests("bench", "--second", "--seconds"));
  CHECK(suggests("net", "--edge", "--edges"));
  CHECK(suggests("plot", "--legand", "--legend"));
  CHECK(suggests("plot", "--xlable", "--xlabel"));
  CHECK(suggests("analyze", "--treshold", "--threshold"));
  CHECK(suggests("sumo", "--car_following", "--car-following"));
  CHECK(suggests("sumo", "--densty", "--density"));
  CHECK(suggests("sumo -c", "--arrivals-per-hr", "--arrivals-per-hour"));
  CHECK(suggests("fcd", "--timeseris", "--timeseries"));
  CHECK(suggests("nosuchcommand", "--densty", NULL));
}

int main(int argc, char **argv) {
  static const struct {
    const char *name;
    void (*fn)(void);
  } cases[] = {{"parse", test_number},
               {"params", test_params},
               {"reading", test_reading},
               {"sanity", test_sanity},
               {"suggest", test_suggest}};
  if (argc != 2) {
    fprintf(stderr, "usage: test_number CASE\n");
    return 2;
  }
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i)
    if (!strcmp(argv[1], cases[i].name)) {
      cases[i].fn();
      return failures ? 1 : 0;
    }
  fprintf(stderr, "test_number: no case '%s'\n", argv[1]);
  return 2;
}
