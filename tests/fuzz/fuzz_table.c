/* fuzz_table.c - CSV text into a busca_table (src/analysis), separator
 * detected, with numeric, needed, optional and filter columns, then grouped
 * into series: a failure has a one-line message (the diag's; the table's
 * whole message may list many columns but has no line break either), kept
 * rows are at most the rows read, NEEDED numeric cells are numbers, and
 * every kept row is in exactly one point of one series. */
#include <math.h>
#include <string.h>

#include "busca_series.h"
#include "busca_table.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  busca_column_spec cols[] = {{"x", "-x", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"y", "-y", BUSCA_COLUMN_NUMERIC | BUSCA_COLUMN_NEEDED},
                              {"g", "--by", BUSCA_COLUMN_OPTIONAL},
                              {"trial", "trial", BUSCA_COLUMN_OPTIONAL}};
  busca_filter f[2];
  busca_diag diag;
  FUZZ_REQUIRE(busca_filter_parse("model=ca", NULL, &f[0], &diag) == BUSCA_OK);
  FUZZ_REQUIRE(busca_filter_parse("model=10^-1", NULL, &f[1], &diag) == BUSCA_OK);
  /* with the filter only when the input names a model column */
  int filtered = size > 0 && (data[0] & 1);
  busca_table_def def = {cols, 4, f, filtered ? 2u : 0u, 0};
  busca_table *t = busca_table_create(&def, &diag);
  FUZZ_REQUIRE(t != NULL);
  memset(&diag, 0, sizeof diag);
  busca_status st = busca_table_read_memory(t, (const char *)data, size, "fuzz.csv", &diag);
  FUZZ_REQUIRE_MESSAGE(st, diag);
  FUZZ_REQUIRE(st == BUSCA_OK || !strchr(busca_table_message(t), '\n'));
  size_t rows = busca_table_rows(t);
  FUZZ_REQUIRE(rows <= busca_table_rows_read(t));
  for (size_t r = 0; r < rows; ++r) {
    FUZZ_REQUIRE(!isnan(busca_table_value(t, r, 0)) && !isnan(busca_table_value(t, r, 1)));
    FUZZ_REQUIRE(busca_table_text(t, r, 2) != NULL && busca_table_row_line(t, r) >= 2);
  }
  size_t by[] = {2};
  busca_series_def sdef = {.x = 0, .y = 1, .by = by, .n_by = 1, .trial = 3};
  busca_series_set set;
  FUZZ_REQUIRE(busca_series_build(t, &sdef, &set, &diag) == BUSCA_OK);
  size_t seen = 0;
  for (size_t s = 0; s < set.count; ++s) {
    size_t in_series = 0;
    for (size_t p = 0; p < set.series[s].n_points; ++p) in_series += set.series[s].points[p].n;
    FUZZ_REQUIRE(in_series == set.series[s].rows);
    seen += in_series;
  }
  FUZZ_REQUIRE(seen == rows);
  busca_series_set_free(&set);
  busca_table_destroy(t);
  return 0;
}
