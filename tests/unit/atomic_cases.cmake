# Outputs that never harm (busca_atomic) and locked FILE.partial tables
# (busca_resume): one ctest entry per case of test_atomic.c, each in its own
# mkdtemp directory under the build's tests directory.
set(BUSCA_ATOMIC_CASES fifo device symlink dangling stdout socket check install
    resume_lock resume_symlink resume_fifo)
add_executable(test_atomic ${CMAKE_SOURCE_DIR}/tests/unit/test_atomic.c)
target_link_libraries(test_atomic busca_io)
foreach(case IN LISTS BUSCA_ATOMIC_CASES)
  add_test(NAME atomic_${case} COMMAND test_atomic ${case}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
