/* busca_fcd_read.c - streaming FCD reader and analysis (busca_fcd_read.h).
 *
 * Reader invariants: libxml2 reads through read_input() (our FILE or
 * memory), so bytes consumed are known and nothing else opens the file; the
 * reader's structured error handler and, around every libxml2 call,
 * busca_xml_errors (encoding and I/O errors) keep the first error, so
 * libxml2 prints nothing. in_timestep
 * is 1 exactly between a non-empty <timestep> and its end tag. Once an error
 * is returned, `failed` is set and every later call fails.
 *
 * Analysis invariants: a timestep's sums are added to the totals when the
 * next timestep starts or the document ends (finish_timestep); rows of the
 * space-time diagram are cleared when their timestep starts. */
#define _POSIX_C_SOURCE 200809L

#include "busca_fcd_read.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <libxml/xmlerror.h>
#include <libxml/xmlreader.h>

#include "busca_xml_errors.h"

/* Reader ------------------------------------------------------------------ */

typedef struct strbuf {
  char *s;
  size_t cap;
} strbuf;

struct busca_fcd_reader {
  xmlTextReaderPtr xr;
  FILE *fp;
  int own_fp;
  const char *mem;
  size_t mem_size, mem_pos;
  int64_t bytes, size;
  int io_errno;
  char name[256];
  int root_seen, in_timestep, done, failed;
  double time;
  long line, text_line; /* current tag; end of the last text node */
  int64_t timesteps, records;
  busca_fcd_vehicle v;
  strbuf id, type, lane;
  busca_xml_errors err; /* the first libxml2 error, of the reader or global */
};

static busca_status reader_fail(busca_fcd_reader *r, busca_diag *diag, busca_status st,
                                long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Sets diag to "name:line: message" (or "name: message" for line 0). */
static busca_status reader_fail(busca_fcd_reader *r, busca_diag *diag, busca_status st,
                                long line, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  r->failed = 1;
  int dline = line > INT_MAX ? INT_MAX : (int)line;
  if (line > 0)
    return busca_diag_set_at(diag, st, r->name, dline, "%s:%ld: %s", r->name, line, msg);
  return busca_diag_set_at(diag, st, r->name, 0, "%s: %s", r->name, msg);
}

static void on_xml_error(void *user, busca_xml_error_ptr e) {
  busca_fcd_reader *r = user;
  if (r) busca_xml_errors_note(&r->err, e);
}

static int read_input(void *ctx, char *buf, int len) {
  busca_fcd_reader *r = ctx;
  size_t want = len > 0 ? (size_t)len : 0, n;
  if (r->mem) {
    n = r->mem_size - r->mem_pos < want ? r->mem_size - r->mem_pos : want;
    memcpy(buf, r->mem + r->mem_pos, n);
    r->mem_pos += n;
  } else {
    n = fread(buf, 1, want, r->fp);
    if (n < want && ferror(r->fp)) {
      r->io_errno = errno ? errno : EIO;
      return -1;
    }
  }
  r->bytes += (int64_t)n;
  return (int)n;
}

static busca_fcd_reader *reader_new(const char *name, busca_diag *diag) {
  busca_fcd_reader *r = calloc(1, sizeof *r);
  if (!r) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "out of memory reading '%s'", name);
    return NULL;
  }
  snprintf(r->name, sizeof r->name, "%s", name);
  r->size = -1;
  r->time = NAN;
  return r;
}

/* Creates the xmlTextReader over read_input(); frees r on failure. */
static busca_fcd_reader *reader_start(busca_fcd_reader *r, busca_diag *diag) {
  int options = XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOERROR |
                XML_PARSE_NOWARNING | XML_PARSE_NOCDATA | XML_PARSE_COMPACT;
  busca_xml_errors_begin(&r->err);
  r->xr = xmlReaderForIO(read_input, NULL, r, r->name, NULL, options);
  busca_xml_errors_end(&r->err);
  if (!r->xr) {
    busca_diag_set(diag, BUSCA_ERR_NOMEM, "cannot start the XML reader for '%s'", r->name);
    busca_fcd_reader_close(r);
    return NULL;
  }
  xmlTextReaderSetStructuredErrorHandler(r->xr, on_xml_error, r);
  return r;
}

busca_fcd_reader *busca_fcd_reader_open(const char *path, busca_diag *diag) {
  int is_stdin = !strcmp(path, "-");
  busca_fcd_reader *r = reader_new(is_stdin ? "stdin" : path, diag);
  if (!r) return NULL;
  r->fp = is_stdin ? stdin : fopen(path, "rb");
  r->own_fp = !is_stdin;
  if (!r->fp) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    r->own_fp = 0;
    busca_fcd_reader_close(r);
    return NULL;
  }
  struct stat sb;
  if (fstat(fileno(r->fp), &sb) == 0 && S_ISREG(sb.st_mode)) r->size = (int64_t)sb.st_size;
  if (fstat(fileno(r->fp), &sb) == 0 && S_ISDIR(sb.st_mode)) {
    busca_diag_set(diag, BUSCA_ERR_IO, "cannot read '%s': is a directory", path);
    busca_fcd_reader_close(r);
    return NULL;
  }
  if (r->own_fp) setvbuf(r->fp, NULL, _IOFBF, 1 << 18);
  return reader_start(r, diag);
}

