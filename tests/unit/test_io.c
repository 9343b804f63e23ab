/* test_io.c - unit tests of the io module: CSV table and reader, atomic
 * files, state files, scenario XML, space-time PNGs and per-step writers.
 *
 * Usage: test_io CASE (one ctest entry per case), test_io all, or
 * test_io bench (timings of the writers; not a ctest entry). Files are
 * written in the working directory under names starting with the case. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <fcntl.h>
#include <libxml/globals.h>
#include <libxml/xmlerror.h>
#include <math.h>
#include <png.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "busca_atomic.h"
#include "busca_csv.h"
#include "busca_limits.h"
#include "busca_outputs.h"
#include "busca_png.h"
#include "busca_scenario_xml.h"
#include "busca_statefile.h"
#include "../check.h"

#ifndef BUSCA_TEST_DATA
#define BUSCA_TEST_DATA "tests/data"
#endif


/* Helpers ------------------------------------------------------------------ */

static int write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

/* Reads a whole file (malloc'ed, NUL-terminated); NULL if missing. */
static char *slurp(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap + 1);
  size_t n;
  while ((n = fread(buf + len, 1, cap - len, f)) > 0) {
    len += n;
    if (len == cap) {
      cap *= 2;
      buf = realloc(buf, cap + 1);
    }
  }
  fclose(f);
  buf[len] = '\0';
  if (size) *size = len;
  return buf;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Number of files in the working directory whose name starts with prefix. */
static int count_prefixed(const char *prefix) {
  DIR *d = opendir(".");
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)) != NULL)
    if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) ++n;
  if (d) closedir(d);
  return n;
}

static busca_params resolved_params(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  busca_diag_clear(&d);
  busca_params_set(&p, "lanes", "2", &d);
  busca_params_set(&p, "bus_fraction", "0.5", &d);
  busca_params_set(&p, "alpha", "0.01", &d);
  busca_params_resolve(&p, &d);
  return p;
}

static busca_observables sample_observables(void) {
  busca_observables o;
  memset(&o, 0, sizeof o);
  o.vehicles = 200;
  o.buses = 100;
  o.density = 0.2;
  o.flow = 0.1;
  o.flow_lane[0] = 0.05;
  o.flow_lane[1] = 0.15;
  o.flow_lane[2] = NAN;
  o.flow_lane[3] = NAN;
  o.speed = 0.5;
  o.speed_bus = NAN;
  o.speed_car = 1.0 / 3.0;
  o.boarded = 12;
  o.wait_mean = 40;
  o.wait_median = 36.5;
  o.wait_q1 = 20;
  o.wait_q3 = 51.25;
  o.wait_max = -1;
  o.spawned = 15;
  o.still_waiting = 3;
  o.full_buses = 0;
  o.t_cap = -1;
  o.bus_headways = 7;
  o.headway_mean = 101.5;
  o.headway_cv = 0.25;
  o.lane_changes = 42;
  return o;
}

/* Index of column `name` in the reader's current record, or -1. */
static long column_of(char **names, size_t n, const char *name) {
  for (size_t i = 0; i < n; ++i)
    if (strcmp(names[i], name) == 0) return (long)i;
  return -1;
}

static char *dup_str(const char *s) {
  char *c = malloc(strlen(s) + 1);
  strcpy(c, s);
  return c;
}

/* CSV ---------------------------------------------------------------------- */

static size_t count_fields(const char *line) {
  size_t n = 1;
  for (; *line; ++line) n += *line == ',';
  return n;
}

static void test_csv_header(void) {
  char h[4096];
  size_t n = busca_csv_header_format(h, sizeof h);
  CHECK(n == strlen(h));
  const char *start = "model,car_following,step_length,point,trial,cells,lanes,";
  CHECK(strncmp(h, start, strlen(start)) == 0);
  CHECK_HAS(h, ",density_requested,");
  CHECK_HAS(h, ",seed,vehicles,buses,density,flow,flow_lane1,flow_lane2,flow_lane3,"
               "flow_lane4,speed,speed_bus,speed_car,boarded,wait_mean,wait_median,"
               "wait_q1,wait_q3,wait_max,wait_mean_min,wait_median_min,spawned,"
               "still_waiting,full_buses,t_cap,bus_headways,headway_mean,headway_cv,"
               "lane_changes,load_bus,flow_veh_h_lane,speed_ms,speed_bus_ms,speed_car_ms");
  size_t n_params = busca_params_column_count(), n_obs = 0;
  CHECK_HAS(h, ",full_bus,sigma,pickup,transient,");
  busca_obs_table(&n_obs);
  CHECK(n_obs == 32);
  CHECK(count_fields(h) == 5 + n_params + n_obs);
  /* the observable part alone is the header's tail */
  char tail[2048];
  size_t m = busca_csv_obs_header_format(tail, sizeof tail);
  CHECK(m < n && !strcmp(h + n - m, tail) && h[n - m - 1] == ',');
  /* snprintf semantics: a short buffer still reports the full length. */
  char small[10];
  CHECK(busca_csv_header_format(small, sizeof small) == n);
  CHECK_STR(small, "model,car");
}

static void test_csv_roundtrip(void) {
  busca_params p = resolved_params();
  busca_observables o = sample_observables();
  busca_csv_row row = {"ca", "nasch", 1.65, 3, 9, &p, &o};
  busca_diag d;
  busca_diag_clear(&d);
  busca_atomic *a = busca_atomic_open("csv_roundtrip.csv", &d);
  CHECK(a);
  if (!a) return;
  CHECK(busca_csv_write_header(busca_atomic_file(a)) == BUSCA_OK);
  CHECK(busca_csv_write_row(busca_atomic_file(a), &row) == BUSCA_OK);
  busca_csv_row odd = row;
  odd.model = "sumo";
  odd.car_following = "Krauss, \"tuned\"";
  odd.step_length = 1.0;
  CHECK(busca_csv_write_row(busca_atomic_file(a), &odd) == BUSCA_OK);
  CHECK(busca_atomic_commit(a, &d) == BUSCA_OK);

  busca_csv_reader *r = busca_csv_reader_open("csv_roundtrip.csv", &d);
  CHECK(r);
  if (!r) return;
  int eof = 0;
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  size_t nh = busca_csv_reader_field_count(r);
  char **names = malloc(nh * sizeof *names);
  for (size_t i = 0; i < nh; ++i) names[i] = dup_str(busca_csv_reader_field(r, i));
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_field_count(r) == nh);
  CHECK(busca_csv_reader_line(r) == 2);
#define FIELD(name) busca_csv_reader_field(r, (size_t)column_of(names, nh, name))
  CHECK_STR(FIELD("model"), "ca");
  CHECK_STR(FIELD("car_following"), "nasch");
  CHECK_STR(FIELD("step_length"), "1.65");
  CHECK_STR(FIELD("point"), "3");
  CHECK_STR(FIELD("trial"), "9");
  CHECK_STR(FIELD("lanes"), "2");
  CHECK_STR(FIELD("density_requested"), "0.2");
  CHECK_STR(FIELD("alpha"), "0.01");
  CHECK_STR(FIELD("capacity"), "inf");
  CHECK_STR(FIELD("update"), "parallel");
  CHECK_STR(FIELD("density"), "0.2");
  CHECK_STR(FIELD("flow"), "0.1");
  CHECK_STR(FIELD("flow_lane1"), "0.05");
  CHECK_STR(FIELD("flow_lane2"), "0.15");
  CHECK_STR(FIELD("flow_lane3"), "");
  CHECK_STR(FIELD("flow_lane4"), "");
  CHECK_STR(FIELD("speed_bus"), "");
  CHECK_STR(FIELD("speed_car"), "0.3333333333"); /* measured: 10 significant digits */
  CHECK_STR(FIELD("wait_median"), "36.5");
  CHECK_STR(FIELD("wait_max"), "");
  CHECK_STR(FIELD("t_cap"), "");
  CHECK_STR(FIELD("wait_mean_min"), "1.1"); /* 40 * 1.65 / 60 */
  CHECK(strtod(FIELD("wait_median_min"), NULL) == 36.5 * 1.65 / 60);
  CHECK_STR(FIELD("lane_changes"), "42");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_field_count(r) == nh);
  CHECK_STR(FIELD("model"), "sumo");
  CHECK_STR(FIELD("car_following"), "Krauss, \"tuned\"");
  CHECK_STR(FIELD("step_length"), "1");
#undef FIELD
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && eof);
  for (size_t i = 0; i < nh; ++i) free(names[i]);
  free(names);
  busca_csv_reader_close(r);
  /* Present values: t_cap and wait_max written when they exist. */
  o.t_cap = 1234;
  o.wait_max = 0;
  char line[4096];
  busca_csv_row_format(&row, line, sizeof line);
  CHECK_HAS(line, ",51.25,0,1.1,"); /* wait_q3, wait_max, wait_mean_min */
  CHECK_HAS(line, ",1234,7,");      /* t_cap, bus_headways */
}

static void test_csv_double(void) {
  char b[BUSCA_CSV_DOUBLE_MAX];
  struct {
    double x;
    const char *s;
  } cases[] = {{0.1, "0.1"},
               {1.0 / 3.0, "0.3333333333333333"},
               {0.1 + 0.2, "0.30000000000000004"},
               {1e-5, "1e-05"},
               {100, "100"},
               {1.65, "1.65"},
               {2.0 / 3.0, "0.6666666666666666"},
               {1e21, "1e+21"},
               {-0.0, "-0"},
               {5e-324, "4.94065645841247e-324"},
               {1.7976931348623157e308, "1.7976931348623157e+308"},
               {INFINITY, "inf"},
               {-INFINITY, "-inf"},
               {NAN, "nan"}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    size_t n = busca_csv_format_double(cases[i].x, b);
    CHECK_STR(b, cases[i].s);
    CHECK(n == strlen(cases[i].s));
  }
  /* Random bit patterns: exact round trip, and no shorter %.Ng would do. */
  uint64_t s = 0x9e3779b97f4a7c15u;
  for (int i = 0; i < 20000; ++i) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    double x;
    memcpy(&x, &s, sizeof x);
    if (!isfinite(x)) continue;
    busca_csv_format_double(x, b);
    CHECK(strtod(b, NULL) == x);
    char shorter[64];
    snprintf(shorter, sizeof shorter, "%.14g", x);
    if (strtod(shorter, NULL) == x) {
      snprintf(shorter, sizeof shorter, "%.15g", x);
      CHECK_STR(b, shorter);
    }
  }
}

