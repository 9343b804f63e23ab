/* busca_batch_kernel.inc - one parallel-update step of a batch group (16
 * single-lane members in lockstep), written once with GCC/Clang vector
 * extensions and compiled per instruction set by busca_batch_avx512.c and
 * busca_batch_avx2.c. Those define, before including this file:
 *   KT                 attributes of every helper (inline, the target);
 *   KERNEL_TARGET      the target attribute of the exported function;
 *   KERNEL_NAME        its name;
 *   k_gather_bytes(base, offsets)    16 x 32-bit loads at byte offsets;
 *   k_gather_u16, k_gather_u32, k_gather_f64 (VW lanes), k_gather_u64 (VW/2 lanes);
 *   k_any(mask), k_movemask(mask), k_anyq(mask64), k_nonzero(v) (the
 *   movemask of v != 0), k_min, k_max (lane-wise signed 32-bit);
 *   k_compress_store(dst, v, m)      the lanes of v in mask m packed at dst;
 *   VW                 lanes per vector (16, or 8: a row in two halves);
 *   K_LANES, K_LO, K_HI the lists 0 .. VW-1, 0 .. VW/2-1, VW/2 .. VW-1;
 * and the vector types vi, vu, vf (VW x 32 bits), vq, vl, vd (VW/2 x 64
 * bits) and vh (VW/2 x 32 bits).
 *
 * Row i of a group holds vehicle i of the 16 members: lane j is member j.
 * The step is the ring kernel's (busca_step_ring.c) with the rules as lane-
 * wise selects: phases 3-5 fused in reverse ring order, phase 3 done first
 * for the rows within the look-ahead of the last vehicle in any lane; each
 * lane draws from its own stream exactly what its member draws alone (the
 * spawn draws, then one slowdown bit per vehicle in reverse index order;
 * the refill of all 16 buffers falls on the same rows since every member
 * has the same n). What concerns single passengers (bookings, boardings,
 * withdrawals) goes through packed lists (`list`, entries of ENTRY_*):
 * the vector code appends the lanes concerned without a branch, a scalar
 * loop then walks the list, so that no branch follows a coin toss per row
 * or round. */

/* A spawn list entry: the cell and the lane (busca_batch_internal.h); a
 * row event: the vehicle's place in the group's arrays (row * 16 + lane,
 * < 2^29) and a flag. */
enum { ENTRY_CELL = (1 << 25) - 1, ENTRY_LANE_SHIFT = 26, EVENT_AT = (1 << 29) - 1,
       EVENT_BOARDS = 1 << 29 };

/* ---- lane-wise helpers ------------------------------------------------------ */

KT vi v_load(const int32_t *p) {
  vi v;
  memcpy(&v, p, sizeof v);
  return v;
}

KT void v_store(int32_t *p, vi v) { memcpy(p, &v, sizeof v); }

KT vi v_sel(vi m, vi a, vi b) { return (a & m) | (b & ~m); }
KT vi v_min(vi a, vi b) { return k_min(a, b); } /* one instruction, not a select */
KT vi v_max(vi a, vi b) { return k_max(a, b); }

/* Trailing zeros of lanes 1 <= x < 2^24, from the exponent of the lowest
 * set bit as a float (exact: a power of two). */
KT vi v_ctz_small(vi x) {
  vi low = x & -x;
  vf f = __builtin_convertvector(low, vf);
  vi e;
  memcpy(&e, &f, sizeof e);
  return (e >> 23) - 127;
}

KT vq q_rotl(vq x, int k) { return (x << k) | (x >> (64 - k)); }
KT vq q_sel(vq m, vq a, vq b) { return (a & m) | (b & ~m); }

/* busca_rng_bernoulli_mask for 16 streams at once: the state of a lane
 * advances only while that lane is undecided, as it would alone. */
