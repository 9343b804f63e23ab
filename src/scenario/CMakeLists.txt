# Parameters (one key table for files, flags and sweep axes), runs, sweeps.
find_package(Threads REQUIRED)
file(GLOB BUSCA_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_scenario STATIC ${BUSCA_SCENARIO_SOURCES})
target_include_directories(busca_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_scenario PUBLIC busca_measure Threads::Threads)
