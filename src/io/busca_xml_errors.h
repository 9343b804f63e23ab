/* busca_xml_errors.h - libxml2's messages routed into busca's diagnostics.
 *
 * libxml2 reports some errors outside any parser context - encoding
 * conversion ("input conversion failed due to input error"), I/O ("encoder
 * error"), the text writer - through its generic and structured error
 * handlers, which print to stderr by default. busca_xml_errors_begin
 * installs, on the calling thread, handlers that keep the first error in
 * *x and print nothing; busca_xml_errors_end puts back the handlers that
 * were there. Every busca reader and writer brackets its libxml2 calls with
 * the pair. libxml2 keeps these handlers per thread, so threads that parse
 * at the same time do not see each other's errors. Per-context handlers
 * (a parser context's serror, a text reader's structured handler) feed the
 * same record through busca_xml_errors_note, so the first error of either
 * kind is the one reported. Used by the io module only. */
#ifndef BUSCA_XML_ERRORS_H
#define BUSCA_XML_ERRORS_H

#include <stddef.h>

#include <libxml/xmlerror.h>
#include <libxml/xmlversion.h>

#if LIBXML_VERSION >= 21200
typedef const xmlError *busca_xml_error_ptr;
#else
typedef xmlErrorPtr busca_xml_error_ptr;
#endif

typedef struct busca_xml_errors {
  int set;          /* an error was kept */
  long line;        /* its line, 0 when libxml2 gave none */
  char message[300];
  /* generic-handler text of the current line */
  char pending[300];
  size_t pending_len;
  /* the handlers to put back */
  xmlGenericErrorFunc old_generic;
  void *old_generic_ctx;
  xmlStructuredErrorFunc old_structured;
  void *old_structured_ctx;
} busca_xml_errors;

/* Empties the record (nothing kept). */
void busca_xml_errors_clear(busca_xml_errors *x);

/* Installs the keeping handlers on this thread (x must stay valid until
 * busca_xml_errors_end). Does not clear what x already kept. */
void busca_xml_errors_begin(busca_xml_errors *x);

/* Puts back the handlers busca_xml_errors_begin found. */
void busca_xml_errors_end(busca_xml_errors *x);

/* Keeps e when it is the first error (warnings are ignored); usable as
 * the body of a per-context structured handler. */
void busca_xml_errors_note(busca_xml_errors *x, busca_xml_error_ptr e);

#endif
