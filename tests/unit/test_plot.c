/* test_plot.c - the SVG plot writer (busca_plot): output parsed back with
 * libxml2. One ctest entry per case: test_plot <case>. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>

#include "busca_plot.h"

#define CHECK(cond)                                                     \
  do {                                                                  \
    if (!(cond)) {                                                      \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      return 1;                                                         \
    }                                                                   \
  } while (0)

/* Renders to memory. */
static char *render(const busca_plot_def *def, const busca_plot_series *s,
                    size_t count, size_t *len, busca_status *st) {
  char *buf = NULL;
  size_t size = 0;
  FILE *fp = open_memstream(&buf, &size);
  if (!fp) return NULL;
  busca_diag d;
  *st = busca_plot_svg_print(fp, def, s, count, &d);
  fclose(fp);
  *len = size;
  return buf;
}

static xmlDocPtr parse(const char *buf, size_t len) {
  return xmlReadMemory(buf, (int)len, "plot.svg", NULL, XML_PARSE_NONET);
}

/* Number of nodes an XPath expression (svg: namespace) selects. */
static int count_nodes(xmlDocPtr doc, const char *expr) {
  xmlXPathContextPtr ctx = xmlXPathNewContext(doc);
  xmlXPathRegisterNs(ctx, BAD_CAST "svg", BAD_CAST "http://www.w3.org/2000/svg");
  xmlXPathObjectPtr r = xmlXPathEvalExpression(BAD_CAST expr, ctx);
  int n = r && r->nodesetval ? r->nodesetval->nodeNr : -1;
  xmlXPathFreeObject(r);
  xmlXPathFreeContext(ctx);
  return n;
}

/* Text of the first node an expression selects ("" if none). */
static void first_text(xmlDocPtr doc, const char *expr, char *out, size_t size) {
  xmlXPathContextPtr ctx = xmlXPathNewContext(doc);
  xmlXPathRegisterNs(ctx, BAD_CAST "svg", BAD_CAST "http://www.w3.org/2000/svg");
  xmlXPathObjectPtr r = xmlXPathEvalExpression(BAD_CAST expr, ctx);
  out[0] = 0;
  if (r && r->nodesetval && r->nodesetval->nodeNr > 0) {
    xmlChar *t = xmlNodeGetContent(r->nodesetval->nodeTab[0]);
    snprintf(out, size, "%s", (const char *)t);
    xmlFree(t);
  }
  xmlXPathFreeObject(r);
  xmlXPathFreeContext(ctx);
}

