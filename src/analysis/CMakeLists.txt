# Analysis: result CSVs into one table, filters, series (mean, standard
# error, median per x), crossovers with bootstrap intervals, line fits.
# Over io's CSV reader; no drawing (that is src/plot), no I/O of its own.
file(GLOB BUSCA_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(busca_analysis STATIC ${BUSCA_ANALYSIS_SOURCES})
target_include_directories(busca_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(busca_analysis PUBLIC busca_io busca_core m)
