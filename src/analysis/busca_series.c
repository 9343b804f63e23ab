/* busca_series.c - rows into groups and points (see busca_series.h).
 *
 * Each kept row becomes an entry (group, x, y, row); entries are sorted by
 * (group, x, row), so a point's values are contiguous and in the order its
 * mean adds them up. Group keys are parsed once (number or text) and a row
 * joins the first group whose every key is the same value. The set points
 * into the table's text: it must not outlive the table, nor be used after
 * the table reads another file. */
#include "busca_series.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "busca_stats.h"

#define GROUP_TOL 1e-9

typedef struct entry {
  size_t group;
  double x, y;
  size_t row;
} entry;

typedef struct key_value {
  const char *text;
  int numeric;
  double num;
} key_value;

typedef struct storage {
  key_value *keys;      /* n_groups * n_by */
  const char **key_text; /* the same, texts only (busca_series.keys) */
  size_t n_groups, cap_groups;
  entry *entries;
  size_t n_entries;
  double *y;
  const char **trial;
  size_t *rows;
  busca_point *points;
} storage;

static key_value key_of(const char *text) {
  key_value k = {text, 0, 0};
  k.numeric = busca_value_parse(text, &k.num);
  return k;
}

static int key_same(const key_value *a, const key_value *b) {
  if (a->numeric && b->numeric) return busca_value_close(a->num, b->num, GROUP_TOL);
  return !strcmp(a->text, b->text);
}

/* The group of a row's keys (a new one if none matches); SIZE_MAX when out
 * of memory. */
static size_t group_of(storage *s, size_t n_by, const key_value *row_keys) {
  for (size_t g = 0; g < s->n_groups; ++g) {
    int same = 1;
    for (size_t k = 0; k < n_by && same; ++k) same = key_same(&s->keys[g * n_by + k], &row_keys[k]);
    if (same) return g;
  }
  if (s->n_groups == s->cap_groups) {
    size_t cap = s->cap_groups ? 2 * s->cap_groups : 16;
    key_value *k = realloc(s->keys, cap * (n_by ? n_by : 1) * sizeof *k);
    if (!k) return (size_t)-1;
    s->keys = k;
    s->cap_groups = cap;
  }
  for (size_t k = 0; k < n_by; ++k) s->keys[s->n_groups * n_by + k] = row_keys[k];
  return s->n_groups++;
}

static int compare_entries(const void *pa, const void *pb) {
  const entry *a = pa, *b = pb;
  if (a->group != b->group) return a->group < b->group ? -1 : 1;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  return a->row < b->row ? -1 : a->row > b->row;
}

/* Key order of two series (their keys are set). */
static int compare_series(const busca_series *a, const busca_series *b, size_t n_by) {
  for (size_t k = 0; k < n_by; ++k) {
    int c = busca_value_compare(a->keys[k], b->keys[k]);
    if (c) return c;
  }
  return 0;
}

/* Stable merge sort by key, with no global comparison context (qsort has
 * none); tmp holds n series. */
static void sort_series(busca_series *v, busca_series *tmp, size_t n, size_t n_by) {
  for (size_t width = 1; width < n; width *= 2) {
    for (size_t lo = 0; lo < n; lo += 2 * width) {
      size_t mid = lo + width < n ? lo + width : n, hi = lo + 2 * width < n ? lo + 2 * width : n;
      size_t i = lo, j = mid, k = lo;
      while (i < mid && j < hi) tmp[k++] = compare_series(&v[j], &v[i], n_by) < 0 ? v[j++] : v[i++];
      while (i < mid) tmp[k++] = v[i++];
      while (j < hi) tmp[k++] = v[j++];
    }
    memcpy(v, tmp, n * sizeof *v);
  }
}

static int in_range(const busca_series_def *def, double x) {
  return (x >= def->x_min || busca_value_close(x, def->x_min, GROUP_TOL)) &&
         (x <= def->x_max || busca_value_close(x, def->x_max, GROUP_TOL));
}

static int collect(const busca_table *t, const busca_series_def *def, storage *s) {
  size_t rows = busca_table_rows(t);
  s->entries = malloc((rows ? rows : 1) * sizeof *s->entries);
  key_value *row_keys = malloc((def->n_by ? def->n_by : 1) * sizeof *row_keys);
  int ok = s->entries && row_keys;
  for (size_t r = 0; ok && r < rows; ++r) {
    double x = busca_table_value(t, r, def->x), y = busca_table_value(t, r, def->y);
    if (isnan(x) || isnan(y)) continue;
    if (def->x_range && !in_range(def, x)) continue;
    for (size_t k = 0; k < def->n_by; ++k) row_keys[k] = key_of(busca_table_text(t, r, def->by[k]));
    size_t g = group_of(s, def->n_by, row_keys);
    ok = g != (size_t)-1;
    if (ok) s->entries[s->n_entries++] = (entry){g, x, y, r};
  }
  free(row_keys);
  return ok;
}

