/* busca_sumocfg.c - .sumocfg reading, vType scanning and writing (see the
 * header). Invariants: a busca_sumocfg owns every string it points to; the
 * vType scan streams each file (xmlTextReader), so route files of any size
 * cost constant memory; libxml2 errors are caught by a handler, never
 * printed. */
#define _POSIX_C_SOURCE 200809L

#include "busca_sumocfg.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>
#include <libxml/xmlreader.h>
#include <libxml/xmlwriter.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_xml_errors.h"

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

void busca_sumocfg_free(busca_sumocfg *cfg) {
  if (!cfg) return;
  free(cfg->net);
  for (size_t i = 0; i < cfg->n_routes; ++i) free(cfg->routes[i]);
  for (size_t i = 0; i < cfg->n_additional; ++i) free(cfg->additional[i]);
  free(cfg->routes);
  free(cfg->additional);
  memset(cfg, 0, sizeof *cfg);
  cfg->begin = cfg->end = cfg->step_length = NAN;
}

static void cfg_init(busca_sumocfg *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->begin = cfg->end = cfg->step_length = NAN;
}

/* A readable regular file, else BUSCA_ERR_IO naming it and `what`. */
static busca_status check_file(const char *path, const char *what, busca_diag *diag) {
  struct stat sb;
  if (stat(path, &sb) != 0)
    return busca_diag_set(diag, BUSCA_ERR_IO, "%s '%s': %s", what, path, strerror(errno));
  if (S_ISDIR(sb.st_mode))
    return busca_diag_set(diag, BUSCA_ERR_IO, "%s '%s' is a directory", what, path);
  FILE *f = fopen(path, "rb");
  if (!f) return busca_diag_set(diag, BUSCA_ERR_IO, "%s '%s': %s", what, path, strerror(errno));
  fclose(f);
  return BUSCA_OK;
}

/* `name` relative to directory `dir` (NULL: as given); malloc'ed. */
static char *resolve(const char *dir, const char *name) {
  if (!dir || name[0] == '/') return dup_str(name);
  size_t n = strlen(dir) + strlen(name) + 2;
  char *p = malloc(n);
  if (p) snprintf(p, n, "%s/%s", dir, name);
  return p;
}

/* Appends the items of a comma/blank-separated list to *list. */
static busca_status add_list(const char *dir, const char *value, char ***list, size_t *n,
                             busca_diag *diag) {
  const char *p = value;
  while (*p) {
    size_t skip = strspn(p, ", \t\r\n");
    p += skip;
    size_t len = strcspn(p, ", \t\r\n");
    if (len == 0) break;
    char item[4096];
    if (len >= sizeof item) return busca_diag_set(diag, BUSCA_ERR_RANGE, "file name too long");
    memcpy(item, p, len);
    item[len] = '\0';
    p += len;
    char **grown = realloc(*list, (*n + 1) * sizeof *grown);
    if (!grown) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    *list = grown;
    grown[*n] = resolve(dir, item);
    if (!grown[*n]) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
    (*n)++;
  }
  return BUSCA_OK;
}

static busca_status check_all(const busca_sumocfg *cfg, const char *origin, busca_diag *diag) {
  char what[512];
  snprintf(what, sizeof what, "%s%snet-file", origin ? origin : "", origin ? ": " : "");
  busca_status st = cfg->net ? check_file(cfg->net, what, diag) : BUSCA_OK;
  snprintf(what, sizeof what, "%s%sroute file", origin ? origin : "", origin ? ": " : "");
  for (size_t i = 0; st == BUSCA_OK && i < cfg->n_routes; ++i)
    st = check_file(cfg->routes[i], what, diag);
  snprintf(what, sizeof what, "%s%sadditional file", origin ? origin : "", origin ? ": " : "");
  for (size_t i = 0; st == BUSCA_OK && i < cfg->n_additional; ++i)
    st = check_file(cfg->additional[i], what, diag);
  return st;
}

