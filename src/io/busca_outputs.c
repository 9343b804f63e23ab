/* busca_outputs.c - trajectory and time-series writers, space-time and
 * hook-list hooks.
 *
 * Invariant: a writer's buffered bytes plus what it has handed to its
 * atomic file are exactly the rows of the steps seen so far inside its
 * window; after a write error the writer is `failed` and writes nothing
 * more. */
#define _POSIX_C_SOURCE 200809L

#include "busca_outputs.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"
#include "busca_csv.h"

/* Buffered sink over an atomic file ------------------------------------------ */

enum { SINK_BUFFER = 1 << 20, LINE_MAX_BYTES = 4096 };

typedef struct sink {
  busca_atomic *file;
  char *buf;
  size_t len;
  int failed;
} sink;

static busca_status sink_open(sink *s, const char *path, busca_diag *diag) {
  memset(s, 0, sizeof *s);
  s->buf = malloc(SINK_BUFFER);
  if (!s->buf) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
  s->file = busca_atomic_open(path, diag);
  if (!s->file) {
    free(s->buf);
    s->buf = NULL;
    return diag ? diag->status : BUSCA_ERR_IO;
  }
  return BUSCA_OK;
}

static busca_status sink_flush(sink *s, busca_diag *diag) {
  if (s->failed) goto fail;
  if (s->len > 0 && fwrite(s->buf, 1, s->len, busca_atomic_file(s->file)) != s->len) {
    s->failed = 1;
    goto fail;
  }
  s->len = 0;
  return BUSCA_OK;
fail:
  return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s': %s",
                        busca_atomic_path(s->file),
                        strerror(busca_atomic_errno(s->file) ? busca_atomic_errno(s->file) : EIO));
}

/* Room for one line of at most LINE_MAX_BYTES; NULL after a write error. */
static char *sink_line(sink *s, busca_diag *diag) {
  if (s->len + LINE_MAX_BYTES > SINK_BUFFER && sink_flush(s, diag) != BUSCA_OK) return NULL;
  return s->buf + s->len;
}

static void sink_commit_line(sink *s, const char *end) { s->len = (size_t)(end - s->buf); }

static busca_status sink_finish(sink *s, busca_diag *diag) {
  busca_status st = sink_flush(s, diag);
  if (st == BUSCA_OK) st = busca_atomic_commit(s->file, diag);
  else busca_atomic_abort(s->file);
  free(s->buf);
  return st;
}

static void sink_abort(sink *s) {
  busca_atomic_abort(s->file);
  free(s->buf);
}

static char *put_text(char *p, const char *s) {
  size_t n = strlen(s);
  memcpy(p, s, n);
  return p + n;
}

/* Decimal integer, by hand: fprintf dominated the trajectory writer. */
static char *put_int(char *p, int64_t v) {
  uint64_t u = (uint64_t)v;
  if (v < 0) {
    *p++ = '-';
    u = (uint64_t)0 - u;
  }
  char tmp[20];
  int n = 0;
  do {
    tmp[n++] = (char)('0' + (int)(u % 10));
    u /= 10;
  } while (u);
  while (n > 0) *p++ = tmp[--n];
  return p;
}

static char *put_double(char *p, double x) {
  char b[BUSCA_CSV_DOUBLE_MAX];
  size_t n = busca_csv_format_measured(x, b);
  memcpy(p, b, n);
  return p + n;
}

static int in_window(int64_t t, int64_t from, int64_t to) {
  return t >= from && (to < 0 || t <= to);
}

/* Trajectories ------------------------------------------------------------------ */

struct busca_trajectory_writer {
  sink out;
  int64_t from, to, rows;
  int32_t *order; /* index of the vehicle with each id */
  int32_t order_cap;
};

busca_trajectory_writer *busca_trajectory_writer_open(const char *path, int64_t from,
                                                      int64_t to, busca_diag *diag) {
  busca_trajectory_writer *w = calloc(1, sizeof *w);
  if (!w) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
    return NULL;
  }
  if (sink_open(&w->out, path, diag) != BUSCA_OK) {
    free(w);
    return NULL;
  }
  w->from = from < 0 ? 0 : from;
  w->to = to;
  char *p = sink_line(&w->out, diag);
  sink_commit_line(&w->out, put_text(p, "step,id,kind,lane,cell,speed\n"));
  return w;
}

