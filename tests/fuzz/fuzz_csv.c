/* fuzz_csv.c - the CSV reader (busca_csv_reader), with ',' and with the
 * separator found from the header line: reads every record to the end or
 * to an error with a one-line message; fields are NUL-terminated strings,
 * offsets never go backwards or past the input, and a detected separator
 * is ',' or ';' once the first record is read. */
#include <string.h>

#include "busca_csv.h"
#include "fuzz.h"

static void read_all(const uint8_t *data, size_t size, char separator) {
  busca_diag diag;
  memset(&diag, 0, sizeof diag);
  busca_csv_reader *r = busca_csv_reader_open_memory((const char *)data, size, "fuzz.csv", &diag);
  FUZZ_REQUIRE(r != NULL);
  FUZZ_REQUIRE(busca_csv_reader_set_separator(r, separator, &diag) == BUSCA_OK);
  int64_t offset = 0;
  for (int records = 0; records < 100000; ++records) {
    int eof = 0;
    memset(&diag, 0, sizeof diag);
    busca_status st = busca_csv_reader_next(r, &eof, &diag);
    FUZZ_REQUIRE_MESSAGE(st, diag);
    if (st != BUSCA_OK || eof) break;
    char sep = busca_csv_reader_separator(r);
    FUZZ_REQUIRE(separator ? sep == separator : (sep == ',' || sep == ';'));
    size_t n = busca_csv_reader_field_count(r);
    for (size_t i = 0; i < n; ++i) FUZZ_REQUIRE(busca_csv_reader_field(r, i) != NULL);
    FUZZ_REQUIRE(busca_csv_reader_line(r) >= 1);
    int64_t now = busca_csv_reader_offset(r);
    FUZZ_REQUIRE(now >= offset && now <= (int64_t)size);
    offset = now;
  }
  busca_csv_reader_close(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  read_all(data, size, ',');
  read_all(data, size, 0);
  return 0;
}
