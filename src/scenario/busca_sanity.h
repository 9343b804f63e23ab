/* busca_sanity.h - parameter sets that are valid but measure nothing, or
 * not what their numbers suggest: refused or warned before a run.
 *
 * Refused (BUSCA_ERR_RANGE, a usage error): a road without vehicles,
 * floor(rho L N) = 0 ("density 0.001 on 500 cells x 1 lane gives 0
 * vehicles: allowed is a density >= 1/(L N) = 0.002").
 * Warned (the run goes on; MODEL.md allows both):
 *   - a bus fraction > 0 that gives no bus, floor(n f_B) = 0;
 *   - a stop spacing d that does not divide L: MODEL.md's stops are
 *     x = 0, d, 2d, ... < L, so the gap across cell 0 is shorter (L mod d)
 *     and A = alpha L / d is not the arrivals per step (alpha ceil(L / d)). */
#ifndef BUSCA_SANITY_H
#define BUSCA_SANITY_H

#include <stddef.h>

#include "busca_params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* p resolved. BUSCA_OK with warn[0] = '\0' (nothing to say) or a one-line
 * warning in warn (several joined by "; "); BUSCA_ERR_RANGE and diag for a
 * refusal. with_state: the vehicles come from a state file, not the density
 * (the vehicle and bus counts are not checked). */
busca_status busca_params_sanity(const busca_params *p, int with_state, char *warn,
                                 size_t warn_size, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
