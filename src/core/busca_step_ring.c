/* busca_step_ring.c - the ring kernel: single-lane roads, whose vehicle
 * indices are in ring order (i+1 is i's leader, n-1's leader is 0), so that
 * each headway comes from the leader's cell without any scan.
 *
 * Parallel update: phases 3-5 fused in one pass over the vehicles in
 * reverse ring order (see ring_parallel). Random-sequential update: one
 * pass in the shuffled order, each vehicle moving before the next starts.
 * Specialised loops (kinds present, capacity, T_wait, MODEL.md's vmax and
 * a_dec as constants) let the compiler drop the tests that cannot succeed.
 * Same trajectories as the reference kernel. Never allocates. */
#include "busca_step_internal.h"

/* Running totals of the ring kernel, kept in registers. */
typedef struct ring_sums {
  int64_t moved_bus, moved_car;
  int32_t crossings;
} ring_sums;

/* What a loop may assume of the road: which kinds exist; `limited`:
 * buses may be full (capacity) and a dwell may outlast the boarding step
 * (T_wait > 1). */
enum { KINDS_MIXED = 0, KINDS_BUSES = 1, KINDS_CARS = 2 };

/* The arrays the ring kernel walks, as locals (restrict: no two alias). */
typedef struct ring_arrays {
  int32_t *restrict cell, *restrict speed, *restrict occ;
} ring_arrays;

/* The specialised loops, one of each per update: name, kinds, limited,
 * MODEL.md's constants (in the order of variant_of's answers). */
#define RING_VARIANTS(X)                 \
  X(limited, KINDS_MIXED, 1, 0)          \
  X(cars, KINDS_CARS, 0, 0)              \
  X(buses_paper, KINDS_BUSES, 0, 1)      \
  X(mixed_paper, KINDS_MIXED, 0, 1)      \
  X(buses, KINDS_BUSES, 0, 0)            \
  X(mixed, KINDS_MIXED, 0, 0)

/* Which specialised loop serves a road. */
enum { V_LIMITED, V_CARS, V_BUSES_PAPER, V_MIXED_PAPER, V_BUSES, V_MIXED };
static int variant_of(const busca_road *r, const busca_rules *k) {
  if (k->capacity > 0 || r->def.dwell > 1) return V_LIMITED;
  if (r->n_bus == 0) return V_CARS;
  if (busca_paper_rules_apply(k)) return r->n_bus == r->n ? V_BUSES_PAPER : V_MIXED_PAPER;
  return r->n_bus == r->n ? V_BUSES : V_MIXED;
}

/* The stream and the step's counts back into the road. */
static void finish(busca_road *r, const busca_rng *rng, const busca_bits *bits,
                   const ring_sums *sums) {
  r->rng = *rng;
  r->slow_bits = *bits;
  busca_step_stats *s = &r->stats;
  s->moved[0] = sums->moved_bus + sums->moved_car;
  s->in_lane[0] = r->n;
  s->moved_bus = sums->moved_bus;
  s->moved_car = sums->moved_car;
  s->bus_crossings = sums->crossings;
}

static inline void add_move(ring_sums *sums, int bus, int32_t to, int32_t L, int32_t v) {
  if (bus) {
    sums->moved_bus += v;
    sums->crossings += to >= L;
  } else {
    sums->moved_car += v;
  }
}

/* ---- parallel ------------------------------------------------------------ */

/* Phases 3 (unless done early), 4 and 5 for vehicle i of a single-lane
 * road whose leader stood at leader_old when the step began. The rules come
 * by value and the running state by pointer to locals of the caller, so
 * that after inlining they all live in registers. */
