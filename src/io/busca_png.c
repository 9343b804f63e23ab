/* busca_png.c - space-time PNG writer (see header).
 *
 * Invariant: pixel values are palette indices equal to pooling ranks
 * (0 empty < 1 passenger < 2 car < 3 bus), plus 4 for the gap, so pooling is
 * a plain max. libpng errors longjmp back into write_image only. */
#define _POSIX_C_SOURCE 200809L

#include "busca_png.h"

#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"

enum { RANK_EMPTY = 0, RANK_PASSENGER = 1, RANK_CAR = 2, RANK_BUS = 3, PIXEL_GAP = 4 };

static const png_color palette[5] = {
    {255, 255, 255}, /* empty */
    {0, 0, 255},     /* passenger */
    {0, 0, 0},       /* car */
    {255, 0, 0},     /* bus */
    {200, 200, 200}  /* gap */
};

busca_png_opts busca_png_opts_default(void) {
  busca_png_opts o = {4000, 4, 1};
  return o;
}

static int64_t rows_of(const busca_spacetime *st) {
  return st->recorded < st->steps ? st->recorded : st->steps;
}

static int64_t ceil_div(int64_t a, int64_t b) { return (a + b - 1) / b; }

void busca_png_layout(const busca_spacetime *st, const busca_png_opts *opts,
                      int *cells_per_px, int *steps_per_px, int *width, int *height) {
  busca_png_opts o = opts ? *opts : busca_png_opts_default();
  if (o.max_size < 1) o.max_size = 1;
  if (o.gap < 0) o.gap = 0;
  int64_t lanes = st->lanes, cells = st->cells, rows = rows_of(st);
  int64_t room = o.max_size - (lanes - 1) * o.gap; /* pixels left for panels */
  int64_t sx = room >= lanes ? ceil_div(lanes * cells, room) : cells;
  if (sx < 1) sx = 1;
  while (sx < cells && lanes * ceil_div(cells, sx) + (lanes - 1) * o.gap > o.max_size) ++sx;
  int64_t sy = rows > o.max_size ? ceil_div(rows, o.max_size) : 1;
  *cells_per_px = (int)sx;
  *steps_per_px = (int)sy;
  *width = (int)(lanes * ceil_div(cells, sx) + (lanes - 1) * o.gap);
  *height = (int)ceil_div(rows, sy);
}

typedef struct image {
  const busca_spacetime *st;
  int sx, sy, width, height, gap, passengers;
  int panel; /* panel width in pixels */
  uint8_t *acc; /* lanes * panel pooled ranks */
  uint8_t *row; /* width pixels */
} image;

static const uint8_t rank_of_code[4] = {RANK_EMPTY, RANK_CAR, RANK_BUS, RANK_EMPTY};

/* Pools the input rows of output row py into img->acc. */
static void pool_row(image *img, int py) {
  const busca_spacetime *st = img->st;
  int64_t cells = st->cells, lanes = st->lanes;
  int64_t r0 = (int64_t)py * img->sy, r1 = r0 + img->sy, rows = rows_of(st);
  if (r1 > rows) r1 = rows;
  memset(img->acc, RANK_EMPTY, (size_t)(lanes * img->panel));
  for (int64_t r = r0; r < r1; ++r) {
    const uint8_t *side = st->sidewalk + r * cells;
    for (int64_t l = 0; l < lanes; ++l) {
      const uint8_t *cellv = st->road + (r * lanes + l) * cells;
      uint8_t *acc = img->acc + l * img->panel;
      int overlay = l == 0 && img->passengers;
      for (int64_t c = 0; c < cells; ++c) {
        uint8_t v = rank_of_code[cellv[c] & 3];
        if (overlay && v == RANK_EMPTY && side[c] == BUSCA_ST_PASSENGER) v = RANK_PASSENGER;
        uint8_t *a = acc + c / img->sx;
        if (v > *a) *a = v;
      }
    }
  }
  memset(img->row, PIXEL_GAP, (size_t)img->width);
  for (int64_t l = 0; l < lanes; ++l)
    memcpy(img->row + l * (img->panel + img->gap), img->acc + l * img->panel,
           (size_t)img->panel);
}

typedef struct png_failure {
  char message[200];
} png_failure;

static void on_png_error(png_structp png, png_const_charp msg) {
  png_failure *f = png_get_error_ptr(png);
  snprintf(f->message, sizeof f->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg;
}

static void write_rows(png_structp png, png_infop info, image *img) {
  png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8,
               PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_PLTE(png, info, palette, 5);
  png_write_info(png, info);
  for (int py = 0; py < img->height; ++py) {
    pool_row(img, py);
    png_write_row(png, img->row);
  }
  png_write_end(png, info);
}

/* 0 on success; on failure f->message says why. */
static int write_image(FILE *fp, image *img, png_failure *f) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, f, on_png_error,
                                            on_png_warning);
  if (!png) {
    snprintf(f->message, sizeof f->message, "out of memory");
    return -1;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, NULL);
    snprintf(f->message, sizeof f->message, "out of memory");
    return -1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return -1;
  }
  png_init_io(png, fp);
  write_rows(png, info, img);
  png_destroy_write_struct(&png, &info);
  return 0;
}

busca_status busca_png_write_spacetime(const char *path, const busca_spacetime *st,
                                       const busca_png_opts *opts, busca_diag *diag) {
  busca_png_opts o = opts ? *opts : busca_png_opts_default();
  if (st->cells < 1 || st->lanes < 1 || st->lanes > BUSCA_MAX_LANES || rows_of(st) < 1)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "space-time buffer for '%s' is empty (%d cells, %d lanes, %lld "
                          "rows): allowed is at least one recorded step",
                          path, (int)st->cells, (int)st->lanes, (long long)rows_of(st));
  image img;
  memset(&img, 0, sizeof img);
  img.st = st;
  img.gap = o.gap < 0 ? 0 : o.gap;
  img.passengers = o.passengers;
  busca_png_layout(st, &o, &img.sx, &img.sy, &img.width, &img.height);
  img.panel = (int)ceil_div(st->cells, img.sx);
  img.acc = malloc((size_t)st->lanes * (size_t)img.panel);
  img.row = malloc((size_t)img.width);
  busca_status status = BUSCA_OK;
  busca_atomic *a = NULL;
  if (!img.acc || !img.row) {
    status = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory writing '%s'", path);
  } else if ((a = busca_atomic_open(path, diag)) == NULL) {
    status = diag ? diag->status : BUSCA_ERR_IO;
  } else {
    png_failure f = {{0}};
    if (write_image(busca_atomic_file(a), &img, &f) != 0) {
      int e = busca_atomic_errno(a);
      busca_atomic_abort(a);
      status = busca_diag_set(diag, BUSCA_ERR_IO, "cannot write PNG '%s': %s", path,
                              e ? strerror(e) : f.message);
    } else {
      status = busca_atomic_commit(a, diag);
    }
  }
  free(img.acc);
  free(img.row);
  return status;
}
