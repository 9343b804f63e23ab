/* test_atomic.c - outputs that never harm (busca_atomic) and locked
 * FILE.partial tables (busca_resume): FIFOs, device nodes, sockets,
 * symlinks, dangling links, stdout, full devices, directories, and two
 * runs on one output.
 *
 * Usage: test_atomic CASE (one ctest entry per case) or test_atomic all.
 * Each case works in its own directory made with mkdtemp under the working
 * directory; device nodes are made there with mknod (as root), never taken
 * from /dev. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* mknod, makedev */

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "busca_atomic.h"
#include "busca_resume.h"
#include "../check.h"

/* Helpers ------------------------------------------------------------------ */

/* A fresh directory "NAME.XXXXXX" in the working directory, into buf. */
static const char *case_dir(const char *name, char *buf, size_t size) {
  snprintf(buf, size, "%s.XXXXXX", name);
  if (!mkdtemp(buf)) {
    perror("mkdtemp");
    exit(1);
  }
  return buf;
}

static char *path_in(const char *dir, const char *name, char *buf, size_t size) {
  snprintf(buf, size, "%s/%s", dir, name);
  return buf;
}

static int write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

/* Reads a whole file (malloc'ed, NUL-terminated); NULL if missing. */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, len = 0, n;
  char *buf = malloc(cap + 1);
  while ((n = fread(buf + len, 1, cap - len, f)) > 0) {
    len += n;
    if (len == cap) buf = realloc(buf, (cap *= 2) + 1);
  }
  fclose(f);
  buf[len] = '\0';
  return buf;
}

/* Entries of dir other than . and .. (temporary files left behind show). */
static int entries(const char *dir) {
  char cmd[600];
  snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", dir);
  FILE *p = popen(cmd, "r");
  int n = -1;
  if (p && fscanf(p, "%d", &n) != 1) n = -1;
  if (p) pclose(p);
  return n;
}

/* Writes text through busca_atomic to path and commits. */
static busca_status put(const char *path, const char *text, busca_diag *d) {
  busca_atomic *a = busca_atomic_open(path, d);
  if (!a) return d->status;
  fputs(text, busca_atomic_file(a));
  return busca_atomic_commit(a, d);
}

/* A child that copies everything readable at `from` into `to` (a FIFO's
 * reader); returns its pid. */
