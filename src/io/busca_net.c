/* busca_net.c - ring networks: plain XML via xmlTextWriter, then netconvert.
 *
 * Invariants: edge i covers cells [floor(i*L/E), floor((i+1)*L/E)), so edge
 * lengths are whole cells and sum to exactly L*cell_length; node i sits on the
 * circle of radius R at angle 2*pi*start(i)/C; edge shapes follow the arc with
 * enough points that the outermost lane's polyline stays within SAGITTA_TOL of
 * its arc. netconvert runs in a private temporary directory; the complete
 * network is delivered by busca_atomic_install (renamed over a regular
 * target, written into a device or FIFO), so path is never half-written.
 * The netconvert child runs through busca_spawn. */
#define _POSIX_C_SOURCE 200809L

#include "busca_net.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <libxml/xmlwriter.h>

#include "busca_atomic.h"
#include "busca_spawn.h"
#include "busca_xml_errors.h"

#define TWO_PI 6.283185307179586476925286766559
/* Largest distance (m) between a lane's polyline and its arc. */
#define SAGITTA_TOL 0.02
/* Largest turn (rad) between two consecutive shape segments: 0.2 degrees. */
#define ANGLE_TOL (0.2 * TWO_PI / 360.0)

busca_net_def busca_net_def_default(void) {
  busca_net_def def;
  def.cells = 500;
  def.lanes = 1;
  def.edges = 0;
  def.cell_length = 5.5;
  def.vmax = 16.67;
  def.lane_width = 3.2;
  def.netconvert = NULL;
  def.nowhere = 0;
  return def;
}

busca_status busca_net_def_check(const busca_net_def *def, busca_diag *diag) {
  if (def == NULL) return busca_diag_set(diag, BUSCA_ERR_INVALID, "network definition is NULL");
  if (def->cells < 3)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "ring cells %d: a ring needs at least 3 cells",
                          def->cells);
  if (def->lanes < 1 || def->lanes > BUSCA_NET_MAX_LANES)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "lanes %d: allowed 1..%d", def->lanes,
                          BUSCA_NET_MAX_LANES);
  if (def->edges != 0 && (def->edges < 3 || def->edges > def->cells))
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "edges %d: allowed 0 (automatic) or 3..cells (%d); "
                          "netconvert needs 3 edges to close a ring",
                          def->edges, def->cells);
  if (!(def->cell_length > 0.0) || !isfinite(def->cell_length))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "cell length %g m: must be positive",
                          def->cell_length);
  if (!(def->vmax > 0.0) || !isfinite(def->vmax))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "vmax %g m/s: must be positive", def->vmax);
  if (!(def->lane_width > 0.0) || !isfinite(def->lane_width))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "lane width %g m: must be positive",
                          def->lane_width);
  return BUSCA_OK;
}

/* ---- geometry ---------------------------------------------------------- */

int busca_net_edge_count(const busca_net_def *def) {
  int n;
  if (def->edges > 0) return def->edges;
  n = def->cells / 4;
  if (n > BUSCA_NET_MAX_AUTO_EDGES) n = BUSCA_NET_MAX_AUTO_EDGES;
  if (n < 3) n = 3;
  return n;
}

double busca_net_ring_length(const busca_net_def *def) {
  return (double)def->cells * def->cell_length;
}

double busca_net_radius(const busca_net_def *def) { return busca_net_ring_length(def) / TWO_PI; }

double busca_net_lane_radius(const busca_net_def *def, int lane) {
  return busca_net_radius(def) + ((double)(def->lanes - lane) - 0.5) * def->lane_width;
}

int busca_net_edge_first_cell(const busca_net_def *def, int edge) {
  long long n = (long long)edge * def->cells / busca_net_edge_count(def);
  return (int)n;
}

double busca_net_edge_start(const busca_net_def *def, int edge) {
  return (double)busca_net_edge_first_cell(def, edge) * def->cell_length;
}

double busca_net_edge_length(const busca_net_def *def, int edge) {
  int cells = busca_net_edge_first_cell(def, edge + 1) - busca_net_edge_first_cell(def, edge);
  return (double)cells * def->cell_length;
}

int busca_net_edge_id(int edge, char *buf, size_t size) { return snprintf(buf, size, "e%d", edge); }

int busca_net_lane_id(int edge, int lane, char *buf, size_t size) {
  return snprintf(buf, size, "e%d_%d", edge, lane);
}

