/* test_net.c - ring networks: geometry helpers, written files, and the
 * networks as SUMO loads them. One case per run: test_net <case>. */
#define _POSIX_C_SOURCE 200809L

#include "busca_net.h"
#include "busca_sumo.h"
#include "../check.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#ifndef BUSCA_TEST_TMP
#define BUSCA_TEST_TMP "."
#endif
#ifndef BUSCA_NET_DIR
#define BUSCA_NET_DIR "net"
#endif

static char case_dir[2048]; /* BUSCA_TEST_TMP/test_net_<case>: files of this case */

static void tmp_path(char *buf, size_t size, const char *name) {
  snprintf(buf, size, "%s/%s", case_dir, name);
}

/* ---- pure helpers -------------------------------------------------------- */

static void test_defaults(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  CHECK(d.cells == 500 && d.lanes == 1 && d.edges == 0);
  CHECK(d.cell_length == 5.5 && d.vmax == 16.67 && d.lane_width == 3.2);
  CHECK(busca_net_edge_count(&d) == 64);
  CHECK(busca_net_ring_length(&d) == 2750.0);
  CHECK_NEAR(busca_net_radius(&d) * 2.0 * 3.14159265358979323846, 2750.0, 1e-9);
  CHECK_OK(busca_net_def_check(&d, &diag), &diag);
}

static void expect_range(busca_net_def d, const char *word) {
  busca_diag diag;
  busca_diag_clear(&diag);
  CHECK(busca_net_def_check(&d, &diag) == BUSCA_ERR_RANGE);
  CHECK(strstr(diag.message, word) != NULL);
}

static void test_check(void) {
  busca_net_def d = busca_net_def_default();
  busca_net_def b;
  d.cells = 20;
  CHECK(busca_net_edge_count(&d) == 5);
  d.cells = 5;
  CHECK(busca_net_edge_count(&d) == 3);
  d.cells = 5120;
  CHECK(busca_net_edge_count(&d) == 64);
  d.edges = 10;
  CHECK(busca_net_edge_count(&d) == 10);
  b = d, b.cells = 2, b.edges = 0;
  expect_range(b, "cells");
  b = d, b.edges = 2;
  expect_range(b, "edges");
  b = d, b.cells = 9;
  expect_range(b, "edges");
  b = d, b.lanes = 0;
  expect_range(b, "lanes");
  b = d, b.lanes = BUSCA_NET_MAX_LANES + 1;
  expect_range(b, "lanes");
  b = d, b.cell_length = 0.0;
  expect_range(b, "cell length");
  b = d, b.vmax = -1.0;
  expect_range(b, "vmax");
  b = d, b.lane_width = NAN;
  expect_range(b, "lane width");
}

static void check_partition(int cells, int edges, double cell_length) {
  busca_net_def d = busca_net_def_default();
  double sum = 0.0, c;
  int e, i;
  d.cells = cells;
  d.edges = edges;
  d.cell_length = cell_length;
  e = busca_net_edge_count(&d);
  c = busca_net_ring_length(&d);
  for (i = 0; i < e; i++) {
    double len = busca_net_edge_length(&d, i);
    CHECK(len >= cell_length);
    CHECK(busca_net_edge_start(&d, i) == sum);
    sum += len;
  }
  CHECK(sum == c);
  CHECK(busca_net_edge_first_cell(&d, e) == cells);
  for (i = 0; i < 4000; i++) {
    double s = c * i / 4000.0 + 0.37 * (i % 3), pos, back;
    int edge = busca_net_locate(&d, s, &pos);
    CHECK(edge >= 0 && edge < e);
    CHECK(pos >= 0.0 && pos < busca_net_edge_length(&d, edge));
    back = busca_net_ring_pos(&d, edge, pos);
    CHECK_NEAR(back, fmod(s, c), 1e-9);
  }
  for (i = 0; i < e; i++) {
    double pos = -1.0;
    CHECK(busca_net_locate(&d, busca_net_edge_start(&d, i), &pos) == i);
    CHECK(pos == 0.0);
  }
}

static void test_partition(void) {
  double pos;
  busca_net_def d = busca_net_def_default();
  check_partition(500, 0, 5.5);
  check_partition(5120, 0, 5.5);
  check_partition(7, 3, 5.5);
  check_partition(101, 13, 7.5);
  check_partition(1000, 999, 5.5);
  /* wrapping */
  CHECK(busca_net_locate(&d, -1.0, &pos) == 63);
  CHECK_NEAR(pos, busca_net_edge_length(&d, 63) - 1.0, 1e-9);
  CHECK(busca_net_locate(&d, 2750.0 + 3.0, &pos) == 0);
  CHECK_NEAR(pos, 3.0, 1e-9);
  CHECK_NEAR(busca_net_ring_pos(&d, 63, busca_net_edge_length(&d, 63)), 0.0, 1e-9);
}

