/* busca_scenario_xml.c - scenario file reader (format in the header).
 *
 * Invariants: after a successful read every axis has at least one value,
 * each accepted by busca_params_set for its key; the axis keys are distinct;
 * the grid has at most BUSCA_SCENARIO_MAX_POINTS points. libxml2's errors,
 * the parser context's and its global ones (encoding, I/O), go through
 * busca_xml_errors into the diagnostic (nothing reaches stderr). */
#define _POSIX_C_SOURCE 200809L

#include "busca_scenario_xml.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include "busca_csv.h"
#include "busca_number.h"
#include "busca_xml_errors.h"

typedef struct parse_ctx {
  busca_scenario *sc;
  busca_diag *diag;
  const char *file;
  unsigned char *key_set; /* per params-table entry: fixed value given */
  size_t n_keys;
  size_t axes_cap;
  size_t sumo_cap;
} parse_ctx;

static busca_status fail(const parse_ctx *pc, busca_status st, int line, const char *fmt,
                         ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static busca_status fail(const parse_ctx *pc, busca_status st, int line, const char *fmt,
                         ...) {
  char msg[440];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (line <= 0) return busca_diag_set_at(pc->diag, st, pc->file, 0, "%s: %s", pc->file, msg);
  return busca_diag_set_at(pc->diag, st, pc->file, line, "%s:%d: %s", pc->file, line, msg);
}

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

static int node_line(const xmlNode *n) { return (int)xmlGetLineNo(n); }

/* Attribute value as a malloc'ed string (xmlFree'd by the caller). */
static char *attr_value(const xmlAttr *a) {
  return (char *)xmlNodeListGetString(a->doc, a->children, 1);
}

/* Parameter keys --------------------------------------------------------- */

/* Table index of a scenario key (not a flag), or -1 with an error. */
static long find_key(const parse_ctx *pc, const char *key, int line) {
  const busca_param_info *info = busca_params_find(key);
  size_t n = 0;
  const busca_param_info *table = busca_params_table(&n);
  if (info && strcmp(info->key, key) == 0) return (long)(info - table);
  char allowed[300];
  size_t len = 0;
  allowed[0] = '\0';
  for (size_t i = 0; i < n && len < sizeof allowed; ++i)
    len += (size_t)snprintf(allowed + len, sizeof allowed - len, "%s%s", i ? ", " : "",
                            table[i].key);
  fail(pc, BUSCA_ERR_INVALID, line, "unknown parameter key '%s': allowed are %s", key,
       allowed);
  return -1;
}

/* Applies key=value to p, turning busca_params_set's message into one with
 * the file and line. */
static busca_status apply(const parse_ctx *pc, busca_params *p, const char *key,
                          const char *value, int line) {
  busca_diag inner;
  busca_diag_clear(&inner);
  busca_status st = busca_params_set(p, key, value, &inner);
  if (st != BUSCA_OK) return fail(pc, st, line, "%s", inner.message);
  return BUSCA_OK;
}

static busca_status set_fixed(parse_ctx *pc, const char *key, const char *value, int line) {
  long idx = find_key(pc, key, line);
  if (idx < 0) return BUSCA_ERR_INVALID;
  if (pc->key_set[idx])
    return fail(pc, BUSCA_ERR_INVALID, line,
                "parameter '%s' is set twice: allowed is one value per key (use <sweep> "
                "for several)",
                key);
  pc->key_set[idx] = 1;
  return apply(pc, &pc->sc->base, key, value, line);
}

/* Numbers in attributes ---------------------------------------------------- */

static busca_status parse_number(const parse_ctx *pc, const char *attr, const char *s,
                                 int line, double *out) {
  double v;
  if (!busca_number_parse(s, &v))
    return fail(pc, BUSCA_ERR_INVALID, line,
                "bad value '%s' for %s: allowed is a finite number (" BUSCA_NUMBER_FORMS ")",
                s, attr);
  *out = v;
  return BUSCA_OK;
}

/* v rounded to 12 significant digits, written as an integer when it is one
 * (so int parameters accept it), else as the shortest exact decimal. */
static void grid_value(double v, char buf[BUSCA_CSV_DOUBLE_MAX]) {
  char tmp[BUSCA_CSV_DOUBLE_MAX];
  snprintf(tmp, sizeof tmp, "%.12g", v);
  double r = strtod(tmp, NULL);
  if (r == 0) r = 0; /* no "-0" */
  if (fabs(r) < 1e15 && r == floor(r)) snprintf(buf, BUSCA_CSV_DOUBLE_MAX, "%.0f", r);
  else busca_csv_format_double(r, buf);
}

/* Sweep axes --------------------------------------------------------------- */

typedef struct sweep_attrs {
  char *key, *values, *from, *to, *step, *lfrom, *lto, *count;
} sweep_attrs;

static void sweep_attrs_free(sweep_attrs *s) {
  char **all[] = {&s->key, &s->values, &s->from, &s->to,
                  &s->step, &s->lfrom, &s->lto, &s->count};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) {
    if (*all[i]) xmlFree(*all[i]);
    *all[i] = NULL;
  }
}