KT void refill(busca_batch_group *g, int32_t lane0, uint64_t thr, vq *bits) {
  if (thr == UINT64_MAX) {
    bits[0] = bits[1] = (vq){0} - 1;
    return;
  }
  vq s[4][2];
  for (int w = 0; w < 4; ++w)
    for (int h = 0; h < 2; ++h)
      memcpy(&s[w][h], g->rng + w * 16 + lane0 + h * (VW / 2), sizeof(vq));
  vq und[2] = {(vq){0} - 1, (vq){0} - 1}, succ[2] = {(vq){0}, (vq){0}};
  for (int level = 63; level >= 0 && k_anyq(und[0] | und[1]); --level) {
    int one = (int)((thr >> level) & 1u);
    for (int h = 0; h < 2; ++h) {
      vq act = (vq)(und[h] != 0);
      vq s0 = s[0][h], s1 = s[1][h], s2 = s[2][h], s3 = s[3][h];
      vq x = (s1 << 2) + s1; /* s1 * 5 */
      vq r = q_rotl(x, 7);
      vq u = (r << 3) + r; /* * 9 */
      vq t = s1 << 17;
      vq n2 = s2 ^ s0, n3 = s3 ^ s1;
      vq n1 = s1 ^ n2, n0 = s0 ^ n3;
      n2 ^= t;
      n3 = q_rotl(n3, 45);
      s[0][h] = q_sel(act, n0, s0);
      s[1][h] = q_sel(act, n1, s1);
      s[2][h] = q_sel(act, n2, s2);
      s[3][h] = q_sel(act, n3, s3);
      if (one) {
        succ[h] |= und[h] & ~u;
        und[h] &= u;
      } else {
        und[h] &= ~u;
      }
    }
  }
  for (int w = 0; w < 4; ++w)
    for (int h = 0; h < 2; ++h)
      memcpy(g->rng + w * 16 + lane0 + h * (VW / 2), &s[w][h], sizeof(vq));
  bits[0] = succ[0];
  bits[1] = succ[1];
}

/* The slowdown bits of the lanes in 32-bit words, the order of the 64-bit
 * buffers kept: `cur` holds the next `ncur` bits of each lane (bit 0
 * first), `nxt` the following `left - ncur`. Taking a bit is an and and a
 * shift, with no 64-to-32-bit conversion per row. */
typedef struct k_bits {
  vi cur, nxt;
  int32_t ncur, left;
} k_bits;

KT vi low32(vq lo, vq hi) {
  return __builtin_shufflevector(__builtin_convertvector(lo, vh), __builtin_convertvector(hi, vh),
                                 K_LANES);
}

/* From the 64-bit buffers (bits[0], bits[1]: the lanes' halves) with
 * `left` bits each. */
KT k_bits bits_split(const vq *bits, int32_t left) {
  k_bits kb;
  kb.cur = low32(bits[0], bits[1]);
  kb.nxt = low32(bits[0] >> 32, bits[1] >> 32);
  kb.left = left;
  kb.ncur = left < 32 ? left : 32;
  return kb;
}

/* Back to 64-bit buffers: the `left` bits in order from bit 0. */
KT void bits_join(const k_bits *kb, vq *bits) {
  vu c = (vu)kb->cur, x = (vu)kb->nxt;
  vq c0 = __builtin_convertvector(__builtin_shufflevector(c, c, K_LO), vq);
  vq c1 = __builtin_convertvector(__builtin_shufflevector(c, c, K_HI), vq);
  vq x0 = __builtin_convertvector(__builtin_shufflevector(x, x, K_LO), vq);
  vq x1 = __builtin_convertvector(__builtin_shufflevector(x, x, K_HI), vq);
  if (kb->left > kb->ncur && kb->ncur < 64) { /* nxt follows cur's ncur bits */
    c0 |= x0 << kb->ncur;
    c1 |= x1 << kb->ncur;
  }
  bits[0] = c0;
  bits[1] = c1;
}

