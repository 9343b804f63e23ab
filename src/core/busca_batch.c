/* busca_batch.c - a batch of member roads stepped together: life cycle,
 * the choice between the vector kernels and the members one by one, the
 * moves of a group's state between its roads and its vector layout, and
 * the scalar pieces of a vector step (spawning, boarding, the counts).
 * Layout and invariants in busca_batch_internal.h. */
#include "busca_batch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "busca_batch_internal.h"
#include "busca_step_internal.h"

enum { W = BUSCA_BATCH_WIDTH, MIRROR = BUSCA_BATCH_MIRROR };

/* ---- CPU features --------------------------------------------------------- */

busca_isa busca_isa_detect(void) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("popcnt"))
    return BUSCA_ISA_AVX512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt")) return BUSCA_ISA_AVX2;
#endif
  return BUSCA_ISA_SCALAR;
}

const char *busca_isa_name(busca_isa isa) {
  switch (isa) {
    case BUSCA_ISA_SCALAR:
      return "scalar";
    case BUSCA_ISA_AVX2:
      return "avx2";
    case BUSCA_ISA_AVX512:
      return "avx512";
  }
  return "?";
}

/* ---- life cycle ------------------------------------------------------------- */

static void *aligned(size_t bytes, int *failed) {
  size_t size = (bytes + 63) / 64 * 64;
  void *p = aligned_alloc(64, size ? size : 64);
  if (!p) *failed = 1;
  else memset(p, 0, size ? size : 64);
  return p;
}

static void group_free(busca_batch_group *g) {
  free(g->cell);
  free(g->speed);
  free(g->load);
  free(g->dwell);
  free(g->kind);
  free(g->pb);
  free(g->vprev);
  free(g->rng);
  free(g->bits);
  free(g->pbits);
  free(g->list);
}

/* What the vector kernel covers: one lane, parallel update, the one-word
 * look-ahead, a ring longer than the look-ahead. */
static int vector_covers(const busca_road_def *d) {
  return d->lanes == 1 && d->update == BUSCA_UPDATE_PARALLEL && d->vmax <= BUSCA_BATCH_VMAX &&
         d->cells > 2 * d->vmax && (int64_t)d->cells * W < INT32_MAX / 4;
}

static int group_alloc(busca_batch *b, busca_batch_group *g) {
  int failed = 0;
  size_t rows = (size_t)b->L * (size_t)b->def.lanes; /* room for any vehicle count */
  size_t row = W * sizeof(int32_t);
  g->cell = aligned(rows * row, &failed);
  g->speed = aligned(rows * row, &failed);
  g->load = aligned(rows * row, &failed);
  g->dwell = aligned(rows * row, &failed);
  g->kind = aligned(rows * row, &failed);
  g->pb = aligned(rows * row, &failed);
  g->vprev = aligned(rows * row, &failed);
  g->rng = aligned(4 * W * sizeof(uint64_t), &failed);
  g->bits = aligned(W * sizeof(uint64_t), &failed);
  g->pbits = aligned((size_t)W * (size_t)b->pstride, &failed);
  g->list = aligned(((size_t)W * (size_t)b->L + 2 * W) * sizeof(int32_t), &failed);
  return !failed;
}

/* C(k) of busca_batch_internal.h: ceil(p 2^53) - 1, exact (p in (0, 1)). */
static uint64_t threshold_of(double p) {
  double y = ceil(p * 9007199254740992.0); /* 2^53: scaling is exact */
  return (uint64_t)y - 1u;
}

static int build_slices(busca_batch *b, const busca_geometric *geo) {
  int failed = 0;
  const int B = BUSCA_GEOMETRIC_BLOCK;
  b->spawn_slices = aligned(BUSCA_BATCH_SLICES * sizeof(uint64_t) + 64, &failed);
  b->spawn_thresholds = aligned((size_t)B * sizeof(uint64_t) + 64, &failed);
  if (failed) return 0;
  for (int k = 0; k < B; ++k) b->spawn_thresholds[k] = threshold_of(geo->pow_q[k]);
  b->spawn_skip = threshold_of(geo->pow_q[B - 1]);
  int above = 0; /* entries >= the upper end of slice j, j decreasing */
  for (int j = BUSCA_BATCH_SLICES - 1; j >= 0; --j) {
    double hi = (double)(j + 1) / BUSCA_BATCH_SLICES, lo = (double)j / BUSCA_BATCH_SLICES;
    while (above < B && geo->pow_q[above] >= hi) above++;
    int in = 0;
    while (above + in < B && geo->pow_q[above + in] >= lo) in++;
    uint64_t count = (uint64_t)(in > 2 ? 2 : in);
    uint64_t c = above < B ? threshold_of(geo->pow_q[above]) : 0;
    b->spawn_slices[j] = count << 62 | (uint64_t)above << BUSCA_SLICE_C_BITS | c;
  }
  return 1;
}

