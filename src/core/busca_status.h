/* busca_status.h - status codes and diagnostics shared by every busca module.
 *
 * Fallible calls return a busca_status and, when given a non-NULL
 * busca_diag, fill it with a one-line message naming the bad value and what
 * is allowed. Nothing in the library prints or exits. */
#ifndef BUSCA_STATUS_H
#define BUSCA_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* The one list the enum and its strings are generated from. */
#define BUSCA_STATUS_LIST(X)                                  \
  X(BUSCA_OK, "ok")                                           \
  X(BUSCA_ERR_INVALID, "invalid argument")                    \
  X(BUSCA_ERR_RANGE, "value out of range")                    \
  X(BUSCA_ERR_NOMEM, "out of memory")                         \
  X(BUSCA_ERR_IO, "input/output error")                       \
  X(BUSCA_ERR_PARSE, "malformed input")                       \
  X(BUSCA_ERR_STATE, "invalid state")                         \
  X(BUSCA_ERR_SUMO, "SUMO error")                             \
  X(BUSCA_ERR_UNSUPPORTED, "unsupported operation")           \
  X(BUSCA_ERR_INTERRUPTED, "interrupted")

typedef enum busca_status {
#define BUSCA_STATUS_ENUM(name, text) name,
  BUSCA_STATUS_LIST(BUSCA_STATUS_ENUM)
#undef BUSCA_STATUS_ENUM
  BUSCA_STATUS_COUNT
} busca_status;

/* Caller-owned diagnostic: message, and the input file/line it refers to
 * (file empty and line 0 when not about a file). */
typedef struct busca_diag {
  busca_status status;
  char message[512];
  char file[256];
  int line;
} busca_diag;

/* Static string for a status code ("ok", "invalid argument", ...). */
const char *busca_status_str(busca_status status);

/* Clears a diagnostic (no-op on NULL). */
void busca_diag_clear(busca_diag *diag);

/* Fills diag (may be NULL) with status and a printf-style message; returns
 * status so that callers can write `return busca_diag_set(d, ...)`. */
busca_status busca_diag_set(busca_diag *diag, busca_status status,
                            const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Same as busca_diag_set, also recording an input file and line. */
busca_status busca_diag_set_at(busca_diag *diag, busca_status status,
                               const char *file, int line, const char *fmt,
                               ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
