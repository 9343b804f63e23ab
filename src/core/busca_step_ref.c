/* busca_step_ref.c - the reference kernel: MODEL.md's step written rule by
 * rule over the occupancy grid, cell by cell, with no speed tricks. The
 * tests hold every other kernel to its trajectories; it is the definition
 * of "the same results". It draws random numbers in the order
 * busca_step_internal.h states, and keeps every shared structure of the
 * road (occ, the sidewalk and its byte map) exact, so that kernels can be
 * switched between steps.
 *
 * Choices where MODEL.md leaves room (README, "Model choices"):
 * - on a single lane with parallel update the processing order cannot
 *   change the outcome, so no shuffle is drawn there;
 * - a slowdown bit is drawn for every vehicle that did not change lanes,
 *   also at v = 0;
 * - lane change: the adjacent lane with the largest headway (true headways,
 *   up to L - 1, when there are two; ties at random) is chosen first; the
 *   car moves only if that headway is larger than dx, the cell beside is
 *   empty and the move is safe. */
#include "busca_step_internal.h"

static int32_t wrap(int32_t L, int32_t c) { return ((c % L) + L) % L; }

static int occupied(const busca_road *r, int32_t lane, int32_t cell) {
  return r->occ[lane * r->L + wrap(r->L, cell)] >= 0;
}

/* Empty cells ahead of cell x in `lane`, counting at most `limit`. */
static int32_t empty_ahead(const busca_road *r, int32_t lane, int32_t x, int32_t limit) {
  int32_t k = 0;
  while (k < limit && !occupied(r, lane, x + 1 + k)) k++;
  return k;
}

/* The own-lane headway dx of MODEL.md (it never matters past vmax). */
static int32_t headway(const busca_road *r, int32_t lane, int32_t x) {
  return empty_ahead(r, lane, x, busca_min32(r->def.vmax, r->L - 1));
}

/* Distance to the nearest waiting passenger ahead of x within 2 vmax
 * cells (and at most L - 1), 2 vmax + 1 when none. */
static int32_t passenger_distance(const busca_road *r, int32_t x) {
  for (int32_t k = 1; k <= r->look; ++k)
    if (r->side[wrap(r->L, x + k)] >= 0) return k;
  return 2 * r->def.vmax + 1;
}

/* ---- step 1 ---------------------------------------------------------- */

static void appear(busca_road *r, int32_t x) {
  if (r->side[x] >= 0 || occupied(r, 0, x)) return;
  r->side[x] = r->t;
  busca_side8_set(r, x, 1);
  r->waiting++;
  r->stats.spawned++;
}

/* One Bernoulli(alpha) trial per stop cell j d; the successes are found by
 * geometric gaps (the same distribution, MODEL.md's notes). */
static void spawn(busca_road *r) {
  int32_t d = r->def.stop_spacing;
  if (!(r->def.alpha > 0.0)) return;
  if (r->def.alpha >= 1.0) {
    for (int32_t j = 0; j < r->n_stops; ++j) appear(r, j * d);
    return;
  }
  int64_t j = busca_geometric_draw(&r->spawn_gaps, &r->rng, r->n_stops);
  while (j < r->n_stops) {
    appear(r, (int32_t)j * d);
    j += 1 + busca_geometric_draw(&r->spawn_gaps, &r->rng, r->n_stops - j - 1);
  }
}

/* ---- step 3 ---------------------------------------------------------- */

static int bus_full(const busca_road *r, int32_t i) {
  return r->def.capacity > 0 && r->load[i] >= r->def.capacity;
}

/* Acceleration and bus loading of vehicle i; sets speed and v_prev. */
static void accelerate_and_load(busca_road *r, int32_t i) {
  int32_t v = r->speed[i];
  r->vprev[i] = v;
  if (r->kind[i] == BUSCA_BUS && r->dwell[i] > 0) {
    r->dwell[i]--;
    v = 0;
  } else {
    v = busca_min32(v + 1, r->def.vmax);
  }
  int32_t x = r->cell[i];
  if (r->kind[i] == BUSCA_BUS && r->side[x] >= 0 && !bus_full(r, i)) {
    busca_step_board(r, i, x);
    v = 0;
  }
  r->speed[i] = v;
}

/* Safety: the nearest vehicle j within vmax cells behind x in `lane`, with
 * g empty cells between, must satisfy g + v >= v_j - a_dec, v_j its speed
 * now (already updated when j came earlier in the order). */