int busca_net_edge_index(const char *edge_id) {
  long v;
  char *end;
  if (edge_id == NULL || edge_id[0] != 'e' || edge_id[1] < '0' || edge_id[1] > '9') return -1;
  errno = 0;
  v = strtol(edge_id + 1, &end, 10);
  if (errno != 0 || *end != '\0' || v > 1000000000L) return -1;
  return (int)v;
}

/* s wrapped into [0, ring length). */
static double wrap(const busca_net_def *def, double s) {
  double c = busca_net_ring_length(def);
  if (s >= 0.0 && s < c) return s;
  s = fmod(s, c);
  if (s < 0.0) s += c;
  if (s >= c) s = 0.0;
  return s;
}

int busca_net_locate(const busca_net_def *def, double s, double *pos) {
  int e = busca_net_edge_count(def);
  long long cell;
  int edge;
  double p;
  s = wrap(def, s);
  cell = (long long)floor(s / def->cell_length);
  if (cell >= def->cells) cell = def->cells - 1;
  /* largest i with floor(i*L/E) <= cell */
  edge = (int)(((cell + 1) * e + def->cells - 1) / def->cells - 1);
  p = s - busca_net_edge_start(def, edge);
  if (p < 0.0) p = 0.0;
  if (pos != NULL) *pos = p;
  return edge;
}

double busca_net_ring_pos(const busca_net_def *def, int edge, double pos) {
  return wrap(def, busca_net_edge_start(def, edge) + pos);
}

void busca_net_xy(const busca_net_def *def, double s, int lane, double *x, double *y,
                  double *angle) {
  double theta = TWO_PI * wrap(def, s) / busca_net_ring_length(def);
  double r = busca_net_lane_radius(def, lane);
  if (x != NULL) *x = r * cos(theta);
  if (y != NULL) *y = r * sin(theta);
  if (angle != NULL) {
    /* heading is theta + 90 deg (counterclockwise); SUMO: 90 - heading */
    double a = -theta * 360.0 / TWO_PI;
    if (a < 0.0) a += 360.0;
    if (a >= 360.0) a -= 360.0;
    *angle = a;
  }
}

/* ---- plain XML --------------------------------------------------------- */

/* Point on the node circle at ring position s (s = ring length maps to the
 * same point as 0, so shared nodes print identically). */
static void circle_point(const busca_net_def *def, double s, double *x, double *y) {
  double c = busca_net_ring_length(def);
  double r = busca_net_radius(def);
  double theta;
  if (s >= c) s -= c;
  theta = TWO_PI * s / c;
  *x = r * cos(theta);
  *y = r * sin(theta);
}

/* Polyline segments per edge: the outermost lane stays within SAGITTA_TOL of
 * its arc and each segment turns by at most ANGLE_TOL, so SUMO's segment
 * directions stay within ANGLE_TOL / 2 of the arc's tangent. */
static int segments_for(const busca_net_def *def, double edge_length) {
  double r_out = busca_net_radius(def) + def->lanes * def->lane_width;
  double c = busca_net_ring_length(def);
  double dtheta = TWO_PI * edge_length / c;
  double amax = 2.0 * acos(1.0 - SAGITTA_TOL / r_out);
  double m;
  if (amax > ANGLE_TOL) amax = ANGLE_TOL;
  m = ceil(dtheta / amax - 1e-9);
  if (m < 1.0) m = 1.0;
  if (m > 100000.0) m = 100000.0;
  return (int)m;
}

/* Node i: on the circle, with a zero-area custom shape along the radius
 * across all lanes. Without it netconvert builds a junction about 0.3 m long
 * and cuts every lane's ends by ~0.15 m, which shifts drawn positions. */
static int write_node(xmlTextWriterPtr w, const busca_net_def *def, int i) {
  double s = busca_net_edge_start(def, i), x, y, ax, ay, bx, by;
  double r = busca_net_radius(def), c = busca_net_ring_length(def);
  double theta = TWO_PI * s / c;
  int rc = 0;
  circle_point(def, s, &x, &y);
  ax = (r - 0.01) * cos(theta);
  ay = (r - 0.01) * sin(theta);
  bx = (r + def->lanes * def->lane_width + 0.01) * cos(theta);
  by = (r + def->lanes * def->lane_width + 0.01) * sin(theta);
  rc |= xmlTextWriterStartElement(w, BAD_CAST "node") < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "id", "n%d", i) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "x", "%.4f", x) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "y", "%.4f", y) < 0;
  rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "type", BAD_CAST "priority") < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "shape", "%.4f,%.4f %.4f,%.4f %.4f,%.4f", ax,
                                          ay, bx, by, ax, ay) < 0;
  rc |= xmlTextWriterEndElement(w) < 0;
  return rc ? -1 : 0;
}

