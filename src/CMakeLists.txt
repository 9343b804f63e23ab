# Each module: one directory, one library target; dependencies point one way.
add_subdirectory(core)
add_subdirectory(measure)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(plot)
if(BUSCA_WITH_SUMO)
  add_subdirectory(sumo)
endif()
# The MPI executor (optional OpenMPI).
include(${CMAKE_CURRENT_SOURCE_DIR}/experiment/mpi.cmake)
# The experiment engine: grid of a scenario (CA + SUMO) and the local executor.
include(${CMAKE_CURRENT_SOURCE_DIR}/experiment/experiment.cmake)
add_subdirectory(cli)