static int safe(const busca_road *r, int32_t lane, int32_t x, int32_t v) {
  for (int32_t g = 0; g < r->def.vmax; ++g) {
    int32_t j = r->occ[lane * r->L + wrap(r->L, x - 1 - g)];
    if (j >= 0) return g + v >= r->speed[j] - r->def.a_dec;
  }
  return 1;
}

static void lane_change(busca_road *r, int32_t i) {
  int32_t l = r->lane[i], x = r->cell[i], v = r->speed[i];
  int32_t dx = headway(r, l, x);
  if (v <= dx) return;
  if (!busca_rng_bernoulli(&r->rng, r->thr_lane)) return;
  int32_t target, h;
  if (l > 0 && l + 1 < r->N) {
    int32_t h_lo = empty_ahead(r, l - 1, x, r->L - 1);
    int32_t h_hi = empty_ahead(r, l + 1, x, r->L - 1);
    target = busca_pick_lane(&r->rng, l, h_lo, h_hi, &h);
  } else {
    target = l > 0 ? l - 1 : l + 1;
    h = headway(r, target, x);
  }
  if (h <= dx || occupied(r, target, x) || !safe(r, target, x, v)) return;
  r->occ[l * r->L + x] = -1;
  r->occ[target * r->L + x] = i;
  r->lane[i] = target;
  r->changed[i] = 1;
  r->stats.lane_changes++;
}

static void phase_three(busca_road *r, int32_t i) {
  r->changed[i] = 0;
  accelerate_and_load(r, i);
  if (r->N > 1 && r->kind[i] == BUSCA_CAR) lane_change(r, i);
}

/* ---- step 4 ---------------------------------------------------------- */

/* Deceleration and random slowdown of vehicle i; returns its new speed. */
static int32_t phase_four(busca_road *r, int32_t i) {
  int32_t v = r->speed[i], vp = r->vprev[i];
  int32_t dx = headway(r, r->lane[i], r->cell[i]);
  int32_t lim = busca_min32(v, dx);
  v = lim;
  int ignores = bus_full(r, i) && r->def.full_bus == BUSCA_FULL_BUS_IGNORE;
  if (r->kind[i] == BUSCA_BUS && !ignores) {
    int32_t p = passenger_distance(r, r->cell[i]);
    int32_t S = 0;
    for (int32_t k = 1; k <= r->def.vmax / r->def.a_dec; ++k) S += vp - k * r->def.a_dec;
    if (S > p)
      v = lim;
    else if (vp + r->def.a_dec >= p && p >= r->def.a_dec)
      v = busca_min32(lim, busca_max32(vp - r->def.a_dec, r->def.a_dec));
    else
      v = busca_min32(lim, p);
  }
  if (!r->changed[i]) v = busca_slow_down(&r->slow_bits, &r->rng, v);
  return v;
}

/* ---- the two updates --------------------------------------------------- */

void busca_ref_parallel(busca_road *r) {
  spawn(r);
  int shuffle = r->N > 1;
  if (shuffle) busca_step_shuffle(r);
  for (int32_t j = 0; j < r->n; ++j) phase_three(r, shuffle ? r->order[j] : j);
  for (int32_t i = r->n - 1; i >= 0; --i) {
    int32_t v = phase_four(r, i);
    r->speed[i] = v;
    busca_count_move(r, i, r->cell[i], v);
    r->ncell[i] = (r->cell[i] + v) % r->L;
  }
  for (int32_t i = 0; i < r->n; ++i) r->occ[r->lane[i] * r->L + r->cell[i]] = -1;
  for (int32_t i = 0; i < r->n; ++i) {
    r->cell[i] = r->ncell[i];
    r->occ[r->lane[i] * r->L + r->cell[i]] = i;
  }
}

void busca_ref_sequential(busca_road *r) {
  spawn(r);
  busca_step_shuffle(r);
  for (int32_t j = 0; j < r->n; ++j) {
    int32_t i = r->order[j];
    phase_three(r, i);
    int32_t v = phase_four(r, i);
    int32_t x = r->cell[i];
    r->speed[i] = v;
    busca_count_move(r, i, x, v);
    r->occ[r->lane[i] * r->L + x] = -1;
    r->cell[i] = (x + v) % r->L;
    r->occ[r->lane[i] * r->L + r->cell[i]] = i;
  }
}
