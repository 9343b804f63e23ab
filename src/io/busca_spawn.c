/* busca_spawn.c - a SUMO tool as a child process (see busca_spawn.h).
 * Invariant: both pipe ends are close-on-exec in the parent, so the child
 * inherits only its dup2'ed stdout/stderr and the read end sees EOF when it
 * exits. */
#define _POSIX_C_SOURCE 200809L

#include "busca_spawn.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* Bytes of the child's output kept for error messages. */
#define OUTPUT_KEEP 4096

/* Reads the child's output until EOF, keeping the first size - 1 bytes. */
static void drain(int fd, char *keep, size_t size) {
  size_t used = 0;
  char buf[4096];
  for (;;) {
    ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (used + 1 < size) {
      size_t take = (size_t)n;
      if (take > size - 1 - used) take = size - 1 - used;
      memcpy(keep + used, buf, take);
      used += take;
    }
  }
  keep[used] = '\0';
}

/* The first "Error:" line of the output (or its start). */
static const char *error_line(char *out) {
  char *p = strstr(out, "Error:"), *nl;
  if (p == NULL) p = out;
  nl = strchr(p, '\n');
  if (nl != NULL) *nl = '\0';
  return p;
}

busca_status busca_spawn_run(char *const argv[], busca_diag *diag) {
  const char *prog = argv[0];
  char out[OUTPUT_KEEP];
  int fds[2], rc, status = 0;
  pid_t pid;
  posix_spawn_file_actions_t fa;
  if (pipe(fds) != 0) return busca_diag_set(diag, BUSCA_ERR_IO, "pipe: %s", strerror(errno));
  (void)fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  (void)fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  rc = posix_spawnp(&pid, prog, &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return busca_diag_set(diag, BUSCA_ERR_IO, "cannot run '%s': %s (is SUMO installed?)", prog,
                          strerror(rc));
  }
  drain(fds[0], out, sizeof out);
  close(fds[0]);
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return busca_diag_set(diag, BUSCA_ERR_IO, "waitpid: %s", strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return BUSCA_OK;
  if (WIFEXITED(status))
    return busca_diag_set(diag, BUSCA_ERR_SUMO, "%s exited with status %d: %s", prog,
                          WEXITSTATUS(status), error_line(out));
  return busca_diag_set(diag, BUSCA_ERR_SUMO, "%s was killed by signal %d", prog,
                        WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}
