/* busca_fcd.h - the CA's trajectories in SUMO's FCD schema.
 *
 * <fcd-export> with one <timestep time="..."> per step (time = step x
 * 1.65 s) and one <vehicle id x y angle type speed pos lane slope/> per
 * vehicle, as `sumo --fcd-output` writes them, on the ring network that
 * `busca net` generates for the same L and N (busca_net.h geometry): a
 * vehicle in cell k has its front at ring position 5.5 k m, lane k of the
 * CA is SUMO lane index k-1, speeds are cells/step x 5.5 / 1.65 m/s, ids are
 * "car<id>" / "bus<id>" with the CA's stable ids (the coupled SUMO run uses
 * the same ids). A bus also carries personNumber="K", its passengers on
 * board after the step (the attribute SUMO uses for a vehicle's person count
 * in its state and netstate files; SUMO 1.15's fcd_file.xsd has no place
 * for it, so a file with buses validates against that schema plus this one
 * optional attribute; the coupled run's SUMO FCD carries the same attribute
 * through --fcd-output.params). Written through busca_atomic: nothing
 * half-written stays. */
#ifndef BUSCA_FCD_H
#define BUSCA_FCD_H

#include <stdint.h>

#include "busca_road.h"
#include "busca_run.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Vehicle length used for the FCD angle (front-to-back direction), metres. */
#define BUSCA_FCD_VEHICLE_LENGTH 5.0

typedef struct busca_fcd_writer busca_fcd_writer;

/* Opens path ("-" = stdout) for the road `def` and steps from..to (to < 0:
 * all), writing the XML prologue. NULL and diag on failure. */
busca_fcd_writer *busca_fcd_writer_open(const char *path, const busca_road_def *def,
                                        int64_t from, int64_t to, busca_diag *diag);

/* Hooks writing one <timestep> per call in the window. */
busca_run_hooks busca_fcd_writer_hooks(busca_fcd_writer *w);

/* Vehicle records written so far. */
int64_t busca_fcd_writer_records(const busca_fcd_writer *w);

/* Closes the document and commits the file; frees w. */
busca_status busca_fcd_writer_finish(busca_fcd_writer *w, busca_diag *diag);

/* Removes the temporary file; frees w (NULL is a no-op). */
void busca_fcd_writer_abort(busca_fcd_writer *w);

#ifdef __cplusplus
}
#endif
#endif