busca_fcd_reader *busca_fcd_reader_open_memory(const char *data, size_t size,
                                               const char *name, busca_diag *diag) {
  busca_fcd_reader *r = reader_new(name, diag);
  if (!r) return NULL;
  r->mem = data ? data : "";
  r->mem_size = data ? size : 0;
  r->size = (int64_t)r->mem_size;
  return reader_start(r, diag);
}

void busca_fcd_reader_close(busca_fcd_reader *r) {
  if (!r) return;
  if (r->xr) {
    busca_xml_errors_begin(&r->err);
    xmlFreeTextReader(r->xr);
    busca_xml_errors_end(&r->err);
  }
  if (r->own_fp && r->fp) fclose(r->fp);
  free(r->id.s);
  free(r->type.s);
  free(r->lane.s);
  free(r);
}

static int strbuf_set(strbuf *b, const char *s) {
  size_t n = strlen(s) + 1;
  if (n > b->cap) {
    size_t cap = n < 64 ? 64 : n * 2;
    char *grown = realloc(b->s, cap);
    if (!grown) return -1;
    b->s = grown;
    b->cap = cap;
  }
  memcpy(b->s, s, n);
  return 0;
}

static const double pow10_table[16] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

/* Parses a finite decimal number filling the whole string. Fast path for
 * [-]digits[.digits] with at most 15 digits: m / 10^k with both exact is
 * correctly rounded, the same double strtod gives. */
