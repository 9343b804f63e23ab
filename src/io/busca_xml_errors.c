/* busca_xml_errors.c - keeping libxml2's messages (see header).
 *
 * Invariant: once `set`, message and line never change; message is one
 * line without a trailing newline or blank. */
#define _POSIX_C_SOURCE 200809L

#include "busca_xml_errors.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <libxml/globals.h>
#include <libxml/parser.h>

/* Removes trailing newlines and blanks, and turns inner line breaks and
 * tabs into spaces. */
static void one_line(char *s) {
  for (char *p = s; *p; p++)
    if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
  size_t n = strlen(s);
  while (n > 0 && s[n - 1] == ' ') s[--n] = '\0';
}

static void keep(busca_xml_errors *x, const char *text, long line, int encoding) {
  if (x->set) return;
  snprintf(x->message, sizeof x->message, "%s", text && text[0] ? text : "XML error");
  one_line(x->message);
  size_t n = strlen(x->message);
  if (encoding)
    snprintf(x->message + n, sizeof x->message - n,
             " (the bytes do not match the declared encoding)");
  x->line = line;
  x->set = 1;
}

void busca_xml_errors_clear(busca_xml_errors *x) {
  x->set = 0;
  x->line = 0;
  x->message[0] = '\0';
  x->pending_len = 0;
  x->pending[0] = '\0';
}

void busca_xml_errors_note(busca_xml_errors *x, busca_xml_error_ptr e) {
  if (!x || !e || e->level < XML_ERR_ERROR) return;
  keep(x, e->message, e->line, e->domain == XML_FROM_I18N);
}

static void on_structured(void *user, busca_xml_error_ptr e) { busca_xml_errors_note(user, e); }

/* libxml2's generic channel: printf-style pieces; the first complete line
 * becomes the message. */
static void on_generic(void *user, const char *fmt, ...) {
  busca_xml_errors *x = user;
  if (!x || x->set) return;
  char piece[300];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(piece, sizeof piece, fmt, ap);
  va_end(ap);
  size_t room = sizeof x->pending - 1 - x->pending_len, n = strlen(piece);
  if (n > room) n = room;
  memcpy(x->pending + x->pending_len, piece, n);
  x->pending_len += n;
  x->pending[x->pending_len] = '\0';
  if (strchr(x->pending, '\n') || x->pending_len + 1 >= sizeof x->pending) {
    keep(x, x->pending, 0, 0);
    x->pending_len = 0;
  }
}

/* libxml2 initialises its globals lazily on first use; two threads doing
 * that at once each make a global mutex and one leaks (LeakSanitizer saw it
 * when the first parses of a process ran on two threads). Every reader and
 * writer comes through here first, so the initialisation happens once. */
static pthread_once_t xml_once = PTHREAD_ONCE_INIT;
static void xml_init(void) { xmlInitParser(); }

void busca_xml_errors_begin(busca_xml_errors *x) {
  pthread_once(&xml_once, xml_init);
  x->old_generic = xmlGenericError;
  x->old_generic_ctx = xmlGenericErrorContext;
  x->old_structured = xmlStructuredError;
  x->old_structured_ctx = xmlStructuredErrorContext;
  xmlSetGenericErrorFunc(x, on_generic);
  xmlSetStructuredErrorFunc(x, on_structured);
}

void busca_xml_errors_end(busca_xml_errors *x) {
  if (x->pending_len > 0 && !x->set) keep(x, x->pending, 0, 0);
  x->pending_len = 0;
  xmlSetGenericErrorFunc(x->old_generic_ctx, x->old_generic);
  xmlSetStructuredErrorFunc(x->old_structured_ctx, x->old_structured);
}