/* Fills the points of one group from its sorted entries [first, first + n). */
static size_t make_points(const busca_series_def *def, storage *s, size_t first, size_t n,
                          busca_point *out, double *work) {
  size_t m = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    if (!def->raw)
      while (j < n && busca_value_close(s->entries[first + j].x, s->entries[first + i].x,
                                        GROUP_TOL))
        ++j;
    busca_point *p = &out[m++];
    p->x = s->entries[first + i].x;
    p->n = j - i;
    p->y = s->y + first + i;
    p->rows = s->rows + first + i;
    p->trial = def->trial >= 0 ? s->trial + first + i : NULL;
    busca_stats_mean_se(p->y, p->n, &p->mean, &p->se);
    if (def->raw) p->se = NAN;
    p->median = busca_stats_median(p->y, p->n, work);
    i = j;
  }
  return m;
}

static int build_series(const busca_table *t, const busca_series_def *def, storage *s,
                        busca_series_set *out) {
  size_t n = s->n_entries;
  s->y = malloc((n ? n : 1) * sizeof *s->y);
  s->rows = malloc((n ? n : 1) * sizeof *s->rows);
  s->trial = malloc((n ? n : 1) * sizeof *s->trial);
  s->points = malloc((n ? n : 1) * sizeof *s->points);
  s->key_text = malloc((s->n_groups * def->n_by + 1) * sizeof *s->key_text);
  out->series = calloc(2 * s->n_groups + 1, sizeof *out->series); /* + merge buffer */
  double *work = malloc((n ? n : 1) * sizeof *work);
  int ok = s->y && s->rows && s->trial && s->points && s->key_text && out->series && work;
  if (ok) {
    for (size_t i = 0; i < n; ++i) {
      s->y[i] = s->entries[i].y;
      s->rows[i] = s->entries[i].row;
      s->trial[i] = def->trial >= 0 ? busca_table_text(t, s->entries[i].row, (size_t)def->trial)
                                    : NULL;
    }
    for (size_t i = 0; i < s->n_groups * def->n_by; ++i) s->key_text[i] = s->keys[i].text;
    size_t first = 0, n_points = 0;
    for (size_t g = 0; g < s->n_groups; ++g) {
      size_t len = 0;
      while (first + len < n && s->entries[first + len].group == g) ++len;
      busca_series *se = &out->series[g];
      se->index = g;
      se->keys = s->key_text + g * def->n_by;
      se->rows = len;
      se->points = s->points + n_points;
      se->n_points = make_points(def, s, first, len, s->points + n_points, work);
      n_points += se->n_points;
      first += len;
    }
    out->count = s->n_groups;
    sort_series(out->series, out->series + s->n_groups + 1, out->count, def->n_by);
  }
  free(work);
  return ok;
}

busca_status busca_series_build(const busca_table *t, const busca_series_def *def,
                                busca_series_set *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  out->n_by = def->n_by;
  storage *s = calloc(1, sizeof *s);
  out->storage = s;
  int ok = s && collect(t, def, s);
  if (ok) qsort(s->entries, s->n_entries, sizeof *s->entries, compare_entries);
  ok = ok && build_series(t, def, s, out);
  if (!ok) {
    busca_series_set_free(out);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory grouping %zu rows",
                          busca_table_rows(t));
  }
  return BUSCA_OK;
}

void busca_series_set_free(busca_series_set *set) {
  storage *s = set->storage;
  if (s) {
    free(s->keys);
    free(s->key_text);
    free(s->entries);
    free(s->y);
    free(s->trial);
    free(s->rows);
    free(s->points);
    free(s);
  }
  free(set->series);
  memset(set, 0, sizeof *set);
}

uint64_t busca_series_hash(const busca_series *s, size_t n_by) {
  uint64_t h = 14695981039346656037u;
  for (size_t k = 0; k < n_by; ++k) {
    for (const unsigned char *c = (const unsigned char *)s->keys[k]; *c; ++c)
      h = (h ^ *c) * 1099511628211u;
    h = (h ^ 0x1fu) * 1099511628211u; /* a unit separator between keys */
  }
  return h;
}
