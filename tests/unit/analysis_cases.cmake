# src/analysis unit tests: one ctest entry per case of test_analysis.c.
# Included from tests/CMakeLists.txt.
set(BUSCA_ANALYSIS_CASES
  values filters table_columns table_filters table_errors series_groups stats
  crossover_logistic crossover_step crossover_none crossover_authors crossover_coverage
  crossover_coverage_paired crossover_pairing crossover_errors fit_line fit_errors)
add_executable(test_analysis ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_analysis.c)
target_link_libraries(test_analysis busca_analysis)
foreach(case IN LISTS BUSCA_ANALYSIS_CASES)
  add_test(NAME analysis_${case} COMMAND test_analysis ${case})
  set_tests_properties(analysis_${case} PROPERTIES LABELS analysis)
endforeach()