static int parse_number(const char *s, double *out) {
  const char *p = s;
  int neg = 0, digits = 0, frac = 0;
  uint64_t m = 0;
  if (*p == '-' || *p == '+') neg = *p++ == '-';
  for (; *p >= '0' && *p <= '9'; ++p, ++digits) m = m * 10 + (uint64_t)(*p - '0');
  if (*p == '.')
    for (++p; *p >= '0' && *p <= '9'; ++p, ++digits, ++frac) m = m * 10 + (uint64_t)(*p - '0');
  if (*p == '\0' && digits > 0 && digits <= 15) {
    double v = (double)m / pow10_table[frac];
    *out = neg ? -v : v;
    return 1;
  }
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* Parses a lane id "e<edge>_<index>" (decimal, each <= 10^9). */
static int parse_lane_id(const char *s, int *edge, int *index) {
  long e = 0, k = 0;
  const char *p = s;
  if (*p++ != 'e' || *p < '0' || *p > '9') return 0;
  for (; *p >= '0' && *p <= '9'; ++p)
    if ((e = e * 10 + (*p - '0')) > 1000000000L) return 0;
  if (*p++ != '_' || *p < '0' || *p > '9') return 0;
  for (; *p >= '0' && *p <= '9'; ++p)
    if ((k = k * 10 + (*p - '0')) > 1000000000L) return 0;
  if (*p != '\0') return 0;
  *edge = (int)e;
  *index = (int)k;
  return 1;
}

/* Value of an attribute: its text child when it is a single one (no copy),
 * else a copy in *copy (xmlFree'd by the caller). */
static const char *attr_text(const xmlAttr *a, xmlChar **copy) {
  *copy = NULL;
  const xmlNode *c = a->children;
  if (!c) return "";
  if (c->type == XML_TEXT_NODE && !c->next && c->content) return (const char *)c->content;
  *copy = xmlNodeListGetString(a->doc, a->children, 1);
  return *copy ? (const char *)*copy : "";
}

enum {
  ATTR_ID = 1 << 0,
  ATTR_X = 1 << 1,
  ATTR_Y = 1 << 2,
  ATTR_ANGLE = 1 << 3,
  ATTR_TYPE = 1 << 4,
  ATTR_SPEED = 1 << 5,
  ATTR_POS = 1 << 6,
  ATTR_LANE = 1 << 7,
  ATTR_ALL = (1 << 8) - 1
};

static const char *const attr_names[8] = {"id", "x", "y", "angle", "type", "speed", "pos", "lane"};

/* Index of a vehicle attribute in attr_names, -1 for others; one string
 * compare per attribute (this runs for every attribute of every record). */
static int attr_index(const char *name) {
  int k;
  switch (name[0]) {
  case 'i': k = 0; break;
  case 'x': k = 1; break;
  case 'y': k = 2; break;
  case 'a': k = 3; break;
  case 't': k = 4; break;
  case 's': k = 5; break;
  case 'p': k = 6; break;
  case 'l': k = 7; break;
  default: return -1;
  }
  return strcmp(name + 1, attr_names[k] + 1) ? -1 : k;
}

/* Stores one attribute of a <vehicle>; returns 0 or a failure status. */
static busca_status vehicle_attr(busca_fcd_reader *r, int k, const char *value,
                                 busca_diag *diag) {
  busca_fcd_vehicle *v = &r->v;
  double *num[8] = {NULL, &v->x, &v->y, &v->angle, NULL, &v->speed, &v->pos, NULL};
  strbuf *str[8] = {&r->id, NULL, NULL, NULL, &r->type, NULL, NULL, &r->lane};
  if (num[k]) {
    if (!parse_number(value, num[k]))
      return reader_fail(r, diag, BUSCA_ERR_PARSE, r->line,
                         "<vehicle> attribute %s=\"%.60s\" is not a finite number",
                         attr_names[k], value);
    return BUSCA_OK;
  }
  if (strbuf_set(str[k], value) != 0)
    return reader_fail(r, diag, BUSCA_ERR_NOMEM, r->line, "out of memory");
  return BUSCA_OK;
}

/* personNumber="K": a whole number of passengers, 0 or more. */
static busca_status read_load(busca_fcd_reader *r, const xmlAttr *a, busca_diag *diag) {
  xmlChar *copy;
  const char *text = attr_text(a, &copy);
  char *end = NULL;
  errno = 0;
  long k = strtol(text, &end, 10);
  int ok = end != text && *end == '\0' && errno == 0 && k >= 0 && k <= INT_MAX;
  busca_status st = BUSCA_OK;
  if (ok) r->v.load = (int)k;
  else
    st = reader_fail(r, diag, BUSCA_ERR_PARSE, r->line,
                     "<vehicle> attribute personNumber=\"%.60s\": allowed is a whole number "
                     ">= 0 (passengers on board)",
                     text);
  if (copy) xmlFree(copy);
  return st;
}

static busca_status read_vehicle(busca_fcd_reader *r, const xmlNode *node, busca_diag *diag) {
  unsigned seen = 0;
  busca_status st = BUSCA_OK;
  r->v.load = -1;
  for (const xmlAttr *a = node->properties; a && st == BUSCA_OK; a = a->next) {
    int k = attr_index((const char *)a->name);
    if (k < 0) {
      if (!strcmp((const char *)a->name, "personNumber")) st = read_load(r, a, diag);
      continue;
    }
    xmlChar *copy;
    st = vehicle_attr(r, k, attr_text(a, &copy), diag);
    if (copy) xmlFree(copy);
    seen |= 1u << k;
  }
  if (st != BUSCA_OK) return st;
  if (seen != ATTR_ALL) {
    int k = 0;
    while (seen & (1u << k)) ++k;
    return reader_fail(r, diag, BUSCA_ERR_PARSE, r->line,
                       "<vehicle%s%s%s> has no %s attribute (FCD vehicles need id, x, y, "
                       "angle, type, speed, pos and lane)",
                       seen & ATTR_ID ? " id=\"" : "", seen & ATTR_ID ? r->id.s : "",
                       seen & ATTR_ID ? "\"" : "", attr_names[k]);
  }
  busca_fcd_vehicle *v = &r->v;
  v->id = r->id.s;
  v->type = r->type.s;
  v->lane = r->lane.s;
  v->time = r->time;
  v->line = r->line;
  if (!parse_lane_id(v->lane, &v->edge, &v->lane_index))
    return reader_fail(r, diag, BUSCA_ERR_PARSE, r->line,
                       "vehicle '%.80s' on lane '%.80s': unknown lane id form (a busca ring "
                       "has lanes e<edge>_<index>, e.g. e0_0)",
                       v->id, v->lane);
  r->records++;
  return BUSCA_OK;
}

static busca_status read_timestep(busca_fcd_reader *r, const xmlNode *node, busca_diag *diag) {
  const xmlAttr *a = node->properties;
  while (a && strcmp((const char *)a->name, "time")) a = a->next;
  if (!a)
    return reader_fail(r, diag, BUSCA_ERR_PARSE, r->line, "<timestep> has no time attribute");
  xmlChar *copy;
  const char *text = attr_text(a, &copy);
  double t;
  int ok = parse_number(text, &t);
  if (!ok)
    reader_fail(r, diag, BUSCA_ERR_PARSE, r->line,
                "<timestep> time=\"%.60s\" is not a finite number", text);
  if (copy) xmlFree(copy);
  if (!ok) return BUSCA_ERR_PARSE;
  r->time = t;
  r->timesteps++;
  return BUSCA_OK;
}

/* Line of an element's start tag. libxml2 keeps 16 bits of it in the node
 * (65535 = "or more"; xmlGetLineNo then guesses from a neighbour, which the
 * reader may have freed); text nodes keep the full line where they end, so
 * past 65535 the line is that of the whitespace before the tag: exact when
 * elements are separated by newlines and indentation, as FCD writers do. */
static long element_line(const busca_fcd_reader *r, const xmlNode *node) {
  if (node->line < 65535) return node->line;
  return r->text_line > 65535 ? r->text_line : 65535;
}

/* An element start; sets *event when it is one to report. */
static busca_status on_element(busca_fcd_reader *r, busca_fcd_event *event, busca_diag *diag) {
  const char *name = (const char *)xmlTextReaderConstLocalName(r->xr);
  int depth = xmlTextReaderDepth(r->xr);
  xmlNodePtr node = xmlTextReaderCurrentNode(r->xr);
  if (!name || !node) return reader_fail(r, diag, BUSCA_ERR_NOMEM, 0, "out of memory");
  long line = element_line(r, node);
  if (depth == 0) {
    if (strcmp(name, "fcd-export"))
      return reader_fail(r, diag, BUSCA_ERR_PARSE, line,
                         "root element <%.60s> is not <fcd-export>: not an FCD file", name);
    r->root_seen = 1;
    return BUSCA_OK;
  }
  if (!strcmp(name, "vehicle")) {
    r->line = line;
    if (!r->in_timestep || depth != 2)
      return reader_fail(r, diag, BUSCA_ERR_PARSE, line, "<vehicle> outside a <timestep>");
    *event = BUSCA_FCD_VEHICLE;
    return read_vehicle(r, node, diag);
  }
  if (!strcmp(name, "timestep")) {
    r->line = line;
    if (depth != 1)
      return reader_fail(r, diag, BUSCA_ERR_PARSE, line,
                         "<timestep> inside another element (timesteps cannot nest)");
    r->in_timestep = !xmlTextReaderIsEmptyElement(r->xr);
    *event = BUSCA_FCD_TIMESTEP;
    return read_timestep(r, node, diag);
  }
  return BUSCA_OK; /* <person>, <container>, ...: skipped */
}

static busca_status xml_failure(busca_fcd_reader *r, busca_diag *diag) {
  if (r->io_errno)
    return reader_fail(r, diag, BUSCA_ERR_IO, 0, "read error: %s", strerror(r->io_errno));
  if (r->err.set)
    return reader_fail(r, diag, BUSCA_ERR_PARSE, r->err.line, "malformed XML: %s",
                       r->err.message);
  return reader_fail(r, diag, BUSCA_ERR_PARSE, 0, "malformed XML");
}

static busca_status next_event(busca_fcd_reader *r, busca_fcd_event *event,
                               busca_diag *diag);

busca_status busca_fcd_reader_next(busca_fcd_reader *r, busca_fcd_event *event,
                                   busca_diag *diag) {
  busca_xml_errors_begin(&r->err);
  busca_status st = next_event(r, event, diag);
  busca_xml_errors_end(&r->err);
  return st;
}

/* busca_fcd_reader_next under busca_xml_errors. */
static busca_status next_event(busca_fcd_reader *r, busca_fcd_event *event,
                               busca_diag *diag) {
  *event = BUSCA_FCD_END;
  if (r->failed)
    return busca_diag_set(diag, BUSCA_ERR_STATE, "%s: reader used after an error", r->name);
  while (!r->done) {
    int rc = xmlTextReaderRead(r->xr);
    if (rc < 0 || r->err.set || r->io_errno) return xml_failure(r, diag);
    if (rc == 0) {
      if (!r->root_seen)
        return reader_fail(r, diag, BUSCA_ERR_PARSE, 0, "no <fcd-export> element");
      r->done = 1;
      break;
    }
    int type = xmlTextReaderNodeType(r->xr);
    if (type == XML_READER_TYPE_ELEMENT) {
      busca_status st = on_element(r, event, diag);
      if (st != BUSCA_OK) {
        *event = BUSCA_FCD_END;
        return st;
      }
      if (*event != BUSCA_FCD_END) return BUSCA_OK;
    } else if (type == XML_READER_TYPE_END_ELEMENT && xmlTextReaderDepth(r->xr) == 1) {
      r->in_timestep = 0;
    } else if (type == XML_READER_TYPE_SIGNIFICANT_WHITESPACE ||
               type == XML_READER_TYPE_WHITESPACE || type == XML_READER_TYPE_TEXT) {
      xmlNodePtr text = xmlTextReaderCurrentNode(r->xr);
      if (text && text->line >= 65535) r->text_line = xmlGetLineNo(text);
    }
  }
  return BUSCA_OK;
}

double busca_fcd_reader_time(const busca_fcd_reader *r) { return r->time; }
const busca_fcd_vehicle *busca_fcd_reader_vehicle(const busca_fcd_reader *r) { return &r->v; }
long busca_fcd_reader_line(const busca_fcd_reader *r) { return r->line; }
int64_t busca_fcd_reader_bytes(const busca_fcd_reader *r) { return r->bytes; }
int64_t busca_fcd_reader_size(const busca_fcd_reader *r) { return r->size; }
int64_t busca_fcd_reader_timesteps(const busca_fcd_reader *r) { return r->timesteps; }
int64_t busca_fcd_reader_records(const busca_fcd_reader *r) { return r->records; }
const char *busca_fcd_reader_name(const busca_fcd_reader *r) { return r->name; }

/* Analysis ---------------------------------------------------------------- */

busca_fcd_opts busca_fcd_opts_default(void) {
  busca_fcd_opts o;
  memset(&o, 0, sizeof o);
  o.from_step = 1;
  o.to_step = INT64_MAX;
  o.from_time = -INFINITY;
  o.to_time = INFINITY;
  o.check_geometry = 1;
  return o;
}

/* Tolerance on a vehicle's pos beyond its edge's ends (m): printing rounds
 * to 0.01 m, and SUMO reports pos == length at an edge's end. */
#define POS_TOLERANCE 0.05
/* Guard against a front at 5.5 k m computing as a hair below it (m). */
#define CELL_EPS 1e-6

/* Lane of each vehicle id in one timestep: open addressing on a hash of
 * the id, ids copied into an arena; emptied (not freed) per timestep, so
 * memory follows the vehicles of one timestep, not the file. */
typedef struct idmap {
  uint64_t *hash; /* 0 = empty slot */
  uint32_t *at;   /* offset of the id in arena */
  int8_t *lane;
  size_t cap, count;
  char *arena;
  size_t arena_len, arena_cap;
} idmap;

static uint64_t id_hash(const char *id) {
  uint64_t h = 1469598103934665603ull; /* FNV-1a */
  for (; *id; ++id) h = (h ^ (unsigned char)*id) * 1099511628211ull;
  return h ? h : 1;
}

static void idmap_free(idmap *m) {
  free(m->hash);
  free(m->at);
  free(m->lane);
  free(m->arena);
  memset(m, 0, sizeof *m);
}

static void idmap_clear(idmap *m) {
  if (m->hash) memset(m->hash, 0, m->cap * sizeof *m->hash);
  m->count = 0;
  m->arena_len = 0;
}

/* The slot of id (hash h): its own, or the empty one where it would go. */
static size_t idmap_slot(const idmap *m, uint64_t h, const char *id) {
  size_t k = (size_t)h & (m->cap - 1);
  while (m->hash[k] && (m->hash[k] != h || strcmp(m->arena + m->at[k], id)))
    k = (k + 1) & (m->cap - 1);
  return k;
}

/* Lane of id, or -1 when it is not in the map. */
static int idmap_get(const idmap *m, const char *id) {
  if (!m->count) return -1;
  size_t k = idmap_slot(m, id_hash(id), id);
  return m->hash[k] ? m->lane[k] : -1;
}

/* Sets id's lane; 0 when out of memory. */
static int idmap_put(idmap *m, const char *id, int lane) {
  if (2 * (m->count + 1) > m->cap) {
    idmap old = *m;
    size_t cap = m->cap ? 2 * m->cap : 256;
    m->hash = calloc(cap, sizeof *m->hash);
    m->at = malloc(cap * sizeof *m->at);
    m->lane = malloc(cap);
    if (!m->hash || !m->at || !m->lane) {
      free(m->hash);
      free(m->at);
      free(m->lane);
      *m = old;
      return 0;
    }
    m->cap = cap;
    for (size_t k = 0; k < old.cap; ++k) {
      if (!old.hash[k]) continue;
      size_t j = idmap_slot(m, old.hash[k], old.arena + old.at[k]);
      m->hash[j] = old.hash[k];
      m->at[j] = old.at[k];
      m->lane[j] = old.lane[k];
    }
    free(old.hash);
    free(old.at);
    free(old.lane);
  }
  uint64_t h = id_hash(id);
  size_t k = idmap_slot(m, h, id);
  if (m->hash[k]) {
    m->lane[k] = (int8_t)lane;
    return 1;
  }
  size_t len = strlen(id) + 1;
  if (m->arena_len + len > m->arena_cap) {
    size_t cap = m->arena_cap ? 2 * m->arena_cap : 4096;
    while (cap < m->arena_len + len) cap *= 2;
    char *g = realloc(m->arena, cap);
    if (!g || cap > UINT32_MAX) {
      if (g) m->arena = g;
      return 0;
    }
    m->arena = g;
    m->arena_cap = cap;
  }
  memcpy(m->arena + m->arena_len, id, len);
  m->hash[k] = h;
  m->at[k] = (uint32_t)m->arena_len;
  m->lane[k] = (int8_t)lane;
  m->arena_len += len;
  m->count++;
  return 1;
}

typedef struct analysis {
  busca_fcd_reader *r;
  const busca_net_def *net;
  const busca_fcd_opts *opts;
  busca_diag *diag;
  int edges, lanes, cells;
  double ring, to_cells; /* ring length (m); m/s -> cells/step */
  /* the CA step being gathered: sums over its timesteps (rates in cells/step) */
  int64_t g_step, g_samples;
  double g_lane[BUSCA_MAX_LANES], g_bus, g_car;
  int64_t g_n, g_bus_n, g_car_n, g_load, g_load_n, g_lane_changes;
  busca_obs_acc *acc;
  /* vehicle lanes in the previous timestep and this one: lane changes */
  idmap lanes_prev, lanes_now;
  /* the timestep being read */
  int in_window;
  double prev_time;      /* previous timestep's time (any), NaN before */
  uint8_t *row, *grown_row; /* its space-time rows (caller's, grown), or NULL */
  double ts_lane[BUSCA_MAX_LANES]; /* sums of the timestep, m/s */
  double ts_bus, ts_car;
  int64_t ts_n, ts_bus_n, ts_car_n;
  int64_t ts_load, ts_load_n; /* personNumber of bus records giving it */
  /* totals over the window */
  int64_t timesteps, steps;
  double first_time, last_time, gap;
  int64_t n_records, veh_max, veh_min;
  /* space-time: grown buffer and the caller's */
  uint8_t *grown;
  int64_t grown_rows, grown_cap;
  size_t row_bytes;
  int64_t caller_rows;
} analysis;

static busca_status check_inputs(const busca_net_def *net, const busca_fcd_opts *o,
                                 busca_diag *diag) {
  busca_status st = busca_net_def_check(net, diag);
  if (st != BUSCA_OK) return st;
  if (net->lanes > BUSCA_MAX_LANES)
    return busca_diag_set(diag, BUSCA_ERR_RANGE, "bad lanes %d: allowed are 1..%d", net->lanes,
                          BUSCA_MAX_LANES);
  if (isnan(o->from_time) || isnan(o->to_time) || o->to_time <= o->from_time)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad time window (%g, %g] s: allowed is from < to", o->from_time,
                          o->to_time);
  if (o->from_step < 0 || o->to_step < o->from_step)
    return busca_diag_set(diag, BUSCA_ERR_RANGE,
                          "bad step window %lld..%lld: allowed is 0 <= from <= to",
                          (long long)o->from_step, (long long)o->to_step);
  const busca_spacetime *s = o->spacetime;
  if (s && (s->cells != net->cells || s->lanes != net->lanes))
    return busca_diag_set(diag, BUSCA_ERR_INVALID,
                          "space-time buffer of %d cells x %d lanes for a ring of %d x %d",
                          s->cells, s->lanes, net->cells, net->lanes);
  return BUSCA_OK;
}