/* Each lane's next slowdown bit (0 or 1); the caller refills at left 0. */
KT vi take_bit(k_bits *kb) {
  if (kb->ncur == 0) { /* cur used up: nxt's bits are next */
    kb->cur = kb->nxt;
    kb->ncur = kb->left;
  }
  vi bit = kb->cur & 1;
  kb->cur = (vi)((vu)kb->cur >> 1);
  kb->ncur--;
  kb->left--;
  return bit;
}

/* ---- spawning --------------------------------------------------------------------- */

/* 64-bit lane masks (two halves) as one 32-bit lane mask. */
KT vi mask_of(vq lo, vq hi) {
  vh a = __builtin_convertvector(lo, vh), c = __builtin_convertvector(hi, vh);
  return __builtin_shufflevector(a, c, K_LANES) != 0;
}

KT vh half_of(vi v, int hi) {
  return hi ? __builtin_shufflevector(v, v, K_HI) : __builtin_shufflevector(v, v, K_LO);
}

/* The streams of lanes lane0 .. lane0 + VW - 1, in registers. */
typedef struct k_streams {
  vq s[4][2];
} k_streams;

KT void streams_load(k_streams *st, const busca_batch_group *g, int32_t lane0) {
  for (int w = 0; w < 4; ++w)
    for (int h = 0; h < 2; ++h)
      memcpy(&st->s[w][h], g->rng + w * 16 + lane0 + h * (VW / 2), sizeof(vq));
}

KT void streams_store(const k_streams *st, busca_batch_group *g, int32_t lane0) {
  for (int w = 0; w < 4; ++w)
    for (int h = 0; h < 2; ++h)
      memcpy(g->rng + w * 16 + lane0 + h * (VW / 2), &st->s[w][h], sizeof(vq));
}

/* The next output >> 11 (the 53 bits of busca_rng_uniform) of the lanes
 * in `want`; the others do not advance. */
KT void uniforms53(k_streams *st, vi want, vq *u) {
  vq act[2] = {(vq)__builtin_convertvector(half_of(want, 0), vl),
               (vq)__builtin_convertvector(half_of(want, 1), vl)};
  for (int h = 0; h < 2; ++h) {
    vq s0 = st->s[0][h], s1 = st->s[1][h], s2 = st->s[2][h], s3 = st->s[3][h];
    vq x = (s1 << 2) + s1;
    vq r = q_rotl(x, 7);
    vq out = (r << 3) + r;
    vq t = s1 << 17;
    vq n2 = s2 ^ s0, n3 = s3 ^ s1;
    vq n1 = s1 ^ n2, n0 = s0 ^ n3;
    n2 ^= t;
    n3 = q_rotl(n3, 45);
    st->s[0][h] = q_sel(act[h], n0, s0);
    st->s[1][h] = q_sel(act[h], n1, s1);
    st->s[2][h] = q_sel(act[h], n2, s2);
    st->s[3][h] = q_sel(act[h], n3, s3);
    u[h] = out >> 11;
  }
}

/* The lanes whose 53-bit value is at most c (signed compares: both < 2^53). */
KT vi at_most(vq c0, vq c1, const vq *u) {
  return mask_of((vq)((vl)u[0] <= (vl)c0), (vq)((vl)u[1] <= (vl)c1));
}

/* k of busca_geometric_draw for lanes whose uniform (u, 53 bits) falls in
 * a block with a success: the number of pow_q entries above u, from the
 * slice table (busca_batch_internal.h), searched on where a slice holds
 * several entries. */
