# Command-line tests: the busca command as a user runs it (exit codes, one-
# line errors, no half-written outputs, determinism, stored answers).
set(BUSCA_CLI_CASES
  help no_args default_run summary numbers did_you_mean exit_codes degenerate
  scenario_run bad_values bad_files no_partial_output
  determinism state_run outputs spacetime sweep_threads regression full_bus bench_cases
  lockstep)
foreach(case IN LISTS BUSCA_CLI_CASES)
  add_test(NAME cli_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_${case} PROPERTIES LABELS cli)
endforeach()

# busca plot: averaged series, figures (SVG, PDF, PNG), legends, filters,
# separators, errors.
foreach(case IN ITEMS help table_means stored_tables missing_values filters separator figures
                      legend errors no_partial_output)
  add_test(NAME plot_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(plot_${case} PROPERTIES LABELS cli)
endforeach()

# busca analyze: crossover and fit on synthetic CSVs with known answers,
# errors, the paper's alpha* from stored rows, and a small real sweep.
foreach(case IN ITEMS help crossover fit errors paper_rho04 real_sweep)
  add_test(NAME analyze_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/analyze_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(analyze_${case} PROPERTIES LABELS "cli;analysis")
endforeach()

# The helper scripts of scenarios/ (joins.awk, results-stage.sh's fine_merge) on
# synthetic CSVs with known answers.
foreach(case IN ITEMS joins fine_merge)
  add_test(NAME scripts_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(scripts_${case} PROPERTIES LABELS cli)
endforeach()

# busca run --fcd and busca fcd: round trip, errors, SUMO's schema (skipped, 77,
# without xmllint from libxml2-utils).
foreach(case IN ITEMS help roundtrip bad_values truncated schema loads)
  add_test(NAME fcd_cli_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fcd_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(fcd_cli_${case} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()

# Outputs that never harm: FIFOs, private device nodes, symlinks, dangling
# links, stdout, full disks, two sweeps on one output (77 = skipped: not root).
foreach(case IN ITEMS fifo device symlink dangling stdout full two_sweeps)
  add_test(NAME outputs_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/outputs_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(outputs_${case} PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# libxml2's messages as one-line diagnostics: broken encodings.
foreach(case IN ITEMS scenario fcd)
  add_test(NAME xml_errors_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xml_errors_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(xml_errors_${case} PROPERTIES LABELS cli)
endforeach()

# Beyond one machine (issue 6.4): resume after kill -9 at random moments,
# shards + busca merge, busca sweep under mpirun (77 = skipped: no MPI).
set(BUSCA_DIST_CASES merge merge_errors shards sigkill)
if(BUSCA_HAVE_MPI)
  list(APPEND BUSCA_DIST_CASES mpi mpi_sigkill mpi_sumo)
endif()
foreach(case IN LISTS BUSCA_DIST_CASES)
  add_test(NAME dist_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/dist_test.sh ${case} $<TARGET_FILE:busca>
                   ${CMAKE_SOURCE_DIR} "$<$<BOOL:${BUSCA_HAVE_MPI}>:${MPIEXEC_EXECUTABLE}>")
  set_tests_properties(dist_${case} PROPERTIES LABELS "cli;dist" SKIP_RETURN_CODE 77 TIMEOUT 600
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# The installed tool: cmake --install into a private prefix (binaries,
# static libraries, headers, busca.pc, busca(1)) and a C program built with
# pkg-config against it; cpack -G DEB's control fields and contents.
# Not in sanitizer or fuzzing builds: their libraries need the sanitizer
# runtime, which an embedding program built with plain pkg-config flags lacks.
if(NOT BUSCA_SANITIZE AND NOT BUSCA_FUZZ)
  foreach(case IN ITEMS tree deb)
    add_test(NAME install_${case}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${case} ${CMAKE_BINARY_DIR}
                     ${CMAKE_SOURCE_DIR})
    set_tests_properties(install_${case} PROPERTIES LABELS install SKIP_RETURN_CODE 77
                         TIMEOUT 600)
  endforeach()
endif()