static void test_csv_reader(void) {
  const char *text =
      "a,b,c\r\n"
      "1,\"x,y\",\"say \"\"hi\"\"\"\r\n"
      "\r\n"
      "2,\"two\nlines\",\r\n"
      ",,\n"
      "3,last,no newline";
  busca_diag d;
  busca_diag_clear(&d);
  busca_csv_reader *r = busca_csv_reader_open_memory(text, strlen(text), "mem.csv", &d);
  int eof = 0;
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_field_count(r) == 3);
  CHECK_STR(busca_csv_reader_field(r, 2), "c");
  CHECK(busca_csv_reader_offset(r) == 7);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_line(r) == 2);
  CHECK_STR(busca_csv_reader_field(r, 1), "x,y");
  CHECK_STR(busca_csv_reader_field(r, 2), "say \"hi\"");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_line(r) == 4);
  CHECK_STR(busca_csv_reader_field(r, 1), "two\nlines");
  CHECK_STR(busca_csv_reader_field(r, 2), "");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_line(r) == 6);
  CHECK(busca_csv_reader_field_count(r) == 3);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_line(r) == 7);
  CHECK_STR(busca_csv_reader_field(r, 2), "no newline");
  CHECK(!busca_csv_reader_terminated(r));
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && eof);
  busca_csv_reader_close(r);

  const char *bad1 = "a,b\n1,2\n3,\"open\n4,5\n";
  r = busca_csv_reader_open_memory(bad1, strlen(bad1), "bad1.csv", &d);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_ERR_PARSE);
  CHECK(d.line == 3);
  CHECK_HAS(d.message, "bad1.csv:3: quoted field not closed");
  busca_csv_reader_close(r);

  const char *bad2 = "a,b\n\"x\"y,2\n";
  r = busca_csv_reader_open_memory(bad2, strlen(bad2), "bad2.csv", &d);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "bad2.csv:2: unexpected 'y' after a closing quote");
  busca_csv_reader_close(r);

  CHECK(busca_csv_reader_open("csv_reader_missing.csv", &d) == NULL);
  CHECK(d.status == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "csv_reader_missing.csv");
}

static void test_csv_scan(void) {
  char header[4096];
  busca_csv_header_format(header, sizeof header);
  size_t cols = count_fields(header);
  char row[8192] = "ca";
  for (size_t i = 1; i < cols; ++i) strcat(row, ",1");
  char *text = malloc(4 * sizeof row + sizeof header);
  sprintf(text, "%s\n%s\n%s\n%s\nca,nasch,1.6", header, row, row, row);
  write_file("csv_scan.csv", text);
  int64_t rows = -1, offset = -1;
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) == BUSCA_OK);
  CHECK(rows == 3);
  CHECK(offset == (int64_t)(strlen(header) + 3 * strlen(row) + 4));

  sprintf(text, "%s\r\n%s\r\n%s\r\n\n", header, row, row);
  write_file("csv_scan.csv", text);
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) == BUSCA_OK);
  CHECK(rows == 2);
  CHECK(offset == (int64_t)(strlen(header) + 2 * strlen(row) + 6));

  write_file("csv_scan.csv", "");
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) == BUSCA_OK);
  CHECK(rows == 0 && offset == 0);
  write_file("csv_scan.csv", "model,car_follo");
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) == BUSCA_OK);
  CHECK(rows == 0 && offset == 0);

  sprintf(text, "model,car_following,step_length,point,trial,cells,lanes,speed\n%s\n", row);
  write_file("csv_scan.csv", text);
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) ==
        BUSCA_ERR_PARSE);
  CHECK(d.line == 1);
  CHECK_HAS(d.message, "csv_scan.csv:1: header differs from the current one at column 8: "
                       "'speed' in the file, 'vmax' expected");

  sprintf(text, "%s\n%s\nca,1,2\n%s\n", header, row, row);
  write_file("csv_scan.csv", text);
  CHECK(busca_csv_scan_complete_rows("csv_scan.csv", header, &rows, &offset, &d) ==
        BUSCA_ERR_PARSE);
  CHECK(d.line == 3);
  CHECK_HAS(d.message, "csv_scan.csv:3: 3 fields, the header has");

  CHECK(busca_csv_scan_complete_rows("csv_scan_missing.csv", header, &rows, &offset, &d) ==
        BUSCA_ERR_IO);
  free(text);
}

/* Atomic files -------------------------------------------------------------- */

/* Text fields: quoted only when needed, quotes doubled; the reader gets
 * the text back. */
static void test_csv_text(void) {
  const char *texts[] = {"plain", "a,b", "say \"hi\"", "two\nlines", "cr\rhere", ""};
  char buf[256];
  FILE *fp = fmemopen(buf, sizeof buf, "w");
  CHECK(fp != NULL);
  if (!fp) return;
  for (size_t k = 0; k < sizeof texts / sizeof texts[0]; ++k) {
    if (k) fputc(',', fp);
    busca_csv_put_text(fp, texts[k]);
  }
  fputc('\n', fp);
  fclose(fp);
  CHECK_STR(buf, "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\"cr\rhere\",\n");
  busca_diag diag;
  busca_csv_reader *r = busca_csv_reader_open_memory(buf, strlen(buf), "text.csv", &diag);
  int eof = 1;
  CHECK(r && busca_csv_reader_next(r, &eof, &diag) == BUSCA_OK && !eof);
  if (r && !eof) {
    CHECK_EQ(busca_csv_reader_field_count(r), 6);
    for (size_t k = 0; k < 6 && k < busca_csv_reader_field_count(r); ++k)
      CHECK_STR(busca_csv_reader_field(r, k), texts[k]);
  }
  busca_csv_reader_close(r);
}

static void test_atomic_commit(void) {
  remove("atomic_commit.txt");
  busca_diag d;
  busca_diag_clear(&d);
  busca_atomic *a = busca_atomic_open("atomic_commit.txt", &d);
  CHECK(a);
  if (!a) return;
  fputs("hello\n", busca_atomic_file(a));
  CHECK(!exists("atomic_commit.txt"));
  CHECK(count_prefixed("atomic_commit.txt.tmp.") == 1);
  CHECK(busca_atomic_commit(a, &d) == BUSCA_OK);
  char *s = slurp("atomic_commit.txt", NULL);
  CHECK_STR(s, "hello\n");
  free(s);
  CHECK(count_prefixed("atomic_commit.txt.tmp.") == 0);
  /* Replacing keeps the old file's mode. */
  chmod("atomic_commit.txt", 0640);
  a = busca_atomic_open("atomic_commit.txt", &d);
  fputs("again\n", busca_atomic_file(a));
  CHECK(busca_atomic_commit(a, &d) == BUSCA_OK);
  s = slurp("atomic_commit.txt", NULL);
  CHECK_STR(s, "again\n");
  free(s);
  struct stat st;
  CHECK(stat("atomic_commit.txt", &st) == 0 && (st.st_mode & 0777) == 0640);
  CHECK(count_prefixed("atomic_commit.txt.tmp.") == 0);
}

static void test_atomic_abort(void) {
  remove("atomic_abort.txt");
  busca_diag d;
  busca_diag_clear(&d);
  busca_atomic *a = busca_atomic_open("atomic_abort.txt", &d);
  CHECK(a);
  if (!a) return;
  fputs("partial", busca_atomic_file(a));
  busca_atomic_abort(a);
  CHECK(!exists("atomic_abort.txt"));
  CHECK(count_prefixed("atomic_abort.txt.tmp.") == 0);
  /* An existing destination survives an abort untouched. */
  write_file("atomic_abort.txt", "old\n");
  a = busca_atomic_open("atomic_abort.txt", &d);
  fputs("new", busca_atomic_file(a));
  busca_atomic_abort(a);
  char *s = slurp("atomic_abort.txt", NULL);
  CHECK_STR(s, "old\n");
  free(s);
  CHECK(count_prefixed("atomic_abort.txt.tmp.") == 0);
  busca_atomic_abort(NULL);
  /* Failures name the path. */
  CHECK(busca_atomic_open("atomic_no_such_dir/x.csv", &d) == NULL);
  CHECK(d.status == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "atomic_no_such_dir/x.csv");
  /* "-" is stdout (its own stream over descriptor 1): commit only flushes. */
  a = busca_atomic_open("-", &d);
  CHECK(a && busca_atomic_file(a) != NULL);
  CHECK(busca_atomic_commit(a, &d) == BUSCA_OK);
}

/* libxml2 messages ------------------------------------------------------------ */

typedef struct encoding_job {
  const char *data, *want;
  int ok;
} encoding_job;

/* Parses a broken-encoding scenario many times; ok when every message is
 * this job's own. */
static void *parse_broken(void *user) {
  encoding_job *j = user;
  j->ok = 1;
  for (int i = 0; i < 200; ++i) {
    busca_scenario sc;
    busca_diag d;
    busca_diag_clear(&d);
    if (busca_scenario_parse(j->data, strlen(j->data), "enc.xml", &sc, &d) != BUSCA_ERR_PARSE ||
        !strstr(d.message, j->want) || strchr(d.message, '\n'))
      j->ok = 0;
    busca_scenario_free(&sc);
  }
  return NULL;
}

static int marker_calls;
static void marker_handler(void *ctx, const char *msg, ...) {
  (void)ctx;
  (void)msg;
  marker_calls++;
}

