/* busca_run.c - one realisation: road set-up, transient, measurement. */
#include "busca_run.h"

#include <stdio.h>

busca_status busca_state_fits(const busca_params *p, const busca_state *state,
                              busca_diag *diag) {
  busca_road *road = busca_road_create(&p->road, diag);
  if (!road) return diag ? diag->status : BUSCA_ERR_INVALID;
  busca_status st = busca_state_apply(state, road, diag);
  busca_road_destroy(road);
  return st;
}

busca_status busca_state_apply(const busca_state *state, busca_road *road,
                               busca_diag *diag) {
  busca_road_clear(road);
  for (size_t k = 0; k < state->count; ++k) {
    const busca_state_item *it = &state->items[k];
    busca_status st;
    if (it->kind == BUSCA_ITEM_PASSENGER)
      st = busca_road_add_passenger(road, it->cell, 0, diag);
    else
      st = busca_road_add_vehicle(road, it->kind == BUSCA_ITEM_BUS ? BUSCA_BUS : BUSCA_CAR,
                                  it->lane, it->cell, it->speed, diag);
    if (st != BUSCA_OK) {
      if (diag) {
        char message[sizeof diag->message];
        snprintf(message, sizeof message, "%s", diag->message);
        const char *src = state->source ? state->source : "state";
        if (it->line > 0)
          busca_diag_set_at(diag, st, src, it->line, "%s:%d: %s", src, it->line, message);
        else
          busca_diag_set_at(diag, st, src, 0, "%s: %s", src, message);
      }
      return st;
    }
  }
  return BUSCA_OK;
}

static busca_status call_hook(const busca_run_hooks *hooks, const busca_road *road,
                              busca_diag *diag) {
  if (!hooks || !hooks->on_step) return BUSCA_OK;
  return hooks->on_step(hooks->user, road, diag);
}

static busca_status run_steps(const busca_params *p, busca_road *road, busca_measure *m,
                              const busca_run_hooks *hooks, int check, busca_diag *diag) {
  busca_status st = call_hook(hooks, road, diag);
  if (st == BUSCA_OK && check) st = busca_road_check(road, diag);
  int64_t total = p->transient + p->steps;
  for (int64_t t = 1; t <= total && st == BUSCA_OK; ++t) {
    busca_road_step(road);
    busca_measure_observe(m, road);
    if (check) st = busca_road_check(road, diag);
    if (st == BUSCA_OK) st = call_hook(hooks, road, diag);
  }
  return st;
}

busca_status busca_run_realisation(const busca_params *p, int32_t trial,
                                   const busca_state *initial,
                                   const busca_run_hooks *hooks, int check_invariants,
                                   busca_observables *out, busca_diag *diag) {
  busca_road *road = busca_road_create(&p->road, diag);
  if (!road) return diag ? diag->status : BUSCA_ERR_INVALID;
  busca_road_seed(road, p->seed, (uint64_t)trial);
  busca_status st =
      initial ? busca_state_apply(initial, road, diag) : busca_road_place_random(road, diag);
  busca_measure *m = NULL;
  if (st == BUSCA_OK) {
    m = busca_measure_create(road, p->transient, p->steps, diag);
    if (!m) st = diag ? diag->status : BUSCA_ERR_NOMEM;
  }
  if (st == BUSCA_OK) st = run_steps(p, road, m, hooks, check_invariants, diag);
  if (st == BUSCA_OK && out) busca_measure_result(m, road, out);
  busca_measure_destroy(m);
  busca_road_destroy(road);
  return st;
}

/* Trials t0 .. t0+count-1 in one busca_batch: random placement, no hooks. */
static busca_status run_batch(const busca_params *p, int32_t t0, int32_t count,
                              busca_observables *out, busca_diag *diag) {
  busca_batch *b = busca_batch_create(&p->road, count, diag);
  if (!b) return diag ? diag->status : BUSCA_ERR_NOMEM;
  busca_batch_seed(b, p->seed, (uint64_t)t0);
  busca_status st = busca_batch_place_random(b, diag);
  busca_measure *m[BUSCA_RUN_BATCH_MAX] = {NULL};
  for (int32_t k = 0; st == BUSCA_OK && k < count; ++k) {
    m[k] = busca_measure_create(busca_batch_member(b, k), p->transient, p->steps, diag);
    if (!m[k]) st = diag ? diag->status : BUSCA_ERR_NOMEM;
  }
  int64_t total = p->transient + p->steps;
  for (int64_t t = 1; st == BUSCA_OK && t <= total; ++t) {
    busca_batch_step(b);
    for (int32_t k = 0; k < count; ++k) busca_measure_observe(m[k], busca_batch_member(b, k));
  }
  for (int32_t k = 0; st == BUSCA_OK && k < count; ++k)
    busca_measure_result(m[k], busca_batch_member(b, k), &out[k]);
  for (int32_t k = 0; k < count; ++k) busca_measure_destroy(m[k]);
  busca_batch_destroy(b);
  return st;
}

/* Trials t0 .. t0+count-1 one by one (out[k] gets trial t0+k). */
static busca_status run_alone(const busca_params *p, int32_t t0, int32_t count,
                              const busca_state *initial, const busca_run_hooks *hooks,
                              int check_invariants, busca_observables *out, int32_t *done,
                              busca_diag *diag) {
  for (int32_t k = 0; k < count; ++k) {
    busca_status st = busca_run_realisation(p, t0 + k, initial, k == 0 ? hooks : NULL,
                                            check_invariants, &out[k], diag);
    if (st != BUSCA_OK) return st;
    *done += 1;
  }
  return BUSCA_OK;
}

busca_status busca_run_trials(const busca_params *p, int32_t t0, int32_t count,
                              const busca_state *initial, const busca_run_hooks *hooks,
                              int check_invariants, busca_observables *out, int32_t *done,
                              busca_diag *diag) {
  *done = 0;
  if (count < 1 || count > BUSCA_RUN_BATCH_MAX)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad batch of %d trials: allowed is 1..%d",
                          (int)count, BUSCA_RUN_BATCH_MAX);
  /* trial by trial where a batch cannot serve (explicit states, checks,
   * hooks on the first trial) or gains nothing (no vector path: members
   * stepped in turn would only share the cache among them) */
  int32_t alone = initial || check_invariants ? count : hooks ? 1 : 0;
  busca_status st = run_alone(p, t0, alone, initial, hooks, check_invariants, out, done, diag);
  if (st != BUSCA_OK || alone == count) return st;
  int32_t rest = count - alone, vec = 0;
  if (busca_batch_isa_of_def(&p->road) != BUSCA_ISA_SCALAR)
    vec = rest / BUSCA_BATCH_WIDTH * BUSCA_BATCH_WIDTH;
  if (vec > 0) {
    st = run_batch(p, t0 + alone, vec, out + alone, diag);
    if (st != BUSCA_OK) return st;
    *done += vec;
  }
  return run_alone(p, t0 + alone + vec, rest - vec, NULL, NULL, 0, out + alone + vec, done,
                   diag);
}