static void test_ids(void) {
  char buf[32];
  CHECK(busca_net_edge_id(12, buf, sizeof buf) == 3 && strcmp(buf, "e12") == 0);
  CHECK(busca_net_lane_id(63, 1, buf, sizeof buf) == 5 && strcmp(buf, "e63_1") == 0);
  CHECK(busca_net_edge_index("e0") == 0);
  CHECK(busca_net_edge_index("e63") == 63);
  CHECK(busca_net_edge_index("e") == -1);
  CHECK(busca_net_edge_index("e1_0") == -1);
  CHECK(busca_net_edge_index(":n0_0") == -1);
  CHECK(busca_net_edge_index(NULL) == -1);
}

static void test_xy(void) {
  busca_net_def d = busca_net_def_default();
  double x, y, a, c, r;
  int k, i;
  d.lanes = 2;
  c = busca_net_ring_length(&d);
  r = busca_net_radius(&d);
  CHECK_NEAR(busca_net_lane_radius(&d, 0), r + 1.5 * 3.2, 1e-12);
  CHECK_NEAR(busca_net_lane_radius(&d, 1), r + 0.5 * 3.2, 1e-12);
  for (k = 0; k < 2; k++) {
    for (i = 0; i < 100; i++) {
      busca_net_xy(&d, c * i / 100.0, k, &x, &y, &a);
      CHECK_NEAR(hypot(x, y), busca_net_lane_radius(&d, k), 1e-9);
      CHECK(a >= 0.0 && a < 360.0);
    }
  }
  busca_net_xy(&d, 0.0, 0, &x, &y, &a); /* east of the centre, heading north */
  CHECK(x > 0.0 && fabs(y) < 1e-9 && fabs(a) < 1e-9);
  busca_net_xy(&d, c / 4.0, 0, &x, &y, &a); /* north, heading west */
  CHECK(fabs(x) < 1e-9 && y > 0.0 && fabs(a - 270.0) < 1e-9);
  busca_net_xy(&d, c / 2.0, 1, &x, &y, &a); /* west, heading south */
  CHECK(x < 0.0 && fabs(a - 180.0) < 1e-9);
  busca_net_xy(&d, c / 2.0, 1, NULL, NULL, NULL);
}

/* ---- written files ------------------------------------------------------ */

static int count_temps(const char *dir) {
  DIR *dp = opendir(dir);
  struct dirent *de;
  int n = 0;
  if (dp == NULL) return -1;
  while ((de = readdir(dp)) != NULL) n += strncmp(de->d_name, ".busca_net_", 11) == 0;
  closedir(dp);
  return n;
}

static double attr_double(xmlNodePtr node, const char *name) {
  xmlChar *v = xmlGetProp(node, BAD_CAST name);
  double d = v ? strtod((const char *)v, NULL) : NAN;
  xmlFree(v);
  return d;
}

static int attr_is(xmlNodePtr node, const char *name, const char *value) {
  xmlChar *v = xmlGetProp(node, BAD_CAST name);
  int same = v != NULL && value != NULL && strcmp((const char *)v, value) == 0;
  int both_null = v == NULL && value == NULL;
  xmlFree(v);
  return same || both_null;
}

/* Largest distance between the vertices of a lane shape and the helper's
 * circle, and between its end points and the helper's x,y there. */
static void check_lane_shape(const busca_net_def *d, xmlNodePtr lane, int edge, int k) {
  xmlChar *shape = xmlGetProp(lane, BAD_CAST "shape");
  const char *p = (const char *)shape;
  double r = busca_net_lane_radius(d, k), x = 0, y = 0, fx = NAN, fy = NAN, hx, hy;
  int n = 0, used;
  CHECK(shape != NULL);
  if (shape == NULL) return;
  while (sscanf(p, "%lf,%lf%n", &x, &y, &used) == 2) {
    if (n++ == 0) fx = x, fy = y;
    CHECK_NEAR(hypot(x, y), r, 0.1);
    p += used;
  }
  CHECK(n >= 2);
  busca_net_xy(d, busca_net_edge_start(d, edge), k, &hx, &hy, NULL);
  CHECK_NEAR(fx, hx, 0.1);
  CHECK_NEAR(fy, hy, 0.1);
  busca_net_xy(d, busca_net_edge_start(d, edge + 1), k, &hx, &hy, NULL);
  CHECK_NEAR(x, hx, 0.1);
  CHECK_NEAR(y, hy, 0.1);
  xmlFree(shape);
}