/* Fills w->order so that vehicles go out in id order; 0 when the ids are not
 * a permutation of 0..n-1 (then index order is used). */
static int order_by_id(busca_trajectory_writer *w, const busca_vehicles *v) {
  if (v->n > w->order_cap) {
    int32_t *o = realloc(w->order, (size_t)v->n * sizeof *o);
    if (!o) return 0;
    w->order = o;
    w->order_cap = v->n;
  }
  for (int32_t i = 0; i < v->n; ++i) w->order[i] = -1;
  for (int32_t i = 0; i < v->n; ++i) {
    int32_t id = v->id[i];
    if (id < 0 || id >= v->n || w->order[id] >= 0) return 0;
    w->order[id] = i;
  }
  return 1;
}

static busca_status trajectory_step(void *user, const busca_road *road, busca_diag *diag) {
  busca_trajectory_writer *w = user;
  int64_t t = busca_road_time(road);
  if (!in_window(t, w->from, w->to)) return BUSCA_OK;
  busca_vehicles v = busca_road_vehicles(road);
  int by_id = order_by_id(w, &v);
  char head[24];
  char *he = put_int(head, t);
  *he++ = ',';
  size_t head_len = (size_t)(he - head);
  for (int32_t k = 0; k < v.n; ++k) {
    int32_t i = by_id ? w->order[k] : k;
    char *p = sink_line(&w->out, diag);
    if (!p) return BUSCA_ERR_IO;
    memcpy(p, head, head_len);
    p = put_int(p + head_len, v.id[i]);
    p = put_text(p, v.kind[i] == BUSCA_BUS ? ",bus," : ",car,");
    p = put_int(p, (int64_t)v.lane[i] + 1);
    *p++ = ',';
    p = put_int(p, v.cell[i]);
    *p++ = ',';
    p = put_int(p, v.speed[i]);
    *p++ = '\n';
    sink_commit_line(&w->out, p);
  }
  w->rows += v.n;
  return BUSCA_OK;
}

busca_run_hooks busca_trajectory_writer_hooks(busca_trajectory_writer *w) {
  busca_run_hooks h = {w, trajectory_step};
  return h;
}

int64_t busca_trajectory_writer_rows(const busca_trajectory_writer *w) { return w->rows; }

busca_status busca_trajectory_writer_finish(busca_trajectory_writer *w, busca_diag *diag) {
  busca_status st = sink_finish(&w->out, diag);
  free(w->order);
  free(w);
  return st;
}

void busca_trajectory_writer_abort(busca_trajectory_writer *w) {
  if (!w) return;
  sink_abort(&w->out);
  free(w->order);
  free(w);
}

/* Time series of step records ---------------------------------------------------- */

struct busca_series_writer {
  sink out;
  char model[64];
  int lanes;
  int64_t from, to;
  busca_obs_acc *acc; /* one step at a time, waits in a list */
};

busca_series_writer *busca_series_writer_open(const char *path, const char *model, int cells,
                                              int lanes, int64_t from, int64_t to,
                                              busca_diag *diag) {
  busca_series_writer *w = calloc(1, sizeof *w);
  if (!w) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
    return NULL;
  }
  w->acc = busca_obs_acc_create(cells, lanes, 1, 1, 0, 16, diag);
  if (!w->acc || sink_open(&w->out, path, diag) != BUSCA_OK) {
    busca_obs_acc_destroy(w->acc);
    free(w);
    return NULL;
  }
  snprintf(w->model, sizeof w->model, "%s", model);
  w->lanes = lanes;
  w->from = from < 0 ? 0 : from;
  w->to = to;
  char *p = sink_line(&w->out, diag);
  p = put_text(p, "model,step,time,");
  p += busca_csv_obs_header_format(p, LINE_MAX_BYTES - 32);
  *p++ = '\n';
  sink_commit_line(&w->out, p);
  return w;
}

