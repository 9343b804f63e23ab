# Observables and space-time buffers over the CA core. No I/O.
file(GLOB BUSCA_MEASURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_measure STATIC ${BUSCA_MEASURE_SOURCES})
target_include_directories(busca_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_measure PUBLIC busca_core)
