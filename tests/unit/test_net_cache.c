/* test_net_cache.c - the ring network cache (busca_net_cache.h): names,
 * default directory, reuse, rebuild of a damaged entry, concurrent builders.
 * One case per run: test_net_cache <case>; files only under the case's own
 * directory (BUSCA_TEST_TMP/test_net_cache_<case>). */
#define _POSIX_C_SOURCE 200809L

#include "busca_net_cache.h"
#include "../check.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef BUSCA_TEST_TMP
#define BUSCA_TEST_TMP "."
#endif

static char case_dir[2048];

static void tmp_path(char *buf, size_t size, const char *name) {
  snprintf(buf, size, "%s/%s", case_dir, name);
}

/* A netconvert that counts its runs (one line each into `count`), waits
 * `delay` seconds, then runs the real one. */
static void make_counter(char *prog, size_t size, const char *count, const char *delay) {
  tmp_path(prog, size, "netconvert-counting");
  FILE *f = fopen(prog, "w");
  CHECK(f != NULL);
  if (!f) return;
  fprintf(f, "#!/bin/sh\necho run >>'%s'\nsleep %s\nexec netconvert \"$@\"\n", count, delay);
  fclose(f);
  CHECK(chmod(prog, 0755) == 0);
}

static int count_lines(const char *path) {
  FILE *f = fopen(path, "r");
  int n = 0, c;
  if (!f) return 0;
  while ((c = fgetc(f)) != EOF) n += c == '\n';
  fclose(f);
  return n;
}

/* Files in dir whose name contains `part`. */
static int count_files(const char *dir, const char *part) {
  DIR *d = opendir(dir);
  struct dirent *e;
  int n = 0;
  if (!d) return -1;
  while ((e = readdir(d)) != NULL) n += strstr(e->d_name, part) != NULL;
  closedir(d);
  return n;
}

static int same_bytes(const char *a, const char *b) {
  FILE *f = fopen(a, "rb"), *g = fopen(b, "rb");
  int same = f && g, c, d;
  while (same && ((c = fgetc(f)) != EOF) + ((d = fgetc(g)) != EOF)) same = c == d;
  if (f) fclose(f);
  if (g) fclose(g);
  return same;
}

/* ---- cases ---------------------------------------------------------------- */

static void test_name(void) {
  busca_net_def d = busca_net_def_default(), e;
  busca_diag diag;
  char a[256], b[256];
  d.cells = 5120;
  CHECK_OK(busca_net_cache_name(&d, a, sizeof a, &diag), &diag);
  CHECK(strncmp(a, "ring-L5120-N1-E64-", 18) == 0 && strstr(a, ".net.xml") != NULL);
  CHECK_OK(busca_net_cache_name(&d, b, sizeof b, &diag), &diag);
  CHECK_STR(a, b);
  /* every input of the network changes the name */
  busca_net_def variants[7];
  for (int k = 0; k < 7; ++k) variants[k] = d;
  variants[0].lanes = 2;
  variants[1].edges = 16;
  variants[2].cell_length = 7.5;
  variants[3].vmax = 16.68;
  variants[4].lane_width = 3.5;
  variants[5].nowhere = 1;
  variants[6].netconvert = "/bin/true";
  for (int k = 0; k < 7; ++k) {
    CHECK_OK(busca_net_cache_name(&variants[k], b, sizeof b, &diag), &diag);
    if (strcmp(a, b) == 0) fprintf(stderr, "variant %d has the same name %s\n", k, b);
    CHECK(strcmp(a, b) != 0);
  }
  /* automatic edges and the same count given explicitly are the same network */
  e = d;
  e.edges = 64;
  CHECK_OK(busca_net_cache_name(&e, b, sizeof b, &diag), &diag);
  CHECK_STR(a, b);
  e.cells = 2;
  CHECK(busca_net_cache_name(&e, b, sizeof b, &diag) == BUSCA_ERR_RANGE);
  CHECK(busca_net_cache_name(&d, b, 10, &diag) == BUSCA_ERR_RANGE);
}

