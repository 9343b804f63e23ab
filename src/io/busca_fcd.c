/* busca_fcd.c - writing CA runs as SUMO FCD (see busca_fcd.h). */
#include "busca_fcd.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_measure.h"
#include "busca_net.h"

struct busca_fcd_writer {
  busca_atomic *file;
  busca_net_def net;
  int64_t from, to, records;
  int32_t *by_id; /* vehicle index of each id, filled per step */
  int32_t by_id_cap;
};

busca_fcd_writer *busca_fcd_writer_open(const char *path, const busca_road_def *def,
                                        int64_t from, int64_t to, busca_diag *diag) {
  busca_fcd_writer *w = calloc(1, sizeof *w);
  if (!w) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
    return NULL;
  }
  w->net = busca_net_def_default();
  w->net.cells = def->cells;
  w->net.lanes = def->lanes;
  w->net.cell_length = BUSCA_CELL_METRES;
  w->from = from;
  w->to = to;
  if (busca_net_def_check(&w->net, diag) != BUSCA_OK) {
    free(w);
    return NULL;
  }
  w->file = busca_atomic_open(path, diag);
  if (!w->file) {
    free(w);
    return NULL;
  }
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<fcd-export xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
        "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/fcd_file.xsd\">\n",
        busca_atomic_file(w->file));
  return w;
}

static busca_status write_vehicle(busca_fcd_writer *w, FILE *fp, const busca_vehicles *v,
                                  int32_t i) {
  double s = (double)v->cell[i] * w->net.cell_length;
  double pos, x, y, angle;
  int edge = busca_net_locate(&w->net, s, &pos);
  busca_net_xy(&w->net, s, v->lane[i], &x, &y, NULL);
  busca_net_xy(&w->net, s - 0.5 * BUSCA_FCD_VEHICLE_LENGTH, v->lane[i], NULL, NULL, &angle);
  char lane[32];
  busca_net_lane_id(edge, v->lane[i], lane, sizeof lane);
  const char *kind = v->kind[i] == BUSCA_BUS ? "bus" : "car";
  double speed = (double)v->speed[i] * BUSCA_CELL_METRES / BUSCA_STEP_SECONDS;
  int n = fprintf(fp,
                  "        <vehicle id=\"%s%d\" x=\"%.2f\" y=\"%.2f\" angle=\"%.2f\" "
                  "type=\"%s\" speed=\"%.2f\" pos=\"%.2f\" lane=\"%s\" slope=\"0.00\"",
                  kind, v->id[i], x, y, angle, kind, speed, pos, lane);
  if (n >= 0 && v->kind[i] == BUSCA_BUS) n = fprintf(fp, " personNumber=\"%d\"", v->load[i]);
  if (n >= 0) n = fputs("/>\n", fp);
  w->records++;
  return n < 0 ? BUSCA_ERR_IO : BUSCA_OK;
}

static busca_status fcd_hook(void *user, const busca_road *road, busca_diag *diag) {
  busca_fcd_writer *w = user;
  int64_t t = busca_road_time(road);
  if (t < w->from || (w->to >= 0 && t > w->to)) return BUSCA_OK;
  busca_vehicles v = busca_road_vehicles(road);
  if (v.n > w->by_id_cap) { /* once per run: the vehicle count is fixed */
    int32_t *grown = realloc(w->by_id, (size_t)v.n * sizeof *grown);
    if (!grown) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing FCD");
    w->by_id = grown;
    w->by_id_cap = v.n;
  }
  for (int32_t k = 0; k < v.n; ++k) w->by_id[k] = -1;
  for (int32_t i = 0; i < v.n; ++i)
    if (v.id[i] >= 0 && v.id[i] < v.n) w->by_id[v.id[i]] = i;
  FILE *fp = busca_atomic_file(w->file);
  busca_status st = BUSCA_OK;
  if (fprintf(fp, "    <timestep time=\"%.2f\">\n", (double)t * BUSCA_STEP_SECONDS) < 0)
    st = BUSCA_ERR_IO;
  for (int32_t k = 0; k < v.n && st == BUSCA_OK; ++k)
    if (w->by_id[k] >= 0) st = write_vehicle(w, fp, &v, w->by_id[k]);
  if (st == BUSCA_OK && fputs("    </timestep>\n", fp) < 0) st = BUSCA_ERR_IO;
  if (st != BUSCA_OK)
    return busca_diag_set(diag, st, "cannot write '%s': %s", busca_atomic_path(w->file),
                          strerror(busca_atomic_errno(w->file) ? busca_atomic_errno(w->file)
                                                                : EIO));
  return BUSCA_OK;
}

busca_run_hooks busca_fcd_writer_hooks(busca_fcd_writer *w) {
  busca_run_hooks h = {w, fcd_hook};
  return h;
}

int64_t busca_fcd_writer_records(const busca_fcd_writer *w) { return w->records; }

busca_status busca_fcd_writer_finish(busca_fcd_writer *w, busca_diag *diag) {
  fputs("</fcd-export>\n", busca_atomic_file(w->file));
  busca_status st = busca_atomic_commit(w->file, diag);
  free(w->by_id);
  free(w);
  return st;
}

void busca_fcd_writer_abort(busca_fcd_writer *w) {
  if (!w) return;
  busca_atomic_abort(w->file);
  free(w->by_id);
  free(w);
}