static int write_nodes(const busca_net_def *def, const char *path) {
  int e = busca_net_edge_count(def), i, rc = 0;
  xmlTextWriterPtr w = xmlNewTextWriterFilename(path, 0);
  if (w == NULL) return -1;
  rc |= xmlTextWriterSetIndent(w, 1) < 0;
  rc |= xmlTextWriterStartDocument(w, NULL, "UTF-8", NULL) < 0;
  rc |= xmlTextWriterStartElement(w, BAD_CAST "nodes") < 0;
  for (i = 0; i < e && rc == 0; i++) rc |= write_node(w, def, i) != 0;
  for (i = 0; def->nowhere && i < 2 && rc == 0; i++) { /* beside the ring's centre */
    rc |= xmlTextWriterStartElement(w, BAD_CAST "node") < 0;
    rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "id", "nowhere%d", i) < 0;
    rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "x", "%d", 10 * i) < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "y", BAD_CAST "0") < 0;
    rc |= xmlTextWriterEndElement(w) < 0;
  }
  rc |= xmlTextWriterEndDocument(w) < 0;
  xmlFreeTextWriter(w);
  return rc ? -1 : 0;
}

/* Shape attribute of edge i: arc points from its start node to its end node. */
static char *edge_shape(const busca_net_def *def, int edge) {
  double a = busca_net_edge_start(def, edge);
  double len = busca_net_edge_length(def, edge);
  int m = segments_for(def, len), j;
  size_t cap = (size_t)(m + 1) * 48 + 1, used = 0;
  char *buf = malloc(cap);
  if (buf == NULL) return NULL;
  buf[0] = '\0';
  for (j = 0; j <= m; j++) {
    double x, y;
    int n;
    circle_point(def, a + len * j / m, &x, &y);
    n = snprintf(buf + used, cap - used, "%s%.4f,%.4f", j ? " " : "", x, y);
    if (n < 0 || (size_t)n >= cap - used) {
      free(buf);
      return NULL;
    }
    used += (size_t)n;
  }
  return buf;
}

static int write_edge(xmlTextWriterPtr w, const busca_net_def *def, int i, int e) {
  int rc = 0, k;
  char *shape = edge_shape(def, i);
  if (shape == NULL) return -1;
  rc |= xmlTextWriterStartElement(w, BAD_CAST "edge") < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "id", "e%d", i) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "from", "n%d", i) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "to", "n%d", (i + 1) % e) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "numLanes", "%d", def->lanes) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "speed", "%.10g", def->vmax) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "length", "%.10g",
                                          busca_net_edge_length(def, i)) < 0;
  rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "width", "%.10g", def->lane_width) < 0;
  rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "spreadType", BAD_CAST "right") < 0;
  rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "shape", BAD_CAST shape) < 0;
  for (k = 1; k < def->lanes; k++) {
    rc |= xmlTextWriterStartElement(w, BAD_CAST "lane") < 0;
    rc |= xmlTextWriterWriteFormatAttribute(w, BAD_CAST "index", "%d", k) < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "disallow", BAD_CAST "bus") < 0;
    rc |= xmlTextWriterEndElement(w) < 0;
  }
  rc |= xmlTextWriterEndElement(w) < 0;
  free(shape);
  return rc ? -1 : 0;
}

static int write_edges(const busca_net_def *def, const char *path) {
  int e = busca_net_edge_count(def), i, rc = 0;
  xmlTextWriterPtr w = xmlNewTextWriterFilename(path, 0);
  if (w == NULL) return -1;
  rc |= xmlTextWriterSetIndent(w, 1) < 0;
  rc |= xmlTextWriterStartDocument(w, NULL, "UTF-8", NULL) < 0;
  rc |= xmlTextWriterStartElement(w, BAD_CAST "edges") < 0;
  for (i = 0; i < e && rc == 0; i++) rc |= write_edge(w, def, i, e) != 0;
  if (def->nowhere && rc == 0) {
    rc |= xmlTextWriterStartElement(w, BAD_CAST "edge") < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "id", BAD_CAST "nowhere") < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "from", BAD_CAST "nowhere0") < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "to", BAD_CAST "nowhere1") < 0;
    rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "numLanes", BAD_CAST "1") < 0;
    rc |= xmlTextWriterEndElement(w) < 0;
  }
  rc |= xmlTextWriterEndDocument(w) < 0;
  xmlFreeTextWriter(w);
  return rc ? -1 : 0;
}

