/* busca_reading.h - a one-word reading of a realisation's state from its
 * observables, for `busca run`'s summary on a terminal.
 *
 * The rules, in this order (the README's "What the summary says" repeats
 * them):
 *   empty      no vehicles;
 *   free flow  mean speed >= 0.9 (vmax - p_slow): nearly everyone at the
 *              free-flow speed of NaSch (vmax - p_slow; 4.9 cells/step with
 *              the defaults);
 *   platoon    at least 2 buses, at least 10 bus headways measured and their
 *              coefficient of variation above 1: buses pass a point more
 *              irregularly than random (Poisson) arrivals would, that is in
 *              bunches: the platoon of the paper, behind a loading bus;
 *   congested  otherwise: slower than free flow without bus bunching
 *              (NaSch's stop-and-go jams, or evenly spread buses that all
 *              stop often).
 * The thresholds are conventions of this summary, not of the model; the
 * CSV carries the numbers they read. */
#ifndef BUSCA_READING_H
#define BUSCA_READING_H

#include "busca_measure.h"
#include "busca_params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum busca_reading {
  BUSCA_READING_EMPTY,
  BUSCA_READING_FREE_FLOW,
  BUSCA_READING_PLATOON,
  BUSCA_READING_CONGESTED,
  BUSCA_READING_COUNT
} busca_reading;

/* The thresholds above. */
#define BUSCA_READING_FREE_SHARE 0.9 /* of vmax - p_slow */
#define BUSCA_READING_PLATOON_CV 1.0 /* bus headway CV above this */
#define BUSCA_READING_MIN_HEADWAYS 10

/* The reading of one realisation (p resolved). */
busca_reading busca_reading_of(const busca_params *p, const busca_observables *o);

/* "free flow", "platoon", "congested", "empty". */
const char *busca_reading_name(busca_reading r);

/* Half a line saying what it means: "buses bunched behind a loading bus". */
const char *busca_reading_meaning(busca_reading r);

#ifdef __cplusplus
}
#endif
#endif