/* A fundamental diagram: q vs rho for three alphas, one value missing. */
static int case_fundamental(void) {
  enum { N = 49 };
  double rho[N], q[3][N];
  for (int i = 0; i < N; i++) {
    rho[i] = 0.02 * (i + 1);
    for (int k = 0; k < 3; k++) q[k][i] = fmin(5 * rho[i], 1 - rho[i]) / (k + 1);
  }
  q[1][10] = NAN;
  busca_plot_series s[3] = {
      {"alpha = 10^-3", N, rho, q[0], NULL, 0},
      {"alpha = 10^-2", N, rho, q[1], NULL, 0},
      {"alpha = 10^-1 <&> \"x\"", N, rho, q[2], NULL, 1},
  };
  busca_plot_def def = busca_plot_def_default();
  def.title = "Fundamental diagram, f_B = 1";
  def.x_label = "density rho";
  def.y_label = "flow q";
  size_t len;
  busca_status st;
  char *buf = render(&def, s, 3, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  xmlDocPtr doc = parse(buf, len);
  CHECK(doc != NULL);
  xmlNodePtr root = xmlDocGetRootElement(doc);
  CHECK(root && strcmp((const char *)root->name, "svg") == 0);
  CHECK(count_nodes(doc, "//svg:g[@class='series']") == 3);
  CHECK(count_nodes(doc, "//svg:g[@class='legend-entry']") == 3);
  CHECK(count_nodes(doc, "//svg:g[@class='legend']/svg:text") == 3);
  /* the NaN splits series 1 in two polylines; the others have one */
  CHECK(count_nodes(doc, "//svg:g[@id='series-0']//svg:polyline") == 1);
  CHECK(count_nodes(doc, "//svg:g[@id='series-1']//svg:polyline") == 2);
  CHECK(count_nodes(doc, "//svg:g[@id='series-2']//svg:polyline") == 1);
  CHECK(count_nodes(doc, "//svg:g[@id='series-0']//svg:circle") == N);
  CHECK(count_nodes(doc, "//svg:g[@id='series-1']//svg:rect") == N - 1);
  CHECK(count_nodes(doc, "//svg:g[@id='series-2']//*[@stroke-dasharray]") == 1);
  char text[256];
  first_text(doc, "//svg:g[@class='legend']/svg:text[3]", text, sizeof text);
  CHECK(strcmp(text, "alpha = 10^-1 <&> \"x\"") == 0);
  first_text(doc, "/svg:svg/svg:title", text, sizeof text);
  CHECK(strcmp(text, "Fundamental diagram, f_B = 1") == 0);
  /* x ticks 0, 0.2, ..., 1 on a linear axis */
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[@text-anchor='middle'][.='0.2']") == 1);
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[@text-anchor='middle'][.='1.0']") == 1);
  xmlFreeDoc(doc);
  free(buf);
  return 0;
}

/* Speed vs alpha on a log axis with error bars: decade labels 10^-3..10^-1,
 * one error bar per point with a positive error. */
static int case_log_axis(void) {
  enum { N = 21 };
  double alpha[N], v[2][N], err[N];
  for (int i = 0; i < N; i++) {
    alpha[i] = pow(10.0, -3.0 + 0.1 * i);
    v[0][i] = 4.5 - 4 / (1 + exp(-(i - 10.0)));
    v[1][i] = 4.0 - 3 / (1 + exp(-(i - 6.0)));
    err[i] = i % 5 == 0 ? 0 : 0.05;
  }
  busca_plot_series s[2] = {
      {"rho = 0.1", N, alpha, v[0], err, 0},
      {"rho = 0.4", N, alpha, v[1], NULL, 0},
  };
  busca_plot_def def = busca_plot_def_default();
  def.log_x = 1;
  def.x_label = "alpha";
  def.y_label = "mean speed";
  size_t len;
  busca_status st;
  char *buf = render(&def, s, 2, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  xmlDocPtr doc = parse(buf, len);
  CHECK(doc != NULL);
  CHECK(count_nodes(doc, "//svg:g[@class='series']") == 2);
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[svg:tspan='-3']") == 1);
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[svg:tspan='-2']") == 1);
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[svg:tspan='-1']") == 1);
  CHECK(count_nodes(doc, "//svg:g[@class='tick-labels']/svg:text[svg:tspan='-4']") == 0);
  CHECK(count_nodes(doc, "//svg:g[@id='series-0']/svg:g[@stroke-width='1']/svg:path") == N - 5);
  CHECK(count_nodes(doc, "//svg:g[@id='series-1']/svg:g[@stroke-width='1']") == 0);
  xmlFreeDoc(doc);
  free(buf);

  /* values <= 0 cannot be drawn on a log axis: skipped, line broken */
  alpha[3] = 0;
  buf = render(&def, s, 1, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  doc = parse(buf, len);
  CHECK(doc != NULL);
  CHECK(count_nodes(doc, "//svg:g[@id='series-0']//svg:polyline") == 2);
  CHECK(count_nodes(doc, "//svg:g[@id='series-0']//svg:circle") == N - 1);
  xmlFreeDoc(doc);
  free(buf);
  return 0;
}

/* Degenerate input still gives a valid document; bad definitions fail. */
static int case_edges(void) {
  busca_plot_def def = busca_plot_def_default();
  size_t len;
  busca_status st;
  char *buf = render(&def, NULL, 0, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  xmlDocPtr doc = parse(buf, len);
  CHECK(doc && count_nodes(doc, "//svg:g[@class='series']") == 0);
  xmlFreeDoc(doc);
  free(buf);

  double x[1] = {0.5}, y[1] = {0.25}, nan1[1] = {NAN};
  busca_plot_series one = {"one point", 1, x, y, NULL, 0};
  buf = render(&def, &one, 1, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  doc = parse(buf, len);
  CHECK(doc && count_nodes(doc, "//svg:g[@id='series-0']//svg:circle") == 1);
  xmlFreeDoc(doc);
  free(buf);

  busca_plot_series none = {"all NaN", 1, x, nan1, NULL, 0};
  buf = render(&def, &none, 1, &len, &st);
  CHECK(buf && st == BUSCA_OK);
  doc = parse(buf, len);
  CHECK(doc && count_nodes(doc, "//svg:g[@id='series-0']//svg:polyline") == 0);
  xmlFreeDoc(doc);
  free(buf);

  busca_diag d;
  FILE *null = fopen("/dev/null", "w");
  CHECK(null != NULL);
  busca_plot_series broken = {"broken", 3, NULL, y, NULL, 0};
  CHECK(busca_plot_svg_print(null, &def, &broken, 1, &d) == BUSCA_ERR_INVALID);
  def.width = 10;
  CHECK(busca_plot_svg_print(null, &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  CHECK(strstr(d.message, "plot size") != NULL);
  def = busca_plot_def_default();
  def.x_min = 1;
  def.x_max = 0;
  CHECK(busca_plot_svg_print(null, &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  def = busca_plot_def_default();
  def.log_y = 1;
  def.y_min = 0;
  CHECK(busca_plot_svg_print(null, &def, &one, 1, &d) == BUSCA_ERR_INVALID);
  fclose(null);
  return 0;
}

/* Files appear whole: the path holds a parsable SVG afterwards, no
 * temporary file is left, and a missing directory is an error. */
static int case_file(void) {
  char dir[] = "/tmp/busca-plot-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char path[256];
  snprintf(path, sizeof path, "%s/fd.svg", dir);
  double x[3] = {0.1, 0.2, 0.3}, y[3] = {0.5, 0.8, 0.7};
  busca_plot_series s = {"q", 3, x, y, NULL, 0};
  busca_plot_def def = busca_plot_def_default();
  busca_diag d;
  CHECK(busca_plot_svg_write(path, &def, &s, 1, &d) == BUSCA_OK);
  xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
  CHECK(doc && count_nodes(doc, "//svg:g[@class='series']") == 1);
  xmlFreeDoc(doc);
  DIR *dp = opendir(dir);
  CHECK(dp != NULL);
  int entries = 0;
  struct dirent *e;
  while ((e = readdir(dp)) != NULL)
    if (e->d_name[0] != '.') entries++;
  closedir(dp);
  CHECK(entries == 1);
  char bad[300];
  snprintf(bad, sizeof bad, "%s/no-such-dir/fd.svg", dir);
  CHECK(busca_plot_svg_write(bad, &def, &s, 1, &d) != BUSCA_OK);
  CHECK(d.message[0] != 0);
  unlink(path);
  rmdir(dir);
  return 0;
}

typedef struct test_case {
  const char *name;
  int (*fn)(void);
} test_case;

static const test_case cases[] = {
    {"fundamental", case_fundamental},
    {"log_axis", case_log_axis},
    {"edges", case_edges},
    {"file", case_file},
};

int main(int argc, char **argv) {
  size_t n = sizeof cases / sizeof cases[0];
  if (argc != 2) {
    fprintf(stderr, "usage: test_plot CASE\n");
    return 2;
  }
  int rc = 2;
  for (size_t i = 0; i < n; i++)
    if (strcmp(argv[1], cases[i].name) == 0) rc = cases[i].fn();
  if (rc == 2) fprintf(stderr, "test_plot: no case '%s'\n", argv[1]);
  xmlCleanupParser();
  return rc;
}
