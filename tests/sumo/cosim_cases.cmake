# Co-simulation controller cases (label sumo), one ctest entry each, and the
# `busca sumo` command-line cases. Uses BUSCA_SUMO_TEST_ENV / _DEFS from
# CMakeLists.txt (SUMO_HOME, LSan suppressions for SUMO's own leaks).
set(BUSCA_COSIM_CASES
  board board_coarse too_close full spacing long_run routes fcd reproducible errors no_control
  first_bus_boards replay)

add_executable(test_cosim ${CMAKE_CURRENT_SOURCE_DIR}/test_cosim.c)
target_link_libraries(test_cosim PRIVATE busca_sumo busca_io)
target_compile_definitions(test_cosim PRIVATE ${BUSCA_SUMO_TEST_DEFS})
foreach(case IN LISTS BUSCA_COSIM_CASES)
  add_test(NAME sumo_cosim_${case} COMMAND test_cosim ${case})
  set_tests_properties(sumo_cosim_${case} PROPERTIES
    LABELS sumo ENVIRONMENT "${BUSCA_SUMO_TEST_ENV}" TIMEOUT 300)
endforeach()

set(BUSCA_COSIM_CLI_CASES help bad_values run_outputs scenario grid grid_resume grid_errors outputs
    fcd_loads gui)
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