/* Broken encodings give one diagnostic and nothing on stderr, in two
 * threads at once; the caller's own libxml2 handler is put back. */
static void test_scenario_encoding(void) {
  const char *iso =
      "<?xml version=\"1.0\" encoding=\"ISO-2022-JP\"?>\n<busca-scenario seed=\"1\">"
      "<!-- \x1b$B\xff\xfe\x80 --></busca-scenario>\n";
  const char *euc = "<?xml version=\"1.0\" encoding=\"EUC-JP\"?>\n<busca-scenario seed=\"1\">"
                    "<!-- \x8f\xff\xff --></busca-scenario>\n";
  fflush(stderr);
  int saved = dup(STDERR_FILENO);
  int fd = open("scenario_encoding.err", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  CHECK(saved >= 0 && fd >= 0 && dup2(fd, STDERR_FILENO) == STDERR_FILENO);
  close(fd);
  int marker = 0;
  xmlSetGenericErrorFunc(&marker, marker_handler);
  encoding_job jobs[2] = {{iso, "bytes 0xFF 0xFE 0x80", 0}, {euc, "bytes 0x8F 0xFF 0xFF", 0}};
  pthread_t t[2];
  for (int k = 0; k < 2; ++k) CHECK(pthread_create(&t[k], NULL, parse_broken, &jobs[k]) == 0);
  for (int k = 0; k < 2; ++k) pthread_join(t[k], NULL);
  parse_broken(&jobs[0]); /* and on this thread */
  int restored = xmlGenericErrorContext == (void *)&marker && marker_calls == 0;
  xmlSetGenericErrorFunc(NULL, NULL);
  fflush(stderr);
  dup2(saved, STDERR_FILENO);
  close(saved);
  CHECK(jobs[0].ok && jobs[1].ok);
  CHECK(restored);
  size_t n = 0;
  char *err = slurp("scenario_encoding.err", &n);
  CHECK_EQ(n, 0);
  if (n) fprintf(stderr, "stderr: %s\n", err);
  free(err);
}

/* State files --------------------------------------------------------------- */

static void test_state_valid(void) {
  busca_state s;
  busca_diag d;
  busca_diag_clear(&d);
  busca_status st = busca_statefile_read(BUSCA_TEST_DATA "/io/state_valid.csv", &s, &d);
  CHECK(st == BUSCA_OK);
  if (st != BUSCA_OK) {
    fprintf(stderr, "%s\n", d.message);
    return;
  }
  CHECK(s.count == 5);
  CHECK_HAS(s.source, "state_valid.csv");
  busca_item_kind kinds[5] = {BUSCA_ITEM_BUS, BUSCA_ITEM_CAR, BUSCA_ITEM_PASSENGER,
                              BUSCA_ITEM_PASSENGER, BUSCA_ITEM_CAR};
  int lanes[5] = {0, 1, 0, 0, 0}, cells[5] = {0, 17, 42, 7, 30}, speeds[5] = {5, 3, 0, 0, 0};
  int lines[5] = {2, 3, 5, 6, 7};
  for (size_t i = 0; i < 5 && i < s.count; ++i) {
    CHECK(s.items[i].kind == kinds[i]);
    CHECK(s.items[i].lane == lanes[i]);
    CHECK(s.items[i].cell == cells[i]);
    CHECK(s.items[i].speed == speeds[i]);
    CHECK(s.items[i].line == lines[i]);
  }
  busca_state_free(&s);
  CHECK(s.count == 0 && s.items == NULL && s.source == NULL);
  /* Header only: an empty state. */
  CHECK(busca_statefile_parse("kind,lane,cell,speed\n", 21, "h.csv", &s, &d) == BUSCA_OK);
  CHECK(s.count == 0);
  busca_state_free(&s);
}

static void test_state_malformed(void) {
  struct {
    const char *text;
    int line;
    const char *message;
  } cases[] = {
      {"kind,lane,cell,speed\ncar,1,0,5\ntruck,1,3,0\n", 3,
       "bad.csv:3: unknown kind 'truck': allowed are car, bus, passenger"},
      {"kind,lane,cell,speed\ncar,1,x3,5\n", 2, "bad.csv:2: cell 'x3' is not an integer"},
      {"kind,lane,cell,speed\ncar,1,2.5,5\n", 2, "bad.csv:2: cell '2.5' is not an integer"},
      {"kind,lane,cell,speed\ncar,1,3,5\n\nbus,1,-4,0\n", 4,
       "bad.csv:4: negative cell -4: allowed is an integer >= 0"},
      {"kind,lane,cell,speed\ncar,1,3\n", 2, "bad.csv:2: 3 fields, missing speed"},
      {"kind,lane,cell,speed\ncar,1,3,,\n", 2, "bad.csv:2: 5 fields: allowed is 4"},
      {"kind,lane,cell,speed\ncar,1,3,\n", 2, "bad.csv:2: missing speed"},
      {"kind,lane,cell,velocity\ncar,1,3,1\n", 1,
       "bad.csv:1: bad header: allowed is exactly kind,lane,cell,speed"},
      {"kind,lane,cell\ncar,1,3\n", 1, "bad.csv:1: bad header"},
      {"", 1, "bad.csv:1: empty file"},
      {"kind,lane,cell,speed\ncar,0,3,1\n", 2, "bad.csv:2: lane 0: lanes are numbered from 1"},
      {"kind,lane,cell,speed\npassenger,one,3,\n", 2, "bad.csv:2: lane 'one' is not an integer"},
      {"kind,lane,cell,speed\npassenger,,,\n", 2, "bad.csv:2: missing cell"},
      {"kind,lane,cell,speed\n,1,3,1\n", 2, "bad.csv:2: missing kind"},
      {"kind,lane,cell,speed\ncar,1,99999999999,1\n", 2, "bad.csv:2: cell '99999999999' is too large"},
      {"kind,lane,cell,speed\ncar,1,3,\"1\n", 2, "bad.csv:2: quoted field not closed"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    busca_state s;
    busca_diag d;
    busca_diag_clear(&d);
    busca_status st = busca_statefile_parse(cases[i].text, strlen(cases[i].text), "bad.csv",
                                            &s, &d);
    CHECK(st == BUSCA_ERR_PARSE);
    CHECK(d.line == cases[i].line);
    CHECK_STR(d.file, "bad.csv");
    CHECK_HAS(d.message, cases[i].message);
    CHECK(s.count == 0 && s.items == NULL);
  }
  busca_state s;
  busca_diag d;
  CHECK(busca_statefile_read("state_missing.csv", &s, &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "state_missing.csv");
}

static void test_state_apply(void) {
  const char *text = "kind,lane,cell,speed\nbus,1,0,5\ncar,2,4,1\nbus,2,9,0\n";
  write_file("state_apply.csv", text);
  busca_state s;
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_statefile_read("state_apply.csv", &s, &d) == BUSCA_OK);
  busca_road_def def = busca_road_def_default();
  def.cells = 20;
  def.lanes = 2;
  def.bus_fraction = 0.5;
  busca_road *road = busca_road_create(&def, &d);
  CHECK(road);
  if (!road) return;
  CHECK(busca_state_apply(&s, road, &d) != BUSCA_OK);
  CHECK(d.line == 4);
  CHECK_HAS(d.message, "state_apply.csv:4:");
  busca_road_destroy(road);
  busca_state_free(&s);
}

/* Scenario XML ------------------------------------------------------------------ */

static busca_status parse_text(const char *xml, busca_scenario *sc, busca_diag *d) {
  busca_diag_clear(d);
  return busca_scenario_parse(xml, strlen(xml), "sc.xml", sc, d);
}

static void test_scenario_values(void) {
  busca_scenario sc;
  busca_diag d;
  busca_diag_clear(&d);
  busca_status st = busca_scenario_read(BUSCA_TEST_DATA "/io/scenario_fd.xml", &sc, &d);
  CHECK(st == BUSCA_OK);
  if (st != BUSCA_OK) {
    fprintf(stderr, "%s\n", d.message);
    return;
  }
  CHECK_STR(sc.name, "fd-single-lane");
  CHECK(sc.base.seed == 7 && sc.base.trials == 50);
  CHECK(sc.base.road.cells == 500 && sc.base.transient == 3000);
  CHECK(sc.n_axes == 3);
  CHECK_STR(sc.axes[0].key, "bus_fraction");
  CHECK(sc.axes[0].n_values == 2);
  CHECK_STR(sc.axes[0].values[0], "0");
  CHECK_STR(sc.axes[0].values[1], "1");
  CHECK_STR(sc.axes[1].key, "density");
  CHECK(sc.axes[1].n_values == 49);
  CHECK(sc.axes[1].line == 7);
  for (size_t i = 0; i < sc.axes[1].n_values; ++i) {
    char want[16];
    snprintf(want, sizeof want, "%g", 0.02 * (double)(i + 1));
    CHECK_STR(sc.axes[1].values[i], want);
  }
  CHECK_STR(sc.axes[1].values[2], "0.06");
  CHECK_STR(sc.axes[1].values[48], "0.98");
  CHECK_STR(sc.axes[2].key, "alpha");
  CHECK(sc.axes[2].n_values == 21);
  CHECK_STR(sc.axes[2].values[0], "0.001");
  CHECK_STR(sc.axes[2].values[1], "0.00125892541179");
  CHECK_STR(sc.axes[2].values[10], "0.01");
  CHECK_STR(sc.axes[2].values[20], "0.1");
  CHECK(busca_scenario_points(&sc) == 2 * 49 * 21);
  CHECK(sc.has_sumo && sc.n_sumo == 3);
  CHECK_STR(sc.sumo[0].name, "car_following");
  CHECK_STR(sc.sumo[0].value, "IDM");
  CHECK_STR(busca_scenario_sumo_get(&sc, "step_length"), "0.825");
  CHECK(busca_scenario_sumo_get(&sc, "tau") == NULL);
  busca_scenario_free(&sc);
  CHECK(sc.n_axes == 0 && sc.axes == NULL);
}

static void test_scenario_range(void) {
  busca_scenario sc;
  busca_diag d;
  const char *xml =
      "<busca-scenario>\n"
      "  <sweep key='p_slow' from='0.1' to='0.5' step='0.1'/>\n"
      "  <sweep key='p_lane' from='1' to='0' step='-0.25'/>\n"
      "  <sweep key='cells' from='100' to='1000' step='100'/>\n"
      "  <sweep key='density' from='0.3' to='0.9' step='0.3'/>\n"
      "  <sweep key='dwell' values='1, 2 ,3'/>\n"
      "  <sweep key='update' values='parallel sequential'/>\n"
      "  <sweep key='vmax' from='5' to='5' step='1'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(xml, &sc, &d) == BUSCA_OK);
  CHECK(sc.n_axes == 7);
  if (sc.n_axes != 7) {
    fprintf(stderr, "%s\n", d.message);
    return;
  }
  const char *p_slow[] = {"0.1", "0.2", "0.3", "0.4", "0.5"};
  CHECK(sc.axes[0].n_values == 5);
  for (size_t i = 0; i < 5; ++i) CHECK_STR(sc.axes[0].values[i], p_slow[i]);
  const char *p_lane[] = {"1", "0.75", "0.5", "0.25", "0"};
  CHECK(sc.axes[1].n_values == 5);
  for (size_t i = 0; i < 5; ++i) CHECK_STR(sc.axes[1].values[i], p_lane[i]);
  CHECK(sc.axes[2].n_values == 10);
  CHECK_STR(sc.axes[2].values[0], "100");
  CHECK_STR(sc.axes[2].values[9], "1000");
  CHECK(sc.axes[3].n_values == 3); /* 0.3 0.6 0.9 */
  CHECK_STR(sc.axes[3].values[2], "0.9");
  CHECK(sc.axes[4].n_values == 3);
  CHECK_STR(sc.axes[4].values[1], "2");
  CHECK(sc.axes[5].n_values == 2);
  CHECK_STR(sc.axes[5].values[1], "sequential");
  CHECK(sc.axes[6].n_values == 1);
  CHECK(busca_scenario_points(&sc) == 5 * 5 * 10 * 3 * 3 * 2 * 1);
  busca_scenario_free(&sc);

  const char *logs =
      "<busca-scenario>\n"
      "  <sweep key='arrivals' log10-from='0' log10-to='2' count='3'/>\n"
      "  <sweep key='alpha' log10-from='-2' log10-to='-2' count='1'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(logs, &sc, &d) == BUSCA_OK);
  CHECK(sc.n_axes == 2 && sc.axes[0].n_values == 3 && sc.axes[1].n_values == 1);
  if (sc.n_axes == 2) {
    CHECK_STR(sc.axes[0].values[0], "1");
    CHECK_STR(sc.axes[0].values[1], "10");
    CHECK_STR(sc.axes[0].values[2], "100");
    CHECK_STR(sc.axes[1].values[0], "0.01");
  }
  busca_scenario_free(&sc);

  /* a step that does not land on 'to' is refused, naming the values */
  const char *off =
      "<busca-scenario>\n"
      "  <sweep key='density' from='0.1' to='0.5' step='0.15'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(off, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(strstr(d.message, "sc.xml:2:") && strstr(d.message, "does not land on 0.5") &&
        strstr(d.message, "0.1, 0.25, 0.4") && strstr(d.message, "to=\"0.4\""));
  busca_scenario_free(&sc);
  /* a long grid is shortened in the message */
  const char *off_long =
      "<busca-scenario>\n"
      "  <sweep key='density' from='0.01' to='0.995' step='0.01'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(off_long, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(strstr(d.message, "0.01, 0.02, 0.03, ..., 0.99"));
  busca_scenario_free(&sc);

  /* numbers as 10^E and A/B, in values and in range attributes */
  const char *forms =
      "<busca-scenario>\n"
      "  <param key='alpha' value='10^-1.6'/>\n"
      "  <sweep key='bus_fraction' values='1/4 1/2'/>\n"
      "  <sweep key='density' from='1/10' to='3/10' step='1/10'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(forms, &sc, &d) == BUSCA_OK);
  CHECK(sc.base.road.alpha == pow(10.0, -1.6));
  CHECK(sc.n_axes == 2 && sc.axes[1].n_values == 3);
  if (sc.n_axes == 2 && sc.axes[1].n_values == 3) {
    CHECK_STR(sc.axes[0].values[0], "1/4");
    CHECK_STR(sc.axes[1].values[2], "0.3");
  }
  busca_scenario_free(&sc);

  struct {
    const char *xml;
    int line;
    const char *message;
  } bad[] = {
      {"<busca-scenario>\n<sweep key='p_slow' from='0.5' to='0.1' step='0.1'/>\n"
       "</busca-scenario>",
       2, "sc.xml:2: bad step '0.1' for sweep 'p_slow' from 0.5 to 0.1"},
      {"<busca-scenario>\n<sweep key='p_slow' from='0' to='1' step='0'/>\n</busca-scenario>", 2,
       "bad step '0'"},
      {"<busca-scenario>\n<sweep key='p_slow' from='0' to='1'/>\n</busca-scenario>", 2,
       "sc.xml:2: sweep 'p_slow': allowed is exactly one of"},
      {"<busca-scenario>\n<sweep key='p_slow' values='0.1' from='0' to='1' step='1'/>\n"
       "</busca-scenario>",
       2, "allowed is exactly one of"},
      {"<busca-scenario>\n<sweep key='p_slow' from='zero' to='1' step='0.5'/>\n"
       "</busca-scenario>",
       2, "sc.xml:2: bad value 'zero' for from: allowed is a finite number"},
      {"<busca-scenario>\n<sweep key='alpha' log10-from='-3' log10-to='-1' count='2.5'/>\n"
       "</busca-scenario>",
       2, "bad count '2.5' for sweep 'alpha'"},
      {"<busca-scenario>\n<sweep key='p_slow' values=' '/>\n</busca-scenario>", 2,
       "sweep 'p_slow' has no values"},
      {"<busca-scenario>\n<sweep key='p_slow' values='0'/>\n\n<sweep key='p_slow' values='1'/>"
       "\n</busca-scenario>",
       4, "sc.xml:4: sweep key 'p_slow' already swept at line 2"},
      {"<busca-scenario>\n<sweep key='cells' from='100' to='150' step='0.5'/>\n"
       "</busca-scenario>",
       2, "sc.xml:2: bad value '100.5' for cells"},
      {"<busca-scenario>\n<sweep key='p_slow' from='0' to='1' step='1e-9'/>\n"
       "</busca-scenario>",
       2, "more than 1000000 values"},
      {"<busca-scenario>\n<sweep key='p_slow' value='0.1'/>\n</busca-scenario>", 2,
       "unknown attribute 'value' of <sweep>"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    CHECK(parse_text(bad[i].xml, &sc, &d) != BUSCA_OK);
    CHECK(d.line == bad[i].line);
    CHECK_HAS(d.message, bad[i].message);
    CHECK(sc.n_axes == 0);
  }
}

static void test_scenario_bad_key(void) {
  busca_scenario sc;
  busca_diag d;
  const char *xml =
      "<busca-scenario name='x'>\n"
      "  <param key='cells' value='100'/>\n"
      "  <param key='cellz' value='100'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(xml, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(d.line == 3);
  CHECK_STR(d.file, "sc.xml");
  CHECK_HAS(d.message, "sc.xml:3: unknown parameter key 'cellz': allowed are model, step_length, cells, lanes,");
  CHECK_HAS(d.message, "seed");
  const char *flag = "<busca-scenario>\n<param key='--cells' value='100'/>\n</busca-scenario>";
  CHECK(parse_text(flag, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "unknown parameter key '--cells'");
  const char *sweep = "<busca-scenario>\n\n<sweep key='rho' values='0.1'/>\n</busca-scenario>";
  CHECK(parse_text(sweep, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(d.line == 3);
  CHECK_HAS(d.message, "unknown parameter key 'rho'");
  const char *root = "<busca-scenario speed='3'>\n</busca-scenario>";
  CHECK(parse_text(root, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "sc.xml:1: unknown parameter key 'speed'");
  const char *twice =
      "<busca-scenario seed='3'>\n<param key='seed' value='4'/>\n</busca-scenario>";
  CHECK(parse_text(twice, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(d.line == 2);
  CHECK_HAS(d.message, "parameter 'seed' is set twice");
  const char *elem = "<busca-scenario>\n<parameter key='seed' value='4'/>\n</busca-scenario>";
  CHECK(parse_text(elem, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "sc.xml:2: unknown element <parameter>: allowed are <param>, <sweep>");
  const char *attr = "<busca-scenario>\n<param key='seed' val='4'/>\n</busca-scenario>";
  CHECK(parse_text(attr, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "unknown attribute 'val' of <param>");
  const char *text = "<busca-scenario>\n<param key='seed' value='4'/>oops\n</busca-scenario>";
  CHECK(parse_text(text, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "unexpected text");
  const char *rootname = "<scenario>\n</scenario>";
  CHECK(parse_text(rootname, &sc, &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "sc.xml:1: root element <scenario>: allowed is <busca-scenario>");
  const char *sumo2 = "<busca-scenario>\n<sumo sigma='1'/>\n<sumo sigma='0'/>\n</busca-scenario>";
  CHECK(parse_text(sumo2, &sc, &d) == BUSCA_ERR_INVALID);
  CHECK(d.line == 3);
  CHECK_HAS(d.message, "second <sumo> element");
}

static void test_scenario_bad_value(void) {
  busca_scenario sc;
  busca_diag d;
  const char *xml =
      "<busca-scenario>\n"
      "  <param key='cells' value='100'/>\n"
      "  <param key='density' value='1.5'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(xml, &sc, &d) == BUSCA_ERR_RANGE);
  CHECK(d.line == 3);
  CHECK_HAS(d.message, "sc.xml:3: bad value '1.5' for density: allowed is a number in (0, 1]");
  const char *sweep = "<busca-scenario>\n<sweep key='p_slow' values='0.1 2'/>\n</busca-scenario>";
  CHECK(parse_text(sweep, &sc, &d) != BUSCA_OK);
  CHECK(d.line == 2);
  CHECK_HAS(d.message, "sc.xml:2: bad value '2' for p_slow");
  const char *root = "<busca-scenario seed='-1'/>";
  CHECK(parse_text(root, &sc, &d) != BUSCA_OK);
  CHECK_HAS(d.message, "sc.xml:1: bad value '-1' for seed");
  const char *upd = "<busca-scenario>\n<param key='update' value='random'/>\n</busca-scenario>";
  CHECK(parse_text(upd, &sc, &d) != BUSCA_OK);
  CHECK_HAS(d.message, "'random'");
  CHECK_HAS(d.message, "parallel or sequential");
}

static void test_scenario_malformed(void) {
  busca_scenario sc;
  busca_diag d;
  fflush(stderr);
  int saved = dup(2);
  int fd = open("scenario_malformed.stderr", O_CREAT | O_TRUNC | O_WRONLY, 0644);
  dup2(fd, 2);
  close(fd);
  const char *xml =
      "<busca-scenario>\n"
      "  <param key='cells' value='100'/>\n"
      "  <sweep key='p_slow' values='0 1'>\n"
      "  <param key='lanes' value='2'/>\n"
      "</busca-scenario>\n";
  busca_status st = parse_text(xml, &sc, &d);
  const char *amp = "<busca-scenario>\n<param key='a' value='x & y'/>\n</busca-scenario>\n";
  busca_diag d2;
  busca_status st2 = parse_text(amp, &sc, &d2);
  busca_diag d3;
  busca_status st3 = parse_text("", &sc, &d3);
  busca_diag d4;
  busca_status st4 = busca_scenario_read("scenario_missing.xml", &sc, &d4);
  const char *net = "<!DOCTYPE x SYSTEM 'http://localhost:1/x.dtd'>\n<busca-scenario/>\n";
  busca_diag d5;
  busca_status st5 = parse_text(net, &sc, &d5);
  busca_scenario_free(&sc);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  CHECK(st == BUSCA_ERR_PARSE);
  CHECK(d.line == 5);
  CHECK_HAS(d.message, "sc.xml:5: malformed XML:");
  CHECK_HAS(d.message, "mismatch");
  CHECK(st2 == BUSCA_ERR_PARSE && d2.line == 2);
  CHECK_HAS(d2.message, "sc.xml:2: malformed XML");
  CHECK(st3 == BUSCA_ERR_PARSE);
  CHECK_HAS(d3.message, "sc.xml:");
  CHECK(st4 == BUSCA_ERR_IO);
  CHECK_HAS(d4.message, "scenario_missing.xml");
  CHECK(st5 == BUSCA_OK); /* the external DTD is not fetched */
  size_t n = 0;
  char *err = slurp("scenario_malformed.stderr", &n);
  CHECK(n == 0); /* libxml2 printed nothing */
  if (n) fprintf(stderr, "stderr had: %s\n", err);
  free(err);
}

static void test_scenario_point(void) {
  busca_scenario sc;
  busca_diag d;
  const char *xml =
      "<busca-scenario seed='5'>\n"
      "  <param key='lanes' value='2'/>\n"
      "  <param key='p_slow' value='0.3'/>\n"
      "  <sweep key='bus_fraction' values='0 0.5'/>\n"
      "  <sweep key='density' values='0.1 0.2 0.3'/>\n"
      "  <sweep key='p_slow' values='0 0.1'/>\n"
      "</busca-scenario>\n";
  CHECK(parse_text(xml, &sc, &d) == BUSCA_OK);
  size_t n = busca_scenario_points(&sc);
  CHECK(n == 12);
  double fb[2] = {0, 0.5}, rho[3] = {0.1, 0.2, 0.3}, ps[2] = {0, 0.1};
  for (size_t k = 0; k < n; ++k) {
    busca_params p;
    CHECK(busca_scenario_point_params(&sc, k, &p, &d) == BUSCA_OK);
    size_t idx[3];
    busca_scenario_point_indices(&sc, k, idx);
    CHECK(idx[0] == k / 6 && idx[1] == (k / 2) % 3 && idx[2] == k % 2);
    CHECK(p.road.bus_fraction == fb[k / 6]);
    CHECK(p.road.density == rho[(k / 2) % 3]);
    CHECK(p.road.p_slow == ps[k % 2]);
    CHECK(p.road.lanes == 2 && p.seed == 5);
    CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  }
  busca_params p;
  CHECK(busca_scenario_point_params(&sc, 12, &p, &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "grid point 12");
  busca_scenario_free(&sc);

  CHECK(parse_text("<busca-scenario name='one'><param key='cells' value='64'/>"
                   "</busca-scenario>",
                   &sc, &d) == BUSCA_OK);
  CHECK(busca_scenario_points(&sc) == 1);
  CHECK(busca_scenario_point_params(&sc, 0, &p, &d) == BUSCA_OK);
  CHECK(p.road.cells == 64 && !sc.has_sumo);
  busca_scenario_free(&sc);
}

/* PNG ------------------------------------------------------------------------- */

/* Reads a PNG as RGB with libpng's simplified API; NULL on failure. */
static unsigned char *read_rgb(const char *path, unsigned *w, unsigned *h) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path)) return NULL;
  img.format = PNG_FORMAT_RGB;
  unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, NULL, buf, 0, NULL)) {
    free(buf);
    return NULL;
  }
  *w = img.width;
  *h = img.height;
  return buf;
}

static uint32_t be32(const unsigned char *p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int pixel_is(const unsigned char *rgb, unsigned w, unsigned x, unsigned y,
                    unsigned r, unsigned g, unsigned b) {
  const unsigned char *p = rgb + 3 * (y * w + x);
  return p[0] == r && p[1] == g && p[2] == b;
}

static void test_png_write(void) {
  busca_diag d;
  busca_diag_clear(&d);
  busca_spacetime *st = busca_spacetime_create(10, 2, 0, 6, &d);
  CHECK(st);
  if (!st) return;
  st->recorded = 5; /* row 5 unrecorded: not drawn */
  uint8_t *road = st->road, *side = st->sidewalk;
  road[0 * 20 + 0 * 10 + 3] = BUSCA_ST_BUS;      /* row 0, lane 1, cell 3 */
  road[0 * 20 + 1 * 10 + 7] = BUSCA_ST_CAR;      /* row 0, lane 2, cell 7 */
  side[0 * 10 + 5] = BUSCA_ST_PASSENGER;         /* passenger beside an empty cell */
  side[0 * 10 + 3] = BUSCA_ST_PASSENGER;         /* hidden by the bus */
  road[4 * 20 + 0 * 10 + 9] = BUSCA_ST_CAR;      /* row 4, lane 1, cell 9 */
  CHECK(busca_png_write_spacetime("png_write.png", st, NULL, &d) == BUSCA_OK);
  size_t n = 0;
  char *bytes = slurp("png_write.png", &n);
  const unsigned char *u = (const unsigned char *)bytes;
  CHECK(bytes && n > 33);
  if (bytes && n > 33) {
    CHECK(memcmp(u, "\x89PNG\r\n\x1a\n", 8) == 0);
    CHECK(memcmp(u + 12, "IHDR", 4) == 0);
    CHECK(be32(u + 16) == 24); /* 2 lanes x 10 cells + gap 4 */
    CHECK(be32(u + 20) == 5);  /* recorded rows */
    CHECK(u[24] == 8 && u[25] == 3); /* 8-bit palette */
  }
  free(bytes);
  unsigned w = 0, h = 0;
  unsigned char *rgb = read_rgb("png_write.png", &w, &h);
  CHECK(rgb && w == 24 && h == 5);
  if (rgb && w == 24 && h == 5) {
    CHECK(pixel_is(rgb, w, 3, 0, 255, 0, 0));        /* bus red */
    CHECK(pixel_is(rgb, w, 14 + 7, 0, 0, 0, 0));     /* car black, lane 2 panel */
    CHECK(pixel_is(rgb, w, 5, 0, 0, 0, 255));        /* passenger blue */
    CHECK(pixel_is(rgb, w, 0, 0, 255, 255, 255));    /* empty white */
    CHECK(pixel_is(rgb, w, 11, 0, 200, 200, 200));   /* gap */
    CHECK(pixel_is(rgb, w, 9, 4, 0, 0, 0));          /* time flows down */
  }
  free(rgb);
  /* Without the overlay the passenger is not drawn. */
  busca_png_opts o = busca_png_opts_default();
  o.passengers = 0;
  o.gap = 0;
  CHECK(busca_png_write_spacetime("png_write2.png", st, &o, &d) == BUSCA_OK);
  rgb = read_rgb("png_write2.png", &w, &h);
  CHECK(rgb && w == 20 && h == 5);
  if (rgb && w == 20) CHECK(pixel_is(rgb, w, 5, 0, 255, 255, 255));
  free(rgb);
  CHECK(count_prefixed("png_write.png.tmp.") == 0);
  busca_spacetime_destroy(st);
}

/* Exact at any size: no pooling, one pixel per cell and step (5000 cells x
 * 2 lanes is wider than the old 4000-pixel cap); a full bus is magenta. */
static void test_png_exact(void) {
  busca_diag d;
  busca_diag_clear(&d);
  busca_spacetime *st = busca_spacetime_create(5000, 2, 0, 30, &d);
  CHECK(st);
  if (!st) return;
  st->recorded = 30;
  size_t row = 2 * 5000;
  st->road[1 * row + 0] = BUSCA_ST_CAR;
  st->road[1 * row + 1] = BUSCA_ST_BUS;
  st->road[1 * row + 2] = BUSCA_ST_FULL_BUS;
  st->sidewalk[1 * 5000 + 3] = BUSCA_ST_PASSENGER;
  st->road[29 * row + 5000 + 4999] = BUSCA_ST_CAR; /* last pixel, lane 2 */
  CHECK(busca_png_write_spacetime("png_exact.png", st, NULL, &d) == BUSCA_OK);
  unsigned uw = 0, uh = 0;
  unsigned char *rgb = read_rgb("png_exact.png", &uw, &uh);
  CHECK(rgb && uw == 2 * 5000 + 4 && uh == 30);
  if (rgb && uw == 2 * 5000 + 4 && uh == 30) {
    CHECK(pixel_is(rgb, uw, 0, 1, 0, 0, 0));
    CHECK(pixel_is(rgb, uw, 1, 1, 255, 0, 0));
    CHECK(pixel_is(rgb, uw, 2, 1, 197, 27, 138));
    CHECK(pixel_is(rgb, uw, 3, 1, 0, 0, 255));
    CHECK(pixel_is(rgb, uw, 4, 1, 255, 255, 255));
    CHECK(pixel_is(rgb, uw, 0, 0, 255, 255, 255));
    CHECK(pixel_is(rgb, uw, uw - 1, uh - 1, 0, 0, 0));
  }
  free(rgb);
  busca_spacetime_destroy(st);
  /* Nothing recorded: an error and no file. */
  st = busca_spacetime_create(10, 1, 0, 3, &d);
  CHECK(busca_png_write_spacetime("png_empty.png", st, NULL, &d) == BUSCA_ERR_INVALID);
  CHECK(!exists("png_empty.png"));
  busca_spacetime_destroy(st);
}

/* Writers ---------------------------------------------------------------------- */

/* A deterministic 2-lane road: p_slow 0, no passengers. */
static busca_road *tiny_road(void) {
  busca_road_def def = busca_road_def_default();
  def.cells = 20;
  def.lanes = 2;
  def.p_slow = 0;
  def.alpha = 0;
  def.bus_fraction = 0.5;
  busca_diag d;
  busca_diag_clear(&d);
  busca_road *road = busca_road_create(&def, &d);
  if (!road) return NULL;
  busca_road_seed(road, 1, 0);
  busca_road_add_vehicle(road, BUSCA_BUS, 0, 0, 0, &d);
  busca_road_add_vehicle(road, BUSCA_CAR, 1, 5, 2, &d);
  busca_road_add_vehicle(road, BUSCA_CAR, 0, 10, 1, &d);
  return road;
}

/* The rows the writer must produce for the road's current step, built with
 * snprintf from busca_road_vehicles (an independent formatter). */
static void expected_rows(const busca_road *road, char *buf, size_t size) {
  busca_vehicles v = busca_road_vehicles(road);
  size_t len = 0;
  for (int32_t id = 0; id < v.n; ++id)
    for (int32_t i = 0; i < v.n; ++i)
      if (v.id[i] == id)
        len += (size_t)snprintf(buf + len, size - len, "%lld,%d,%s,%d,%d,%d\n",
                                (long long)busca_road_time(road), id,
                                v.kind[i] == BUSCA_BUS ? "bus" : "car", v.lane[i] + 1,
                                v.cell[i], v.speed[i]);
}

static void test_trajectory_writer(void) {
  busca_road *road = tiny_road();
  CHECK(road);
  if (!road) return;
  busca_diag d;
  busca_diag_clear(&d);
  remove("traj_all.csv");
  busca_trajectory_writer *all = busca_trajectory_writer_open("traj_all.csv", 0, -1, &d);
  busca_trajectory_writer *win = busca_trajectory_writer_open("traj_win.csv", 2, 3, &d);
  CHECK(all && win);
  if (!all || !win) return;
  busca_run_hooks ha = busca_trajectory_writer_hooks(all);
  busca_run_hooks hw = busca_trajectory_writer_hooks(win);
  char want_all[8192] = "step,id,kind,lane,cell,speed\n";
  char want_win[8192] = "step,id,kind,lane,cell,speed\n";
  char rows[1024];
  for (int t = 0; t <= 5; ++t) {
    if (t > 0) busca_road_step(road);
    CHECK(ha.on_step(ha.user, road, &d) == BUSCA_OK);
    CHECK(hw.on_step(hw.user, road, &d) == BUSCA_OK);
    expected_rows(road, rows, sizeof rows);
    strcat(want_all, rows);
    if (t >= 2 && t <= 3) strcat(want_win, rows);
  }
  CHECK(busca_trajectory_writer_rows(all) == 18);
  CHECK(busca_trajectory_writer_rows(win) == 6);
  CHECK(!exists("traj_all.csv")); /* nothing under the final name before finish */
  CHECK(busca_trajectory_writer_finish(all, &d) == BUSCA_OK);
  CHECK(busca_trajectory_writer_finish(win, &d) == BUSCA_OK);
  char *got = slurp("traj_all.csv", NULL);
  CHECK_STR(got, want_all);
  /* Step 0 is the initial state, lanes from 1, rows in id order. */
  CHECK_HAS(got, "\n0,0,bus,1,0,0\n0,1,car,2,5,2\n0,2,car,1,10,1\n");
  free(got);
  got = slurp("traj_win.csv", NULL);
  CHECK_STR(got, want_win);
  free(got);
  /* Abort leaves nothing. */
  remove("traj_abort.csv");
  busca_trajectory_writer *ab = busca_trajectory_writer_open("traj_abort.csv", 0, -1, &d);
  busca_run_hooks hb = busca_trajectory_writer_hooks(ab);
  hb.on_step(hb.user, road, &d);
  busca_trajectory_writer_abort(ab);
  CHECK(!exists("traj_abort.csv"));
  CHECK(count_prefixed("traj_") == 2);
  busca_road_destroy(road);
}

/* Index of column `name` in the current record of r, or -1. */
static int field_index(const busca_csv_reader *r, const char *name) {
  for (size_t i = 0; i < busca_csv_reader_field_count(r); ++i)
    if (!strcmp(busca_csv_reader_field(r, i), name)) return (int)i;
  return -1;
}

static void test_timeseries_writer(void) {
  busca_road *road = tiny_road();
  CHECK(road);
  if (!road) return;
  busca_diag d;
  busca_diag_clear(&d);
  busca_timeseries_writer *w =
      busca_timeseries_writer_open("timeseries.csv", busca_road_def_of(road), 0, -1, &d);
  CHECK(w);
  if (!w) return;
  busca_run_hooks h = busca_timeseries_writer_hooks(w);
  CHECK(h.on_step(h.user, road, &d) == BUSCA_OK); /* step 0: no row */
  busca_step_stats want[5];
  for (int t = 1; t <= 4; ++t) {
    busca_road_step(road);
    CHECK(h.on_step(h.user, road, &d) == BUSCA_OK);
    want[t] = *busca_road_last_step(road);
  }
  CHECK(busca_timeseries_writer_finish(w, &d) == BUSCA_OK);
  size_t size = 0;
  char *got = slurp("timeseries.csv", &size);
  /* header: model,step,time and the result table's observables */
  char obs[2048], header[2100];
  busca_csv_obs_header_format(obs, sizeof obs);
  snprintf(header, sizeof header, "model,step,time,%s\n", obs);
  CHECK(!strncmp(got, header, strlen(header)));
  busca_csv_reader *r = busca_csv_reader_open_memory(got, size, "timeseries.csv", &d);
  int eof = 0;
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  int c_step = field_index(r, "step"), c_flow = field_index(r, "flow"),
      c_speed = field_index(r, "speed"), c_wait = field_index(r, "still_waiting"),
      c_full = field_index(r, "full_buses"), c_board = field_index(r, "boarded"),
      c_spawn = field_index(r, "spawned"), c_time = field_index(r, "time");
  CHECK(c_step == 1 && c_time == 2 && c_flow > 0 && c_wait > 0 && c_spawn > 0);
  for (int t = 1; t <= 4; ++t) {
    CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
    if (eof) break;
    const busca_step_stats *s = &want[t];
    int64_t moved = s->moved[0] + s->moved[1];
    char fl[32], sp[32], tm[32];
    busca_csv_format_measured((double)moved / 40.0, fl);
    busca_csv_format_measured((double)moved / 3.0, sp);
    busca_csv_format_measured(t * 165 / 100.0, tm);
    CHECK_STR(busca_csv_reader_field(r, 0), "ca");
    CHECK(atoi(busca_csv_reader_field(r, (size_t)c_step)) == t);
    CHECK_STR(busca_csv_reader_field(r, (size_t)c_time), tm);
    CHECK_STR(busca_csv_reader_field(r, (size_t)c_flow), fl);
    CHECK_STR(busca_csv_reader_field(r, (size_t)c_speed), sp);
    CHECK(atoi(busca_csv_reader_field(r, (size_t)c_wait)) == s->waiting);
    CHECK(atoi(busca_csv_reader_field(r, (size_t)c_full)) == s->full_buses);
    CHECK(atoi(busca_csv_reader_field(r, (size_t)c_board)) == s->boarded);
    CHECK(atoi(busca_csv_reader_field(r, (size_t)c_spawn)) == s->spawned);
  }
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && eof);
  busca_csv_reader_close(r);
  free(got);
  busca_road_destroy(road);
}

typedef struct counting_hook {
  int calls;
  busca_status result;
} counting_hook;

static busca_status count_step(void *user, const busca_road *road, busca_diag *diag) {
  (void)road;
  counting_hook *c = user;
  c->calls++;
  if (c->result != BUSCA_OK) return busca_diag_set(diag, c->result, "hook failed");
  return BUSCA_OK;
}

static void test_hook_list(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  busca_diag_clear(&d);
  busca_params_set(&p, "cells", "100", &d);
  busca_params_set(&p, "transient", "10", &d);
  busca_params_set(&p, "steps", "20", &d);
  busca_params_set(&p, "alpha", "0.1", &d);
  CHECK(busca_params_resolve(&p, &d) == BUSCA_OK);
  int64_t total = p.transient + p.steps;
  busca_spacetime *st = busca_spacetime_create(100, 1, 0, total + 1, &d);
  busca_trajectory_writer *tw = busca_trajectory_writer_open("hook_traj.csv", 0, -1, &d);
  busca_timeseries_writer *ts = busca_timeseries_writer_open("hook_ts.csv", &p.road, 0, -1, &d);
  counting_hook c = {0, BUSCA_OK};
  busca_run_hooks hc = {&c, count_step};
  busca_hook_list list;
  busca_hook_list_init(&list);
  CHECK(busca_hook_list_add(&list, busca_spacetime_hooks(st), &d) == BUSCA_OK);
  CHECK(busca_hook_list_add(&list, busca_trajectory_writer_hooks(tw), &d) == BUSCA_OK);
  CHECK(busca_hook_list_add(&list, busca_timeseries_writer_hooks(ts), &d) == BUSCA_OK);
  CHECK(busca_hook_list_add(&list, hc, &d) == BUSCA_OK);
  busca_run_hooks none = {NULL, NULL};
  CHECK(busca_hook_list_add(&list, none, &d) == BUSCA_OK);
  CHECK(list.count == 4);
  busca_run_hooks all = busca_hook_list_hooks(&list);
  busca_observables o;
  CHECK(busca_run_realisation(&p, 0, NULL, &all, 1, &o, &d) == BUSCA_OK);
  CHECK(c.calls == total + 1);
  CHECK(st->recorded == total + 1);
  CHECK(busca_trajectory_writer_rows(tw) == o.vehicles * (total + 1));
  CHECK(busca_trajectory_writer_finish(tw, &d) == BUSCA_OK);
  CHECK(busca_timeseries_writer_finish(ts, &d) == BUSCA_OK);
  size_t n = 0;
  char *text = slurp("hook_traj.csv", &n);
  size_t lines = 0;
  for (size_t i = 0; i < n; ++i) lines += text[i] == '\n';
  CHECK(lines == (size_t)(o.vehicles * (total + 1) + 1));
  free(text);
  text = slurp("hook_ts.csv", &n);
  lines = 0;
  for (size_t i = 0; i < n; ++i) lines += text[i] == '\n';
  CHECK(lines == (size_t)(total + 1));
  free(text);
  CHECK(busca_png_write_spacetime("hook_st.png", st, NULL, &d) == BUSCA_OK);
  busca_spacetime_destroy(st);

  /* A failing hook stops the list and the run. */
  counting_hook first = {0, BUSCA_OK}, bad = {0, BUSCA_ERR_IO}, after = {0, BUSCA_OK};
  busca_hook_list_init(&list);
  busca_run_hooks h1 = {&first, count_step}, h2 = {&bad, count_step}, h3 = {&after, count_step};
  busca_hook_list_add(&list, h1, &d);
  busca_hook_list_add(&list, h2, &d);
  busca_hook_list_add(&list, h3, &d);
  all = busca_hook_list_hooks(&list);
  CHECK(busca_run_realisation(&p, 0, NULL, &all, 0, &o, &d) == BUSCA_ERR_IO);
  CHECK(first.calls == 1 && bad.calls == 1 && after.calls == 0);
  for (int i = 0; i < BUSCA_HOOK_LIST_MAX - 3; ++i)
    CHECK(busca_hook_list_add(&list, h1, &d) == BUSCA_OK);
  CHECK(busca_hook_list_add(&list, h1, &d) == BUSCA_ERR_RANGE);
}

/* Bench (not a ctest entry) ------------------------------------------------------ */

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void bench(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  busca_diag_clear(&d);
  busca_params_set(&p, "cells", "2500", &d); /* 500 vehicles at rho 0.2 */
  busca_params_set(&p, "transient", "0", &d);
  busca_params_set(&p, "steps", "6000", &d);
  busca_params_resolve(&p, &d);
  busca_observables o;
  double t0 = now();
  busca_run_realisation(&p, 0, NULL, NULL, 0, &o, &d);
  double t_run = now() - t0;
  busca_trajectory_writer *tw = busca_trajectory_writer_open("bench_traj.csv", 0, -1, &d);
  busca_run_hooks h = busca_trajectory_writer_hooks(tw);
  t0 = now();
  busca_run_realisation(&p, 0, NULL, &h, 0, &o, &d);
  int64_t rows = busca_trajectory_writer_rows(tw);
  busca_trajectory_writer_finish(tw, &d);
  double t_traj = now() - t0 - t_run;
  struct stat sb;
  stat("bench_traj.csv", &sb);
  printf("trajectories: %lld rows, %.1f MB in %.3f s (%.0f MB/s; run alone %.3f s)\n",
         (long long)rows, (double)sb.st_size / 1e6, t_traj, (double)sb.st_size / 1e6 / t_traj,
         t_run);
  busca_timeseries_writer *ts = busca_timeseries_writer_open("bench_ts.csv", &p.road, 0, -1, &d);
  h = busca_timeseries_writer_hooks(ts);
  t0 = now();
  busca_run_realisation(&p, 0, NULL, &h, 0, &o, &d);
  busca_timeseries_writer_finish(ts, &d);
  printf("time series: 6000 rows in %.3f s\n", now() - t0 - t_run);
  busca_spacetime *st = busca_spacetime_create(2500, 1, 0, 6001, &d);
  h = busca_spacetime_hooks(st);
  busca_run_realisation(&p, 0, NULL, &h, 0, &o, &d);
  t0 = now();
  busca_png_write_spacetime("bench_st.png", st, NULL, &d);
  stat("bench_st.png", &sb);
  printf("space-time PNG: 2500 x 6001 -> %.1f KB in %.3f s\n", (double)sb.st_size / 1e3,
         now() - t0);
  busca_spacetime_destroy(st);
  busca_observables obs = sample_observables();
  busca_csv_row row = {"ca", "nasch", 1.65, 0, 0, &p, &obs};
  FILE *f = fopen("bench_rows.csv", "wb");
  t0 = now();
  for (int i = 0; i < 100000; ++i) busca_csv_write_row(f, &row);
  fclose(f);
  printf("result rows: 100000 in %.3f s\n", now() - t0);
}

/* Separators: ';' set or detected from the header line (SUMO's xml2csv.py
 * writes ';'); quoted fields keep either character; a header of one column
 * falls back to ','. */
static void test_csv_separator(void) {
  busca_diag d;
  busca_diag_clear(&d);
  int eof = 0;
  const char *semi = "timestep_time;vehicle_id;note\n0.00;bus0;\"a;b,c\"\n1.65;car1,x;\n";
  busca_csv_reader *r = busca_csv_reader_open_memory(semi, strlen(semi), "semi.csv", &d);
  CHECK_OK(busca_csv_reader_set_separator(r, 0, &d), &d);
  CHECK(busca_csv_reader_separator(r) == 0);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_separator(r) == ';');
  CHECK_EQ(busca_csv_reader_field_count(r), 3);
  CHECK_STR(busca_csv_reader_field(r, 1), "vehicle_id");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK_STR(busca_csv_reader_field(r, 2), "a;b,c");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK_EQ(busca_csv_reader_field_count(r), 3);
  CHECK_STR(busca_csv_reader_field(r, 1), "car1,x");
  CHECK(busca_csv_reader_set_separator(r, ',', &d) == BUSCA_ERR_INVALID);
  busca_csv_reader_close(r);

  /* a quoted header field with ';' inside: the first ',' outside decides */
  const char *comma = "\"a;b\",c;d\n1,2\n";
  r = busca_csv_reader_open_memory(comma, strlen(comma), "comma.csv", &d);
  CHECK_OK(busca_csv_reader_set_separator(r, 0, &d), &d);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_separator(r) == ',');
  CHECK_STR(busca_csv_reader_field(r, 0), "a;b");
  CHECK_STR(busca_csv_reader_field(r, 1), "c;d");
  busca_csv_reader_close(r);

  /* one column: ',' from then on, so a later ';' is data */
  const char *one = "\n\nspeed\n1;2\n";
  r = busca_csv_reader_open_memory(one, strlen(one), "one.csv", &d);
  CHECK_OK(busca_csv_reader_set_separator(r, 0, &d), &d);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK(busca_csv_reader_separator(r) == ',');
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK_EQ(busca_csv_reader_field_count(r), 1);
  CHECK_STR(busca_csv_reader_field(r, 0), "1;2");
  busca_csv_reader_close(r);

  /* an explicit tab; a quote is refused; the closing-quote error names it */
  const char *tab = "a\tb\n\"x\"y\t2\n";
  r = busca_csv_reader_open_memory(tab, strlen(tab), "tab.csv", &d);
  CHECK(busca_csv_reader_set_separator(r, '"', &d) == BUSCA_ERR_INVALID);
  CHECK_OK(busca_csv_reader_set_separator(r, '\t', &d), &d);
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_OK && !eof);
  CHECK_STR(busca_csv_reader_field(r, 1), "b");
  CHECK(busca_csv_reader_next(r, &eof, &d) == BUSCA_ERR_PARSE);
  CHECK_HAS(d.message, "tab.csv:2: unexpected 'y' after a closing quote: allowed are a tab");
  busca_csv_reader_close(r);
}

/* Driver ---------------------------------------------------------------------------- */


/* Registry ------------------------------------------------------------------ */

/* A value of limit l just outside [min, max] on one side (for probing). */
static double outside(const busca_limit *l, int high) {
  double x = high ? l->max : l->min;
  if (high ? l->max_open : l->min_open) return x;
  return high ? (l->integer ? x + 1 : x + 1e-9) : (l->integer ? x - 1 : x - 1e-9);
}

/* Every road range exists once: the parameter table's entry is the limits
 * table's, and busca_road_def_validate enforces exactly it, probed at both
 * bounds, with the table's message. */
static void test_registry_ranges(void) {
  size_t n = 0;
  const busca_param_info *t = busca_params_table(&n);
  for (int id = 0; id < BUSCA_LIMIT_COUNT; ++id) {
    const busca_limit *l = busca_limit_get((busca_limit_id)id);
    const busca_param_info *info = busca_params_find(l->key);
    CHECK(info != NULL);
    if (!info) continue;
    CHECK(info->min == l->min && info->max == l->max);
    CHECK(info->min_open == l->min_open && info->max_open == l->max_open);
    CHECK(info->allowed == l->allowed); /* the same string, not a copy */
    for (int high = 0; high <= 1; ++high) {
      double in = high ? l->max : l->min, out = outside(l, high);
      if (high ? l->max_open : l->min_open) in = high ? l->max - 1e-9 : l->min + 1e-9;
      busca_params p = busca_params_default();
      busca_road_def *d = &p.road;
      d->cells = 100000000; /* stop_spacing's bound is cells */
      d->lanes = 1;
      d->alpha = 0.01;
      d->bus_fraction = 0;
      char *field = (char *)&p + info->offset;
      busca_diag diag;
      for (int k = 0; k < 2; ++k) {
        double x = k ? out : in;
        if (!strcmp(l->key, "capacity") && x == 0) x = -1; /* 0 means unlimited */
        if (info->type == BUSCA_PARAM_DOUBLE) memcpy(field, &x, sizeof x);
        else {
          int v = (int)x;
          memcpy(field, &v, sizeof v);
        }
        if (!strcmp(l->key, "cells") && x < 100000000) d->stop_spacing = 1;
        busca_diag_clear(&diag);
        busca_status st = busca_road_def_validate(d, &diag);
        if (k == 0) {
          if (st != BUSCA_OK) fprintf(stderr, "%s at %g: %s\n", l->key, x, diag.message);
          CHECK(st == BUSCA_OK);
        } else {
          if (st == BUSCA_OK) fprintf(stderr, "%s at %g accepted\n", l->key, x);
          CHECK(st == BUSCA_ERR_RANGE);
          CHECK_HAS(diag.message, l->allowed);
          CHECK_HAS(diag.message, l->key);
        }
        /* the parser takes the same decision from the same table */
        char text[64];
        snprintf(text, sizeof text, "%.17g", x);
        busca_params q = busca_params_default();
        busca_status ps = busca_params_set(&q, l->key, text, &diag);
        CHECK((ps == BUSCA_OK) == (k == 0));
        if (k && ps != BUSCA_OK) CHECK_HAS(diag.message, l->allowed);
      }
    }
  }
  /* every entry names a family, and cross-family ones say what is used instead */
  for (size_t k = 0; k < n; ++k)
    if (t[k].family != BUSCA_FAMILY_BOTH) CHECK(t[k].instead != NULL);
}

/* model / sigma / step_length are parameters; not-applicable columns are
 * empty; a single-family run refuses a setting it cannot honour. */
static void test_registry_families(void) {
  busca_diag d;
  busca_diag_clear(&d);
  busca_params ca = busca_params_default();
  CHECK(busca_params_set(&ca, "p_slow", "0.3", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&ca, &d) == BUSCA_OK);
  CHECK(busca_params_set(&ca, "sigma", "0.2", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&ca, &d) == BUSCA_ERR_UNSUPPORTED);
  CHECK_STR(d.message, "--sigma 0.2 applies to SUMO only; the CA's randomness is --p-slow");
  busca_params su = busca_params_default();
  CHECK(busca_params_set(&su, "model", "IDM", &d) == BUSCA_OK);
  CHECK(busca_params_family(&su) == BUSCA_FAMILY_SUMO);
  CHECK(busca_params_set(&su, "--step-length", "0.55", &d) == BUSCA_OK);
  CHECK(busca_params_set(&su, "p_lane", "0", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&su, &d) == BUSCA_OK);
  busca_params bad = su;
  CHECK(busca_params_set(&bad, "p_slow", "0.3", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&bad, &d) == BUSCA_ERR_UNSUPPORTED);
  CHECK_STR(d.message, "--p-slow 0.3 applies to the CA only; SUMO's randomness is --sigma");
  bad = su;
  CHECK(busca_params_set(&bad, "update", "sequential", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&bad, &d) == BUSCA_ERR_UNSUPPORTED);
  CHECK_HAS(d.message, "--update sequential applies to the CA only");
  bad = su;
  CHECK(busca_params_set(&bad, "p_lane", "0.5", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&bad, &d) == BUSCA_ERR_UNSUPPORTED);
  CHECK_HAS(d.message, "--p-lane 0.5 applies to the CA only; SUMO takes p_lane 0");
  CHECK(busca_params_set(&bad, "model", "Foo", &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "bad value 'Foo' for model: allowed is ca or a SUMO car-following");
  CHECK(busca_params_set(&bad, "step_length", "0.7", &d) == BUSCA_ERR_RANGE);
  CHECK_HAS(d.message, "bad value '0.7' for step_length: allowed is 1.65 s divided");
  /* pickup: busca | sumo; a CA run takes busca (its own rules), refuses sumo;
   * pickup sumo needs d >= 2 */
  CHECK(busca_params_set(&bad, "pickup", "bus", &d) == BUSCA_ERR_RANGE);
  CHECK_STR(d.message, "bad value 'bus' for pickup: allowed is busca or sumo");
  busca_params pc = busca_params_default();
  CHECK(busca_params_set(&pc, "--pickup", "busca", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&pc, &d) == BUSCA_OK);
  CHECK(busca_params_set(&pc, "pickup", "sumo", &d) == BUSCA_OK && pc.pickup == 1);
  CHECK(busca_params_check_family(&pc, &d) == BUSCA_ERR_UNSUPPORTED);
  CHECK_STR(d.message,
            "--pickup sumo applies to SUMO only; the CA picks passengers up by its own rules "
            "(MODEL.md)");
  CHECK(busca_params_resolve(&pc, &d) == BUSCA_OK); /* d = 1 is the CA's: no check */
  pc = su;
  CHECK(busca_params_set(&pc, "pickup", "sumo", &d) == BUSCA_OK);
  CHECK(busca_params_check_family(&pc, &d) == BUSCA_OK);
  CHECK(busca_params_resolve(&pc, &d) == BUSCA_ERR_INVALID);
  CHECK_HAS(d.message, "pickup=sumo needs a stop spacing d >= 2: d = 1");
  CHECK(busca_params_set(&pc, "stop_spacing", "10", &d) == BUSCA_OK);
  CHECK(busca_params_resolve(&pc, &d) == BUSCA_OK);
  /* rows: a SUMO row leaves p_slow and update empty, a CA row sigma and
   * pickup */
  CHECK(busca_params_resolve(&ca, &d) == BUSCA_OK);
  CHECK(busca_params_resolve(&su, &d) == BUSCA_OK);
  busca_observables o = sample_observables();
  char head[8192], line[8192];
  busca_csv_header_format(head, sizeof head);
  busca_csv_row rc = {"ca", "nasch", 1.65, 0, 0, &ca, &o};
  busca_csv_row rs = {"sumo", "IDM", 0.55, 0, 0, &su, &o};
  const char *want[][3] = {{"p_slow", "0.3", ""}, {"update", "parallel", ""},
                           {"sigma", "", "0.5"}, {"p_lane", "1", "0"},
                           {"pickup", "", "busca"}};
  for (int k = 0; k < 2; ++k) {
    busca_csv_row_format(k ? &rs : &rc, line, sizeof line);
    for (size_t w = 0; w < sizeof want / sizeof want[0]; ++w) {
      /* field index of column want[w][0] in the header */
      size_t idx = 0, col = 0;
      const char *h = head;
      while (h) {
        const char *e = strchr(h, ',');
        size_t len = e ? (size_t)(e - h) : strlen(h);
        if (len == strlen(want[w][0]) && !strncmp(h, want[w][0], len)) idx = col;
        col++;
        h = e ? e + 1 : NULL;
      }
      const char *f = line;
      for (size_t c = 0; c < idx && f; ++c) f = strchr(f, ',') + 1;
      const char *e = strchr(f, ',');
      char value[64];
      snprintf(value, sizeof value, "%.*s", (int)(e - f), f);
      if (strcmp(value, want[w][1 + k]))
        fprintf(stderr, "%s row, column %s: '%s'\n", k ? "SUMO" : "CA", want[w][0], value);
      CHECK_STR(value, want[w][1 + k]);
    }
  }
  size_t nm = 0;
  const char *const *models = busca_params_models(&nm);
  CHECK(nm > 2 && !strcmp(models[0], "ca") && !strcmp(models[1], "Krauss"));
}

static const check_case cases[] = {
    {"csv_header", test_csv_header},
    {"registry_ranges", test_registry_ranges},
    {"registry_families", test_registry_families},
    {"csv_roundtrip", test_csv_roundtrip},
    {"csv_double", test_csv_double},
    {"csv_reader", test_csv_reader},
    {"csv_separator", test_csv_separator},
    {"csv_scan", test_csv_scan},
    {"csv_text", test_csv_text},
    {"atomic_commit", test_atomic_commit},
    {"atomic_abort", test_atomic_abort},
    {"state_valid", test_state_valid},
    {"state_malformed", test_state_malformed},
    {"state_apply", test_state_apply},
    {"scenario_values", test_scenario_values},
    {"scenario_range", test_scenario_range},
    {"scenario_bad_key", test_scenario_bad_key},
    {"scenario_bad_value", test_scenario_bad_value},
    {"scenario_malformed", test_scenario_malformed},
    {"scenario_point", test_scenario_point},
    {"scenario_encoding", test_scenario_encoding},
    {"png_write", test_png_write},
    {"png_exact", test_png_exact},
    {"trajectory_writer", test_trajectory_writer},
    {"timeseries_writer", test_timeseries_writer},
    {"hook_list", test_hook_list},
};

int main(int argc, char **argv) {
  if (argc == 2 && strcmp(argv[1], "bench") == 0) {
    bench();
    return 0;
  }
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
