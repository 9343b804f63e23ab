# What a user types and what busca says back: numbers (10^E, A/B), the
# default bus fraction, the summary's reading, refusals and warnings, "did
# you mean". Included from tests/CMakeLists.txt; one ctest entry per case.
add_executable(test_number ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_number.c
                           ${PROJECT_SOURCE_DIR}/src/cli/cli_common.c)
target_include_directories(test_number PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(test_number busca_io)
foreach(case IN ITEMS parse params reading sanity suggest)
  add_test(NAME number_${case} COMMAND test_number ${case})
endforeach()