KT vi first_success(const busca_batch *b, vi found, const vq *u) {
  const vq c_mask = (vq){0} + (((uint64_t)1 << BUSCA_SLICE_C_BITS) - 1);
  vi slice = __builtin_shufflevector(__builtin_convertvector(u[0] >> 42, vh),
                                     __builtin_convertvector(u[1] >> 42, vh), K_LANES);
  vq e0 = k_gather_u64(b->spawn_slices, half_of(slice, 0));
  vq e1 = k_gather_u64(b->spawn_slices, half_of(slice, 1));
  vi g = __builtin_shufflevector(__builtin_convertvector((e0 >> 53) & 511, vh),
                                 __builtin_convertvector((e1 >> 53) & 511, vh), K_LANES);
  vi count = __builtin_shufflevector(__builtin_convertvector(e0 >> 62, vh),
                                     __builtin_convertvector(e1 >> 62, vh), K_LANES);
  vi first = at_most(e0 & c_mask, e1 & c_mask, u) & (count > 0);
  vi k = g - first; /* + 1 where the slice's entry is above u */
  vi more = found & first & (count > 1);
  while (k_any(more)) { /* rare: several entries in the slice */
    vi above = more & at_most(k_gather_u64(b->spawn_thresholds, half_of(k, 0)),
                              k_gather_u64(b->spawn_thresholds, half_of(k, 1)), u);
    k -= above;
    more = above;
  }
  return k;
}

/* The lanes' sidewalks as local pointers, for the scalar passes over a
 * list (byte stores alias everything: these do not reload). */
typedef struct k_lanes {
  uint8_t *pbits[16];
  int64_t *side[16];
  int32_t *waits[16];
  int32_t count[16], boarded[16], full[16];
  int64_t t;
} k_lanes;

KT void lanes_of(const busca_batch *b, busca_batch_group *g, k_lanes *kl) {
  const int32_t gi = (int32_t)(g - b->group);
  for (int32_t j = 0; j < 16; ++j) {
    kl->pbits[j] = g->pbits + (size_t)j * (size_t)b->pstride;
    kl->side[j] = b->roads[gi * 16 + j]->side;
    kl->waits[j] = b->roads[gi * 16 + j]->waits;
    kl->count[j] = kl->boarded[j] = kl->full[j] = 0;
  }
  kl->t = b->roads[gi * 16]->t;
}

/* MODEL.md step 1 for lanes lane0 .. lane0 + VW - 1: busca_step_spawn's
 * loop in lockstep, one uniform per lane and round as each member draws
 * alone (the gap being drawn starts at stop `pos`, `base` is the block tried
 * in it). A success is a candidate cell where no passenger waits, booked
 * after the rounds; the rows withdraw the candidates a vehicle stands on. */
KT void spawn_part(busca_batch *b, busca_batch_group *g, int32_t lane0) {
  const int32_t gi = (int32_t)(g - b->group), L = b->L, B = BUSCA_GEOMETRIC_BLOCK;
  const busca_road *r0 = b->roads[gi * 16];
  const int32_t n_stops = r0->n_stops, d = r0->def.stop_spacing;
  const vq skip_at = (vq){0} + b->spawn_skip;
  const vi lanes = {K_LANES};
  const vi pbase = (lanes + lane0) * b->pstride;
  const vi tag = (lanes + lane0) << ENTRY_LANE_SHIFT;
  int32_t ne = 0; /* entries in g->list */
  k_streams st;
  streams_load(&st, g, lane0);
  vi pos = (vi){0}, base = (vi){0};
  vi active = ((vi){0} + n_stops) > 0;
  while (k_any(active)) {
    vq u[2];
    uniforms53(&st, active, u);
    vi skip = at_most(skip_at, skip_at, u) & active;
    vi hit = active & ~skip; /* a success in this block */
    base += skip & B;
    if (k_any(hit)) {
      vi j = pos + base + first_success(b, hit, u); /* the candidate stop */
      vi found = hit & (j < n_stops);
      vi x = (j * d) & found; /* cell 0 where no candidate: a harmless read */
      vu word = (vu)k_gather_bytes(g->pbits, pbase + (x >> 3)) >> (vu)(x & 7);
      vi waiting = (vi)(word & 1) != 0;
      uint32_t m = k_movemask(found & ~waiting);
      ne += k_compress_store(g->list + ne, x | tag, m);
      pos = v_sel(hit, j + 1, pos); /* the next gap starts after the success */
      base = v_sel(hit, (vi){0}, base);
    }
    active &= pos + base < n_stops;
  }
  streams_store(&st, g, lane0);
  /* the bookings: a lane's candidates are distinct cells, so that none of
   * them could have changed a later round's "no passenger there" */
  k_lanes kl;
  lanes_of(b, g, &kl);
  const int32_t *restrict list = g->list;
  for (int32_t e = 0; e < ne; ++e) {
    int32_t c = list[e] & ENTRY_CELL, lane = (int32_t)((uint32_t)list[e] >> ENTRY_LANE_SHIFT);
    uint8_t *bits = kl.pbits[lane];
    bits[c >> 3] = (uint8_t)(bits[c >> 3] | 1u << (c & 7));
    if (c < BUSCA_BATCH_MIRROR) bits[(c + L) >> 3] = (uint8_t)(bits[(c + L) >> 3] | 1u << ((c + L) & 7));
    kl.side[lane][c] = kl.t;
    kl.count[lane]++;
  }
  for (int32_t j = 0; j < VW; ++j) { /* waiting and spawned rise together */
    busca_road *r = b->roads[gi * 16 + lane0 + j];
    r->waiting += kl.count[lane0 + j];
    r->stats.spawned += kl.count[lane0 + j];
  }
}

