# Co-simulation controller cases (label sumo), one ctest entry each, and the
# `busca sumo` command-line cases. Uses BUSCA_SUMO_TEST_ENV / _DEFS from
# CMakeLists.txt (SUMO_HOME, LSan suppressions for SUMO's own leaks).
set(BUSCA_COSIM_CASES
  board board_coarse too_close full spacing long_run routes fcd reproducible errors no_control
  first_bus_boards stop_wrap replay records lanes_bulk lazy)

add_executable(test_cosim ${CMAKE_CURRENT_SOURCE_DIR}/test_cosim.c)
target_link_libraries(test_cosim PRIVATE busca_sumo busca_io)
target_compile_definitions(test_cosim PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_COSIM_CASES)
  add_test(NAME sumo_cosim_${case} COMMAND test_cosim ${case})
  set_tests_properties(sumo_cosim_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300)
endforeach()

set(BUSCA_COSIM_CLI_CASES help bad_values run_outputs scenario grid grid_resume grid_errors outputs
    fcd_loads timeseries gui net_cache)
foreach(case IN LISTS BUSCA_COSIM_CLI_CASES)
  add_test(NAME sumo_cli_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cosim_cli.sh $<TARGET_FILE:busca> ${case}
            ${CMAKE_CURRENT_BINARY_DIR}/cosim_cli_${case} ${CMAKE_CURRENT_SOURCE_DIR}/../data/sumo)
  set_tests_properties(sumo_cli_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300)
endforeach()

# sumo-gui under xvfb-run (label gui): skipped (77) when xvfb-run is missing.
add_test(NAME sumo_cli_gui_xvfb
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cosim_cli.sh $<TARGET_FILE:busca> gui_xvfb
          ${CMAKE_CURRENT_BINARY_DIR}/cosim_cli_gui_xvfb ${CMAKE_CURRENT_SOURCE_DIR}/../data/sumo)
set_tests_properties(sumo_cli_gui_xvfb PROPERTIES
  LABELS "sumo;gui" ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300 SKIP_RETURN_CODE 77)

# busca sumo -c (the controller of a user's scenario): the hand-made
# network of tests/data/netsim, built by netconvert at test time into the
# build tree (fixture netsim_net), then one ctest entry per rule.
set(BUSCA_NETSIM_DATA ${CMAKE_CURRENT_SOURCE_DIR}/../data/netsim)
set(BUSCA_NETSIM_NET_DIR ${CMAKE_CURRENT_BINARY_DIR}/netsim_net)
add_test(NAME sumo_netsim_network
  COMMAND sh -c "rm -rf '${BUSCA_NETSIM_NET_DIR}' && mkdir -p '${BUSCA_NETSIM_NET_DIR}' && netconvert -c '${BUSCA_NETSIM_DATA}/cross.netccfg' -o '${BUSCA_NETSIM_NET_DIR}/cross.net.xml' && cp '${BUSCA_NETSIM_DATA}/cross.rou.xml' '${BUSCA_NETSIM_DATA}/cross.add.xml' '${BUSCA_NETSIM_DATA}/cross.sumocfg' '${BUSCA_NETSIM_NET_DIR}/'")
set_tests_properties(sumo_netsim_network PROPERTIES
  LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" FIXTURES_SETUP netsim_net TIMEOUT 120)

set(BUSCA_NETSIM_CASES
  first_bus full_bus too_late dwell dwell_cell route_end scheduled teleports lanes lines
  bus_types sigma insertion_delay headways arrivals cell_blocked waits full_queue)
add_executable(test_netsim ${CMAKE_CURRENT_SOURCE_DIR}/test_netsim.c)
target_link_libraries(test_netsim PRIVATE busca_sumo busca_io)
target_compile_definitions(test_netsim PRIVATE ${BUSCA_SUMO_TEST_DEFS}
  BUSCA_NETSIM_NET="${BUSCA_NETSIM_NET_DIR}/cross.net.xml")
foreach(case IN LISTS BUSCA_NETSIM_CASES)
  add_test(NAME sumo_netsim_${case} COMMAND test_netsim ${case})
  set_tests_properties(sumo_netsim_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" FIXTURES_REQUIRED netsim_net TIMEOUT 300)
endforeach()

set(BUSCA_NETSIM_CLI_CASES help ring_row cross errors adlershof interrupt)
foreach(case IN LISTS BUSCA_NETSIM_CLI_CASES)
  add_test(NAME sumo_netsim_cli_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/netsim_cli.sh $<TARGET_FILE:busca> ${case}
            ${CMAKE_CURRENT_BINARY_DIR}/netsim_cli_${case} ${BUSCA_NETSIM_NET_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios)
  set_tests_properties(sumo_netsim_cli_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" FIXTURES_REQUIRED netsim_net TIMEOUT 300)
endforeach()
add_test(NAME sumo_netsim_cli_gui_xvfb
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/netsim_cli.sh $<TARGET_FILE:busca> gui_xvfb
          ${CMAKE_CURRENT_BINARY_DIR}/netsim_cli_gui_xvfb ${BUSCA_NETSIM_NET_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios)
set_tests_properties(sumo_netsim_cli_gui_xvfb PROPERTIES
  LABELS "sumo;gui" ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" FIXTURES_REQUIRED netsim_net TIMEOUT 300
  SKIP_RETURN_CODE 77)

# pickup = sumo: SUMO's own persons and onDemand stops (busca_ptsim).
set(BUSCA_PTSIM_CASES wait queue capacity too_close no_passengers reproducible same_problem on_demand
    errors)
add_executable(test_ptsim ${CMAKE_CURRENT_SOURCE_DIR}/test_ptsim.c)
target_link_libraries(test_ptsim PRIVATE busca_sumo busca_io)
target_compile_definitions(test_ptsim PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_PTSIM_CASES)
  add_test(NAME sumo_ptsim_${case} COMMAND test_ptsim ${case})
  set_tests_properties(sumo_ptsim_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300)
endforeach()

# busca sweep on grids of both families (the experiment engine, issue 6)
foreach(case IN ITEMS mixed_rows jobs_bytes worker_death interrupt flags
                     pickup_rows pickup_mixed pickup_refusals)
  add_test(NAME sumo_engine_${case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/engine_cli.sh $<TARGET_FILE:busca> ${case}
            ${CMAKE_CURRENT_BINARY_DIR}/engine_cli_${case})
  set_tests_properties(sumo_engine_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300)
endforeach()

# The controller's rows and per-step records on six configurations, byte for
# byte against tests/data/sumo/cosim_golden.txt (skipped, 77, on another SUMO
# version). `sh cosim_golden.sh BUSCA DIR GOLDEN --write` makes it afresh.
add_test(NAME sumo_cosim_golden
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cosim_golden.sh $<TARGET_FILE:busca>
          ${CMAKE_CURRENT_BINARY_DIR}/cosim_golden ${CMAKE_CURRENT_SOURCE_DIR}/../data/sumo/cosim_golden.txt)
set_tests_properties(sumo_cosim_golden PROPERTIES
  LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300 SKIP_RETURN_CODE 77)