static busca_status add_value(const parse_ctx *pc, busca_scenario_axis *axis,
                              size_t *cap, const char *v, int line) {
  if (axis->n_values >= BUSCA_SCENARIO_MAX_VALUES)
    return fail(pc, BUSCA_ERR_RANGE, line, "sweep '%s' has more than %u values", axis->key,
                BUSCA_SCENARIO_MAX_VALUES);
  busca_params scratch = pc->sc->base;
  busca_status st = apply(pc, &scratch, axis->key, v, line);
  if (st != BUSCA_OK) return st;
  if (axis->n_values == *cap) {
    size_t ncap = *cap ? 2 * *cap : 16;
    char **vals = realloc(axis->values, ncap * sizeof *vals);
    if (!vals) return fail(pc, BUSCA_ERR_NOMEM, line, "out of memory");
    axis->values = vals;
    *cap = ncap;
  }
  axis->values[axis->n_values] = copy_string(v);
  if (!axis->values[axis->n_values]) return fail(pc, BUSCA_ERR_NOMEM, line, "out of memory");
  axis->n_values++;
  return BUSCA_OK;
}

static busca_status values_list(const parse_ctx *pc, busca_scenario_axis *axis,
                                const char *list, int line) {
  size_t cap = 0;
  const char *p = list;
  char tok[256];
  for (;;) {
    p += strspn(p, " \t\r\n,");
    if (!*p) break;
    size_t n = strcspn(p, " \t\r\n,");
    if (n >= sizeof tok)
      return fail(pc, BUSCA_ERR_INVALID, line, "value '%.40s...' of sweep '%s' is too long",
                  p, axis->key);
    memcpy(tok, p, n);
    tok[n] = '\0';
    busca_status st = add_value(pc, axis, &cap, tok, line);
    if (st != BUSCA_OK) return st;
    p += n;
  }
  if (axis->n_values == 0)
    return fail(pc, BUSCA_ERR_INVALID, line,
                "sweep '%s' has no values: allowed is a list separated by spaces or commas",
                axis->key);
  return BUSCA_OK;
}