/* The CA step of a timestep at time t: the step (1.65 (k-1), 1.65 k] holding it. */
static int64_t step_of(double t) {
  return (int64_t)ceil((t - BUSCA_FCD_TIME_EPS) / BUSCA_STEP_SECONDS);
}

/* The gathered CA step as a record: means over its timesteps; into the
 * accumulator and to opts->on_record. An FCD has no passengers, capacity or
 * headways; lane changes come from following ids. */
static busca_status flush_step(analysis *a) {
  if (a->g_samples == 0) return BUSCA_OK;
  busca_step_record r;
  busca_step_record_clear(&r);
  double k = (double)a->g_samples;
  r.step = a->g_step;
  for (int l = 0; l < BUSCA_MAX_LANES; ++l) r.rate_lane[l] = a->g_lane[l] / k;
  r.rate_bus = a->g_bus / k;
  r.rate_car = a->g_car / k;
  r.vehicles = (double)a->g_n / k;
  r.buses = (double)a->g_bus_n / k;
  r.cars = (double)a->g_car_n / k;
  r.load_sum = a->g_load;
  r.load_count = a->g_load_n;
  r.lane_changes = (int32_t)a->g_lane_changes;
  r.unknown = BUSCA_REC_NO_PASSENGERS | BUSCA_REC_NO_FULL | BUSCA_REC_NO_HEADWAYS;
  busca_obs_acc_add(a->acc, &r);
  a->steps++;
  a->g_samples = 0;
  memset(a->g_lane, 0, sizeof a->g_lane);
  a->g_bus = a->g_car = 0;
  a->g_n = a->g_bus_n = a->g_car_n = a->g_load = a->g_load_n = a->g_lane_changes = 0;
  if (!a->opts->on_record) return BUSCA_OK;
  busca_status st = a->opts->on_record(a->opts->record_user, &r, a->diag);
  if (st != BUSCA_OK) a->r->failed = 1;
  return st;
}

