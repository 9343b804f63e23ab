/* busca_net.h - closed ring networks for SUMO, and the ring geometry.
 *
 * A ring of L cells of cell_length metres is split into E edges "e0".."e{E-1}"
 * (each a whole number of cells, edge i starting at cell floor(i*L/E)), each
 * with N lanes "e{i}_{k}". Traffic runs counterclockwise; ring position s = 0
 * is at angle 0 (east of the centre, which is at the origin). Lane 0 is the
 * rightmost (outermost) lane, the CA's lane 1 beside the sidewalk, and the only
 * lane admitting buses (lanes >= 1 disallow "bus").
 *
 * Geometry as netconvert builds it (spreadType "right", checked by the tests):
 * the edge shape is an arc of radius R = L*cell_length/(2*pi) through the
 * nodes, lanes lie outside it, lane k's centre line at radius
 * R + (N - k - 0.5) * lane_width. Every lane of an edge has the edge's length
 * (explicit `length`), so each lane of the ring is exactly L*cell_length long,
 * and a vehicle at position p on edge i is drawn at the fraction
 * p / length(i) of the edge's arc. Nodes get a zero-area custom shape so that
 * netconvert does not cut the lane ends, and edge shapes have enough points
 * that polylines stay within 0.02 m and 0.1 degree of the arcs: the helpers
 * below reproduce SUMO's x,y within 0.1 m without running SUMO. */
#ifndef BUSCA_NET_H
#define BUSCA_NET_H

#include <stddef.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest automatic edge count (many short edges are faster for SUMO). */
#define BUSCA_NET_MAX_AUTO_EDGES 64
/* Largest lane count accepted. */
#define BUSCA_NET_MAX_LANES 16

/* Ring network definition. */
typedef struct busca_net_def {
  int cells;              /* ring length L in cells (>= 3) */
  int lanes;              /* lanes N (1..BUSCA_NET_MAX_LANES) */
  int edges;              /* edge count E (3..cells); 0 = automatic */
  double cell_length;     /* metres per cell */
  double vmax;            /* lane speed limit written to the network, m/s */
  double lane_width;      /* metres */
  const char *netconvert; /* program busca_net_write runs; NULL = "netconvert" */
  int nowhere;            /* 1: also an edge "nowhere" (one lane, 10 m) apart from
                             the ring, joined to nothing: where SUMO persons
                             ride to who never alight (busca_ptsim) */
} busca_net_def;

/* Defaults: L = 500, N = 1, automatic edges, 5.5 m cells, vmax 16.67 m/s, no "nowhere",
 * lane width 3.2 m (SUMO's default), "netconvert" from PATH. */
busca_net_def busca_net_def_default(void);

/* Checks a definition; BUSCA_ERR_RANGE with a message naming the field. */
busca_status busca_net_def_check(const busca_net_def *def, busca_diag *diag);

/* Writes the ring as a SUMO .net.xml at path: plain XML files and a netconvert
 * run in a private temporary directory, then busca_atomic_install (path is
 * never half-written; a symlink is followed, a device or FIFO written). */
busca_status busca_net_write(const busca_net_def *def, const char *path, busca_diag *diag);

/* Edge count actually used: def->edges, or min(64, max(3, cells / 4)) for 0. */
int busca_net_edge_count(const busca_net_def *def);

/* Ring circumference L * cell_length (m). */
double busca_net_ring_length(const busca_net_def *def);

/* Radius of the node circle R = ring length / (2 pi) (m). */
double busca_net_radius(const busca_net_def *def);

/* Radius of lane k's centre line (m): R + (N - k - 0.5) * lane_width. */
double busca_net_lane_radius(const busca_net_def *def, int lane);

/* First cell of edge i (0 <= i <= E; i = E gives L). */
int busca_net_edge_first_cell(const busca_net_def *def, int edge);

/* Ring position (m) where edge i starts (0 <= i <= E). */
double busca_net_edge_start(const busca_net_def *def, int edge);

/* Length of edge i in metres (a whole number of cells). */
double busca_net_edge_length(const busca_net_def *def, int edge);

/* Writes "e<i>" into buf; returns snprintf's result (>= size: truncated). */
int busca_net_edge_id(int edge, char *buf, size_t size);

/* Writes the lane id "e<i>_<k>" into buf; returns snprintf's result. */
int busca_net_lane_id(int edge, int lane, char *buf, size_t size);

/* Parses an edge id "e<i>"; returns i, or -1 if id is not of that form. */
int busca_net_edge_index(const char *edge_id);

/* Ring position s (m, wrapped into [0, ring length)) -> edge index, and
 * position on that edge in *pos (0 <= *pos < edge length; pos may be NULL). */
int busca_net_locate(const busca_net_def *def, double s, double *pos);

/* Inverse of busca_net_locate: edge index and position on it -> ring position
 * s in [0, ring length). */
double busca_net_ring_pos(const busca_net_def *def, int edge, double pos);

/* x, y (m) of ring position s on lane k as SUMO draws it, and the direction
 * of travel there (degrees, 0 = north, clockwise: SUMO's convention); any
 * output may be NULL. SUMO's vehicle angle is the direction from the
 * vehicle's back to its front: for a vehicle of length l whose front is at s,
 * that is the angle at s - l/2. */
void busca_net_xy(const busca_net_def *def, double s, int lane, double *x, double *y,
                  double *angle);

#ifdef __cplusplus
}
#endif
#endif