static busca_status linear_range(const parse_ctx *pc, busca_scenario_axis *axis,
                                 const sweep_attrs *s, int line) {
  double from = 0, to = 0, step = 0;
  busca_status st = parse_number(pc, "from", s->from, line, &from);
  if (st == BUSCA_OK) st = parse_number(pc, "to", s->to, line, &to);
  if (st == BUSCA_OK) st = parse_number(pc, "step", s->step, line, &step);
  if (st != BUSCA_OK) return st;
  double x = (to - from) / step;
  if (step == 0 || !isfinite(x) || x < -1e-9)
    return fail(pc, BUSCA_ERR_INVALID, line,
                "bad step '%s' for sweep '%s' from %s to %s: allowed is a non-zero step "
                "going from 'from' towards 'to'",
                s->step, axis->key, s->from, s->to);
  if (x + 1 > (double)BUSCA_SCENARIO_MAX_VALUES)
    return fail(pc, BUSCA_ERR_RANGE, line, "sweep '%s' would have more than %u values",
                axis->key, BUSCA_SCENARIO_MAX_VALUES);
  size_t n = (size_t)floor(x + 1e-9) + 1, cap = 0;
  char buf[BUSCA_CSV_DOUBLE_MAX];
  if (fabs(x - round(x)) > 1e-9 * (fabs(x) > 1 ? fabs(x) : 1)) {
    /* 'to' is not on the grid: say which values it would give, and refuse */
    char list[160], last[BUSCA_CSV_DOUBLE_MAX];
    size_t len = 0;
    list[0] = '\0';
    for (size_t i = 0; i < n && len < sizeof list; ++i) {
      if (n > 6 && i == 3) {
        len += (size_t)snprintf(list + len, sizeof list - len, ", ...");
        i = n - 2;
        continue;
      }
      grid_value(from + (double)i * step, buf);
      len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", buf);
    }
    grid_value(from + (double)(n - 1) * step, last);
    return fail(pc, BUSCA_ERR_INVALID, line,
                "sweep '%s' from %s to %s step %s does not land on %s (it gives %s): allowed "
                "is a step that divides to - from (e.g. to=\"%s\"), or values=\"...\"",
                axis->key, s->from, s->to, s->step, s->to, list, last);
  }
  for (size_t i = 0; i < n && st == BUSCA_OK; ++i) {
    grid_value(from + (double)i * step, buf);
    st = add_value(pc, axis, &cap, buf, line);
  }
  return st;
}

static busca_status log_range(const parse_ctx *pc, busca_scenario_axis *axis,
                              const sweep_attrs *s, int line) {
  double from = 0, to = 0, count = 0;
  busca_status st = parse_number(pc, "log10-from", s->lfrom, line, &from);
  if (st == BUSCA_OK) st = parse_number(pc, "log10-to", s->lto, line, &to);
  if (st == BUSCA_OK) st = parse_number(pc, "count", s->count, line, &count);
  if (st != BUSCA_OK) return st;
  if (count < 1 || count != floor(count) || count > (double)BUSCA_SCENARIO_MAX_VALUES)
    return fail(pc, BUSCA_ERR_INVALID, line,
                "bad count '%s' for sweep '%s': allowed is an integer in [1, %u]", s->count,
                axis->key, BUSCA_SCENARIO_MAX_VALUES);
  size_t n = (size_t)count, cap = 0;
  char buf[BUSCA_CSV_DOUBLE_MAX];
  for (size_t i = 0; i < n && st == BUSCA_OK; ++i) {
    double e = n == 1 ? from
               : i + 1 == n ? to
                            : from + (double)i * (to - from) / (double)(n - 1);
    grid_value(pow(10.0, e), buf);
    st = add_value(pc, axis, &cap, buf, line);
  }
  return st;
}

static busca_status read_sweep_attrs(const parse_ctx *pc, const xmlNode *node,
                                     sweep_attrs *s) {
  struct {
    const char *name;
    char **slot;
  } known[] = {{"key", &s->key},     {"values", &s->values},    {"from", &s->from},
               {"to", &s->to},       {"step", &s->step},        {"log10-from", &s->lfrom},
               {"log10-to", &s->lto}, {"count", &s->count}};
  size_t n_known = sizeof known / sizeof known[0];
  for (const xmlAttr *a = node->properties; a; a = a->next) {
    size_t i = 0;
    while (i < n_known && strcmp((const char *)a->name, known[i].name) != 0) ++i;
    if (i == n_known)
      return fail(pc, BUSCA_ERR_INVALID, node_line(node),
                  "unknown attribute '%s' of <sweep>: allowed are key, and values, or "
                  "from/to/step, or log10-from/log10-to/count",
                  (const char *)a->name);
    *known[i].slot = attr_value(a);
  }
  return BUSCA_OK;
}

static busca_scenario_axis *new_axis(parse_ctx *pc, int line) {
  busca_scenario *sc = pc->sc;
  if (sc->n_axes == pc->axes_cap) {
    size_t cap = pc->axes_cap ? 2 * pc->axes_cap : 8;
    busca_scenario_axis *a = realloc(sc->axes, cap * sizeof *a);
    if (!a) {
      fail(pc, BUSCA_ERR_NOMEM, line, "out of memory");
      return NULL;
    }
    sc->axes = a;
    pc->axes_cap = cap;
  }
  busca_scenario_axis *axis = &sc->axes[sc->n_axes++];
  memset(axis, 0, sizeof *axis);
  axis->line = line;
  return axis;
}