static void check_edge(const busca_net_def *d, xmlNodePtr edge, double *lane_sums) {
  xmlNodePtr lane;
  char id[32];
  int k = 0, i;
  xmlChar *eid = xmlGetProp(edge, BAD_CAST "id");
  i = busca_net_edge_index((const char *)eid);
  xmlFree(eid);
  CHECK(i >= 0 && i < busca_net_edge_count(d));
  if (i < 0) return;
  for (lane = edge->children; lane; lane = lane->next) {
    if (lane->type != XML_ELEMENT_NODE || strcmp((const char *)lane->name, "lane") != 0) continue;
    busca_net_lane_id(i, k, id, sizeof id);
    CHECK(attr_is(lane, "id", id));
    CHECK_NEAR(attr_double(lane, "length"), busca_net_edge_length(d, i), 0.005);
    CHECK_NEAR(attr_double(lane, "speed"), d->vmax, 0.005);
    CHECK(attr_is(lane, "allow", NULL));
    CHECK(attr_is(lane, "disallow", k == 0 ? NULL : "bus"));
    check_lane_shape(d, lane, i, k);
    if (k < d->lanes) lane_sums[k] += attr_double(lane, "length");
    k++;
  }
  CHECK(k == d->lanes);
}

static void check_net_file(const busca_net_def *d, const char *path) {
  xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
  xmlNodePtr n;
  double sums[BUSCA_NET_MAX_LANES] = {0};
  int edges = 0, junctions = 0, k;
  CHECK(doc != NULL);
  if (doc == NULL) return;
  for (n = xmlDocGetRootElement(doc)->children; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (strcmp((const char *)n->name, "edge") == 0) {
      CHECK(attr_is(n, "function", NULL)); /* no internal edges */
      check_edge(d, n, sums);
      edges++;
    } else if (strcmp((const char *)n->name, "junction") == 0) {
      CHECK(attr_is(n, "intLanes", ""));
      junctions++;
    }
  }
  CHECK(edges == busca_net_edge_count(d));
  CHECK(junctions == busca_net_edge_count(d));
  for (k = 0; k < d->lanes; k++) CHECK_NEAR(sums[k], busca_net_ring_length(d), 0.01);
  xmlFreeDoc(doc);
}

static void test_write(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char path[4096];
  struct stat sb;
  d.lanes = 2;
  tmp_path(path, sizeof path, "net_write_500_2.net.xml");
  remove(path);
  CHECK_OK(busca_net_write(&d, path, &diag), &diag);
  CHECK(stat(path, &sb) == 0 && sb.st_size > 1000 && (sb.st_mode & 0444) == 0444);
  CHECK(count_temps(case_dir) == 0);
  check_net_file(&d, path);
  /* a small ring with few edges, and another cell length */
  d.cells = 40;
  d.lanes = 1;
  d.cell_length = 7.5;
  tmp_path(path, sizeof path, "net_write_40_1.net.xml");
  CHECK_OK(busca_net_write(&d, path, &diag), &diag);
  check_net_file(&d, path);
}

static void test_write_bad_dir(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char path[4096];
  tmp_path(path, sizeof path, "no/such/dir/x.net.xml");
  busca_diag_clear(&diag);
  CHECK(busca_net_write(&d, path, &diag) == BUSCA_ERR_IO);
  CHECK(strstr(diag.message, "no/such/dir") != NULL);
}

static void test_write_bad_program(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char path[4096];
  struct stat sb;
  FILE *f;
  char buf[64] = "";
  tmp_path(path, sizeof path, "net_bad_program.net.xml");
  remove(path);
  d.netconvert = "/nonexistent/netconvert";
  CHECK(busca_net_write(&d, path, &diag) == BUSCA_ERR_IO);
  CHECK(strstr(diag.message, "/nonexistent/netconvert") != NULL);
  CHECK(stat(path, &sb) != 0);
  /* a netconvert that fails leaves an existing file untouched */
  f = fopen(path, "w");
  CHECK(f != NULL);
  if (f == NULL) return;
  fputs("previous", f);
  fclose(f);
  d.netconvert = "false";
  CHECK(busca_net_write(&d, path, &diag) == BUSCA_ERR_SUMO);
  CHECK(strstr(diag.message, "exited with status 1") != NULL);
  f = fopen(path, "r");
  CHECK(f != NULL && fgets(buf, sizeof buf, f) != NULL && strcmp(buf, "previous") == 0);
  if (f) fclose(f);
  CHECK(count_temps(case_dir) == 0);
}

