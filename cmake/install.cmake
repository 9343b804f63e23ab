# install.cmake - `cmake --install build --prefix P` and `cpack -G DEB`.
#
# Installs: bin/busca (and bin/busca-sumo, bin/busca-gui beside it, which
# `busca sumo` and `busca sumo --gui` re-execute from busca's own directory), the static libraries of the
# simulation (busca_core, busca_measure, busca_scenario) and of its files
# (busca_io: CSV, scenario XML, state files, FCD), their public headers under
# include/busca/, lib/pkgconfig/busca.pc, the man page busca(1) generated from
# --help, and the README, MODEL choices included, as share/doc/busca.
include(GNUInstallDirs)

install(TARGETS busca RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(sibling busca-sumo busca-gui)
  if(TARGET ${sibling})
    install(TARGETS ${sibling} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

set(BUSCA_INSTALL_LIBS busca_io busca_scenario busca_measure busca_core)
install(TARGETS ${BUSCA_INSTALL_LIBS} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# public headers: every header of those modules but their internals
set(BUSCA_PUBLIC_HEADERS)
foreach(dir core measure scenario io)
  file(GLOB hs ${PROJECT_SOURCE_DIR}/src/${dir}/busca_*.h)
  foreach(h IN LISTS hs)
    get_filename_component(name ${h} NAME)
    if(NOT name MATCHES "_internal\\.h$" AND NOT name STREQUAL "busca_batch_vec.h")
      list(APPEND BUSCA_PUBLIC_HEADERS ${h})
    endif()
  endforeach()
endforeach()
install(FILES ${BUSCA_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/busca)

# pkg-config: the libraries in link order, libxml2 and libpng for busca_io
set(BUSCA_PC_LIBS "")
foreach(lib IN LISTS BUSCA_INSTALL_LIBS)
  string(APPEND BUSCA_PC_LIBS " -l${lib}")
endforeach()
file(RELATIVE_PATH BUSCA_PC_UP ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" BUSCA_PC_UP "${BUSCA_PC_UP}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/busca.pc.in ${PROJECT_BINARY_DIR}/busca.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/busca.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the man page, from the built busca's --help texts
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/busca.1
  COMMAND ${CMAKE_COMMAND} -DBUSCA=$<TARGET_FILE:busca> -DOUT=${PROJECT_BINARY_DIR}/busca.1
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/busca_man.cmake
  DEPENDS busca ${PROJECT_SOURCE_DIR}/cmake/busca_man.cmake
  COMMENT "busca(1) from busca --help")
add_custom_target(busca_man ALL DEPENDS ${PROJECT_BINARY_DIR}/busca.1)
install(FILES ${PROJECT_BINARY_DIR}/busca.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# CPack: a Debian package with its run-time dependencies declared (what
# `ldd busca busca-sumo busca-gui` needs, by Debian 12 package: libsumocpp.so and
# libtracicpp.so are in the package sumo, which also brings sumo-gui and
# netconvert; sumo-tools holds SUMO_HOME's tools and schemas)
set(CPACK_PACKAGE_NAME busca)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "busca maintainers <busca@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "bus-car cellular automaton (Dailisan & Lim 2020) and its SUMO coupling")
set(CPACK_PACKAGE_DESCRIPTION
    "busca runs the bus-car mixed-traffic cellular automaton of Dailisan & Lim (Physica A 2020): scenarios, parameter sweeps on all cores, plots and crossover analysis, FCD traces, and a co-simulation driving SUMO buses with the same pickup rules.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # busca_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.34), libstdc++6, libxml2 (>= 2.9), libpng16-16, libcairo2 (>= 1.16), libfontconfig1")
if(BUSCA_WITH_SUMO AND TARGET busca_sumo)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", sumo")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "sumo-tools, fonts-dejavu-core")
else()
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core")
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