static inline __attribute__((always_inline)) void ring_vehicle(
    busca_road *r, const busca_rules k, ring_arrays a, busca_rng *rng, busca_bits *bits,
    ring_sums *sums, int32_t i, int32_t leader_old, int phase3_done, int kinds, int limited) {
  const int32_t x = a.cell[i];
  const int bus = kinds == KINDS_BUSES ? 1 : kinds == KINDS_CARS ? 0 : r->kind[i] == BUSCA_BUS;
  int32_t vp, v;
  if (phase3_done) {
    vp = r->vprev[i];
    v = a.speed[i];
  } else {
    vp = a.speed[i];
    v = busca_accelerate(vp, k.vmax);
    if (bus) {
      if (limited && r->dwell[i] > 0) {
        r->dwell[i]--;
        v = 0;
      }
      if (r->side8[x] && !(limited && busca_is_full(r->load[i], k.capacity))) {
        busca_step_board(r, i, x);
        v = 0;
      }
    }
  }
  v = busca_min32(v, busca_ring_gap(k.L, x, leader_old));
  if (bus && (!limited || busca_bus_brakes(&k, r->load[i])))
    v = busca_bus_brake(&k, vp, v, busca_passenger_ahead(r->side8, &k, x));
  v = busca_slow_down(bits, rng, v);
  a.speed[i] = v;
  int32_t to = x + v;
  add_move(sums, bus, to, k.L, v);
  to = to >= k.L ? to - k.L : to;
  a.cell[i] = to;
  /* the last vehicle may already have moved into vehicle 0's old cell */
  if (a.occ[x] == i) a.occ[x] = -1;
  a.occ[to] = i;
}

/* Vehicles n-1 down to `early`, for one combination of assumptions. */
static inline __attribute__((always_inline)) int32_t ring_main(
    busca_road *r, const busca_rules *rules_in, busca_rng *rng, busca_bits *bits_io,
    ring_sums *sums_io, int32_t early, int kinds, int limited, int paper) {
  const busca_rules k = paper ? busca_paper_rules(*rules_in) : *rules_in;
  const ring_arrays a = {r->cell, r->speed, r->occ};
  busca_bits bits = *bits_io;
  ring_sums sums = *sums_io;
  int32_t leader_old = a.cell[0];
  for (int32_t i = r->n - 1; i >= early; --i) {
    int32_t x = a.cell[i];
    ring_vehicle(r, k, a, rng, &bits, &sums, i, leader_old, 0, kinds, limited);
    leader_old = x;
  }
  *bits_io = bits;
  *sums_io = sums;
  return leader_old;
}

#define RING_MAIN_VARIANT(name, kinds, limited, paper)                                    \
  static __attribute__((noinline)) int32_t ring_main_##name(                              \
      busca_road *r, const busca_rules *k, busca_rng *rng, busca_bits *bits,              \
      ring_sums *sums, int32_t early) {                                                   \
    return ring_main(r, k, rng, bits, sums, early, kinds, limited, paper);                \
  }
RING_VARIANTS(RING_MAIN_VARIANT)
#undef RING_MAIN_VARIANT

/* The hot loop of the benchmarks. Phases 3-5 fused in one pass over the
 * vehicles in reverse ring order: when vehicle i is decelerated, every
 * vehicle ahead of it has already done its phase 3 (loading), as the
 * parallel update requires, and i's leader has moved, so its old cell is
 * carried along. Vehicles at the start of the array within the look-ahead
 * of the last one get their phase 3 first (the ring wraps). Slowdown draws
 * come in reverse index order, as in the reference. */