static busca_status fill_axis(parse_ctx *pc, const sweep_attrs *s, int line) {
  if (!s->key) return fail(pc, BUSCA_ERR_INVALID, line, "<sweep> without a 'key' attribute");
  if (find_key(pc, s->key, line) < 0) return BUSCA_ERR_INVALID;
  for (size_t i = 0; i < pc->sc->n_axes; ++i)
    if (strcmp(pc->sc->axes[i].key, s->key) == 0)
      return fail(pc, BUSCA_ERR_INVALID, line,
                  "sweep key '%s' already swept at line %d: allowed is one axis per key",
                  s->key, pc->sc->axes[i].line);
  int has_list = s->values != NULL;
  int has_lin = s->from || s->to || s->step;
  int has_log = s->lfrom || s->lto || s->count;
  int full_lin = s->from && s->to && s->step;
  int full_log = s->lfrom && s->lto && s->count;
  if (has_list + has_lin + has_log != 1 || (has_lin && !full_lin) || (has_log && !full_log))
    return fail(pc, BUSCA_ERR_INVALID, line,
                "sweep '%s': allowed is exactly one of values=\"...\", from/to/step, or "
                "log10-from/log10-to/count",
                s->key);
  busca_scenario_axis *axis = new_axis(pc, line);
  if (!axis) return BUSCA_ERR_NOMEM;
  snprintf(axis->key, sizeof axis->key, "%s", s->key);
  if (has_list) return values_list(pc, axis, s->values, line);
  if (has_lin) return linear_range(pc, axis, s, line);
  return log_range(pc, axis, s, line);
}

static busca_status read_sweep(parse_ctx *pc, const xmlNode *node) {
  sweep_attrs s;
  memset(&s, 0, sizeof s);
  busca_status st = read_sweep_attrs(pc, node, &s);
  if (st == BUSCA_OK) st = fill_axis(pc, &s, node_line(node));
  sweep_attrs_free(&s);
  return st;
}

/* <param>, <sumo>, root ------------------------------------------------------ */

static busca_status read_param(parse_ctx *pc, const xmlNode *node) {
  int line = node_line(node);
  char *key = NULL, *value = NULL;
  busca_status st = BUSCA_OK;
  for (const xmlAttr *a = node->properties; a && st == BUSCA_OK; a = a->next) {
    const char *name = (const char *)a->name;
    if (strcmp(name, "key") == 0 && !key) key = attr_value(a);
    else if (strcmp(name, "value") == 0 && !value) value = attr_value(a);
    else
      st = fail(pc, BUSCA_ERR_INVALID, line,
                "unknown attribute '%s' of <param>: allowed are key and value", name);
  }
  if (st == BUSCA_OK && (!key || !value))
    st = fail(pc, BUSCA_ERR_INVALID, line, "<param> needs both 'key' and 'value'");
  if (st == BUSCA_OK) st = set_fixed(pc, key, value, line);
  if (key) xmlFree(key);
  if (value) xmlFree(value);
  return st;
}

static busca_status add_sumo_attr(parse_ctx *pc, const char *name, const char *value,
                                  int line) {
  busca_scenario *sc = pc->sc;
  if (sc->n_sumo == pc->sumo_cap) {
    size_t cap = pc->sumo_cap ? 2 * pc->sumo_cap : 8;
    busca_scenario_attr *a = realloc(sc->sumo, cap * sizeof *a);
    if (!a) return fail(pc, BUSCA_ERR_NOMEM, line, "out of memory");
    sc->sumo = a;
    pc->sumo_cap = cap;
  }
  busca_scenario_attr *at = &sc->sumo[sc->n_sumo];
  at->name = copy_string(name);
  at->value = copy_string(value);
  if (!at->name || !at->value) {
    free(at->name);
    free(at->value);
    return fail(pc, BUSCA_ERR_NOMEM, line, "out of memory");
  }
  sc->n_sumo++;
  return BUSCA_OK;
}