busca_status busca_sumocfg_from_files(const char *net, const char *routes,
                                      const char *additional, busca_sumocfg *cfg,
                                      busca_diag *diag) {
  cfg_init(cfg);
  busca_status st = BUSCA_OK;
  if (net && net[0]) {
    cfg->net = dup_str(net);
    if (!cfg->net) st = busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  if (st == BUSCA_OK && routes) st = add_list(NULL, routes, &cfg->routes, &cfg->n_routes, diag);
  if (st == BUSCA_OK && additional)
    st = add_list(NULL, additional, &cfg->additional, &cfg->n_additional, diag);
  if (st == BUSCA_OK) st = check_all(cfg, NULL, diag);
  if (st != BUSCA_OK) busca_sumocfg_free(cfg);
  return st;
}

/* ---- reading a .sumocfg ---------------------------------------------------------- */

typedef busca_xml_errors xml_error;

static void on_xml_error(void *user, busca_xml_error_ptr e) {
  if (user) busca_xml_errors_note(user, e);
}

static const int XML_OPTIONS = XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOERROR |
                               XML_PARSE_NOWARNING | XML_PARSE_NOCDATA | XML_PARSE_COMPACT;

/* A streaming reader on path whose errors go to *xe (NULL: cannot open);
 * its libxml2 calls run between busca_xml_errors_begin and _end. */
static xmlTextReaderPtr open_reader(const char *path, xml_error *xe) {
  busca_xml_errors_clear(xe);
  busca_xml_errors_begin(xe);
  xmlTextReaderPtr r = xmlReaderForFile(path, NULL, XML_OPTIONS);
  if (r) xmlTextReaderSetStructuredErrorHandler(r, on_xml_error, xe);
  else busca_xml_errors_end(xe);
  return r;
}

static void close_reader(xmlTextReaderPtr r, xml_error *xe) {
  xmlFreeTextReader(r);
  busca_xml_errors_end(xe);
}

static busca_status malformed(const char *path, const xml_error *xe, busca_diag *diag) {
  int line = (int)xe->line;
  return busca_diag_set_at(diag, BUSCA_ERR_PARSE, path, line, "%s:%d: malformed XML: %s", path,
                           line, xe->set ? xe->message : "cannot parse");
}

static int is_option(const char *name, const char *long_name, const char *short_name) {
  return !strcmp(name, long_name) || (short_name && !strcmp(name, short_name));
}

static busca_status parse_time(const char *path, int line, const char *name, const char *value,
                               double *out, busca_diag *diag) {
  char *end;
  errno = 0;
  double v = strtod(value, &end);
  while (*end == ' ') end++;
  if (end == value || *end || errno || !isfinite(v))
    return busca_diag_set_at(diag, BUSCA_ERR_PARSE, path, line,
                             "%s:%d: %s '%s': allowed is a number of seconds", path, line, name,
                             value);
  *out = v;
  return BUSCA_OK;
}

/* One option element: name and value (attribute value, or v). */
static busca_status read_option(const char *path, const char *dir, int line, const char *name,
                                const char *value, busca_sumocfg *cfg, busca_diag *diag) {
  busca_status st = BUSCA_OK;
  if (is_option(name, "net-file", "n")) {
    free(cfg->net);
    cfg->net = NULL;
    char **one = NULL;
    size_t k = 0;
    st = add_list(dir, value, &one, &k, diag);
    if (st == BUSCA_OK && k > 0) cfg->net = one[0];
    for (size_t i = 1; i < k; ++i) free(one[i]);
    free(one);
  } else if (is_option(name, "route-files", "r")) {
    st = add_list(dir, value, &cfg->routes, &cfg->n_routes, diag);
  } else if (is_option(name, "additional-files", "a")) {
    st = add_list(dir, value, &cfg->additional, &cfg->n_additional, diag);
  } else if (is_option(name, "begin", "b")) {
    st = parse_time(path, line, name, value, &cfg->begin, diag);
  } else if (is_option(name, "end", "e")) {
    st = parse_time(path, line, name, value, &cfg->end, diag);
  } else if (is_option(name, "step-length", NULL)) {
    st = parse_time(path, line, name, value, &cfg->step_length, diag);
  }
  return st;
}

/* Directory part of path, or NULL for "." (malloc'ed). */
static char *dir_of(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash) return NULL;
  size_t n = (size_t)(slash - path);
  char *d = malloc(n + 2);
  if (!d) return NULL;
  memcpy(d, path, n ? n : 1);
  d[n ? n : 1] = '\0';
  return d;
}

/* Every element under the root <configuration> is an option. */
static busca_status read_config(const char *path, xmlTextReaderPtr r, xml_error *xe,
                                busca_sumocfg *cfg, busca_diag *diag) {
  char *dir = dir_of(path);
  busca_status st = BUSCA_OK;
  int rc;
  while (st == BUSCA_OK && (rc = xmlTextReaderRead(r)) == 1) {
    if (xmlTextReaderNodeType(r) != XML_READER_TYPE_ELEMENT) continue;
    const char *name = (const char *)xmlTextReaderConstLocalName(r);
    if (xmlTextReaderDepth(r) == 0) {
      if (strcmp(name, "configuration") != 0)
        st = busca_diag_set(diag, BUSCA_ERR_PARSE,
                            "%s: not a SUMO configuration (the root element is <%s>, not "
                            "<configuration>)",
                            path, name);
      continue;
    }
    xmlChar *v = xmlTextReaderGetAttribute(r, (const xmlChar *)"value");
    if (!v) v = xmlTextReaderGetAttribute(r, (const xmlChar *)"v");
    if (v)
      st = read_option(path, dir, xmlTextReaderGetParserLineNumber(r), name, (const char *)v,
                       cfg, diag);
    xmlFree(v);
  }
  free(dir);
  if (st == BUSCA_OK && (rc < 0 || xe->set)) st = malformed(path, xe, diag);
  return st;
}

