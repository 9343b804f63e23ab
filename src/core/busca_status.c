/* busca_status.c - status strings and diagnostic helpers. */
#include "busca_status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const status_text[] = {
#define BUSCA_STATUS_TEXT(name, text) text,
    BUSCA_STATUS_LIST(BUSCA_STATUS_TEXT)
#undef BUSCA_STATUS_TEXT
};

const char *busca_status_str(busca_status status) {
  if ((unsigned)status >= (unsigned)BUSCA_STATUS_COUNT) return "unknown status";
  return status_text[status];
}

void busca_diag_clear(busca_diag *diag) {
  if (!diag) return;
  memset(diag, 0, sizeof *diag);
}

/* Messages are one line: embedded line breaks and tabs (libxml2's own
 * messages have them) become single spaces, trailing blanks are dropped, and
 * a message with no text at all says "unknown error". */
static void one_line(char *msg) {
  char *w = msg;
  for (const char *r = msg; *r; ++r) {
    if (*r == '\n' || *r == '\r' || *r == '\t') {
      if (w > msg && w[-1] != ' ') *w++ = ' ';
    } else {
      *w++ = *r;
    }
  }
  while (w > msg && w[-1] == ' ') --w;
  *w = '\0';
  if (!*msg) snprintf(msg, 16, "unknown error");
}

static void diag_vset(busca_diag *diag, busca_status status, const char *file,
                      int line, const char *fmt, va_list ap) {
  diag->status = status;
  vsnprintf(diag->message, sizeof diag->message, fmt, ap);
  one_line(diag->message);
  snprintf(diag->file, sizeof diag->file, "%s", file ? file : "");
  diag->line = line;
}

busca_status busca_diag_set(busca_diag *diag, busca_status status,
                            const char *fmt, ...) {
  if (!diag) return status;
  va_list ap;
  va_start(ap, fmt);
  diag_vset(diag, status, NULL, 0, fmt, ap);
  va_end(ap);
  return status;
}

busca_status busca_diag_set_at(busca_diag *diag, busca_status status,
                               const char *file, int line, const char *fmt,
                               ...) {
  if (!diag) return status;
  va_list ap;
  va_start(ap, fmt);
  diag_vset(diag, status, file, line, fmt, ap);
  va_end(ap);
  return status;
}
