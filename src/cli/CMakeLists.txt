# The busca command: uses only the modules' public headers.
file(GLOB BUSCA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(busca ${BUSCA_CLI_SOURCES})
target_link_libraries(busca PRIVATE busca_io)
if(BUSCA_WITH_SUMO AND TARGET busca_sumo)
  target_link_libraries(busca PRIVATE busca_sumo)
  target_compile_definitions(busca PRIVATE BUSCA_HAVE_SUMO=1)
endif()