busca_status busca_sumocfg_read(const char *path, busca_sumocfg *cfg, busca_diag *diag) {
  cfg_init(cfg);
  busca_status st = check_file(path, "SUMO configuration", diag);
  if (st != BUSCA_OK) return st;
  xml_error xe;
  xmlTextReaderPtr r = open_reader(path, &xe);
  if (!r) return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s'", path);
  st = read_config(path, r, &xe, cfg, diag);
  close_reader(r, &xe);
  if (st == BUSCA_OK && !cfg->net)
    st = busca_diag_set(diag, BUSCA_ERR_PARSE, "%s: names no net-file", path);
  if (st == BUSCA_OK) st = check_all(cfg, path, diag);
  if (st != BUSCA_OK) busca_sumocfg_free(cfg);
  return st;
}

/* ---- vehicle types ----------------------------------------------------------------- */

void busca_vtype_models_free(busca_vtype_models *m) {
  if (!m) return;
  for (size_t i = 0; i < m->count; ++i) {
    free(m->items[i].id);
    free(m->items[i].model);
  }
  free(m->items);
  memset(m, 0, sizeof *m);
}

const char *busca_vtype_models_find(const busca_vtype_models *m, const char *id) {
  for (size_t i = 0; id && i < m->count; ++i)
    if (!strcmp(m->items[i].id, id)) return m->items[i].model;
  return NULL;
}

static busca_status add_model(busca_vtype_models *m, const char *id, const char *model,
                              busca_diag *diag) {
  busca_vtype_model *grown = realloc(m->items, (m->count + 1) * sizeof *grown);
  if (!grown) return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  m->items = grown;
  grown[m->count].id = dup_str(id);
  grown[m->count].model = dup_str(model);
  if (!grown[m->count].id || !grown[m->count].model) {
    free(grown[m->count].id);
    free(grown[m->count].model);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory");
  }
  m->count++;
  return BUSCA_OK;
}

/* The <vType>s of one file, streamed. */
static busca_status scan_file(const char *path, busca_vtype_models *m, busca_diag *diag) {
  xml_error xe;
  xmlTextReaderPtr r = open_reader(path, &xe);
  if (!r) return busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s'", path);
  busca_status st = BUSCA_OK;
  char id[256] = "", model[64] = "";
  int in_vtype = 0, vtype_depth = -1, rc;
  while (st == BUSCA_OK && (rc = xmlTextReaderRead(r)) == 1) {
    int type = xmlTextReaderNodeType(r), depth = xmlTextReaderDepth(r);
    const char *name = (const char *)xmlTextReaderConstLocalName(r);
    if (type == XML_READER_TYPE_ELEMENT && name && !strcmp(name, "vType")) {
      xmlChar *a = xmlTextReaderGetAttribute(r, (const xmlChar *)"id");
      xmlChar *cf = xmlTextReaderGetAttribute(r, (const xmlChar *)"carFollowModel");
      snprintf(id, sizeof id, "%s", a ? (const char *)a : "");
      snprintf(model, sizeof model, "%s", cf ? (const char *)cf : "Krauss");
      xmlFree(a);
      xmlFree(cf);
      if (xmlTextReaderIsEmptyElement(r)) {
        st = add_model(m, id, model, diag);
      } else {
        in_vtype = 1;
        vtype_depth = depth;
      }
    } else if (in_vtype && type == XML_READER_TYPE_ELEMENT && name &&
               !strncmp(name, "carFollowing-", 13)) {
      snprintf(model, sizeof model, "%s", name + 13);
    } else if (in_vtype && type == XML_READER_TYPE_END_ELEMENT && depth == vtype_depth) {
      in_vtype = 0;
      st = add_model(m, id, model, diag);
    }
  }
  if (st == BUSCA_OK && (rc < 0 || xe.set)) st = malformed(path, &xe, diag);
  close_reader(r, &xe);
  return st;
}

