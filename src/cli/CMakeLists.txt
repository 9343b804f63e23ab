# The busca command: uses only the modules' public headers.
file(GLOB BUSCA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(busca ${BUSCA_CLI_SOURCES})
target_link_libraries(busca PRIVATE busca_experiment_ca busca_exec_mpi busca_io busca_analysis
                      busca_plot)
# SUMO_HOME for a run whose environment has none: the SUMO this busca is
# built with (the directory above its CMake package, e.g. /usr/share/sumo).
if(SUMO_DIR)
  get_filename_component(BUSCA_SUMO_HOME "${SUMO_DIR}" DIRECTORY)
else()
  set(BUSCA_SUMO_HOME /usr/share/sumo)
endif()
# busca-sumo: the same command with libsumo in process. busca itself does not
# link SUMO (libsumo pulls in ~200 shared libraries: 0.2 s of CPU and 65 MB
# at every start of every command) and hands `busca sumo` to busca-sumo
# from its own directory (cli_exec_sibling).
if(BUSCA_WITH_SUMO AND TARGET busca_sumo)
  add_executable(busca-sumo ${BUSCA_CLI_SOURCES})
  target_link_libraries(busca-sumo PRIVATE busca_experiment busca_exec_mpi busca_io busca_analysis
                        busca_plot busca_sumo)
  target_compile_definitions(busca-sumo PRIVATE BUSCA_HAVE_SUMO=1
                             BUSCA_SUMO_HOME="${BUSCA_SUMO_HOME}")
  target_compile_definitions(busca PRIVATE BUSCA_SUMO_PROGRAM="busca-sumo")
  add_dependencies(busca busca-sumo)
endif()

# busca-gui: the same command over libtraci (busca_sumo_traci), so that
# `busca sumo --gui` can watch the run in a sumo-gui child; `busca sumo --gui`
# re-executes it from its own directory, so it is built with busca.
if(BUSCA_WITH_SUMO AND TARGET busca_sumo_traci)
  add_executable(busca-gui ${BUSCA_CLI_SOURCES})
  target_link_libraries(busca-gui PRIVATE busca_experiment_traci busca_exec_mpi busca_io busca_analysis
                        busca_plot
                        busca_sumo_traci)
  target_compile_definitions(busca-gui PRIVATE BUSCA_HAVE_SUMO=1 BUSCA_SUMO_GUI=1
                             BUSCA_SUMO_HOME="${BUSCA_SUMO_HOME}")
  add_dependencies(busca busca-gui)
endif()