/* ---- temporary files and netconvert ------------------------------------ */

/* The plain files and netconvert's output live in a private temporary
 * directory; the finished network is delivered by busca_atomic_install. */
typedef struct tmpfiles {
  char dir[4096], nod[4200], edg[4200], net[4200];
} tmpfiles;

/* Creates the private directory "$TMPDIR/busca-net.XXXXXX" (or /tmp). */
static busca_status make_temps(tmpfiles *t, busca_diag *diag) {
  const char *base = getenv("TMPDIR");
  if (!base || !base[0]) base = "/tmp";
  int n = snprintf(t->dir, sizeof t->dir, "%s/busca-net.XXXXXX", base);
  if (n < 0 || (size_t)n >= sizeof t->dir || !mkdtemp(t->dir)) {
    int e = n < 0 || (size_t)n >= sizeof t->dir ? ENAMETOOLONG : errno;
    t->dir[0] = '\0';
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot create a temporary directory in '%s': %s",
                          base, strerror(e));
  }
  snprintf(t->nod, sizeof t->nod, "%s/ring.nod.xml", t->dir);
  snprintf(t->edg, sizeof t->edg, "%s/ring.edg.xml", t->dir);
  snprintf(t->net, sizeof t->net, "%s/ring.net.xml", t->dir);
  return BUSCA_OK;
}

static void remove_temps(tmpfiles *t) {
  if (!t->dir[0]) return;
  unlink(t->nod);
  unlink(t->edg);
  unlink(t->net);
  rmdir(t->dir);
}

static busca_status run_netconvert(const busca_net_def *def, const tmpfiles *t, busca_diag *diag) {
  const char *prog = def->netconvert ? def->netconvert : "netconvert";
  char *argv[] = {(char *)prog,   "--node-files",
                  (char *)t->nod, "--edge-files",
                  (char *)t->edg, "--output-file",
                  (char *)t->net, "--no-internal-links",
                  "true",         "--no-turnarounds",
                  "true",         "--offset.disable-normalization",
                  "true",         "--xml-validation",
                  "never",        "--no-warnings",
                  "true",         NULL};
  return busca_spawn_run(argv, diag);
}

/* Writes one plain file with writer(), libxml2's messages kept in the
 * diagnostic (busca_xml_errors), never printed. */
static busca_status write_one(const busca_net_def *def, const char *path,
                              int (*writer)(const busca_net_def *, const char *),
                              busca_diag *diag) {
  busca_xml_errors xe;
  busca_xml_errors_clear(&xe);
  busca_xml_errors_begin(&xe);
  errno = 0;
  int rc = writer(def, path);
  int e = errno;
  busca_xml_errors_end(&xe);
  if (rc == 0) return BUSCA_OK;
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s", path,
                        xe.set ? xe.message : strerror(e ? e : EIO));
}

static busca_status write_plain(const busca_net_def *def, tmpfiles *t, busca_diag *diag) {
  busca_status st = make_temps(t, diag);
  if (st == BUSCA_OK) st = write_one(def, t->nod, write_nodes, diag);
  if (st == BUSCA_OK) st = write_one(def, t->edg, write_edges, diag);
  return st;
}

busca_status busca_net_write(const busca_net_def *def, const char *path, busca_diag *diag) {
  tmpfiles t;
  busca_status st = busca_net_def_check(def, diag);
  if (st != BUSCA_OK) return st;
  if (path == NULL || path[0] == '\0')
    return busca_diag_set(diag, BUSCA_ERR_INVALID, "network path is empty");
  memset(&t, 0, sizeof t);
  st = busca_atomic_check(path, diag);
  if (st == BUSCA_OK) st = write_plain(def, &t, diag);
  if (st == BUSCA_OK) st = run_netconvert(def, &t, diag);
  if (st == BUSCA_OK) st = busca_atomic_install(t.net, path, diag);
  remove_temps(&t);
  return st;
}
