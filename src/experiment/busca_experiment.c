/* busca_experiment.c - the grid of a scenario (see busca_experiment.h). */
#define _POSIX_C_SOURCE 200809L

#include "busca_experiment.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "busca_run.h"

#ifdef BUSCA_HAVE_SUMO
#include "busca_cosim.h"
#include "busca_net_cache.h"
#endif

/* --dry-run cost model, measured on the 2-core VM (Release, libsumo): a SUMO
 * session's set-up and vehicle-substeps per second, single lane and
 * multi-lane (lane changes cost SUMO ~4x); CA vehicle-updates per second. */
#define SUMO_SETUP_SECONDS 0.15
#define SUMO_RATE_ONE_LANE 0.6e6
#define SUMO_RATE_LANES 0.15e6
#define CA_RATE 2.0e8
/* pickup = sumo costs SUMO about 1.8x (persons, onDemand stops; L = 500:
 * 3.1 s against 1.8 s, 6.6 against 3.5 s CPU). */
#define PICKUP_SUMO_FACTOR 1.8

struct busca_experiment {
  busca_experiment_def def;
  busca_scenario empty; /* stands for def.sc when it is NULL */
  const busca_scenario *sc;
  int64_t points;
  int32_t trials;
  int mixed;
  int64_t sumo_points;
  busca_params *params; /* resolved, per point */
  busca_params *raw;    /* the same before busca_params_resolve */
  char work_dir[PATH_MAX]; /* SUMO files; "" until first used */
  int own_work_dir;        /* created here (removed at destroy) */
};

static const busca_param_info *entry_of(const char *key) { return busca_params_find(key); }

static int given(const busca_params *p, const char *key) {
  size_t n;
  const busca_param_info *t = busca_params_table(&n);
  const busca_param_info *info = entry_of(key);
  return info && (p->given >> (size_t)(info - t) & 1u);
}

/* Unresolved parameters of point k: scenario, flags, default model. */
static busca_status point_params(const busca_experiment *e, int64_t k, busca_params *p,
                                 busca_diag *diag) {
  busca_status st = busca_scenario_point_params(e->sc, (size_t)k, p, diag);
  for (size_t j = 0; j < e->def.n_ov && st == BUSCA_OK; ++j)
    st = busca_params_set(p, e->def.ov[j].key, e->def.ov[j].value, diag);
  if (st != BUSCA_OK) return st;
  if (e->def.default_model && !given(p, "model")) {
    uint64_t g = p->given;
    st = busca_params_set(p, "model", e->def.default_model, diag);
    p->given = g;
  }
  return st;
}

static busca_status check_point(const busca_experiment *e, busca_params *p, busca_diag *diag) {
  if (e->def.require_family == 1 && p->model == 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "model ca is the cellular automaton: run it with busca run or busca "
                          "sweep (busca sumo runs SUMO's models)");
  if (e->def.require_family == 2 && p->model != 0)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "model %s is SUMO's: run it with busca sumo or busca sweep",
                          busca_params_models(NULL)[p->model]);
  busca_status st = BUSCA_OK;
  if (!e->mixed) st = busca_params_check_family(p, diag);
  if (st == BUSCA_OK) st = busca_params_resolve(p, diag);
#if defined(BUSCA_HAVE_SUMO) || defined(BUSCA_SUMO_SIBLING)
  /* BUSCA_SUMO_SIBLING: this library is busca's, without libsumo; its SUMO
   * points run in busca-sumo (the CLI hands the grid over), so they are
   * checked here like the CA's. */
  if (st == BUSCA_OK && p->model != 0 && p->road.full_bus != BUSCA_FULL_BUS_IGNORE)
    st = busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                        "--full-bus brake applies to the CA only; the SUMO controller "
                        "implements full_bus ignore (MODEL.md)");
#else
  if (st == BUSCA_OK && p->model != 0)
    st = busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                        "model %s needs SUMO, and this busca was built without it "
                        "(cmake -DBUSCA_WITH_SUMO=ON)",
                        busca_params_models(NULL)[p->model]);
#endif
  return st;
}

void busca_experiment_describe_point(const busca_experiment *e, int64_t k, char *buf,
                                     size_t size) {
  size_t idx[64], len = 0;
  if (size) buf[0] = '\0';
  if (e->sc->n_axes == 0 || e->sc->n_axes > 64 || size < 4) return;
  busca_scenario_point_indices(e->sc, (size_t)k, idx);
  for (size_t a = 0; a < e->sc->n_axes && len + 2 < size; a++) {
    int w = snprintf(buf + len, size - len - 1, "%s%s=%s", a ? ", " : " (", e->sc->axes[a].key,
                     e->sc->axes[a].values[idx[a]]);
    if (w < 0) return;
    len += (size_t)w < size - len - 1 ? (size_t)w : size - len - 2;
  }
  snprintf(buf + len, size - len, ")");
}

