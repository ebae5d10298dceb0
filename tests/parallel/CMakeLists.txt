# Data-parallel training: ranks as threads (always), and over MPI where MPI was found.
hoil_add_test(test_parallel_threads threads_test.cpp)

if(HOIL_WITH_MPI AND HOIL_MPIEXEC AND NOT HOIL_SANITIZE)
  hoil_executable(test_parallel_mpi mpi_test.cpp)
  target_link_libraries(test_parallel_mpi PRIVATE hoil::mpi)
  target_include_directories(test_parallel_mpi PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  foreach(ranks 1 2)
    add_test(NAME test_parallel_mpi_${ranks}
             COMMAND ${HOIL_MPIEXEC} -np ${ranks} ${HOIL_MPIEXEC_OPTIONS} $<TARGET_FILE:test_parallel_mpi>)
    set_tests_properties(test_parallel_mpi_${ranks} PROPERTIES PROCESSORS ${ranks} LABELS mpi)
  endforeach()
else()
  # Open MPI's runtime keeps memory to the end of the process, which LeakSanitizer reports: the
  # sanitizer build runs the thread-rank test only.
  foreach(ranks 1 2)
    add_test(NAME test_parallel_mpi_${ranks}
             COMMAND ${CMAKE_COMMAND} -E echo "MPI not found (find_package(MPI) and mpiexec), or a sanitizer build; the MPI test is skipped")
    set_tests_properties(test_parallel_mpi_${ranks} PROPERTIES SKIP_REGULAR_EXPRESSION "the MPI test is skipped")
  endforeach()
endif()