/* ---- networks as SUMO loads them ---------------------------------------- */

static int start_sumo(const char *net, busca_diag *diag) {
  const char *opts[] = {"-n", net, "--no-step-log", "true", "--step-length", "1.0"};
  busca_status st = busca_sumo_start(NULL, 6, opts, diag);
  CHECK_OK(st, diag);
  return st == BUSCA_OK;
}

/* Lane counts, ring length per lane and bus permissions of a loaded network. */
static void check_loaded(const busca_net_def *d) {
  busca_diag diag;
  double sums[BUSCA_NET_MAX_LANES] = {0};
  int e = busca_net_edge_count(d), i, k, lanes = 0;
  char id[32], extra[32];
  for (i = 0; i < e; i++) {
    busca_net_edge_id(i, id, sizeof id);
    CHECK_OK(busca_sumo_edge_lane_count(id, &lanes, &diag), &diag);
    CHECK(lanes == d->lanes);
    for (k = 0; k < d->lanes; k++) {
      double len = 0.0;
      int bus = -1;
      busca_net_lane_id(i, k, id, sizeof id);
      CHECK_OK(busca_sumo_lane_info(id, &len, &bus, &diag), &diag);
      CHECK(bus == (k == 0));
      sums[k] += len;
    }
  }
  for (k = 0; k < d->lanes; k++) {
    CHECK_NEAR(sums[k], busca_net_ring_length(d), 0.005 * busca_net_ring_length(d));
    CHECK_NEAR(sums[k], busca_net_ring_length(d), 0.01);
  }
  busca_net_edge_id(e, extra, sizeof extra); /* no more edges than that */
  CHECK(busca_sumo_edge_lane_count(extra, &lanes, &diag) == BUSCA_ERR_SUMO);
}