busca_batch *busca_batch_create(const busca_road_def *def, int32_t members, busca_diag *diag) {
  if (members < 1)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad batch size %d: allowed is an integer >= 1", members),
           NULL;
  if (busca_road_def_validate(def, diag) != BUSCA_OK) return NULL;
  busca_batch *b = calloc(1, sizeof *b);
  if (!b) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory creating a batch"), NULL;
  b->def = *def;
  b->K = members;
  b->L = def->cells;
  b->forced = -1;
  b->detected = busca_isa_detect();
  b->vector_ok = vector_covers(def);
  b->groups = b->vector_ok ? members / W : 0;
  b->pstride = ((b->L + 2 * MIRROR) / 8 + 8 + 3) / 4 * 4;
  int failed = 0;
  b->roads = calloc((size_t)members, sizeof *b->roads);
  b->group = calloc((size_t)(b->groups ? b->groups : 1), sizeof *b->group);
  if (!b->roads || !b->group) failed = 1;
  for (int32_t k = 0; !failed && k < members; ++k) {
    b->roads[k] = busca_road_create(def, diag);
    if (!b->roads[k]) {
      busca_batch_destroy(b);
      return NULL;
    }
    b->roads[k]->batch = b;
    b->roads[k]->member = k;
  }
  for (int32_t g = 0; !failed && g < b->groups; ++g)
    if (!group_alloc(b, &b->group[g])) failed = 1;
  if (!failed && b->groups > 0 && def->alpha > 0.0 && def->alpha < 1.0 &&
      !build_slices(b, &b->roads[0]->spawn_gaps))
    failed = 1;
  if (failed) {
    busca_batch_destroy(b);
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory creating a batch of %d roads",
                   members);
    return NULL;
  }
  return b;
}

void busca_batch_destroy(busca_batch *b) {
  if (!b) return;
  if (b->roads)
    for (int32_t k = 0; k < b->K; ++k) busca_road_destroy(b->roads[k]);
  if (b->group)
    for (int32_t g = 0; g < b->groups; ++g) group_free(&b->group[g]);
  free(b->roads);
  free(b->group);
  free(b->spawn_slices);
  free(b->spawn_thresholds);
  free(b);
}

int32_t busca_batch_members(const busca_batch *b) { return b->K; }

/* ---- moving state between the roads and a group's vector layout ----------- */

/* Vector state -> road of lane j of group g. */
static void sync_out_lane(busca_batch *b, busca_batch_group *g, int32_t gi, int32_t j) {
  busca_road *r = b->roads[gi * W + j];
  for (int32_t i = 0; i < r->n; ++i) {
    r->cell[i] = g->cell[i * W + j];
    r->speed[i] = g->speed[i * W + j];
    r->load[i] = g->load[i * W + j];
    r->dwell[i] = g->dwell[i * W + j];
  }
  for (int w = 0; w < 4; ++w) r->rng.s[w] = g->rng[w * W + j];
  r->slow_bits.bits = g->bits[j];
  r->slow_bits.left = g->left;
  for (int32_t x = 0; x < r->L; ++x) busca_side8_set(r, x, r->side[x] >= 0);
  r->occ_stale = r->o8_stale = 1;
  r->vehicles_stale = 0;
}

void busca_batch_sync_member(busca_batch *b, int32_t k) {
  int32_t gi = k / W;
  if (gi < b->groups && b->group[gi].in_vector) sync_out_lane(b, &b->group[gi], gi, k % W);
  b->roads[k]->vehicles_stale = 0;
}

