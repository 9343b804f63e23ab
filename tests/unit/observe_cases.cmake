# The one observation path (busca_observe.h): table, accumulator, the CA as
# records. Included from tests/CMakeLists.txt; one ctest entry per case of
# test_observe.c.
set(BUSCA_OBSERVE_CASES table window wait_list ca_records readme)
add_executable(test_observe ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_observe.c)
target_link_libraries(test_observe busca_io)
target_compile_definitions(test_observe PRIVATE BUSCA_README="${CMAKE_SOURCE_DIR}/README.md")
foreach(case IN LISTS BUSCA_OBSERVE_CASES)
  add_test(NAME observe_${case} COMMAND test_observe ${case})
endforeach()
