# The MPI executor (busca_exec_mpi) under mpirun, when busca is built with
# MPI: every case with 2 ranks and with 4 (--oversubscribe: more ranks than
# cores). As root, OpenMPI's mpirun needs the two ALLOW_RUN_AS_ROOT
# variables. Included from tests/CMakeLists.txt.
if(BUSCA_HAVE_MPI)
  set(BUSCA_MPI_CASES order shard empty few error emit_error cancel setup ca launched)
  add_executable(test_exec_mpi ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_exec_mpi.c)
  target_link_libraries(test_exec_mpi busca_exec_mpi busca_io)
  set(BUSCA_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                    OMPI_MCA_rmaps_base_oversubscribe=1)
  if(BUSCA_SANITIZE)
    # OpenMPI's own allocations at MPI_Init are never freed.
    list(APPEND BUSCA_MPI_ENV ASAN_OPTIONS=detect_leaks=0)
  endif()
  foreach(case IN LISTS BUSCA_MPI_CASES)
    foreach(n 2 4)
      add_test(NAME exec_mpi_${case}_n${n}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe
                       ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_exec_mpi> ${case})
      # a session directory of its own: concurrent mpiruns (ctest -j) race
      # to create the shared /tmp/ompi.HOST.UID ("File exists", orte_init
      # fails), and a test writes only below its own directory
      set(session ${CMAKE_CURRENT_BINARY_DIR}/mpi-sessions/${case}_n${n})
      file(MAKE_DIRECTORY ${session})
      set_tests_properties(exec_mpi_${case}_n${n} PROPERTIES LABELS mpi TIMEOUT 120
                           ENVIRONMENT "${BUSCA_MPI_ENV};OMPI_MCA_orte_tmpdir_base=${session}")
    endforeach()
  endforeach()
endif()