/* ---- the step ------------------------------------------------------------------- */

enum { K_MIXED = 0, K_BUSES = 1, K_CARS = 2 };

typedef struct k_rules {
  int32_t L, vmax, a_dec, K, S_const, look_mask, p_none, capacity, tw, full_brakes;
} k_rules;

/* Phase 3 of row i in registers: acceleration, dwell, loading (the
 * passenger's books follow the rows). Returns v; sets *vp, *ld (the load
 * after boarding, limited only: else it rises with the books) and *bd
 * (the boarding lanes: a passenger beside, the bus below capacity). */
KT vi phase3(busca_batch_group *g, const k_rules *k, int32_t lane0, int32_t i, vi bus,
             vi *vp_out, vi *ld_out, vi *bd_out, int kinds, int limited) {
  i = i * 16 + lane0; /* from here on: the offset of the row's part */
  vi vp = v_load(g->speed + i);
  vi v = v_min(vp + 1, (vi){0} + k->vmax);
  vi ld = (vi){0}, board = (vi){0};
  if (limited) {
    ld = v_load(g->load + i);
    vi dw = v_load(g->dwell + i);
    vi stand = dw > 0;
    v &= ~stand;
    dw += stand; /* -1 where standing */
    v_store(g->dwell + i, dw);
  }
  if (kinds != K_CARS) { /* without branches: boardings are no rarity */
    board = v_load(g->pb + i) & bus;
    if (limited && k->capacity > 0) board &= ~(ld >= k->capacity);
    v &= ~board;
    if (limited) {
      ld -= board; /* + 1 where boarding */
      v_store(g->load + i, ld);
      vi dw = v_load(g->dwell + i);
      v_store(g->dwell + i, v_sel(board, (vi){0} + (k->tw - 1), dw));
    }
  }
  *vp_out = vp;
  *ld_out = ld;
  *bd_out = board;
  return v;
}

