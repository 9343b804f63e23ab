/* replay_main.c - runs a fuzz driver over corpus files without libFuzzer:
 *   fuzz_<reader>_replay FILE_OR_DIR...
 * Every regular file (directories: their entries, not recursively) is one
 * input. Exits 0 when all ran (a broken contract aborts), 2 on bad usage or
 * an unreadable input. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz.h"

static int run_file(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    fprintf(stderr, "replay: cannot open %s\n", path);
    return 0;
  }
  size_t cap = 1 << 16, n = 0;
  uint8_t *buf = malloc(cap);
  size_t got;
  while (buf && (got = fread(buf + n, 1, cap - n, fp)) > 0) {
    n += got;
    if (n == cap) {
      uint8_t *grown = realloc(buf, cap *= 2);
      if (!grown) {
        free(buf);
        buf = NULL;
      }
      buf = grown;
    }
  }
  fclose(fp);
  if (!buf) {
    fprintf(stderr, "replay: out of memory reading %s\n", path);
    return 0;
  }
  LLVMFuzzerTestOneInput(buf, n);
  free(buf);
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s FILE_OR_DIR...\n", argv[0]);
    return 2;
  }
  int inputs = 0;
  for (int a = 1; a < argc; ++a) {
    struct stat st;
    if (stat(argv[a], &st) != 0) {
      fprintf(stderr, "replay: no such file or directory: %s\n", argv[a]);
      return 2;
    }
    if (!S_ISDIR(st.st_mode)) {
      if (!run_file(argv[a])) return 2;
      inputs++;
      continue;
    }
    DIR *dir = opendir(argv[a]);
    if (!dir) {
      fprintf(stderr, "replay: cannot open directory %s\n", argv[a]);
      return 2;
    }
    struct dirent *e;
    while ((e = readdir(dir))) {
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
      if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
      if (!run_file(path)) {
        closedir(dir);
        return 2;
      }
      inputs++;
    }
    closedir(dir);
  }
  printf("replayed %d inputs\n", inputs);
  return inputs > 0 ? 0 : 2;
}
