/* busca_png.c - space-time PNG writer (see header).
 *
 * Invariant: pixel values are palette indices (0 empty, 1 passenger, 2 car,
 * 3 bus, 4 full bus, 5 the gap). libpng errors longjmp back into
 * write_image only. */
#define _POSIX_C_SOURCE 200809L

#include "busca_png.h"

#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_atomic.h"

enum {
  PIXEL_EMPTY = 0,
  PIXEL_PASSENGER = 1,
  PIXEL_CAR = 2,
  PIXEL_BUS = 3,
  PIXEL_FULL_BUS = 4,
  PIXEL_GAP = 5,
  PALETTE = 6
};

static const png_color palette[PALETTE] = {
    {255, 255, 255}, /* empty */
    {0, 0, 255},     /* passenger */
    {0, 0, 0},       /* car */
    {255, 0, 0},     /* bus */
    {197, 27, 138},  /* full bus */
    {200, 200, 200}  /* gap */
};

busca_png_opts busca_png_opts_default(void) {
  busca_png_opts o = {4, 1};
  return o;
}

static int64_t rows_of(const busca_spacetime *st) {
  return st->recorded < st->steps ? st->recorded : st->steps;
}

typedef struct image {
  const busca_spacetime *st;
  int width, height, gap, passengers;
  uint8_t *row; /* width pixels */
} image;

static const uint8_t pixel_of_code[8] = {PIXEL_EMPTY, PIXEL_CAR,   PIXEL_BUS,   PIXEL_EMPTY,
                                         PIXEL_FULL_BUS, PIXEL_EMPTY, PIXEL_EMPTY, PIXEL_EMPTY};

/* Row r of the image: the lanes' cells side by side. */
static void make_row(image *img, int64_t r) {
  const busca_spacetime *st = img->st;
  int64_t cells = st->cells, lanes = st->lanes;
  const uint8_t *side = st->sidewalk + r * cells;
  memset(img->row, PIXEL_GAP, (size_t)img->width);
  for (int64_t l = 0; l < lanes; ++l) {
    const uint8_t *cellv = st->road + (r * lanes + l) * cells;
    uint8_t *out = img->row + l * (cells + img->gap);
    int overlay = l == 0 && img->passengers;
    for (int64_t c = 0; c < cells; ++c) {
      uint8_t v = pixel_of_code[cellv[c] & 7];
      if (overlay && v == PIXEL_EMPTY && side[c] == BUSCA_ST_PASSENGER) v = PIXEL_PASSENGER;
      out[c] = v;
    }
  }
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
  png_set_PLTE(png, info, palette, PALETTE);
  png_write_info(png, info);
  for (int py = 0; py < img->height; ++py) {
    make_row(img, py);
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
  int64_t width = (int64_t)st->lanes * st->cells + (int64_t)(st->lanes - 1) * img.gap;
  if (width > 0x7fffffff || rows_of(st) > 0x7fffffff)
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "space-time image '%s' would be %lld x %lld pixels: allowed is at "
                          "most 2^31 - 1 a side",
                          path, (long long)width, (long long)rows_of(st));
  img.width = (int)width;
  img.height = (int)rows_of(st);
  img.row = malloc((size_t)img.width);
  busca_status status = BUSCA_OK;
  busca_atomic *a = NULL;
  if (!img.row) {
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
  free(img.row);
  return status;
}