static int has_element_or_text(const xmlNode *node);

static busca_status read_sumo(parse_ctx *pc, const xmlNode *node) {
  int line = node_line(node);
  if (pc->sc->has_sumo)
    return fail(pc, BUSCA_ERR_INVALID, line, "second <sumo> element: allowed is one");
  if (has_element_or_text(node))
    return fail(pc, BUSCA_ERR_INVALID, line, "<sumo> takes attributes only, no content");
  pc->sc->has_sumo = 1;
  busca_status st = BUSCA_OK;
  for (const xmlAttr *a = node->properties; a && st == BUSCA_OK; a = a->next) {
    char *v = attr_value(a);
    const char *name = (const char *)a->name;
    st = add_sumo_attr(pc, name, v ? v : "", line);
    /* <sumo sigma= step_length= pickup=/> sets the keys sigma, step_length
     * and pickup, as SUMO-side settings (not "given": a CA run of the file
     * is not refused for them); car_following is the model of a SUMO run of the file
     * (busca sumo FILE, or a grid's SUMO default), checked here. */
    if (st == BUSCA_OK) {
      if (!strcmp(name, "car_following")) {
        busca_params scratch = busca_params_default();
        st = apply(pc, &scratch, "model", v ? v : "", line);
        if (st == BUSCA_OK && scratch.model == 0)
          st = fail(pc, BUSCA_ERR_INVALID, line,
                    "bad value 'ca' for <sumo car_following>: allowed is a SUMO "
                    "car-following model");
      } else if (!strcmp(name, "sigma") || !strcmp(name, "step_length") ||
                 !strcmp(name, "pickup")) {
        st = set_fixed(pc, name, v ? v : "", line);
        long idx = find_key(pc, name, line);
        if (idx >= 0) pc->sc->base.given &= ~((uint64_t)1 << idx);
      } else
        st = fail(pc, BUSCA_ERR_INVALID, line,
                  "unknown <sumo> attribute '%s': allowed are car_following, sigma, "
                  "step_length, pickup (the keys model, sigma, step_length, pickup)",
                  name);
    }
    if (v) xmlFree(v);
  }
  return st;
}

static int is_blank(const xmlChar *s) {
  if (!s) return 1;
  for (; *s; ++s)
    if (*s != ' ' && *s != '\t' && *s != '\r' && *s != '\n') return 0;
  return 1;
}

static int has_element_or_text(const xmlNode *node) {
  for (const xmlNode *c = node->children; c; c = c->next) {
    if (c->type == XML_ELEMENT_NODE || c->type == XML_ENTITY_REF_NODE) return 1;
    if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) &&
        !is_blank(c->content))
      return 1;
  }
  return 0;
}

static busca_status read_root_attrs(parse_ctx *pc, const xmlNode *root) {
  busca_status st = BUSCA_OK;
  int line = node_line(root);
  for (const xmlAttr *a = root->properties; a && st == BUSCA_OK; a = a->next) {
    const char *name = (const char *)a->name;
    char *v = attr_value(a);
    const char *value = v ? v : "";
    if (strcmp(name, "name") == 0) {
      if (strlen(value) >= sizeof pc->sc->name)
        st = fail(pc, BUSCA_ERR_INVALID, line,
                  "scenario name '%.40s...' is too long: allowed are up to %d characters",
                  value, BUSCA_SCENARIO_NAME_MAX - 1);
      else
        snprintf(pc->sc->name, sizeof pc->sc->name, "%s", value);
    } else {
      st = set_fixed(pc, name, value, line);
    }
    if (v) xmlFree(v);
  }
  return st;
}