/* Back to the roads: every lane brought up to date, the group left. */
static void sync_out(busca_batch *b, int32_t gi) {
  busca_batch_group *g = &b->group[gi];
  if (!g->in_vector) return;
  for (int32_t j = 0; j < W; ++j)
    if (b->roads[gi * W + j]->vehicles_stale) sync_out_lane(b, g, gi, j);
  g->in_vector = 0;
}

/* Sets cell x's bit (and its mirror) to 1 where `on`, without a branch. */
static inline void pbit_or(uint8_t *bits, int32_t L, int32_t x, int32_t on) {
  bits[x >> 3] = (uint8_t)(bits[x >> 3] | on << (x & 7));
  int32_t y = x < MIRROR ? x + L : x;
  bits[y >> 3] = (uint8_t)(bits[y >> 3] | on << (y & 7));
}

static void pbit_set(uint8_t *bits, int32_t L, int32_t x, int on) {
  uint8_t m = (uint8_t)(1u << (x & 7));
  bits[x >> 3] = (uint8_t)(on ? bits[x >> 3] | m : bits[x >> 3] & ~m);
  if (x < MIRROR) {
    int32_t y = x + L;
    uint8_t my = (uint8_t)(1u << (y & 7));
    bits[y >> 3] = (uint8_t)(on ? bits[y >> 3] | my : bits[y >> 3] & ~my);
  }
}

/* Roads -> vector layout. 0 when the members cannot run in lockstep (not
 * the same vehicle count, time or position in the slowdown stream). */
static int sync_in(busca_batch *b, int32_t gi) {
  busca_batch_group *g = &b->group[gi];
  busca_road *r0 = b->roads[gi * W];
  for (int32_t j = 0; j < W; ++j) {
    busca_road *r = b->roads[gi * W + j];
    if (r->n != r0->n || r->t != r0->t || r->slow_bits.left != r0->slow_bits.left ||
        r->order_dirty || r->n_bus != r0->n_bus)
      return 0;
  }
  const int32_t n = r0->n, L = b->L;
  b->n = n;
  g->left = r0->slow_bits.left;
  for (int32_t j = 0; j < W; ++j) {
    busca_road *r = b->roads[gi * W + j];
    uint8_t *bits = g->pbits + (size_t)j * (size_t)b->pstride;
    memset(bits, 0, (size_t)b->pstride);
    for (int32_t x = 0; x < L; ++x)
      if (r->side[x] >= 0) pbit_set(bits, L, x, 1);
    for (int32_t i = 0; i < n; ++i) {
      int32_t x = r->cell[i];
      g->cell[i * W + j] = x;
      g->speed[i * W + j] = r->speed[i];
      g->load[i * W + j] = r->load[i];
      g->dwell[i * W + j] = r->dwell[i];
      g->kind[i * W + j] = r->kind[i] == BUSCA_BUS ? -1 : 0;
      g->pb[i * W + j] = r->side8[x] ? -1 : 0;
    }
    for (int w = 0; w < 4; ++w) g->rng[w * W + j] = r->rng.s[w];
    g->bits[j] = r->slow_bits.bits;
    r->vehicles_stale = BUSCA_STALE_BATCH;
    r->lv_valid = 0;
  }
  g->in_vector = 1;
  return 1;
}

/* ---- the scalar pieces of a vector step -------------------------------------- */

/* MODEL.md step 1 for member road r on lane j, as busca_step_spawn, but
 * without looking at the vehicles: a candidate beside one is withdrawn by
 * the rows (busca_batch_kernel.inc); no branch on the outcome. */
static void spawn_lane(busca_batch *b, busca_batch_group *g, busca_road *r, int32_t j) {
  double alpha = r->def.alpha;
  if (!(alpha > 0.0)) return;
  const int32_t d = r->def.stop_spacing, L = b->L;
  uint8_t *bits = g->pbits + (size_t)j * (size_t)b->pstride;
  busca_rng rng;
  for (int w = 0; w < 4; ++w) rng.s[w] = g->rng[w * W + j];
  int64_t next = alpha >= 1.0 ? 0 : busca_geometric_draw(&r->spawn_gaps, &rng, r->n_stops);
  while (next < r->n_stops) {
    int32_t x = (int32_t)next * d;
    int32_t ok = r->side[x] < 0;
    r->side[x] = ok ? r->t : r->side[x]; /* side8 is rebuilt when leaving */
    pbit_or(bits, L, x, ok);
    r->waiting += ok;
    r->stats.spawned += ok;
    if (alpha >= 1.0) next++;
    else next += 1 + busca_geometric_draw(&r->spawn_gaps, &rng, r->n_stops - next - 1);
  }
  for (int w = 0; w < 4; ++w) g->rng[w * W + j] = rng.s[w];
}