busca_status busca_series_writer_add(busca_series_writer *w, const busca_step_record *r,
                                     busca_diag *diag) {
  if (!in_window(r->step, w->from, w->to)) return BUSCA_OK;
  busca_obs_acc_reset(w->acc, r->step, r->step);
  busca_status st = busca_obs_acc_reserve(w->acc, r->boarded, diag);
  if (st != BUSCA_OK) return st;
  busca_obs_acc_add(w->acc, r);
  busca_observables o;
  busca_obs_acc_result(w->acc, &o);
  char *p = sink_line(&w->out, diag);
  if (!p) return BUSCA_ERR_IO;
  char *start = p;
  for (const char *m = w->model; *m; ++m) /* a model name is one plain field */
    *p++ = (*m == ',' || *m == '"' || *m == '\n' || *m == '\r') ? '_' : *m;
  *p++ = ',';
  p = put_int(p, r->step);
  *p++ = ',';
  p = put_double(p, (double)(r->step * 165) / 100.0); /* 1.65 k s, as the FCD writes it */
  *p++ = ',';
  size_t room = LINE_MAX_BYTES - 1 - (size_t)(p - start);
  size_t n = busca_csv_obs_row_format(&o, w->lanes, p, room);
  p += n < room ? n : room - 1;
  *p++ = '\n';
  sink_commit_line(&w->out, p);
  return BUSCA_OK;
}

busca_status busca_series_writer_finish(busca_series_writer *w, busca_diag *diag) {
  busca_status st = sink_finish(&w->out, diag);
  busca_obs_acc_destroy(w->acc);
  free(w);
  return st;
}

void busca_series_writer_abort(busca_series_writer *w) {
  if (!w) return;
  sink_abort(&w->out);
  busca_obs_acc_destroy(w->acc);
  free(w);
}

/* The CA's time series: its step records through a series writer ------------------ */

struct busca_timeseries_writer {
  busca_series_writer *series;
  int64_t boarded; /* since step 1: passengers on board */
};

busca_timeseries_writer *busca_timeseries_writer_open(const char *path,
                                                      const busca_road_def *def, int64_t from,
                                                      int64_t to, busca_diag *diag) {
  busca_timeseries_writer *w = calloc(1, sizeof *w);
  if (!w) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
    return NULL;
  }
  w->series = busca_series_writer_open(path, "ca", def->cells, def->lanes, from, to, diag);
  if (!w->series) {
    free(w);
    return NULL;
  }
  return w;
}

static busca_status timeseries_step(void *user, const busca_road *road, busca_diag *diag) {
  busca_timeseries_writer *w = user;
  if (busca_road_time(road) <= 0) return BUSCA_OK;
  busca_step_record r;
  busca_measure_record(road, busca_road_vehicles(road).n, w->boarded, &r);
  w->boarded = r.load_sum;
  return busca_series_writer_add(w->series, &r, diag);
}

busca_run_hooks busca_timeseries_writer_hooks(busca_timeseries_writer *w) {
  busca_run_hooks h = {w, timeseries_step};
  return h;
}

busca_status busca_timeseries_writer_finish(busca_timeseries_writer *w, busca_diag *diag) {
  busca_status st = busca_series_writer_finish(w->series, diag);
  free(w);
  return st;
}

void busca_timeseries_writer_abort(busca_timeseries_writer *w) {
  if (!w) return;
  busca_series_writer_abort(w->series);
  free(w);
}

/* Space-time and hook lists ------------------------------------------------------------ */

static busca_status spacetime_step(void *user, const busca_road *road, busca_diag *diag) {
  (void)diag;
  busca_spacetime_record(user, road);
  return BUSCA_OK;
}

busca_run_hooks busca_spacetime_hooks(busca_spacetime *st) {
  busca_run_hooks h = {st, spacetime_step};
  return h;
}

void busca_hook_list_init(busca_hook_list *list) { memset(list, 0, sizeof *list); }

busca_status busca_hook_list_add(busca_hook_list *list, busca_run_hooks hooks,
                                 busca_diag *diag) {
  if (!hooks.on_step) return BUSCA_OK;
  if (list->count >= BUSCA_HOOK_LIST_MAX)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "too many output hooks: allowed are %d",
                          BUSCA_HOOK_LIST_MAX);
  list->hooks[list->count++] = hooks;
  return BUSCA_OK;
}

static busca_status list_step(void *user, const busca_road *road, busca_diag *diag) {
  const busca_hook_list *list = user;
  for (size_t i = 0; i < list->count; ++i) {
    busca_status st = list->hooks[i].on_step(list->hooks[i].user, road, diag);
    if (st != BUSCA_OK) return st;
  }
  return BUSCA_OK;
}

busca_run_hooks busca_hook_list_hooks(busca_hook_list *list) {
  busca_run_hooks h = {list, list_step};
  return h;
}
