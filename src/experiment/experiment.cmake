# busca_experiment: the grid of a scenario for both model families (registry
# points, checks, expected rows, CA and SUMO rows) and the local executor
# (threads + worker processes). Layer: core <- measure <- scenario/io <- sumo
# <- experiment <- cli. Built once per SUMO bridge, like busca_sumo:
#   busca_experiment        with busca_sumo (libsumo), or without SUMO
#   busca_experiment_traci  with busca_sumo_traci (linked into busca-gui)
find_package(Threads REQUIRED)
set(BUSCA_EXPERIMENT_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/busca_experiment.c
  ${CMAKE_CURRENT_LIST_DIR}/busca_exec_local.c)
function(busca_experiment_library name sumo_target)
  add_library(${name} STATIC ${BUSCA_EXPERIMENT_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(${name} PUBLIC busca_io busca_scenario Threads::Threads m)
  if(sumo_target)
    target_link_libraries(${name} PUBLIC ${sumo_target})
    target_compile_definitions(${name} PRIVATE BUSCA_HAVE_SUMO=1)
  endif()
endfunction()
#   busca_experiment_ca     without SUMO (linked into busca, which hands
#                           grids with SUMO points to busca-sumo)
busca_experiment_library(busca_experiment_ca "")
if(BUSCA_WITH_SUMO AND TARGET busca_sumo)
  target_compile_definitions(busca_experiment_ca PRIVATE BUSCA_SUMO_SIBLING=1)
endif()
if(BUSCA_WITH_SUMO AND TARGET busca_sumo)
  busca_experiment_library(busca_experiment busca_sumo)
else()
  add_library(busca_experiment ALIAS busca_experiment_ca)
endif()
if(BUSCA_WITH_SUMO AND TARGET busca_sumo_traci)
  busca_experiment_library(busca_experiment_traci busca_sumo_traci)
endif()
