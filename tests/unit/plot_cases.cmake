# Figure module unit tests (src/plot: line plots, space-time diagrams): one
# ctest entry per case of test_plot.c. Included from tests/CMakeLists.txt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
set(BUSCA_PLOT_CASES
    formats svg_words png_size legend_best ticks markup names edges placements
    spacetime_layout spacetime_figure spacetime_errors)
add_executable(test_plot ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_plot.c)
target_link_libraries(test_plot busca_plot PkgConfig::CAIRO)
foreach(case IN LISTS BUSCA_PLOT_CASES)
  add_test(NAME plot_${case} COMMAND test_plot ${case})
endforeach()