static busca_status read_children(parse_ctx *pc, const xmlNode *root) {
  busca_status st = BUSCA_OK;
  for (const xmlNode *c = root->children; c && st == BUSCA_OK; c = c->next) {
    int line = node_line(c);
    if (c->type == XML_ELEMENT_NODE) {
      const char *name = (const char *)c->name;
      if (has_element_or_text(c) && strcmp(name, "sumo") != 0)
        st = fail(pc, BUSCA_ERR_INVALID, line, "<%s> takes attributes only, no content", name);
      else if (strcmp(name, "param") == 0) st = read_param(pc, c);
      else if (strcmp(name, "sweep") == 0) st = read_sweep(pc, c);
      else if (strcmp(name, "sumo") == 0) st = read_sumo(pc, c);
      else
        st = fail(pc, BUSCA_ERR_INVALID, line,
                  "unknown element <%s>: allowed are <param>, <sweep>, <sumo>", name);
    } else if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) &&
               !is_blank(c->content)) {
      st = fail(pc, BUSCA_ERR_INVALID, line,
                "unexpected text in <busca-scenario>: allowed are elements and comments");
    } else if (c->type == XML_ENTITY_REF_NODE) {
      st = fail(pc, BUSCA_ERR_INVALID, line, "entity references are not allowed");
    }
  }
  return st;
}

static busca_status check_points(const parse_ctx *pc) {
  size_t total = 1;
  for (size_t i = 0; i < pc->sc->n_axes; ++i) {
    size_t n = pc->sc->axes[i].n_values;
    if (total > BUSCA_SCENARIO_MAX_POINTS / n)
      return fail(pc, BUSCA_ERR_RANGE, pc->sc->axes[i].line,
                  "the sweep grid has more than %u points", BUSCA_SCENARIO_MAX_POINTS);
    total *= n;
  }
  return BUSCA_OK;
}

static busca_status read_document(parse_ctx *pc, const xmlDoc *doc) {
  const xmlNode *root = xmlDocGetRootElement(doc);
  if (!root) return fail(pc, BUSCA_ERR_PARSE, 1, "no root element");
  if (strcmp((const char *)root->name, "busca-scenario") != 0)
    return fail(pc, BUSCA_ERR_PARSE, node_line(root),
                "root element <%s>: allowed is <busca-scenario>", (const char *)root->name);
  busca_status st = read_root_attrs(pc, root);
  if (st == BUSCA_OK) st = read_children(pc, root);
  if (st == BUSCA_OK) st = check_points(pc);
  return st;
}

/* libxml2 plumbing ------------------------------------------------------------ */

static void on_xml_error(void *user, busca_xml_error_ptr e) {
  xmlParserCtxtPtr ctxt = user;
  busca_xml_errors_note(ctxt ? ctxt->_private : NULL, e);
}

/* Parses under busca_xml_errors: libxml2's own messages (encoding, I/O)
 * and the parser's become the one diagnostic, nothing reaches stderr. */
static busca_status parse_xml(parse_ctx *pc, const char *data, size_t size) {
  if (size > (size_t)INT_MAX)
    return fail(pc, BUSCA_ERR_RANGE, 0, "file too large (%zu bytes)", size);
  busca_xml_errors xe;
  busca_xml_errors_clear(&xe);
  busca_xml_errors_begin(&xe);
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (!ctxt) {
    busca_xml_errors_end(&xe);
    return fail(pc, BUSCA_ERR_NOMEM, 0, "out of memory");
  }
  ctxt->_private = &xe;
  ctxt->sax->serror = on_xml_error;
  int options = XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOERROR |
                XML_PARSE_NOWARNING | XML_PARSE_NOCDATA;
  xmlDocPtr doc = xmlCtxtReadMemory(ctxt, data, (int)size, pc->file, NULL, options);
  busca_status st = BUSCA_OK;
  if (!doc || !ctxt->wellFormed || xe.set) {
    if (!xe.set) {
      const xmlError *e = xmlCtxtGetLastError(ctxt);
      xe.line = e ? e->line : 0;
      snprintf(xe.message, sizeof xe.message, "%s",
               e && e->message ? e->message : "malformed XML");
      size_t n = strlen(xe.message);
      while (n > 0 && (xe.message[n - 1] == '\n' || xe.message[n - 1] == ' '))
        xe.message[--n] = '\0';
    }
    st = fail(pc, BUSCA_ERR_PARSE, xe.line > INT_MAX ? INT_MAX : (int)xe.line,
              "malformed XML: %s", xe.message);
  } else {
    st = read_document(pc, doc);
  }
  if (doc) xmlFreeDoc(doc);
  xmlFreeParserCtxt(ctxt);
  busca_xml_errors_end(&xe);
  return st;
}

