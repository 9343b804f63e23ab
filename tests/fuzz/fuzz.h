/* fuzz.h - what busca's fuzz drivers share. Each fuzz_<reader>.c defines
 * LLVMFuzzerTestOneInput for one reader of untrusted input. Built with
 * -DBUSCA_FUZZ=ON (clang) they are libFuzzer targets; otherwise they link
 * with replay_main.c, which runs them over tests/fuzz/corpus/<reader>/ as a
 * ctest (under ASan + UBSan in CI). A driver aborts (FUZZ_REQUIRE) when a
 * reader breaks its contract: an error without a message, a success that
 * returns impossible values. */
#ifndef BUSCA_FUZZ_H
#define BUSCA_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "busca_status.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_REQUIRE(cond)                                                      \
  do {                                                                          \
    if (!(cond)) {                                                              \
      fprintf(stderr, "%s:%d: contract broken: %s\n", __FILE__, __LINE__, #cond); \
      abort();                                                                  \
    }                                                                           \
  } while (0)

/* A failed call must say why, in one line. */
#define FUZZ_REQUIRE_MESSAGE(st, diag)                                               \
  FUZZ_REQUIRE((st) == BUSCA_OK ||                                                   \
               ((diag).message[0] != '\0' && !strchr((diag).message, '\n')))

#endif
