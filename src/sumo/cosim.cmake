# The co-simulation controller (C) over the bridge, and its benchmark.
#   busca_sumo        controller + libsumo bridge (linked into `busca`)
#   busca_sumo_traci  the same over libtraci (a sumo / sumo-gui child), linked
#                     into `busca-gui` (src/cli), which `busca sumo --gui` runs
#   bench_cosim       coupling overhead: coupled run vs plain SUMO stepping
add_library(busca_sumo STATIC ${CMAKE_CURRENT_SOURCE_DIR}/busca_cosim.c)
target_include_directories(busca_sumo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_sumo PUBLIC busca_sumo_bridge busca_io m)

add_library(busca_sumo_traci STATIC ${CMAKE_CURRENT_SOURCE_DIR}/busca_cosim.c)
target_include_directories(busca_sumo_traci PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_sumo_traci PUBLIC busca_sumo_bridge_traci busca_io m)

add_executable(bench_cosim ${CMAKE_CURRENT_SOURCE_DIR}/bench_cosim.c)
target_link_libraries(bench_cosim PRIVATE busca_sumo)

# The controller of a user's scenario (busca sumo -c), in both builds.
target_sources(busca_sumo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/busca_netsim.c)
target_sources(busca_sumo_traci PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/busca_netsim.c)

# pickup = sumo: SUMO's own persons and onDemand stops on the ring (busca_cosim).
target_sources(busca_sumo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/busca_ptsim.c)
target_sources(busca_sumo_traci PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/busca_ptsim.c)