/* Adds the timestep just read to its CA step and the totals. */
static busca_status finish_timestep(analysis *a) {
  if (!a->in_window) return BUSCA_OK;
  a->in_window = 0;
  for (int k = 0; k < BUSCA_MAX_LANES; ++k) a->g_lane[k] += a->ts_lane[k] * a->to_cells;
  a->g_bus += a->ts_bus * a->to_cells;
  a->g_car += a->ts_car * a->to_cells;
  a->g_n += a->ts_n;
  a->g_bus_n += a->ts_bus_n;
  a->g_car_n += a->ts_car_n;
  a->g_load += a->ts_load;
  a->g_load_n += a->ts_load_n;
  a->g_samples++;
  a->n_records += a->ts_n;
  if (a->timesteps == 1 || a->ts_n > a->veh_max) a->veh_max = a->ts_n;
  if (a->timesteps == 1 || a->ts_n < a->veh_min) a->veh_min = a->ts_n;
  return BUSCA_OK;
}

static busca_status fail_line(analysis *a, busca_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static busca_status fail_line(analysis *a, busca_status st, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return reader_fail(a->r, a->diag, st, busca_fcd_reader_line(a->r), "%s", msg);
}

/* Rows for the timestep starting now: the caller's (if it has room) and
 * the grown buffer's (if asked for). */
static busca_status start_rows(analysis *a) {
  a->row = a->grown_row = NULL;
  busca_spacetime *s = a->opts->spacetime;
  int64_t k = a->timesteps - 1;
  if (s && k < s->steps) {
    a->row = s->road + (size_t)k * a->row_bytes;
    memset(a->row, BUSCA_ST_EMPTY, a->row_bytes);
    memset(s->sidewalk + (size_t)k * (size_t)a->cells, BUSCA_ST_EMPTY, (size_t)a->cells);
    if (k + 1 > s->recorded) s->recorded = k + 1;
    a->caller_rows = k + 1;
  }
  if (!a->opts->spacetime_out) return BUSCA_OK;
  int64_t max = a->opts->spacetime_max_bytes;
  if (max > 0 && (a->grown_rows + 1) * (int64_t)a->row_bytes > max)
    return fail_line(a, BUSCA_ERR_RANGE,
                     "the space-time diagram of more than %lld timesteps x %d lanes x %d "
                     "cells exceeds %lld bytes: narrow the time window",
                     (long long)a->grown_rows, a->lanes, a->cells, (long long)max);
  if (a->grown_rows == a->grown_cap) {
    int64_t cap = a->grown_cap ? a->grown_cap * 2 : 256;
    uint8_t *g = realloc(a->grown, (size_t)cap * a->row_bytes);
    if (!g)
      return fail_line(a, BUSCA_ERR_NOMEM,
                       "out of memory for a %lld-timestep space-time diagram",
                       (long long)cap);
    a->grown = g;
    a->grown_cap = cap;
  }
  a->grown_row = a->grown + (size_t)a->grown_rows++ * a->row_bytes;
  memset(a->grown_row, BUSCA_ST_EMPTY, a->row_bytes);
  return BUSCA_OK;
}

/* Checks the spacing of window timesteps: increasing and uniform. */
static busca_status check_spacing(analysis *a, double t) {
  if (a->timesteps == 0) {
    a->first_time = t;
    return BUSCA_OK;
  }
  double g = t - a->last_time;
  if (a->timesteps == 1) {
    a->gap = g;
    return BUSCA_OK;
  }
  double tol = 1e-3 * a->gap + 1e-9 * fabs(t);
  if (fabs(g - a->gap) > tol)
    return fail_line(a, BUSCA_ERR_PARSE,
                     "timestep time %.6g follows %.6g: spacing %.6g s differs from the %.6g s "
                     "of the first ones (non-uniform timesteps; choose a window with "
                     "from/to)",
                     t, a->last_time, g, a->gap);
  return BUSCA_OK;
}

/* A <timestep>: closes the previous one; 1 in *stop past the window. */
static busca_status on_timestep(analysis *a, int *stop) {
  busca_status st = finish_timestep(a);
  if (st != BUSCA_OK) return st;
  idmap swap = a->lanes_prev; /* this timestep's lanes become the previous ones */
  a->lanes_prev = a->lanes_now;
  a->lanes_now = swap;
  idmap_clear(&a->lanes_now);
  double t = busca_fcd_reader_time(a->r);
  if (!isnan(a->prev_time) && !(t > a->prev_time))
    return fail_line(a, BUSCA_ERR_PARSE,
                     "timestep time %.6g after %.6g: times must increase", t, a->prev_time);
  a->prev_time = t;
  int64_t k = step_of(t);
  if (t > a->opts->to_time + BUSCA_FCD_TIME_EPS || k > a->opts->to_step) {
    *stop = 1;
    return BUSCA_OK;
  }
  if (!(t > a->opts->from_time + BUSCA_FCD_TIME_EPS) || k < a->opts->from_step)
    return BUSCA_OK;
  st = check_spacing(a, t);
  if (st != BUSCA_OK) return st;
  if (k != a->g_step) {
    st = flush_step(a);
    if (st != BUSCA_OK) return st;
    a->g_step = k;
  }
  a->in_window = 1;
  a->last_time = t;
  a->timesteps++;
  a->ts_bus = a->ts_car = 0.0;
  memset(a->ts_lane, 0, sizeof a->ts_lane);
  a->ts_n = a->ts_bus_n = a->ts_car_n = 0;
  a->ts_load = a->ts_load_n = 0;
  return start_rows(a);
}

static busca_status on_vehicle(analysis *a) {
  const busca_fcd_vehicle *v = busca_fcd_reader_vehicle(a->r);
  if (v->edge >= a->edges || v->lane_index >= a->lanes)
    return fail_line(a, BUSCA_ERR_RANGE,
                     "vehicle '%.80s' on lane '%.40s': not in the ring of %d edges (e0..e%d) "
                     "and %d lane%s (index 0..%d)",
                     v->id, v->lane, a->edges, a->edges - 1, a->lanes, a->lanes > 1 ? "s" : "",
                     a->lanes - 1);
  double len = busca_net_edge_length(a->net, v->edge);
  if (v->pos < -POS_TOLERANCE || v->pos > len + POS_TOLERANCE)
    return fail_line(a, BUSCA_ERR_RANGE,
                     "vehicle '%.80s' at pos %.2f on lane '%.40s', outside its edge of "
                     "%.2f m: the ring is not %d cells in %d edges (check cells/edges)",
                     v->id, v->pos, v->lane, len, a->cells, a->edges);
  double s = busca_net_ring_pos(a->net, v->edge, v->pos);
  if (a->opts->check_geometry) {
    double x, y;
    busca_net_xy(a->net, s, v->lane_index, &x, &y, NULL);
    double off = hypot(v->x - x, v->y - y);
    if (off > BUSCA_FCD_XY_TOLERANCE)
      return fail_line(a, BUSCA_ERR_RANGE,
                       "vehicle '%.80s' at x,y %.2f,%.2f is %.2f m from lane '%.40s' pos "
                       "%.2f on a ring of %d cells, %d lanes, %d edges (%.2f,%.2f): wrong "
                       "cells/lanes/edges, or other coordinates (skip the geometry check)",
                       v->id, v->x, v->y, off, v->lane, v->pos, a->cells, a->lanes, a->edges,
                       x, y);
  }
  int before = idmap_get(&a->lanes_prev, v->id);
  if (!idmap_put(&a->lanes_now, v->id, v->lane_index))
    return fail_line(a, BUSCA_ERR_NOMEM, "out of memory following vehicle '%.80s'", v->id);
  if (!a->in_window) return BUSCA_OK;
  if (before >= 0 && before != v->lane_index) a->g_lane_changes++;
  int bus = !strcmp(v->type, "bus");
  a->ts_lane[v->lane_index] += v->speed;
  a->ts_n++;
  if (bus) {
    a->ts_bus += v->speed;
    a->ts_bus_n++;
    if (v->load >= 0) {
      a->ts_load += v->load;
      a->ts_load_n++;
    }
  } else {
    a->ts_car += v->speed;
    a->ts_car_n++;
  }
  if (a->row || a->grown_row) {
    long cell = (long)floor((s + CELL_EPS) / a->net->cell_length);
    if (cell >= a->cells) cell -= a->cells;
    if (cell < 0) cell = 0;
    size_t at = (size_t)v->lane_index * (size_t)a->cells + (size_t)cell;
    uint8_t code = bus ? BUSCA_ST_BUS : BUSCA_ST_CAR;
    if (a->row && (bus || a->row[at] == BUSCA_ST_EMPTY)) a->row[at] = code;
    if (a->grown_row && (bus || a->grown_row[at] == BUSCA_ST_EMPTY)) a->grown_row[at] = code;
  }
  return BUSCA_OK;
}

static void fill_result(const analysis *a, busca_fcd_result *out) {
  double T = (double)a->timesteps;
  out->timesteps = a->timesteps;
  out->steps = a->steps;
  out->first_time = a->first_time;
  out->last_time = a->last_time;
  out->dt = a->timesteps > 1 ? (a->last_time - a->first_time) / (T - 1) : NAN;
  out->records = a->n_records;
  out->vehicles_min = a->veh_min;
  out->vehicles_constant = a->veh_max == a->veh_min;
  busca_obs_acc_result(a->acc, &out->obs);
  out->spacetime_rows = a->caller_rows;
  out->bytes = busca_fcd_reader_bytes(a->r);
}

/* Hands the grown rows out as a busca_spacetime. */
static busca_status make_spacetime(analysis *a, const busca_fcd_result *res) {
  int64_t first = res->dt > 0 ? (int64_t)llround(res->first_time / res->dt) : 0;
  busca_spacetime *s =
      busca_spacetime_create(a->cells, a->lanes, first, a->grown_rows, a->diag);
  if (!s) return a->diag ? a->diag->status : BUSCA_ERR_NOMEM;
  memcpy(s->road, a->grown, (size_t)a->grown_rows * a->row_bytes);
  s->recorded = a->grown_rows;
  *a->opts->spacetime_out = s;
  return BUSCA_OK;
}

/* "no timestep in the window ...", naming the window as it was given. */
static busca_status busca_fcd_window_empty(busca_fcd_reader *r, const busca_fcd_opts *o,
                                           busca_diag *diag) {
  char steps[96] = "", times[96] = "";
  if (o->from_step > 1 || o->to_step < INT64_MAX) {
    if (o->to_step < INT64_MAX)
      snprintf(steps, sizeof steps, "steps %lld..%lld", (long long)o->from_step,
               (long long)o->to_step);
    else
      snprintf(steps, sizeof steps, "steps %lld..", (long long)o->from_step);
  }
  if (isfinite(o->from_time) || isfinite(o->to_time))
    snprintf(times, sizeof times, "%s(%g, %g] s", steps[0] ? ", " : "", o->from_time,
             o->to_time);
  return reader_fail(r, diag, BUSCA_ERR_RANGE, 0,
                     "no timestep in the window %s%s (CA step k is the time (1.65 (k-1), "
                     "1.65 k] s; step 0, the initial state, is in none)",
                     steps[0] || times[0] ? steps : "of steps 1..", times);
}

static busca_status read_all(analysis *a) {
  const busca_fcd_opts *o = a->opts;
  busca_fcd_event ev;
  int stop = 0;
  busca_status st;
  do {
    st = busca_fcd_reader_next(a->r, &ev, a->diag);
    if (st == BUSCA_OK && ev == BUSCA_FCD_TIMESTEP) {
      st = on_timestep(a, &stop);
      if (o->progress) o->progress(o->progress_user, a->r->bytes, a->r->size);
    } else if (st == BUSCA_OK && ev == BUSCA_FCD_VEHICLE) {
      st = on_vehicle(a);
    }
  } while (st == BUSCA_OK && ev != BUSCA_FCD_END && !stop);
  if (st == BUSCA_OK) st = finish_timestep(a);
  if (st == BUSCA_OK) st = flush_step(a);
  if (st != BUSCA_OK) return st;
  if (o->progress) o->progress(o->progress_user, a->r->bytes, a->r->size);
  if (a->timesteps == 0) {
    if (busca_fcd_reader_timesteps(a->r) == 0)
      return reader_fail(a->r, a->diag, BUSCA_ERR_RANGE, 0, "no timesteps in the file");
    return busca_fcd_window_empty(a->r, o, a->diag);
  }
  return BUSCA_OK;
}

busca_status busca_fcd_analyse_reader(busca_fcd_reader *r, const busca_net_def *net,
                                      const busca_fcd_opts *opts, busca_fcd_result *out,
                                      busca_diag *diag) {
  busca_fcd_opts defaults = busca_fcd_opts_default();
  if (!opts) opts = &defaults;
  if (opts->spacetime_out) *opts->spacetime_out = NULL;
  busca_status st = check_inputs(net, opts, diag);
  if (st != BUSCA_OK) return st;
  analysis a;
  memset(&a, 0, sizeof a);
  a.r = r;
  a.net = net;
  a.opts = opts;
  a.diag = diag;
  a.edges = busca_net_edge_count(net);
  a.lanes = net->lanes;
  a.cells = net->cells;
  a.ring = busca_net_ring_length(net);
  a.to_cells = BUSCA_STEP_SECONDS / net->cell_length;
  a.prev_time = NAN;
  a.g_step = -1;
  a.row_bytes = (size_t)net->lanes * (size_t)net->cells;
  a.acc = busca_obs_acc_create(net->cells, net->lanes, opts->from_step, opts->to_step, 0, 0,
                               diag);
  if (!a.acc) return diag ? diag->status : BUSCA_ERR_NOMEM;
  st = read_all(&a);
  busca_fcd_result res;
  memset(&res, 0, sizeof res);
  if (st == BUSCA_OK) fill_result(&a, &res);
  if (st == BUSCA_OK && opts->spacetime_out) st = make_spacetime(&a, &res);
  free(a.grown);
  busca_obs_acc_destroy(a.acc);
  idmap_free(&a.lanes_prev);
  idmap_free(&a.lanes_now);
  if (st == BUSCA_OK && out) *out = res;
  return st;
}

busca_status busca_fcd_analyse(const char *path, const busca_net_def *net,
                               const busca_fcd_opts *opts, busca_fcd_result *out,
                               busca_diag *diag) {
  busca_fcd_reader *r = busca_fcd_reader_open(path, diag);
  if (!r) return diag ? diag->status : BUSCA_ERR_IO;
  busca_status st = busca_fcd_analyse_reader(r, net, opts, out, diag);
  busca_fcd_reader_close(r);
  return st;
}
