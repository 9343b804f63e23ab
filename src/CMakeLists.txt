# Each module: one directory, one library target; dependencies point one way.
add_subdirectory(core)
add_subdirectory(measure)
add_subdirectory(scenario)
add_subdirectory(io)
if(BUSCA_WITH_SUMO)
  add_subdirectory(sumo)
endif()
add_subdirectory(cli)