static void test_default_dir(void) {
  char buf[4096];
  busca_diag diag;
  setenv("XDG_CACHE_HOME", "/some/where", 1);
  setenv("HOME", "/home/u", 1);
  CHECK_OK(busca_net_cache_default_dir(buf, sizeof buf, &diag), &diag);
  CHECK_STR(buf, "/some/where/busca");
  setenv("XDG_CACHE_HOME", "relative/dir", 1); /* not absolute: ignored (XDG spec) */
  CHECK_OK(busca_net_cache_default_dir(buf, sizeof buf, &diag), &diag);
  CHECK_STR(buf, "/home/u/.cache/busca");
  unsetenv("XDG_CACHE_HOME");
  CHECK_OK(busca_net_cache_default_dir(buf, sizeof buf, &diag), &diag);
  CHECK_STR(buf, "/home/u/.cache/busca");
  unsetenv("HOME");
  CHECK(busca_net_cache_default_dir(buf, sizeof buf, &diag) == BUSCA_ERR_STATE);
  setenv("HOME", "/home/u", 1);
  CHECK(busca_net_cache_default_dir(buf, 8, &diag) == BUSCA_ERR_RANGE);
}

static void test_reuse(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char count[4096], prog[4096], dir[4096], path[4400], again[4400], dest[4096], direct[4096];
  int built = -1;
  tmp_path(count, sizeof count, "runs");
  remove(count);
  make_counter(prog, sizeof prog, count, "0");
  tmp_path(dir, sizeof dir, "cache/nested/busca"); /* parents are created */
  d.netconvert = prog;
  d.lanes = 2;
  CHECK_OK(busca_net_cache_get(&d, dir, path, sizeof path, &built, &diag), &diag);
  CHECK(built == 1 && count_lines(count) == 1);
  CHECK_OK(busca_net_cache_get(&d, dir, again, sizeof again, &built, &diag), &diag);
  CHECK(built == 0 && count_lines(count) == 1);
  CHECK_STR(path, again);
  /* delivered copies: the cached bytes, netconvert not run again */
  tmp_path(dest, sizeof dest, "ring.net.xml");
  CHECK_OK(busca_net_write_cached(&d, dir, dest, &built, &diag), &diag);
  CHECK(built == 0 && count_lines(count) == 1 && same_bytes(path, dest));
  CHECK_OK(busca_net_write_cached(&d, dir, dest, &built, &diag), &diag); /* over the old one */
  CHECK(same_bytes(path, dest));
  /* without a cache directory: built at dest every time */
  tmp_path(direct, sizeof direct, "direct.net.xml");
  CHECK_OK(busca_net_write_cached(&d, NULL, direct, &built, &diag), &diag);
  CHECK(built == 1 && count_lines(count) == 2);
  /* another network: another file */
  d.lanes = 1;
  CHECK_OK(busca_net_cache_get(&d, dir, again, sizeof again, &built, &diag), &diag);
  CHECK(built == 1 && count_lines(count) == 3 && strcmp(path, again) != 0);
  /* a damaged entry (no closing </net>) is rebuilt */
  CHECK(truncate(again, 100) == 0);
  CHECK_OK(busca_net_cache_get(&d, dir, again, sizeof again, &built, &diag), &diag);
  CHECK(built == 1 && count_lines(count) == 4);
  CHECK(count_files(dir, ".tmp") == 0);
  CHECK(count_files(dir, ".net.xml.lock") == 2);
}

