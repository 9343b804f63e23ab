# Figures: line plots and space-time diagrams as SVG, PDF or PNG through
# cairo (the only cairo user), over busca_io (atomic outputs) and
# busca_measure (space-time buffers).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
file(GLOB BUSCA_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_plot STATIC ${BUSCA_PLOT_SOURCES})
target_include_directories(busca_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_plot PUBLIC busca_io PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG m)
