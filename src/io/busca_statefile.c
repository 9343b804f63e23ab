/* busca_statefile.c - parser for `kind,lane,cell,speed` state files.
 *
 * Invariant: on success every item has kind set, lane 0-based (>= 0) for
 * vehicles, cell and speed >= 0, and line > 0; state->source is a heap copy
 * of the file name owned by the state. */
#define _POSIX_C_SOURCE 200809L

#include "busca_statefile.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "busca_csv.h"

static const char *const header[4] = {"kind", "lane", "cell", "speed"};

/* Copies s without surrounding spaces and tabs into buf (truncating). */
static const char *trim(const char *s, char *buf, size_t size) {
  while (*s == ' ' || *s == '\t') ++s;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) --n;
  if (n >= size) n = size - 1;
  memcpy(buf, s, n);
  buf[n] = '\0';
  return buf;
}

typedef struct ctx {
  const char *name;
  int line;
  busca_diag *diag;
} ctx;

static busca_status parse_error(const ctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static busca_status parse_error(const ctx *c, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return busca_diag_set_at(c->diag, BUSCA_ERR_PARSE, c->name, c->line, "%s:%d: %s",
                           c->name, c->line, msg);
}

/* Parses a non-negative decimal integer that fits in int32. */
static busca_status parse_count(const ctx *c, const char *what, const char *s,
                                int32_t *out) {
  if (*s == '\0') return parse_error(c, "missing %s: allowed is an integer >= 0", what);
  const char *p = s;
  int negative = 0;
  if (*p == '-' || *p == '+') negative = *p++ == '-';
  if (!isdigit((unsigned char)*p))
    return parse_error(c, "%s '%s' is not an integer: allowed is an integer >= 0", what, s);
  int64_t v = 0;
  for (; isdigit((unsigned char)*p); ++p) {
    v = v * 10 + (*p - '0');
    if (v > INT32_MAX)
      return parse_error(c, "%s '%s' is too large: allowed is at most %d", what, s,
                         INT32_MAX);
  }
  if (*p != '\0')
    return parse_error(c, "%s '%s' is not an integer: allowed is an integer >= 0", what, s);
  if (negative && v != 0)
    return parse_error(c, "negative %s %s: allowed is an integer >= 0", what, s);
  *out = (int32_t)v;
  return BUSCA_OK;
}

static busca_status check_header(const busca_csv_reader *r, const ctx *c) {
  size_t n = busca_csv_reader_field_count(r);
  char buf[64];
  int ok = n == 4;
  for (size_t i = 0; ok && i < 4; ++i)
    ok = strcmp(trim(busca_csv_reader_field(r, i), buf, sizeof buf), header[i]) == 0;
  if (!ok) return parse_error(c, "bad header: allowed is exactly kind,lane,cell,speed");
  return BUSCA_OK;
}

static busca_status parse_kind(const ctx *c, const char *s, busca_item_kind *kind) {
  if (strcmp(s, "car") == 0) *kind = BUSCA_ITEM_CAR;
  else if (strcmp(s, "bus") == 0) *kind = BUSCA_ITEM_BUS;
  else if (strcmp(s, "passenger") == 0) *kind = BUSCA_ITEM_PASSENGER;
  else if (*s == '\0') return parse_error(c, "missing kind: allowed are car, bus, passenger");
  else return parse_error(c, "unknown kind '%s': allowed are car, bus, passenger", s);
  return BUSCA_OK;
}

static busca_status parse_row(const busca_csv_reader *r, const ctx *c,
                              busca_state_item *item) {
  size_t n = busca_csv_reader_field_count(r);
  if (n < 4)
    return parse_error(c, "%zu field%s, missing %s: allowed is kind,lane,cell,speed", n,
                       n == 1 ? "" : "s", header[n]);
  if (n > 4) return parse_error(c, "%zu fields: allowed is 4 (kind,lane,cell,speed)", n);
  char f[4][64];
  for (size_t i = 0; i < 4; ++i) trim(busca_csv_reader_field(r, i), f[i], sizeof f[i]);
  memset(item, 0, sizeof *item);
  item->line = c->line;
  busca_status st = parse_kind(c, f[0], &item->kind);
  if (st != BUSCA_OK) return st;
  int passenger = item->kind == BUSCA_ITEM_PASSENGER;
  int32_t lane = 0, speed = 0;
  if (!passenger || f[1][0]) {
    st = parse_count(c, "lane", f[1], &lane);
    if (st != BUSCA_OK) return st;
    if (!passenger && lane == 0)
      return parse_error(c, "lane 0: lanes are numbered from 1 (beside the sidewalk)");
  }
  st = parse_count(c, "cell", f[2], &item->cell);
  if (st != BUSCA_OK) return st;
  if (!passenger || f[3][0]) {
    st = parse_count(c, "speed", f[3], &speed);
    if (st != BUSCA_OK) return st;
  }
  if (!passenger) {
    item->lane = lane - 1;
    item->speed = speed;
  }
  return BUSCA_OK;
}

static busca_status push(busca_state *s, size_t *cap, const busca_state_item *item) {
  if (s->count == *cap) {
    size_t ncap = *cap ? 2 * *cap : 64;
    busca_state_item *it = realloc(s->items, ncap * sizeof *it);
    if (!it) return BUSCA_ERR_NOMEM;
    s->items = it;
    *cap = ncap;
  }
  s->items[s->count++] = *item;
  return BUSCA_OK;
}

static busca_status read_all(busca_csv_reader *r, busca_state *out, busca_diag *diag) {
  ctx c = {busca_csv_reader_name(r), 1, diag};
  int eof = 0;
  busca_status st = busca_csv_reader_next(r, &eof, diag);
  if (st != BUSCA_OK) return st;
  if (eof) return parse_error(&c, "empty file: allowed starts with kind,lane,cell,speed");
  c.line = busca_csv_reader_line(r);
  st = check_header(r, &c);
  size_t cap = 0;
  while (st == BUSCA_OK) {
    st = busca_csv_reader_next(r, &eof, diag);
    if (st != BUSCA_OK || eof) break;
    c.line = busca_csv_reader_line(r);
    busca_state_item item;
    st = parse_row(r, &c, &item);
    if (st == BUSCA_OK && push(out, &cap, &item) != BUSCA_OK)
      st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory reading '%s'", c.name);
  }
  return st;
}

static busca_status finish(busca_csv_reader *r, busca_state *out, busca_diag *diag) {
  busca_status st = read_all(r, out, diag);
  if (st == BUSCA_OK) {
    const char *name = busca_csv_reader_name(r);
    size_t n = strlen(name) + 1;
    char *source = malloc(n);
    if (source) {
      memcpy(source, name, n);
      out->source = source;
    } else {
      st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory reading '%s'", name);
    }
  }
  busca_csv_reader_close(r);
  if (st != BUSCA_OK) busca_state_free(out);
  return st;
}

busca_status busca_statefile_read(const char *path, busca_state *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  busca_csv_reader *r = busca_csv_reader_open(path, diag);
  if (!r) return diag ? diag->status : BUSCA_ERR_IO;
  return finish(r, out, diag);
}

busca_status busca_statefile_parse(const char *data, size_t size, const char *name,
                                   busca_state *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  busca_csv_reader *r = busca_csv_reader_open_memory(data, size, name, diag);
  if (!r) return BUSCA_ERR_NOMEM;
  return finish(r, out, diag);
}

void busca_state_free(busca_state *state) {
  if (!state) return;
  free(state->items);
  free((void *)(uintptr_t)state->source);
  memset(state, 0, sizeof *state);
}
