# SUMO tests (label `sumo`): the bridge over libsumo and libtraci, and ring
# networks (they need SUMO's netconvert). One ctest entry per case; each case
# writes its files under its own directory in this build directory.
find_package(LibXml2 REQUIRED)

# SUMO_HOME for SUMO's data files; LSan suppressions for leaks inside SUMO's
# libraries (used when built with BUSCA_SANITIZE).
set(BUSCA_SUMO_TEST_ENV
  SUMO_HOME=/usr/share/sumo
  LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0)
set(BUSCA_SUMO_TEST_DEFS
  BUSCA_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}"
  BUSCA_NET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../net")

set(BUSCA_BRIDGE_CASES
  lifecycle bad_network bad_option second_start before_start pending restart
  stops vtype vtype_additional read_modes handles counters routes gui child_killed
  collisions subset_modes)

add_executable(test_bridge ${CMAKE_CURRENT_SOURCE_DIR}/test_bridge.c)
target_link_libraries(test_bridge PRIVATE busca_sumo_bridge busca_io)
target_compile_definitions(test_bridge PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_BRIDGE_CASES)
  add_test(NAME sumo_bridge_${case} COMMAND test_bridge ${case})
  set_tests_properties(sumo_bridge_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 120)
endforeach()

# The same cases over libtraci: each starts a `sumo` child on a free port.
add_executable(test_bridge_traci ${CMAKE_CURRENT_SOURCE_DIR}/test_bridge.c)
target_link_libraries(test_bridge_traci PRIVATE busca_sumo_bridge_traci busca_io)
target_compile_definitions(test_bridge_traci PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_BRIDGE_CASES)
  add_test(NAME sumo_bridge_traci_${case} COMMAND test_bridge_traci ${case})
  set_tests_properties(sumo_bridge_traci_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 120)
endforeach()

set(BUSCA_NET_CASES
  defaults check partition ids xy write write_bad_dir write_bad_program
  sumo_loads xy_matches_sumo
  repo_ring500_1 repo_ring500_2 repo_ring5120_1 repo_ring5120_2)

add_executable(test_net ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_net.c)
target_link_libraries(test_net PRIVATE busca_io busca_sumo_bridge LibXml2::LibXml2)
target_compile_definitions(test_net PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_NET_CASES)
  add_test(NAME sumo_net_${case} COMMAND test_net ${case})
  set_tests_properties(sumo_net_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 120)
endforeach()

# The network cache (busca_net_cache.h): every case in its own fresh directory.
set(BUSCA_NET_CACHE_CASES name default_dir reuse errors concurrent)
add_executable(test_net_cache ${CMAKE_CURRENT_SOURCE_DIR}/../unit/test_net_cache.c)
target_link_libraries(test_net_cache PRIVATE busca_io)
target_compile_definitions(test_net_cache PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_NET_CACHE_CASES)
  add_test(NAME sumo_net_cache_${case} COMMAND test_net_cache ${case})
  set_tests_properties(sumo_net_cache_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 120)
endforeach()
include(${CMAKE_CURRENT_SOURCE_DIR}/cosim_cases.cmake)
