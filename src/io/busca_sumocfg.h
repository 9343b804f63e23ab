/* busca_sumocfg.h - SUMO configuration files (.sumocfg): read the files and
 * times a scenario names, find its vehicle types' car-following models,
 * and write a configuration that plain `sumo -c` / `sumo-gui -c` runs.
 *
 * Reading follows SUMO's own rules where busca depends on them: options are
 * elements anywhere under <configuration> whose name is the option's long
 * name (net-file, route-files, additional-files, begin, end, step-length,
 * or the short synonyms n, r, a, b, e) with the value in attribute `value`
 * (or `v`); list values are separated by commas or blanks; relative paths
 * are relative to the configuration file's directory, and come back
 * resolved against it. Every file named must exist (else BUSCA_ERR_IO
 * naming it and the option). Nothing is printed: libxml2's messages go into
 * the diag. */
#ifndef BUSCA_SUMOCFG_H
#define BUSCA_SUMOCFG_H

#include <stddef.h>
#include <stdint.h>

#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A scenario's input files and times. */
typedef struct busca_sumocfg {
  char *net;                  /* net-file, resolved; NULL if none */
  char **routes;              /* route-files, resolved */
  size_t n_routes;
  char **additional;          /* additional-files, resolved */
  size_t n_additional;
  double begin, end;          /* s; NaN when not set */
  double step_length;         /* s; NaN when not set */
} busca_sumocfg;

/* Reads a .sumocfg; on failure *cfg is empty and diag names the file. */
busca_status busca_sumocfg_read(const char *path, busca_sumocfg *cfg, busca_diag *diag);

/* Builds the same description from --net / --routes / --additional style
 * lists (comma-separated; NULL or "" for none), checking that the files
 * exist; paths stay as given. */
busca_status busca_sumocfg_from_files(const char *net, const char *routes,
                                      const char *additional, busca_sumocfg *cfg,
                                      busca_diag *diag);

void busca_sumocfg_free(busca_sumocfg *cfg);

/* The car-following model of every <vType> (also inside
 * <vTypeDistribution>) in the given files: attribute carFollowModel, or a
 * nested <carFollowing-MODEL> element, or "Krauss" (SUMO's default). */
typedef struct busca_vtype_model {
  char *id;
  char *model;
} busca_vtype_model;

typedef struct busca_vtype_models {
  busca_vtype_model *items;
  size_t count;
} busca_vtype_models;

busca_status busca_sumocfg_vtype_models(const busca_sumocfg *cfg, busca_vtype_models *out,
                                        busca_diag *diag);

/* Model of type `id`, or NULL if the files do not define it. */
const char *busca_vtype_models_find(const busca_vtype_models *m, const char *id);

void busca_vtype_models_free(busca_vtype_models *m);

/* A configuration to write: the run's own SUMO settings, so that plain
 * SUMO reproduces busca's SUMO run (without busca's passengers). Paths are
 * written as given; NULL/NaN/negative fields are left out. */
typedef struct busca_sumocfg_out {
  const char *net;
  const char *const *routes;
  size_t n_routes;
  const char *const *additional;
  size_t n_additional;
  double begin, end, step_length; /* s */
  double time_to_teleport;        /* s; NaN: not written (SUMO's 300 s) */
  int64_t seed;                   /* SUMO's --seed; < 0: not written */
  const char *comment;            /* one line for the header comment, or NULL */
  int scratch;                    /* 1: a work directory's file, not fsynced
                                     (busca_atomic_set_sync) */
} busca_sumocfg_out;

/* Writes the configuration atomically (busca_atomic). */
busca_status busca_sumocfg_write(const char *path, const busca_sumocfg_out *cfg,
                                 busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
