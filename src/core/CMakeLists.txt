# The CA core: rules, road, sidewalk, RNG. No I/O; links only libm.
file(GLOB BUSCA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_core STATIC ${BUSCA_CORE_SOURCES})
target_include_directories(busca_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_core PUBLIC m)
