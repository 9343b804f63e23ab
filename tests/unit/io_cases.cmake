# io module unit tests: one ctest entry per case of test_io.c.
# Included from tests/CMakeLists.txt; test data lives in tests/data/io.
find_package(PNG REQUIRED)
find_package(LibXml2 REQUIRED)
find_package(Threads REQUIRED)
add_executable(test_io ${CMAKE_SOURCE_DIR}/tests/unit/test_io.c)
target_link_libraries(test_io busca_io PNG::PNG LibXml2::LibXml2 Threads::Threads)
target_compile_definitions(test_io PRIVATE BUSCA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
set(BUSCA_IO_CASES
  csv_header registry_ranges registry_families csv_roundtrip csv_double csv_reader csv_separator csv_scan csv_text
  atomic_commit atomic_abort
  state_valid state_malformed state_apply
  scenario_values scenario_range scenario_bad_key scenario_bad_value
  scenario_malformed scenario_point scenario_encoding
  png_write png_exact
  trajectory_writer timeseries_writer hook_list)
foreach(case IN LISTS BUSCA_IO_CASES)
  add_test(NAME io_${case} COMMAND test_io ${case}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
