/* busca_png.h - space-time diagrams as PNG images.
 *
 * x = cell, y = step, time flowing down (as in the paper's figures). One
 * panel per lane, left to right from lane 1 (beside the sidewalk), separated
 * by a grey gap. Waiting passengers are overlaid on lane 1's panel where its
 * cell is empty. Colours: car black, bus red, passenger blue, empty white.
 * One pixel per cell and step, unless the image would exceed max_size in a
 * dimension: then whole blocks of cells x steps are pooled into one pixel by
 * priority (bus > car > passenger > empty). Only the recorded rows are
 * drawn. Written through busca_atomic, so a failed write leaves nothing. */
#ifndef BUSCA_PNG_H
#define BUSCA_PNG_H

#include "busca_measure.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_png_opts {
  int max_size;   /* largest width or height in pixels (default 4000) */
  int gap;        /* pixels between lane panels (default 4) */
  int passengers; /* overlay waiting passengers on lane 1 (default 1) */
} busca_png_opts;

busca_png_opts busca_png_opts_default(void);

/* Writes st as a palette PNG to path ("-" = stdout); opts may be NULL. An
 * empty buffer (no recorded rows) is BUSCA_ERR_INVALID. */
busca_status busca_png_write_spacetime(const char *path, const busca_spacetime *st,
                                       const busca_png_opts *opts, busca_diag *diag);

/* Pooling factors chosen for st: *cells_per_px and *steps_per_px (>= 1),
 * and the image size. */
void busca_png_layout(const busca_spacetime *st, const busca_png_opts *opts,
                      int *cells_per_px, int *steps_per_px, int *width, int *height);

#ifdef __cplusplus
}
#endif
#endif