busca_experiment *busca_experiment_create(const busca_experiment_def *def, busca_diag *diag) {
  busca_experiment *e = calloc(1, sizeof *e);
  if (!e) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    return NULL;
  }
  e->def = *def;
  e->empty.base = busca_params_default();
  snprintf(e->empty.source, sizeof e->empty.source, "%s", def->source ? def->source : "busca");
  e->sc = def->sc ? def->sc : &e->empty;
  const char *src = def->source ? def->source : e->sc->source;
  for (size_t a = 0; a < e->sc->n_axes; a++) {
    if (!strcmp(e->sc->axes[a].key, "trials")) {
      busca_diag_set(diag, BUSCA_ERR_INVALID,
                     "%s:%d: trials cannot be swept (set it once; points x trials is the grid)",
                     src, e->sc->axes[a].line);
      goto fail;
    }
    if (!strcmp(e->sc->axes[a].key, "model")) e->mixed = 1;
    for (size_t j = 0; j < def->n_ov; ++j)
      if (!strcmp(e->sc->axes[a].key, def->ov[j].key)) {
        busca_diag_set(diag, BUSCA_ERR_INVALID,
                       "%s sets %s, which %s:%d sweeps: drop the flag or the <sweep>",
                       entry_of(def->ov[j].key)->flag, def->ov[j].key, src,
                       e->sc->axes[a].line);
        goto fail;
      }
  }
  e->points = (int64_t)busca_scenario_points(e->sc);
  e->params = calloc((size_t)e->points, sizeof *e->params);
  e->raw = calloc((size_t)e->points, sizeof *e->raw);
  if (!e->params || !e->raw) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory for %lld points", (long long)e->points);
    goto fail;
  }
  for (int64_t k = 0; k < e->points; k++) {
    busca_diag d;
    busca_diag_clear(&d);
    busca_params *p = &e->params[k];
    busca_status st = point_params(e, k, p, &d);
    e->raw[k] = *p;
    if (st == BUSCA_OK) st = check_point(e, p, &d);
    if (st != BUSCA_OK) {
      char where[512];
      busca_experiment_describe_point(e, k, where, sizeof where);
      if (e->points > 1)
        busca_diag_set(diag, st, "%s: point %lld%s: %s", src, (long long)k, where,
                       d.message[0] ? d.message : busca_status_str(st));
      else
        busca_diag_set(diag, st, "%s", d.message[0] ? d.message : busca_status_str(st));
      goto fail;
    }
    if (p->model != 0) e->sumo_points++;
  }
  e->trials = e->params[0].trials;
  return e;
fail:
  busca_experiment_destroy(e);
  return NULL;
}

void busca_experiment_remove_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *ent;
  while ((ent = readdir(d)) != NULL) {
    if (!strcmp(ent->d_name, ".") || !strcmp(ent->d_name, "..")) continue;
    char path[PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, ent->d_name) < (int)sizeof path) unlink(path);
  }
  closedir(d);
  rmdir(dir);
}

void busca_experiment_destroy(busca_experiment *e) {
  if (!e) return;
  if (e->own_work_dir) busca_experiment_remove_dir(e->work_dir);
  free(e->params);
  free(e->raw);
  free(e);
}

int64_t busca_experiment_points(const busca_experiment *e) { return e->points; }
int32_t busca_experiment_trials(const busca_experiment *e) { return e->trials; }
int64_t busca_experiment_total(const busca_experiment *e) {
  return e->points * (int64_t)e->trials;
}
int busca_experiment_mixed(const busca_experiment *e) { return e->mixed; }
int64_t busca_experiment_sumo_points(const busca_experiment *e) { return e->sumo_points; }

const busca_params *busca_experiment_point(const busca_experiment *e, int64_t k) {
  return &e->params[k];
}

const busca_params *busca_experiment_point_unresolved(const busca_experiment *e, int64_t k) {
  return &e->raw[k];
}

busca_csv_row busca_experiment_csv_row(const busca_params *p, int64_t point, int32_t trial,
                                       const busca_observables *obs) {
  busca_csv_row row = {"ca", "nasch", BUSCA_STEP_SECONDS, point, trial, p, obs};
  if (p->model != 0) {
    row.model = "sumo";
    row.car_following = busca_params_models(NULL)[p->model];
    row.step_length = p->step_length;
  }
  return row;
}

char *busca_experiment_format_row(const busca_params *p, int64_t point, int32_t trial,
                                  const busca_observables *obs) {
  busca_csv_row row = busca_experiment_csv_row(p, point, trial, obs);
  size_t n = busca_csv_row_format(&row, NULL, 0);
  char *buf = malloc(n + 1);
  if (buf) busca_csv_row_format(&row, buf, n + 1);
  return buf;
}

