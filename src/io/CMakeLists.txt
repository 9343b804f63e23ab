# I/O: the only libxml2 and libpng user (CSV, scenario XML, state files, FCD,
# space-time PNGs, SUMO ring networks).
find_package(LibXml2 REQUIRED)
find_package(PNG REQUIRED)
file(GLOB BUSCA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_io STATIC ${BUSCA_IO_SOURCES})
target_include_directories(busca_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_io PUBLIC busca_scenario PRIVATE LibXml2::LibXml2 PNG::PNG)
