# FCD reader and analysis (busca_fcd_read.h) and the CA's FCD writer
# (busca_fcd.h). Included from tests/CMakeLists.txt; one ctest entry per
# case of test_fcd.c; data in tests/data/fcd.
set(BUSCA_FCD_CASES
    parse_memory parse_file errors geometry big_lines truncated window spacetime_buffer
    roundtrip_one_lane roundtrip_two_lanes constant_memory)
add_executable(test_fcd ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_fcd.c)
target_link_libraries(test_fcd busca_io)
target_compile_definitions(test_fcd PRIVATE BUSCA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
foreach(case IN LISTS BUSCA_FCD_CASES)
  add_test(NAME fcd_${case} COMMAND test_fcd ${case}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
