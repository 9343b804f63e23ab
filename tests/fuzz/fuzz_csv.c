/* fuzz_csv.c - the CSV reader (busca_csv_reader): reads every record to the
 * end or to an error with a one-line message; fields are NUL-terminated
 * strings and offsets never go backwards or past the input. */
#include <string.h>

#include "busca_csv.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_csv_reader *r = busca_csv_reader_open_memory((const char *)data, size, "fuzz.csv", &diag);
  FUZZ_REQUIRE(r != NULL);
  int64_t offset = 0;
  for (int records = 0; records < 100000; ++records) {
    int eof = 0;
    memset(&diag, 0, sizeof diag);
    busca_status st = busca_csv_reader_next(r, &eof, &diag);
    FUZZ_REQUIRE_MESSAGE(st, diag);
    if (st != BUSCA_OK || eof) break;
    size_t n = busca_csv_reader_field_count(r);
    for (size_t i = 0; i < n; ++i) FUZZ_REQUIRE(busca_csv_reader_field(r, i) != NULL);
    FUZZ_REQUIRE(busca_csv_reader_line(r) >= 1);
    int64_t now = busca_csv_reader_offset(r);
    FUZZ_REQUIRE(now >= offset && now <= (int64_t)size);
    offset = now;
  }
  busca_csv_reader_close(r);
  return 0;
}
