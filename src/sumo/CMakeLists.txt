# SUMO bridge: the only C++ in busca. One source, built twice:
#   busca_sumo_bridge        libsumo, SUMO inside the process (the default)
#   busca_sumo_bridge_traci  libtraci, a sumo / sumo-gui child over a socket
# Sources are listed explicitly; other targets of this directory (the C
# controller) are added below this block by their owners.
find_package(SUMO CONFIG REQUIRED PATHS /usr/share/sumo/cmake $ENV{SUMO_HOME}/cmake)

add_library(busca_sumo_bridge STATIC ${CMAKE_CURRENT_SOURCE_DIR}/busca_sumo_bridge.cpp)
target_include_directories(busca_sumo_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_sumo_bridge PUBLIC busca_core PRIVATE SUMO::libsumocpp)

add_library(busca_sumo_bridge_traci STATIC ${CMAKE_CURRENT_SOURCE_DIR}/busca_sumo_bridge.cpp)
target_include_directories(busca_sumo_bridge_traci PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(busca_sumo_bridge_traci PRIVATE BUSCA_SUMO_TRACI=1)
target_link_libraries(busca_sumo_bridge_traci PUBLIC busca_core PRIVATE SUMO::libtracicpp)

# Read-path benchmark (not a test): getters over cached ids vs subscriptions,
# on a 28,160 m single-lane ring with 1024 vehicles and 64 edges.
add_executable(bench_bridge ${CMAKE_CURRENT_SOURCE_DIR}/bench_bridge.c)
target_link_libraries(bench_bridge PRIVATE busca_sumo_bridge)
target_compile_definitions(bench_bridge PRIVATE
  BUSCA_BENCH_NET="${CMAKE_CURRENT_SOURCE_DIR}/../../net/ring5120_1.net.xml")
# The same over libtraci (give fewer steps: each getter is a socket round trip).
add_executable(bench_bridge_traci ${CMAKE_CURRENT_SOURCE_DIR}/bench_bridge.c)
target_link_libraries(bench_bridge_traci PRIVATE busca_sumo_bridge_traci)
target_compile_definitions(bench_bridge_traci PRIVATE
  BUSCA_BENCH_NET="${CMAKE_CURRENT_SOURCE_DIR}/../../net/ring5120_1.net.xml")
include(${CMAKE_CURRENT_SOURCE_DIR}/cosim.cmake)