/* Lanes lane0 .. lane0 + VW - 1 of a group, all rows. */
KT void part_step(busca_batch *b, busca_batch_group *g, const k_rules *kr, int32_t lane0,
                  int64_t *moved_bus, int64_t *moved_car, int32_t *crossings, int kinds,
                  int limited) {
  /* The passengers beside a vehicle at the start of the step that leave
   * in its phase 3 (`gone`: boarded, or a candidate of this step's spawn,
   * booked without looking at the vehicles and never eligible: withdrawn,
   * told apart from one already there by pb) are masked out of the rows'
   * look-ahead and listed; their bits and books follow the rows. Row i's
   * mask (bit k: a passenger k cells ahead leaves) follows from row
   * i + 1's and the headway, as the rows go down from n - 1; row n - 1's
   * from the rows ahead of it across the ring's end, the E done early.
   * Without spawning and no passenger waiting on any member (or cars
   * only without spawning): nothing to list. */
  const double alpha = b->def.alpha;
  int waiting = 0;
  for (int32_t j = 0; j < 16; ++j) waiting |= b->roads[(g - b->group) * 16 + j]->waiting > 0;
  const int listed = alpha > 0.0 || (kinds != K_CARS && waiting);
  const int all_leave = kinds == K_BUSES && !limited;
  const k_rules k = *kr;
  const int32_t n = b->n, L = b->L;
  const uint64_t thr = b->roads[(g - b->group) * 16]->thr_slow;
  const vi lanes = {K_LANES};
  const vi pbase = (lanes + lane0) * b->pstride;
  const vi all = (vi){0} - 1;
#define ROW(a, i) ((a) + (i) * 16 + lane0)
  /* rows within the look-ahead of the last vehicle, in any lane */
  int32_t E = 0;
  {
    vi xl = v_load(ROW(g->cell, n - 1)), active = all;
    for (int32_t i = 0; i < n - 1; ++i) {
      vi ahead = v_load(ROW(g->cell, i)) - xl;
      ahead += (ahead <= 0) & L;
      active &= ahead <= 2 * k.vmax;
      if (!k_any(active)) break;
      E = i + 1;
    }
  }
  vi bd_early[2 * BUSCA_BATCH_VMAX]; /* E <= 2 vmax: the boardings of rows < E */
  vu gone = (vu){0}; /* relative to row 0's cell until row n - 1 shifts it */
  const vi x0 = v_load(ROW(g->cell, 0));
  for (int32_t i = 0; i < E; ++i) {
    vi vp, ld, bd;
    vi bus = kinds == K_BUSES ? all : kinds == K_CARS ? (vi){0} : v_load(ROW(g->kind, i));
    vi v = phase3(g, &k, lane0, i, bus, &vp, &ld, &bd, kinds, limited);
    v_store(ROW(g->speed, i), v);
    v_store(ROW(g->vprev, i), vp);
    bd_early[i] = bd;
    if (listed) { /* as in the rows below */
      vi ahead = v_load(ROW(g->cell, i)) - x0;
      ahead += (ahead >> 31) & L;
      vi goes = all_leave ? all : ~v_load(ROW(g->pb, i)) | bd;
      gone |= ((vu)(goes & (ahead < 32)) & 1) << (vu)(ahead & 31);
    }
  }
  int32_t ne = 0; /* entries in g->list: the passengers that leave */
  vq bits[2];
  memcpy(&bits[0], g->bits + lane0, sizeof(vq));
  memcpy(&bits[1], g->bits + lane0 + VW / 2, sizeof(vq));
  k_bits kb = bits_split(bits, g->left);
  vi sum_bus = (vi){0}, sum_car = (vi){0}, sum_cross = (vi){0};
  vi leader_old = v_load(ROW(g->cell, 0));
  for (int32_t i = n - 1; i >= 0; --i) {
    vi x = v_load(ROW(g->cell, i)), v, vp, ld, bd;
    vi bus = kinds == K_BUSES ? all : kinds == K_CARS ? (vi){0} : v_load(ROW(g->kind, i));
    if (i >= E) {
      v = phase3(g, &k, lane0, i, bus, &vp, &ld, &bd, kinds, limited);
    } else {
      v = v_load(ROW(g->speed, i));
      vp = v_load(ROW(g->vprev, i));
      ld = limited ? v_load(ROW(g->load, i)) : (vi){0};
      bd = bd_early[i];
    }
    vi gap = leader_old - x - 1;
    gap += (gap >> 31) & L;
    vi lim = v_min(v, gap);
    vu w = (vu){0}; /* the sidewalk from cell x on, without the passengers that leave */
    v = lim;
    if (listed) {
      w = (vu)k_gather_bytes(g->pbits, pbase + (x >> 3)) >> (vu)(x & 7);
      /* a passenger beside the vehicle stays iff pb knew it and it does not
       * board: the mask takes every other vehicle's cell, without waiting
       * for the row's read (a cell without a passenger can go in it); with
       * buses only and no limits every one leaves (as a constant: faster) */
      vi goes = all_leave ? all : ~v_load(ROW(g->pb, i)) | bd;
      vi leaves = ((vi)(w & 1) != 0) & goes;
      /* buses only, no limits: bd is pb, read again (AVX2: fewer live registers) */
      vi flag = (all_leave ? v_load(ROW(g->pb, i)) : bd) & EVENT_BOARDS;
      ne += k_compress_store(g->list + ne, (lanes + (lane0 + i * 16)) | flag, k_movemask(leaves));
      gone = (gone << (vu)v_min(gap + 1, (vi){0} + 31)) | ((vu)goes & 1);
      w &= ~gone; /* bit 0 also serves pb_next at v = 0 */
    }
    if (kinds == K_BUSES || (kinds == K_MIXED && k_any(bus))) {
      vi ahead = (vi)(w >> 1) & k.look_mask;
      vi none = ahead == 0;
      vi p = v_sel(none, (vi){0} + k.p_none, v_ctz_small(ahead | (none & 1)) + 1);
      vi S = vp * k.K - k.S_const;
      vi early = v_min(lim, v_max(vp - k.a_dec, (vi){0} + k.a_dec));
      vi rest = v_sel((vp + k.a_dec >= p) & (p >= k.a_dec), early, v_min(lim, p));
      vi braked = v_sel(S > p, lim, rest);
      vi brakes = bus;
      if (limited && k.capacity > 0 && !k.full_brakes) brakes &= ~(ld >= k.capacity);
      v = v_sel(brakes, braked, lim);
    }
    if (kb.left == 0) {
      refill(g, lane0, thr, bits);
      kb = bits_split(bits, 64);
    }
    vi slow = take_bit(&kb);
    v -= slow & (v > 0);
    vi pb_next = -(vi)((w >> (vu)v) & 1); /* a passenger beside the new cell */
    v_store(ROW(g->speed, i), v);
    vi to = x + v, cross = to >= L;
    to -= cross & L;
    sum_bus += v & bus;
    sum_car += v & ~bus;
    sum_cross -= cross & bus;
    v_store(ROW(g->cell, i), to);
    v_store(ROW(g->pb, i), pb_next);
    leader_old = x;
    if ((i & (BUSCA_BATCH_FLUSH - 1)) == 0) {
      for (int j = 0; j < VW; ++j) {
        moved_bus[lane0 + j] += sum_bus[j];
        moved_car[lane0 + j] += sum_car[j];
        crossings[lane0 + j] += sum_cross[j];
      }
      sum_bus = sum_car = sum_cross = (vi){0};
    }
  }
#undef ROW
  if (ne) { /* the listed passengers leave the sidewalk, booked */
    const int32_t gi = (int32_t)(g - b->group);
    k_lanes kl;
    lanes_of(b, g, &kl);
    const int32_t *restrict list = g->list, *restrict cell = g->cell, *restrict speed = g->speed;
    int32_t *restrict load = g->load;
    for (int32_t e = 0; e < ne; ++e) { /* without a branch on the kind */
      int32_t en = list[e], at = en & EVENT_AT, boarding = (en & EVENT_BOARDS) != 0;
      int32_t lane = at & 15, c = cell[at] - speed[at]; /* its cell before the move */
      c += (c >> 31) & L;
      if (!limited) load[at] += boarding; /* limited: phase 3 raised it */
      kl.full[lane] += boarding & (k.capacity > 0 && load[at] >= k.capacity); /* busca_is_full */
      uint8_t *pb8 = kl.pbits[lane];
      pb8[c >> 3] = (uint8_t)(pb8[c >> 3] & ~(1u << (c & 7)));
      if (c < BUSCA_BATCH_MIRROR) pb8[(c + L) >> 3] = (uint8_t)(pb8[(c + L) >> 3] & ~(1u << ((c + L) & 7)));
      int64_t *side = kl.side[lane] + c;
      /* the slot after the lane's boardings: at most one event per vehicle */
      kl.waits[lane][kl.boarded[lane]] = (int32_t)(kl.t - *side);
      *side = -1;
      kl.boarded[lane] += boarding;
      kl.count[lane] += 1 - boarding; /* withdrawn */
    }
    for (int32_t j = lane0; j < lane0 + VW; ++j) {
      busca_road *r = b->roads[gi * 16 + j];
      r->full_buses += kl.full[j];
      r->stats.boarded += kl.boarded[j];
      r->total_boarded += kl.boarded[j];
      r->waiting -= kl.boarded[j] + kl.count[j];
      r->stats.spawned -= kl.count[j];
    }
  }
  bits_join(&kb, bits);
  memcpy(g->bits + lane0, &bits[0], sizeof(vq));
  memcpy(g->bits + lane0 + VW / 2, &bits[1], sizeof(vq));
  if (lane0 + VW == 16) g->left = kb.left;
}

