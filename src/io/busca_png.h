/* busca_png.h - space-time diagrams as exact PNG images (the raw mode of
 * --spacetime; busca_plot draws the figure with axes and a key).
 *
 * x = cell, y = step, time flowing down (as in the paper's figures), one
 * pixel per cell and step, nothing pooled: the image is the buffer. One
 * panel per lane, left to right from lane 1 (beside the sidewalk),
 * separated by a grey gap. Waiting passengers are overlaid on lane 1's
 * panel where its cell is empty. Colours: car black, bus red, full bus
 * magenta, passenger blue, empty white. Rows are written as they are made
 * (memory: one row), so any size works. Only the recorded rows are drawn.
 * Written through busca_atomic, so a failed write leaves nothing. */
#ifndef BUSCA_PNG_H
#define BUSCA_PNG_H

#include "busca_measure.h"
#include "busca_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct busca_png_opts {
  int gap;        /* pixels between lane panels (default 4) */
  int passengers; /* overlay waiting passengers on lane 1 (default 1) */
} busca_png_opts;

busca_png_opts busca_png_opts_default(void);

/* Writes st as a palette PNG to path ("-" = stdout); opts may be NULL. An
 * empty buffer (no recorded rows) is BUSCA_ERR_INVALID. */
busca_status busca_png_write_spacetime(const char *path, const busca_spacetime *st,
                                       const busca_png_opts *opts, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
