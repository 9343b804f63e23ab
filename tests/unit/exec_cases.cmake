# busca_exec_local on a toy grid (threads and worker processes).
add_executable(test_exec_local ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_exec_local.c)
target_link_libraries(test_exec_local busca_experiment)
foreach(case IN ITEMS order processes failure worker_death cancel)
  add_test(NAME exec_local_${case} COMMAND test_exec_local ${case})
  set_tests_properties(exec_local_${case} PROPERTIES TIMEOUT 120)
endforeach()