busca_status busca_experiment_expected_row(void *user, int64_t r, busca_csv_row *row,
                                           busca_params *params, busca_diag *diag) {
  const busca_experiment *e = user;
  if (r < 0 || r >= busca_experiment_total(e))
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "realisation %lld is outside the grid",
                          (long long)r);
  *params = e->params[r / e->trials];
  *row = busca_experiment_csv_row(params, r / e->trials, (int32_t)(r % e->trials), row->obs);
  return BUSCA_OK;
}

double busca_experiment_cost(const busca_experiment *e, int64_t r) {
  const busca_params *p = &e->params[r / e->trials];
  double steps = (double)(p->transient + p->steps);
  double vehicles = (double)busca_road_def_vehicles(&p->road);
  if (p->model == 0) return vehicles * steps / CA_RATE + 1e-6;
  double substeps = steps * BUSCA_STEP_SECONDS / p->step_length;
  return SUMO_SETUP_SECONDS +
         vehicles * substeps / (p->road.lanes > 1 ? SUMO_RATE_LANES : SUMO_RATE_ONE_LANE) *
             (p->pickup ? PICKUP_SUMO_FACTOR : 1.0);
}

static busca_real_kind grid_kind(void *user, int64_t r) {
  const busca_experiment *e = user;
  return e->params[r / e->trials].model != 0 ? BUSCA_REAL_PROCESS : BUSCA_REAL_THREAD;
}

static double grid_cost(void *user, int64_t r) { return busca_experiment_cost(user, r); }

static busca_status grid_row(void *user, int64_t r, char **row, busca_diag *diag) {
  return busca_experiment_row(user, r, row, diag);
}

busca_grid busca_experiment_grid(busca_experiment *e) {
  busca_grid g;
  memset(&g, 0, sizeof g);
  g.total = busca_experiment_total(e);
  g.user = e;
  g.kind = grid_kind;
  g.cost = grid_cost;
  g.row = grid_row;
  return g;
}

#ifdef BUSCA_HAVE_SUMO
/* The SUMO work directory of this process (see busca_experiment_row). */
static busca_status work_dir(busca_experiment *e, busca_diag *diag) {
  if (e->work_dir[0]) return BUSCA_OK;
  const char *given_dir = getenv("BUSCA_WORK_DIR");
  if (given_dir && given_dir[0]) {
    snprintf(e->work_dir, sizeof e->work_dir, "%s", given_dir);
    return BUSCA_OK;
  }
  const char *tmp = getenv("TMPDIR");
  snprintf(e->work_dir, sizeof e->work_dir, "%s/busca-sumo.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(e->work_dir)) {
    busca_status st = busca_diag_set(diag, BUSCA_ERR_IO, "cannot create a temporary directory '%s': %s",
                                     e->work_dir, strerror(errno));
    e->work_dir[0] = '\0';
    return st;
  }
  e->own_work_dir = 1;
  return BUSCA_OK;
}
#endif

busca_status busca_experiment_row(busca_experiment *e, int64_t r, char **row,
                                  busca_diag *diag) {
  *row = NULL;
  int64_t point = r / e->trials;
  int32_t trial = (int32_t)(r % e->trials);
  const busca_params *p = &e->params[point];
  busca_observables obs;
  busca_status st;
  if (p->model == 0) {
    st = busca_run_realisation(p, trial, NULL, NULL, 0, &obs, diag);
  } else {
#ifdef BUSCA_HAVE_SUMO
    st = work_dir(e, diag);
    if (st == BUSCA_OK) {
      busca_cosim_def def = busca_cosim_def_default();
      def.params = *p;
      def.car_following = busca_params_models(NULL)[p->model];
      def.step_length = p->step_length;
      def.sigma = p->sigma;
      def.pickup = p->pickup;
      def.work_dir = e->work_dir;
      def.lazy = 1; /* rows only: reads on demand (busca_cosim.h) */
      static char cache[4096]; /* the network cache of this process (busca_net_cache.h) */
      static int cache_known;
      if (!cache_known && !busca_net_cache_env_dir(cache, sizeof cache)) cache[0] = '\0';
      cache_known = 1;
      def.net_cache = cache[0] ? cache : NULL;
      st = busca_cosim_run(&def, trial, NULL, NULL, NULL, &obs, diag);
    }
#else
    st = busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                        "this busca was built without libsumo (SUMO points run in busca-sumo)");
#endif
  }
  if (st != BUSCA_OK) return st;
  *row = busca_experiment_format_row(p, point, trial, &obs);
  return *row ? BUSCA_OK : busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
}