busca_status busca_sumocfg_vtype_models(const busca_sumocfg *cfg, busca_vtype_models *out,
                                        busca_diag *diag) {
  memset(out, 0, sizeof *out);
  busca_status st = BUSCA_OK;
  for (size_t i = 0; st == BUSCA_OK && i < cfg->n_additional; ++i)
    st = scan_file(cfg->additional[i], out, diag);
  for (size_t i = 0; st == BUSCA_OK && i < cfg->n_routes; ++i)
    st = scan_file(cfg->routes[i], out, diag);
  if (st != BUSCA_OK) busca_vtype_models_free(out);
  return st;
}

/* ---- writing ------------------------------------------------------------------------ */

/* <name value="..."/> (a list joined by commas); nothing for n == 0. */
static int put_value(xmlTextWriterPtr w, const char *name, const char *const *items, size_t n) {
  if (n == 0) return 0;
  size_t len = 1;
  for (size_t i = 0; i < n; ++i) len += strlen(items[i]) + 1;
  char *v = malloc(len);
  if (!v) return 1;
  v[0] = '\0';
  for (size_t i = 0; i < n; ++i) {
    if (i) strcat(v, ",");
    strcat(v, items[i]);
  }
  int rc = xmlTextWriterStartElement(w, BAD_CAST name) < 0;
  rc |= xmlTextWriterWriteAttribute(w, BAD_CAST "value", BAD_CAST v) < 0;
  rc |= xmlTextWriterEndElement(w) < 0;
  free(v);
  return rc;
}

static int put_number(xmlTextWriterPtr w, const char *name, double x) {
  if (isnan(x)) return 0;
  char b[BUSCA_CSV_DOUBLE_MAX];
  busca_csv_format_double(x, b);
  const char *one[] = {b};
  return put_value(w, name, one, 1);
}

static int put_section(xmlTextWriterPtr w, const char *name, int open) {
  return (open ? xmlTextWriterStartElement(w, BAD_CAST name) : xmlTextWriterEndElement(w)) < 0;
}

static int write_xml(xmlTextWriterPtr w, const busca_sumocfg_out *cfg) {
  int rc = xmlTextWriterSetIndent(w, 1) < 0;
  rc |= xmlTextWriterStartDocument(w, NULL, "UTF-8", NULL) < 0;
  if (cfg->comment) rc |= xmlTextWriterWriteFormatComment(w, " %s ", cfg->comment) < 0;
  rc |= put_section(w, "configuration", 1) | put_section(w, "input", 1);
  if (cfg->net) rc |= put_value(w, "net-file", &cfg->net, 1);
  rc |= put_value(w, "route-files", cfg->routes, cfg->n_routes);
  rc |= put_value(w, "additional-files", cfg->additional, cfg->n_additional);
  rc |= put_section(w, "input", 0) | put_section(w, "time", 1);
  rc |= put_number(w, "begin", cfg->begin) | put_number(w, "end", cfg->end);
  rc |= put_number(w, "step-length", cfg->step_length) | put_section(w, "time", 0);
  if (!isnan(cfg->time_to_teleport))
    rc |= put_section(w, "processing", 1) |
          put_number(w, "time-to-teleport", cfg->time_to_teleport) |
          put_section(w, "processing", 0);
  if (cfg->seed >= 0)
    rc |= put_section(w, "random_number", 1) | put_number(w, "seed", (double)cfg->seed) |
          put_section(w, "random_number", 0);
  rc |= put_section(w, "configuration", 0);
  rc |= xmlTextWriterEndDocument(w) < 0;
  return rc;
}

busca_status busca_sumocfg_write(const char *path, const busca_sumocfg_out *cfg,
                                 busca_diag *diag) {
  busca_atomic *a = busca_atomic_open(path, diag);
  if (!a) return diag ? diag->status : BUSCA_ERR_IO;
  busca_atomic_set_sync(a, !cfg->scratch);
  xmlOutputBufferPtr out = xmlOutputBufferCreateFile(busca_atomic_file(a), NULL);
  xmlTextWriterPtr w = out ? xmlNewTextWriter(out) : NULL;
  if (!w) {
    if (out) xmlOutputBufferClose(out);
    busca_atomic_abort(a);
    return busca_diag_set(diag, BUSCA_ERR_NOMEM, "cannot write '%s': out of memory", path);
  }
  busca_xml_errors xe;
  busca_xml_errors_clear(&xe);
  busca_xml_errors_begin(&xe);
  int rc = write_xml(w, cfg);
  xmlFreeTextWriter(w); /* flushes into the FILE (not closed: busca_atomic owns it) */
  busca_xml_errors_end(&xe);
  if (rc) {
    busca_atomic_abort(a);
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot write '%s'%s%s", path, xe.set ? ": " : "",
                          xe.set ? xe.message : "");
  }
  return busca_atomic_commit(a, diag);
}