busca_status busca_scenario_parse(const char *data, size_t size, const char *name,
                                  busca_scenario *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  out->base = busca_params_default();
  snprintf(out->source, sizeof out->source, "%s", name);
  parse_ctx pc;
  memset(&pc, 0, sizeof pc);
  pc.sc = out;
  pc.diag = diag;
  pc.file = name;
  busca_params_table(&pc.n_keys);
  pc.key_set = calloc(pc.n_keys ? pc.n_keys : 1, 1);
  if (!pc.key_set) return fail(&pc, BUSCA_ERR_NOMEM, 0, "out of memory");
  busca_status st = parse_xml(&pc, data, size);
  free(pc.key_set);
  if (st != BUSCA_OK) busca_scenario_free(out);
  return st;
}

static char *read_file(const char *path, size_t *size, busca_diag *diag) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    return NULL;
  }
  size_t cap = 1 << 14, len = 0;
  char *buf = malloc(cap);
  while (buf) {
    len += fread(buf + len, 1, cap - len, f);
    if (len < cap) break;
    char *nb = cap < (size_t)INT_MAX ? realloc(buf, cap * 2) : NULL;
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int err = ferror(f) ? (errno ? errno : EIO) : 0;
  fclose(f);
  if (!buf || err) {
    free(buf);
    busca_diag_set(diag, err ? BUSCA_ERR_IO : BUSCA_ERR_NOMEM, "cannot read '%s': %s", path,
                   err ? strerror(err) : "out of memory");
    return NULL;
  }
  *size = len;
  return buf;
}

busca_status busca_scenario_read(const char *path, busca_scenario *out, busca_diag *diag) {
  memset(out, 0, sizeof *out);
  size_t size = 0;
  char *data = read_file(path, &size, diag);
  if (!data) return diag ? diag->status : BUSCA_ERR_IO;
  busca_status st = busca_scenario_parse(data, size, path, out, diag);
  free(data);
  return st;
}

void busca_scenario_free(busca_scenario *sc) {
  if (!sc) return;
  for (size_t i = 0; i < sc->n_axes; ++i) {
    for (size_t j = 0; j < sc->axes[i].n_values; ++j) free(sc->axes[i].values[j]);
    free(sc->axes[i].values);
  }
  free(sc->axes);
  for (size_t i = 0; i < sc->n_sumo; ++i) {
    free(sc->sumo[i].name);
    free(sc->sumo[i].value);
  }
  free(sc->sumo);
  memset(sc, 0, sizeof *sc);
}

/* Grid ---------------------------------------------------------------------- */

size_t busca_scenario_points(const busca_scenario *sc) {
  size_t total = 1;
  for (size_t i = 0; i < sc->n_axes; ++i) total *= sc->axes[i].n_values;
  return total;
}

void busca_scenario_point_indices(const busca_scenario *sc, size_t k, size_t *indices) {
  for (size_t i = sc->n_axes; i-- > 0;) {
    size_t n = sc->axes[i].n_values;
    indices[i] = k % n;
    k /= n;
  }
}

busca_status busca_scenario_point_params(const busca_scenario *sc, size_t k,
                                         busca_params *out, busca_diag *diag) {
  size_t points = busca_scenario_points(sc);
  if (k >= points)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "grid point %zu of scenario '%s': allowed is 0..%zu", k,
                          sc->source, points - 1);
  *out = sc->base;
  for (size_t i = sc->n_axes; i-- > 0;) {
    const busca_scenario_axis *axis = &sc->axes[i];
    busca_status st = busca_params_set(out, axis->key, axis->values[k % axis->n_values], diag);
    if (st != BUSCA_OK) return st;
    k /= axis->n_values;
  }
  return BUSCA_OK;
}

const char *busca_scenario_sumo_get(const busca_scenario *sc, const char *name) {
  for (size_t i = 0; i < sc->n_sumo; ++i)
    if (strcmp(sc->sumo[i].name, name) == 0) return sc->sumo[i].value;
  return NULL;
}