static void test_errors(void) {
  busca_net_def d = busca_net_def_default();
  busca_diag diag;
  char file[4096], dir[4200], path[4400];
  tmp_path(file, sizeof file, "plain-file");
  FILE *f = fopen(file, "w");
  CHECK(f != NULL);
  if (f) fclose(f);
  snprintf(dir, sizeof dir, "%s/sub", file); /* below a regular file */
  busca_diag_clear(&diag);
  CHECK(busca_net_cache_get(&d, dir, path, sizeof path, NULL, &diag) == BUSCA_ERR_IO);
  CHECK(strstr(diag.message, "plain-file") != NULL);
  CHECK(busca_net_cache_get(&d, "", path, sizeof path, NULL, &diag) == BUSCA_ERR_INVALID);
  /* a netconvert that fails leaves no entry */
  tmp_path(dir, sizeof dir, "cache");
  d.netconvert = "false";
  CHECK(busca_net_cache_get(&d, dir, path, sizeof path, NULL, &diag) == BUSCA_ERR_SUMO);
  CHECK(access(path, F_OK) != 0);
  CHECK(count_files(dir, ".tmp") == 0);
}

/* Six processes ask for the same missing network at once (netconvert made
 * slow): it is built once and every one gets the complete file. */
static void test_concurrent(void) {
  enum { WORKERS = 6 };
  busca_net_def d = busca_net_def_default();
  char count[4096], prog[4096], dir[4096], path[4400];
  busca_diag diag;
  tmp_path(count, sizeof count, "runs");
  remove(count);
  make_counter(prog, sizeof prog, count, "0.5");
  tmp_path(dir, sizeof dir, "cache");
  d.netconvert = prog;
  d.cells = 1000;
  pid_t pids[WORKERS];
  for (int k = 0; k < WORKERS; ++k) {
    pids[k] = fork();
    CHECK(pids[k] >= 0);
    if (pids[k] == 0) {
      char mine[4400], dest[4200];
      busca_diag dg;
      snprintf(dest, sizeof dest, "%s/worker%d.net.xml", case_dir, k);
      int ok = busca_net_write_cached(&d, dir, dest, NULL, &dg) == BUSCA_OK &&
               busca_net_cache_get(&d, dir, mine, sizeof mine, NULL, &dg) == BUSCA_OK &&
               same_bytes(mine, dest);
      if (!ok) fprintf(stderr, "worker %d: %s\n", k, dg.message);
      _exit(ok ? 0 : 1);
    }
  }
  for (int k = 0; k < WORKERS; ++k) {
    int status = 0;
    CHECK(pids[k] > 0 && waitpid(pids[k], &status, 0) == pids[k]);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  CHECK_EQ(count_lines(count), 1);
  CHECK_OK(busca_net_cache_get(&d, dir, path, sizeof path, NULL, &diag), &diag);
  CHECK_EQ(count_lines(count), 1);
  CHECK(count_files(dir, ".tmp") == 0);
}

typedef struct test_case {
  const char *name;
  void (*run)(void);
} test_case;

static const test_case cases[] = {
    {"name", test_name},     {"default_dir", test_default_dir}, {"reuse", test_reuse},
    {"errors", test_errors}, {"concurrent", test_concurrent},
};

static void remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st) != 0) return;
  if (S_ISDIR(st.st_mode)) {
    DIR *d = opendir(path);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
      char sub[4096];
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
      remove_tree(sub);
    }
    if (d) closedir(d);
    rmdir(path);
  } else {
    unlink(path);
  }
}

int main(int argc, char **argv) {
  for (size_t i = 0; argc == 2 && i < sizeof cases / sizeof cases[0]; i++) {
    if (strcmp(argv[1], cases[i].name) != 0) continue;
    snprintf(case_dir, sizeof case_dir, "%s/test_net_cache_%s", BUSCA_TEST_TMP, cases[i].name);
    remove_tree(case_dir); /* a fresh directory: the cache starts empty */
    if (mkdir(case_dir, 0755) != 0 && errno != EEXIST) {
      fprintf(stderr, "cannot create %s: %s\n", case_dir, strerror(errno));
      return 1;
    }
    cases[i].run();
    printf("%s: %s\n", cases[i].name, failures ? "FAIL" : "ok");
    return failures ? 1 : 0;
  }
  fprintf(stderr, "usage: test_net_cache CASE; cases:");
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) fprintf(stderr, " %s", cases[i].name);
  fprintf(stderr, "\n");
  return 2;
}
