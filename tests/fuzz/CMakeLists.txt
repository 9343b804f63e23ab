# Fuzz drivers of the readers of untrusted input. Always: a replay build of
# each driver runs its corpus as a ctest (fuzz_<reader>). With -DBUSCA_FUZZ=ON
# (clang): libFuzzer targets fuzz_<reader>, e.g.
#   ./build-fuzz/tests/fuzz/fuzz_scenario -max_total_time=300 tests/fuzz/corpus/scenario
set(BUSCA_FUZZ_READERS statefile scenario csv table)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_fcd.c)
  list(APPEND BUSCA_FUZZ_READERS fcd)
endif()
# the table reader is src/analysis's, over io's CSV reader
set(BUSCA_FUZZ_LIBS_table busca_analysis)
foreach(reader IN LISTS BUSCA_FUZZ_READERS)
  add_executable(fuzz_${reader}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${reader}.c
                                       ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.c)
  target_link_libraries(fuzz_${reader}_replay PRIVATE busca_io ${BUSCA_FUZZ_LIBS_${reader}})
  add_test(NAME fuzz_${reader}
           COMMAND fuzz_${reader}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
  set_tests_properties(fuzz_${reader} PROPERTIES LABELS fuzz)
  if(BUSCA_FUZZ)
    add_executable(fuzz_${reader} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${reader}.c)
    target_link_libraries(fuzz_${reader} PRIVATE busca_io ${BUSCA_FUZZ_LIBS_${reader}})
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