static pid_t spawn_reader(const char *from, const char *to) {
  pid_t pid = fork();
  if (pid != 0) return pid;
  int in = open(from, O_RDONLY), out = open(to, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  char buf[4096];
  ssize_t n;
  while (in >= 0 && out >= 0 && (n = read(in, buf, sizeof buf)) > 0)
    if (write(out, buf, (size_t)n) != n) _exit(1);
  _exit(in >= 0 && out >= 0 ? 0 : 1);
}

static int child_ok(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/* mknod of a character device (major, minor) at path; 0 when not allowed
 * (not root), with a note. */
static int make_char_device(const char *path, unsigned major_no, unsigned minor_no) {
  if (mknod(path, S_IFCHR | 0666, makedev(major_no, minor_no)) == 0) return 1;
  printf("skip: mknod %s: %s\n", path, strerror(errno));
  return 0;
}

/* busca_atomic --------------------------------------------------------------- */

/* A FIFO is written directly: the reader gets the bytes, the FIFO stays. */
static void test_fifo(void) {
  char dir[64], fifo[128], got[128];
  case_dir("atomic_fifo", dir, sizeof dir);
  path_in(dir, "pipe", fifo, sizeof fifo);
  path_in(dir, "got.txt", got, sizeof got);
  CHECK(mkfifo(fifo, 0644) == 0);
  pid_t reader = spawn_reader(fifo, got);
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_atomic_is_direct(fifo));
  CHECK_OK(put(fifo, "through the pipe\n", &d), &d);
  CHECK(child_ok(reader));
  char *s = slurp(got);
  CHECK_STR(s, "through the pipe\n");
  free(s);
  struct stat st;
  CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
  CHECK_EQ(entries(dir), 2);
}

/* A private node of /dev/null's device (1,3) stays a device; one of
 * /dev/full's (1,7) gives the system's reason, and an abort on a device
 * only closes it. */
static void test_device(void) {
  char dir[64], null_node[128], full_node[128];
  case_dir("atomic_device", dir, sizeof dir);
  path_in(dir, "null", null_node, sizeof null_node);
  path_in(dir, "full", full_node, sizeof full_node);
  if (!make_char_device(null_node, 1, 3) || !make_char_device(full_node, 1, 7)) return;
  busca_diag d;
  busca_diag_clear(&d);
  CHECK_OK(put(null_node, "discarded\n", &d), &d);
  struct stat st;
  CHECK(lstat(null_node, &st) == 0 && S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, 3));
  CHECK(busca_atomic_check(null_node, &d) == BUSCA_OK);
  busca_atomic *a = busca_atomic_open(null_node, &d);
  CHECK(a != NULL);
  if (a) fputs("dropped", busca_atomic_file(a));
  busca_atomic_abort(a);
  CHECK(lstat(null_node, &st) == 0 && S_ISCHR(st.st_mode));
  busca_diag_clear(&d);
  CHECK(put(full_node, "no room\n", &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "No space left on device");
  CHECK_HAS(d.message, full_node);
  CHECK(lstat(full_node, &st) == 0 && S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, 7));
  /* more than one buffer: the failure is mid-stream, the reason still kept */
  a = busca_atomic_open(full_node, &d);
  char line[100];
  memset(line, 'x', sizeof line - 1);
  line[sizeof line - 1] = '\0';
  for (int i = 0; a && i < 10000; i++) fputs(line, busca_atomic_file(a));
  CHECK(a && busca_atomic_errno(a) == ENOSPC);
  busca_diag_clear(&d);
  CHECK(a && busca_atomic_commit(a, &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "No space left on device");
  CHECK_EQ(entries(dir), 2);
}

/* A chain of symlinks (relative and absolute) stays links; the final
 * target is replaced atomically and keeps its mode. */
static void test_symlink(void) {
  char dir[64], sub[128], data[128], file[160], link1[160], link2[160], abs_link[160];
  case_dir("atomic_symlink", dir, sizeof dir);
  path_in(dir, "sub", sub, sizeof sub);
  path_in(dir, "data", data, sizeof data);
  CHECK(mkdir(sub, 0755) == 0 && mkdir(data, 0755) == 0);
  path_in(data, "real.csv", file, sizeof file);
  path_in(sub, "one", link1, sizeof link1);
  path_in(dir, "two", link2, sizeof link2);
  CHECK(write_file(file, "old\n") == 0 && chmod(file, 0640) == 0);
  CHECK(symlink("../data/real.csv", link1) == 0); /* relative to sub/ */
  CHECK(symlink("sub/one", link2) == 0);          /* relative to dir/ */
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(!busca_atomic_is_direct(link2));
  char resolved[256];
  CHECK_OK(busca_atomic_resolve(link2, resolved, sizeof resolved, &d), &d);
  CHECK_HAS(resolved, "sub/../data/real.csv");
  CHECK_OK(put(link2, "new\n", &d), &d);
  struct stat st;
  CHECK(lstat(link1, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(lstat(link2, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(lstat(file, &st) == 0 && S_ISREG(st.st_mode) && (st.st_mode & 0777) == 0640);
  char *s = slurp(file);
  CHECK_STR(s, "new\n");
  free(s);
  CHECK_EQ(entries(data), 1); /* no temporary file left beside the target */
  CHECK_EQ(entries(sub), 1);
  /* an absolute link */
  char cwd[4096], target[4300];
  CHECK(getcwd(cwd, sizeof cwd) != NULL);
  snprintf(target, sizeof target, "%s/%s", cwd, file);
  path_in(dir, "abs", abs_link, sizeof abs_link);
  CHECK(symlink(target, abs_link) == 0);
  CHECK_OK(put(abs_link, "absolute\n", &d), &d);
  CHECK(lstat(abs_link, &st) == 0 && S_ISLNK(st.st_mode));
  s = slurp(file);
  CHECK_STR(s, "absolute\n");
  free(s);
  /* a failed write leaves target and link as they were */
  busca_atomic *a = busca_atomic_open(link2, &d);
  fputs("never", busca_atomic_file(a));
  busca_atomic_abort(a);
  s = slurp(file);
  CHECK_STR(s, "absolute\n");
  free(s);
  CHECK_EQ(entries(data), 1);
}

/* A dangling symlink writes the path it names; a loop is refused. */
static void test_dangling(void) {
  char dir[64], link[128], target[128], loop_a[128], loop_b[128];
  case_dir("atomic_dangling", dir, sizeof dir);
  path_in(dir, "link", link, sizeof link);
  path_in(dir, "made.csv", target, sizeof target);
  CHECK(symlink("made.csv", link) == 0);
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_atomic_check(link, &d) == BUSCA_OK);
  CHECK_OK(put(link, "created\n", &d), &d);
  struct stat st;
  CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(lstat(target, &st) == 0 && S_ISREG(st.st_mode));
  char *s = slurp(target);
  CHECK_STR(s, "created\n");
  free(s);
  path_in(dir, "a", loop_a, sizeof loop_a);
  path_in(dir, "b", loop_b, sizeof loop_b);
  CHECK(symlink("b", loop_a) == 0 && symlink("a", loop_b) == 0);
  CHECK(busca_atomic_open(loop_a, &d) == NULL);
  CHECK_HAS(d.message, "Too many levels of symbolic links");
  CHECK_EQ(entries(dir), 4);
}

/* "-" writes standard output; a directory is refused with the reason. */
static void test_stdout(void) {
  char dir[64], out[128];
  case_dir("atomic_stdout", dir, sizeof dir);
  path_in(dir, "out.txt", out, sizeof out);
  fflush(stdout);
  int saved = dup(STDOUT_FILENO);
  int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  CHECK(saved >= 0 && fd >= 0 && dup2(fd, STDOUT_FILENO) == STDOUT_FILENO);
  close(fd);
  printf("before ");
  busca_diag d;
  busca_diag_clear(&d);
  busca_status st = put("-", "through stdout\n", &d);
  printf("after\n");
  fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  CHECK_OK(st, &d);
  char *s = slurp(out);
  CHECK_STR(s, "before through stdout\nafter\n");
  free(s);
  CHECK(busca_atomic_is_direct("-"));
  CHECK(busca_atomic_open(dir, &d) == NULL);
  CHECK_HAS(d.message, "Is a directory");
  CHECK(busca_atomic_check(dir, &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "Is a directory");
  CHECK(busca_atomic_check("atomic_no_such_dir/x.csv", &d) == BUSCA_ERR_IO);
  CHECK_HAS(d.message, "No such file or directory");
}

/* A Unix socket is connected to and written. */
static void test_socket(void) {
  char dir[64], sock[96], got[128];
  case_dir("atomic_socket", dir, sizeof dir);
  path_in(dir, "sock", sock, sizeof sock);
  path_in(dir, "got.txt", got, sizeof got);
  int s = socket(AF_UNIX, SOCK_STREAM, 0);
  struct sockaddr_un addr;
  memset(&addr, 0, sizeof addr);
  addr.sun_family = AF_UNIX;
  snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock);
  CHECK(s >= 0 && bind(s, (struct sockaddr *)&addr, sizeof addr) == 0 && listen(s, 1) == 0);
  pid_t pid = fork();
  if (pid == 0) {
    int c = accept(s, NULL, NULL), out = open(got, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    char buf[256];
    ssize_t n;
    while (c >= 0 && (n = read(c, buf, sizeof buf)) > 0)
      if (write(out, buf, (size_t)n) != n) _exit(1);
    _exit(c >= 0 ? 0 : 1);
  }
  close(s);
  busca_diag d;
  busca_diag_clear(&d);
  CHECK_OK(put(sock, "over a socket\n", &d), &d);
  CHECK(child_ok(pid));
  char *text = slurp(got);
  CHECK_STR(text, "over a socket\n");
  free(text);
  struct stat st;
  CHECK(lstat(sock, &st) == 0 && S_ISSOCK(st.st_mode));
}

/* busca_atomic_check opens nothing: on a FIFO without a reader it returns
 * at once (an open for writing would block). */
static void test_check(void) {
  char dir[64], fifo[128], ro[128], inside[160];
  case_dir("atomic_check", dir, sizeof dir);
  path_in(dir, "pipe", fifo, sizeof fifo);
  CHECK(mkfifo(fifo, 0644) == 0);
  busca_diag d;
  busca_diag_clear(&d);
  alarm(10);
  CHECK_OK(busca_atomic_check(fifo, &d), &d);
  alarm(0);
  path_in(dir, "ro", ro, sizeof ro);
  path_in(ro, "x.csv", inside, sizeof inside);
  CHECK(mkdir(ro, 0555) == 0);
  if (geteuid() != 0) {
    CHECK(busca_atomic_check(inside, &d) == BUSCA_ERR_IO);
    CHECK_HAS(d.message, "Permission denied");
  }
  CHECK_EQ(entries(dir), 2);
}

/* busca_atomic_install delivers a finished file by the same rules. */
static void test_install(void) {
  char dir[64], tmp[128], file[128], link[128], fifo[128], got[128];
  case_dir("atomic_install", dir, sizeof dir);
  path_in(dir, "tmp.xml", tmp, sizeof tmp);
  path_in(dir, "out.xml", file, sizeof file);
  path_in(dir, "link.xml", link, sizeof link);
  path_in(dir, "pipe", fifo, sizeof fifo);
  path_in(dir, "got.xml", got, sizeof got);
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(write_file(file, "old") == 0 && chmod(file, 0600) == 0);
  CHECK(symlink("out.xml", link) == 0);
  CHECK(write_file(tmp, "<new/>\n") == 0);
  CHECK_OK(busca_atomic_install(tmp, link, &d), &d);
  struct stat st;
  CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(stat(file, &st) == 0 && (st.st_mode & 0777) == 0600);
  char *s = slurp(file);
  CHECK_STR(s, "<new/>\n");
  free(s);
  CHECK(access(tmp, F_OK) != 0);
  CHECK(mkfifo(fifo, 0644) == 0);
  pid_t reader = spawn_reader(fifo, got);
  CHECK(write_file(tmp, "<piped/>\n") == 0);
  CHECK_OK(busca_atomic_install(tmp, fifo, &d), &d);
  CHECK(child_ok(reader));
  s = slurp(got);
  CHECK_STR(s, "<piped/>\n");
  free(s);
  CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
  CHECK(access(tmp, F_OK) != 0);
}

/* busca_resume ----------------------------------------------------------------- */

/* Realisation r of a one-point run with default parameters. */
static busca_status id_row(void *user, int64_t r, busca_csv_row *row, busca_params *p,
                           busca_diag *d) {
  (void)user;
  *p = busca_params_default();
  busca_status st = busca_params_resolve(p, d);
  busca_csv_row id = {"ca", "nasch", 1.65, 0, (int32_t)r, p, row->obs};
  *row = id;
  return st;
}

/* Writes rows from..to-1 and flushes. */
static void put_rows(FILE *fp, int64_t from, int64_t to) {
  busca_params p;
  busca_observables obs;
  memset(&obs, 0, sizeof obs);
  for (int64_t r = from; r < to; r++) {
    busca_csv_row row = {"", "", 0, 0, 0, &p, &obs};
    id_row(NULL, r, &row, &p, NULL);
    row.obs = &obs;
    busca_csv_write_row(fp, &row);
  }
  fflush(fp);
}

/* Lines in a file (-1 when missing). */
static int lines_of(const char *path) {
  char *s = slurp(path);
  if (!s) return -1;
  int n = 0;
  for (const char *c = s; *c; c++) n += *c == '\n';
  free(s);
  return n;
}

/* Begin, plan, open: a stream after the kept rows, *start the first row. */
static FILE *start_table(busca_resume *r, int64_t total, int64_t *start, busca_diag *d) {
  busca_resume_plan plan = {0, -1};
  if (busca_resume_plan_file(r, total, id_row, NULL, &plan, d) != BUSCA_OK) return NULL;
  *start = plan.start;
  return busca_resume_open(r, &plan, d);
}

/* While one process holds out.csv.partial a second refuses at once, naming
 * the file and the holder's pid; afterwards the name is free again. */
static void test_resume_lock(void) {
  char dir[64], out[128], partial[160];
  case_dir("atomic_resume_lock", dir, sizeof dir);
  path_in(dir, "out.csv", out, sizeof out);
  snprintf(partial, sizeof partial, "%s.partial", out);
  int ready[2], go[2];
  CHECK(pipe(ready) == 0 && pipe(go) == 0);
  pid_t child = fork();
  if (child == 0) {
    busca_diag cd;
    int64_t start = -1;
    busca_resume *r = busca_resume_begin(out, &cd);
    FILE *fp = r ? start_table(r, 3, &start, &cd) : NULL;
    if (!fp || start != 0) _exit(3);
    put_rows(fp, 0, 2);
    char c = 'r';
    if (write(ready[1], &c, 1) != 1 || read(go[0], &c, 1) != 1) _exit(4);
    put_rows(fp, 2, 3);
    _exit(busca_resume_finish(r, &cd) == BUSCA_OK ? 0 : 5);
  }
  char c;
  CHECK(read(ready[0], &c, 1) == 1);
  busca_diag d;
  busca_diag_clear(&d);
  CHECK(busca_resume_begin(out, &d) == NULL);
  char want[256];
  snprintf(want, sizeof want, "%s is in use by process %ld (another run on the same output)",
           partial, (long)child);
  CHECK_HAS(d.message, want);
  CHECK_EQ(lines_of(partial), 3); /* the holder's rows, untouched */
  CHECK(write(go[1], "g", 1) == 1);
  CHECK(child_ok(child));
  CHECK_EQ(lines_of(out), 4);
  CHECK(access(partial, F_OK) != 0);
  /* free again: a new run may begin; ending it unused leaves no .partial */
  busca_resume *r = busca_resume_begin(out, &d);
  CHECK(r != NULL && !busca_resume_found(r));
  busca_resume_end(r);
  CHECK(access(partial, F_OK) != 0);
  CHECK_EQ(lines_of(out), 4);
}

/* An interrupted table (rows and a cut-off line) resumes after its last
 * complete row; through a symlink the .partial lives beside the target
 * and the link stays a link. */
static void test_resume_symlink(void) {
  char dir[64], data[128], link[128], real[160], partial[200];
  case_dir("atomic_resume_symlink", dir, sizeof dir);
  path_in(dir, "data", data, sizeof data);
  CHECK(mkdir(data, 0755) == 0);
  path_in(dir, "link.csv", link, sizeof link);
  path_in(data, "real.csv", real, sizeof real);
  snprintf(partial, sizeof partial, "%s.partial", real);
  CHECK(symlink("data/real.csv", link) == 0);
  CHECK(write_file(real, "old\n") == 0 && chmod(real, 0640) == 0);
  busca_diag d;
  busca_diag_clear(&d);
  int64_t start = -1;
  busca_resume *r = busca_resume_begin(link, &d);
  CHECK(r != NULL);
  if (!r) return;
  CHECK_STR(busca_resume_partial(r), partial);
  FILE *fp = start_table(r, 4, &start, &d);
  CHECK(fp && start == 0);
  put_rows(fp, 0, 2);
  fputs("ca,nasch,1.65,0,2,cut off", fp);
  busca_resume_end(r); /* interrupted */
  CHECK_EQ(lines_of(partial), 3);
  r = busca_resume_begin(link, &d);
  CHECK(r && busca_resume_found(r));
  fp = r ? start_table(r, 4, &start, &d) : NULL;
  CHECK(fp && start == 2);
  if (fp) put_rows(fp, 2, 4);
  CHECK_OK(busca_resume_finish(r, &d), &d);
  struct stat st;
  CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(stat(real, &st) == 0 && (st.st_mode & 0777) == 0640);
  CHECK_EQ(lines_of(real), 5);
  char *s = slurp(real);
  CHECK(s && !strstr(s, "cut off"));
  free(s);
  CHECK(access(partial, F_OK) != 0);
  CHECK_EQ(entries(data), 1);
}

/* A FIFO output is written directly: no .partial, the reader gets the
 * table. */
static void test_resume_fifo(void) {
  char dir[64], fifo[128], got[128];
  case_dir("atomic_resume_fifo", dir, sizeof dir);
  path_in(dir, "pipe", fifo, sizeof fifo);
  path_in(dir, "got.csv", got, sizeof got);
  CHECK(mkfifo(fifo, 0644) == 0);
  pid_t reader = spawn_reader(fifo, got);
  busca_diag d;
  busca_diag_clear(&d);
  int64_t start = -1;
  busca_resume *r = busca_resume_begin(fifo, &d);
  CHECK(r && busca_resume_partial(r) == NULL && !busca_resume_found(r));
  FILE *fp = r ? start_table(r, 2, &start, &d) : NULL;
  CHECK(fp && start == 0);
  if (fp) put_rows(fp, 0, 2);
  CHECK_OK(busca_resume_finish(r, &d), &d);
  CHECK(child_ok(reader));
  CHECK_EQ(lines_of(got), 3);
  struct stat st;
  CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
  CHECK_EQ(entries(dir), 2);
}

/* Driver --------------------------------------------------------------------- */

static const check_case cases[] = {
    {"fifo", test_fifo},         {"device", test_device}, {"symlink", test_symlink},
    {"dangling", test_dangling}, {"stdout", test_stdout}, {"socket", test_socket},
    {"check", test_check},       {"install", test_install},
    {"resume_lock", test_resume_lock}, {"resume_symlink", test_resume_symlink},
    {"resume_fifo", test_resume_fifo},
};

int main(int argc, char **argv) {
  signal(SIGPIPE, SIG_IGN);
  return check_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}