KT void group_step(busca_batch *b, busca_batch_group *g, int kinds, int limited) {
  const busca_road_def *d = &b->def;
  k_rules k;
  k.L = b->L;
  k.vmax = d->vmax;
  k.a_dec = d->a_dec;
  k.K = d->vmax / d->a_dec;
  k.S_const = d->a_dec * k.K * (k.K + 1) / 2;
  k.look_mask = (int32_t)((1u << (2 * d->vmax)) - 1u); /* L > 2 vmax: look = 2 vmax */
  k.p_none = 2 * d->vmax + 1;
  k.capacity = d->capacity;
  k.tw = d->dwell;
  k.full_brakes = d->full_bus == BUSCA_FULL_BUS_BRAKE;
  int vector_spawn = d->alpha > 0.0 && d->alpha < 1.0;
  busca_batch_begin_step(b, g, vector_spawn);
  if (vector_spawn)
    for (int32_t lane0 = 0; lane0 < 16; lane0 += VW)
      spawn_part(b, g, lane0);
  int64_t moved_bus[16] = {0}, moved_car[16] = {0};
  int32_t crossings[16] = {0};
  if (b->n > 0)
    for (int32_t lane0 = 0; lane0 < 16; lane0 += VW)
      part_step(b, g, &k, lane0, moved_bus, moved_car, crossings, kinds, limited);
  busca_batch_end_step(b, g, moved_bus, moved_car, crossings);
}

#define K_VARIANT(name, kinds, limited)                                              \
  static __attribute__((noinline)) KERNEL_TARGET void name(busca_batch *b,           \
                                                           busca_batch_group *g) {   \
    group_step(b, g, kinds, limited);                                                \
  }
K_VARIANT(step_buses, K_BUSES, 0)
K_VARIANT(step_cars, K_CARS, 0)
K_VARIANT(step_mixed, K_MIXED, 0)
K_VARIANT(step_limited, K_MIXED, 1)
#undef K_VARIANT

KERNEL_TARGET void KERNEL_NAME(busca_batch *b, busca_batch_group *g) {
  const busca_road *r0 = b->roads[(g - b->group) * 16];
  if (b->def.capacity > 0 || b->def.dwell > 1) step_limited(b, g);
  else if (r0->n_bus == 0) step_cars(b, g);
  else if (r0->n_bus == r0->n) step_buses(b, g);
  else step_mixed(b, g);
}
