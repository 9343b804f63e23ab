# Unit tests: one executable per module, one ctest entry per case.
add_executable(test_core ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_core.c)
target_link_libraries(test_core busca_scenario)
include(${CMAKE_CURRENT_SOURCE_DIR}/unit/core_cases.cmake)
foreach(case IN LISTS BUSCA_CORE_CASES)
  add_test(NAME core_${case} COMMAND test_core ${case})
endforeach()

foreach(fragment io_cases atomic_cases sweep_cases fcd_cases analysis_cases plot_cases
                 mpi_cases exec_cases number_cases observe_cases)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${fragment}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/unit/${fragment}.cmake)
  endif()
endforeach()

add_subdirectory(fuzz)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(BUSCA_WITH_SUMO AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sumo/CMakeLists.txt)
  add_subdirectory(sumo)
endif()