void busca_ring_parallel(busca_road *r) {
  busca_step_spawn(r);
  const busca_rules k = busca_rules_of(r);
  const int32_t n = r->n;
  if (n == 0) return;
  int32_t early = 0;
  const int32_t x_last = r->cell[n - 1];
  while (early < n - 1) {
    int32_t ahead = r->cell[early] - x_last;
    if (ahead <= 0) ahead += k.L;
    if (ahead > k.look) break;
    r->speed[early] = busca_accelerate_and_load(r, &k, early);
    early++;
  }
  busca_rng rng = r->rng;
  busca_bits bits = r->slow_bits;
  ring_sums sums = {0, 0, 0};
#define LOOP(name, kinds, limited, paper) ring_main_##name,
  int32_t (*const loops[])(busca_road *, const busca_rules *, busca_rng *, busca_bits *,
                           ring_sums *, int32_t) = {RING_VARIANTS(LOOP)};
#undef LOOP
  int32_t leader_old = loops[variant_of(r, &k)](r, &k, &rng, &bits, &sums, early);
  const ring_arrays a = {r->cell, r->speed, r->occ};
  for (int32_t i = early - 1; i >= 0; --i) {
    int32_t x = r->cell[i];
    ring_vehicle(r, k, a, &rng, &bits, &sums, i, leader_old, 1, KINDS_MIXED, 1);
    leader_old = x;
  }
  finish(r, &rng, &bits, &sums);
}

/* ---- random-sequential ------------------------------------------------------ */

/* Vehicles in the shuffled order, each moving before the next starts: its
 * headway comes from its leader's cell now (moved or not). One combination
 * of assumptions, as ring_main. */
static inline __attribute__((always_inline)) void sequential_main(busca_road *r,
                                                                  const busca_rules *rules_in,
                                                                  int kinds, int limited,
                                                                  int paper) {
  const busca_rules k = paper ? busca_paper_rules(*rules_in) : *rules_in;
  const int32_t n = r->n, L = k.L;
  int32_t *restrict cell = r->cell, *restrict speed = r->speed, *restrict occ = r->occ;
  int32_t *restrict dwell = r->dwell;
  const int32_t *restrict order = r->order, *restrict load = r->load;
  const uint8_t *restrict kind = r->kind;
  const uint8_t *side8 = r->side8; /* boarding writes it */
  busca_rng rng = r->rng;
  busca_bits bits = r->slow_bits;
  ring_sums sums = {0, 0, 0};
  for (int32_t j = 0; j < n; ++j) {
    const int32_t i = order[j], x = cell[i];
    const int32_t leader = cell[i + 1 < n ? i + 1 : 0];
    const int bus = kinds == KINDS_BUSES ? 1 : kinds == KINDS_CARS ? 0 : kind[i];
    const int32_t vp = speed[i];
    int32_t v = busca_accelerate(vp, k.vmax);
    if (bus) {
      if (limited && dwell[i] > 0) {
        dwell[i]--;
        v = 0;
      }
      if (side8[x] && !(limited && busca_is_full(load[i], k.capacity))) {
        busca_step_board(r, i, x);
        v = 0;
      }
    }
    v = busca_min32(v, busca_ring_gap(L, x, leader));
    if (bus && (!limited || busca_bus_brakes(&k, load[i])))
      v = busca_bus_brake(&k, vp, v, busca_passenger_ahead(side8, &k, x));
    v = busca_slow_down(&bits, &rng, v);
    speed[i] = v;
    int32_t to = x + v;
    add_move(&sums, bus, to, L, v);
    to -= to >= L ? L : 0;
    cell[i] = to;
    occ[x] = -1;
    occ[to] = i;
  }
  finish(r, &rng, &bits, &sums);
}

#define SEQUENTIAL_VARIANT(name, kinds, limited, paper)                                   \
  static __attribute__((noinline)) void sequential_##name(busca_road *r,                  \
                                                          const busca_rules *k) {         \
    sequential_main(r, k, kinds, limited, paper);                                         \
  }
RING_VARIANTS(SEQUENTIAL_VARIANT)
#undef SEQUENTIAL_VARIANT

void busca_ring_sequential(busca_road *r) {
  busca_step_spawn(r);
  busca_step_shuffle(r);
  const busca_rules k = busca_rules_of(r);
  if (r->n == 0) return;
#define LOOP(name, kinds, limited, paper) sequential_##name,
  void (*const loops[])(busca_road *, const busca_rules *) = {RING_VARIANTS(LOOP)};
#undef LOOP
  loops[variant_of(r, &k)](r, &k);
}