static void test_sumo_loads(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char path[4096];
  d.lanes = 2;
  tmp_path(path, sizeof path, "net_sumo_loads.net.xml");
  CHECK_OK(busca_net_write(&d, path, &diag), &diag);
  if (!start_sumo(path, &diag)) return;
  check_loaded(&d);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void add_ring_routes(const busca_net_def *d, busca_diag *diag) {
  int e = busca_net_edge_count(d), i, k;
  char ids[BUSCA_NET_MAX_AUTO_EDGES + 1][16], rid[16];
  const char *list[BUSCA_NET_MAX_AUTO_EDGES + 1];
  for (i = 0; i < e; i++) {
    for (k = 0; k <= e; k++) {
      busca_net_edge_id((i + k) % e, ids[k], sizeof ids[k]);
      list[k] = ids[k];
    }
    snprintf(rid, sizeof rid, "r%d", i);
    CHECK_OK(busca_sumo_route_add(rid, e + 1, list, diag), diag);
  }
}

/* Vehicles on both lanes all around the ring: SUMO's x,y and angle against
 * the helpers, at insertion and after some driving. */
static void test_xy_matches_sumo(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  busca_sumo_vtype t = busca_sumo_vtype_default();
  char path[4096], ids[64][16];
  const char *edges[64];
  int e, i, n = 40, step;
  double worst_xy = 0.0, worst_angle = 0.0;
  d.lanes = 2;
  e = busca_net_edge_count(&d);
  tmp_path(path, sizeof path, "net_xy.net.xml");
  CHECK_OK(busca_net_write(&d, path, &diag), &diag);
  if (!start_sumo(path, &diag)) return;
  for (i = 0; i < e; i++) {
    busca_net_edge_id(i, ids[i], sizeof ids[i]);
    edges[i] = ids[i];
  }
  CHECK_OK(busca_sumo_edges_register(e, edges, &diag), &diag);
  add_ring_routes(&d, &diag);
  t.id = "car", t.length = 5.0, t.min_gap = 0.5, t.speed_dev = 0.0, t.speed_factor = 1.0;
  CHECK_OK(busca_sumo_vtype_add(&t, &diag), &diag);
  for (i = 0; i < n; i++) {
    busca_sumo_vehicle v = busca_sumo_vehicle_default();
    char id[16], route[16];
    double s = busca_net_ring_length(&d) * i / n + 3.3, pos;
    int edge = busca_net_locate(&d, s, &pos);
    snprintf(id, sizeof id, "v%d", i);
    snprintf(route, sizeof route, "r%d", edge);
    v.id = id, v.route = route, v.type = "car", v.depart_lane = i % 2, v.depart_pos = pos;
    CHECK_OK(busca_sumo_vehicle_add(&v, NULL, &diag), &diag);
    CHECK_OK(busca_sumo_vehicle_set_lane_change_mode(i, 0, &diag), &diag);
  }
  for (step = 0; step < 30; step++) {
    int edge[64], lane[64];
    double pos[64];
    busca_sumo_state out = {edge, lane, pos, NULL, NULL};
    int missing = -1;
    CHECK_OK(busca_sumo_step(&diag), &diag);
    CHECK_OK(busca_sumo_read(&out, &missing, &diag), &diag);
    CHECK(missing == 0);
    for (i = 0; i < n && missing == 0; i++) {
      double x, y, a, hx, hy, ha, s = busca_net_ring_pos(&d, edge[i], pos[i]), da;
      CHECK_OK(busca_sumo_vehicle_xy(i, &x, &y, &a, &diag), &diag);
      busca_net_xy(&d, s, lane[i], &hx, &hy, NULL);
      busca_net_xy(&d, s - t.length / 2.0, lane[i], NULL, NULL, &ha);
      da = fabs(fmod(a - ha + 540.0, 360.0) - 180.0);
      if (hypot(x - hx, y - hy) > worst_xy) worst_xy = hypot(x - hx, y - hy);
      if (da > worst_angle) worst_angle = da;
    }
  }
  printf("xy: worst distance %.4f m, worst angle %.4f deg\n", worst_xy, worst_angle);
  CHECK(worst_xy <= 0.1);
  CHECK(worst_angle <= 0.15);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

/* The checked-in networks net/ring<L>_<N>.net.xml. */
static void test_repo_net(int cells, int lanes) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char path[4096];
  d.cells = cells;
  d.lanes = lanes;
  snprintf(path, sizeof path, "%s/ring%d_%d.net.xml", BUSCA_NET_DIR, cells, lanes);
  check_net_file(&d, path);
  if (!start_sumo(path, &diag)) return;
  check_loaded(&d);
  CHECK_OK(busca_sumo_close(&diag), &diag);
}

static void test_repo_ring500_1(void) { test_repo_net(500, 1); }
static void test_repo_ring500_2(void) { test_repo_net(500, 2); }
static void test_repo_ring5120_1(void) { test_repo_net(5120, 1); }
static void test_repo_ring5120_2(void) { test_repo_net(5120, 2); }

/* ---- driver ------------------------------------------------------------- */

typedef struct test_case {
  const char *name;
  void (*run)(void);
} test_case;

static const test_case cases[] = {
    {"defaults", test_defaults},
    {"check", test_check},
    {"partition", test_partition},
    {"ids", test_ids},
    {"xy", test_xy},
    {"write", test_write},
    {"write_bad_dir", test_write_bad_dir},
    {"write_bad_program", test_write_bad_program},
    {"sumo_loads", test_sumo_loads},
    {"xy_matches_sumo", test_xy_matches_sumo},
    {"repo_ring500_1", test_repo_ring500_1},
    {"repo_ring500_2", test_repo_ring500_2},
    {"repo_ring5120_1", test_repo_ring5120_1},
    {"repo_ring5120_2", test_repo_ring5120_2},
};

int main(int argc, char **argv) {
  size_t i;
  for (i = 0; argc == 2 && i < sizeof cases / sizeof cases[0]; i++) {
    if (strcmp(argv[1], cases[i].name) != 0) continue;
    snprintf(case_dir, sizeof case_dir, "%s/test_net_%s", BUSCA_TEST_TMP, cases[i].name);
    if (mkdir(case_dir, 0755) != 0 && errno != EEXIST) {
      fprintf(stderr, "cannot create %s: %s\n", case_dir, strerror(errno));
      return 1;
    }
    cases[i].run();
    printf("%s: %s\n", cases[i].name, failures ? "FAIL" : "ok");
    return failures ? 1 : 0;
  }
  fprintf(stderr, "usage: test_net CASE; cases:");
  for (i = 0; i < sizeof cases / sizeof cases[0]; i++) fprintf(stderr, " %s", cases[i].name);
  fprintf(stderr, "\n");
  return 2;
}