void busca_batch_begin_step(busca_batch *b, busca_batch_group *g, int vector_spawn) {
  int32_t gi = (int32_t)(g - b->group);
  for (int32_t j = 0; j < W; ++j) {
    busca_road *r = b->roads[gi * W + j];
    busca_road_begin_step(r);
    if (!vector_spawn) spawn_lane(b, g, r, j);
  }
}

void busca_batch_end_step(busca_batch *b, busca_batch_group *g, const int64_t *moved_bus,
                          const int64_t *moved_car, const int32_t *crossings) {
  int32_t gi = (int32_t)(g - b->group);
  for (int32_t j = 0; j < W; ++j) {
    busca_road *r = b->roads[gi * W + j];
    busca_step_stats *s = &r->stats;
    s->moved[0] = moved_bus[j] + moved_car[j];
    s->in_lane[0] = r->n;
    s->moved_bus = moved_bus[j];
    s->moved_car = moved_car[j];
    s->bus_crossings = crossings[j];
    busca_road_end_step(r);
    r->vehicles_stale = BUSCA_STALE_BATCH;
  }
}

/* ---- seeding, placement, stepping --------------------------------------------- */

void busca_batch_seed(busca_batch *b, uint64_t seed, uint64_t trial0) {
  for (int32_t g = 0; g < b->groups; ++g) sync_out(b, g);
  for (int32_t k = 0; k < b->K; ++k) busca_road_seed(b->roads[k], seed, trial0 + (uint64_t)k);
}

busca_status busca_batch_place_random(busca_batch *b, busca_diag *diag) {
  for (int32_t g = 0; g < b->groups; ++g) sync_out(b, g);
  for (int32_t k = 0; k < b->K; ++k) {
    busca_status st = busca_road_place_random(b->roads[k], diag);
    if (st != BUSCA_OK) return st;
  }
  return BUSCA_OK;
}

busca_isa busca_batch_isa_of_def(const busca_road_def *def) {
  return vector_covers(def) ? busca_isa_detect() : BUSCA_ISA_SCALAR;
}

busca_isa busca_batch_isa(const busca_batch *b) {
  if (!b->vector_ok) return BUSCA_ISA_SCALAR;
  return b->forced >= 0 ? (busca_isa)b->forced : b->detected;
}

busca_status busca_batch_force_isa(busca_batch *b, busca_isa isa, busca_diag *diag) {
  if ((int)isa < 0 || isa > b->detected)
    return busca_diag_set(diag, BUSCA_ERR_UNSUPPORTED,
                          "this CPU does not run the %s kernel (best: %s)", busca_isa_name(isa),
                          busca_isa_name(b->detected));
  b->forced = (int)isa;
  return BUSCA_OK;
}

void busca_batch_step(busca_batch *b) {
  busca_isa isa = busca_batch_isa(b);
  for (int32_t gi = 0; gi < b->groups; ++gi) {
    busca_batch_group *g = &b->group[gi];
    if (isa != BUSCA_ISA_SCALAR && (g->in_vector || sync_in(b, gi))) {
      if (isa == BUSCA_ISA_AVX512) busca_batch_step_avx512(b, g);
      else busca_batch_step_avx2(b, g);
      continue;
    }
    sync_out(b, gi);
    for (int32_t j = 0; j < W; ++j) busca_road_step(b->roads[gi * W + j]);
  }
  for (int32_t k = b->groups * W; k < b->K; ++k) busca_road_step(b->roads[k]);
}

const busca_step_stats *busca_batch_last_step(const busca_batch *b, int32_t k) {
  return &b->roads[k]->stats;
}

const busca_road *busca_batch_member(const busca_batch *b, int32_t k) { return b->roads[k]; }
