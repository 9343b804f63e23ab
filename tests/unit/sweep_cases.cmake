# Sweeps (busca_sweep) and the `busca sweep` command (cli_sweep_main).
# Included from tests/CMakeLists.txt; one ctest entry per case.
set(BUSCA_SWEEP_CASES
    threads direct lockstep resume cancel error result_error progress limits
    cli_output cli_resume cli_interrupt cli_bad_path cli_bad_args cli_help)
# the command's source is compiled in: the cases run `busca sweep` in process
add_executable(test_sweep ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_sweep.c
                          ${PROJECT_SOURCE_DIR}/src/cli/cli_sweep.c
                          ${PROJECT_SOURCE_DIR}/src/cli/cli_common.c)
target_include_directories(test_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(test_sweep busca_experiment busca_exec_mpi busca_io)
foreach(case IN LISTS BUSCA_SWEEP_CASES)
  add_test(NAME sweep_${case} COMMAND test_sweep ${case})
endforeach()
# every scenarios/*.xml parses and passes the point checks
add_test(NAME sweep_scenarios COMMAND test_sweep scenarios ${PROJECT_SOURCE_DIR}/scenarios)
