# Settings shared by the project's own executables (tests, benchmarks, examples); none of this
# reaches users of the installed package.
# GCC 12 reports false (maybe-)uninitialized warnings inside its own AVX-512 intrinsics, inlined
# from Eigen's vectorised functions; they point into the compiler's headers, never ours.
set(HOIL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-maybe-uninitialized -Wno-uninitialized)

if(HOIL_SANITIZE)
  set(HOIL_SANITIZER_FLAGS -fsanitize=${HOIL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
endif()

# hoil_executable(NAME SOURCES...): an executable on hoil::hoil with our warnings (and sanitizers).
function(hoil_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hoil::hoil)
  target_compile_options(${name} PRIVATE ${HOIL_WARNINGS} ${HOIL_SANITIZER_FLAGS})
  target_link_options(${name} PRIVATE ${HOIL_SANITIZER_FLAGS})
endfunction()

# mpiexec for the MPI tests (tests/parallel, examples): HOIL_MPIEXEC, empty where none is found,
# with HOIL_MPIEXEC_OPTIONS, which for Open MPI are --allow-run-as-root (CI runs as root) and
# --oversubscribe (two ranks where fewer slots are free).
find_program(HOIL_MPIEXEC NAMES mpiexec mpirun DOC "mpiexec for the MPI tests")
set(HOIL_MPIEXEC_OPTIONS)
set(HOIL_MPIEXEC_IS_OPEN_MPI OFF)
if(HOIL_MPIEXEC)
  execute_process(COMMAND ${HOIL_MPIEXEC} --version OUTPUT_VARIABLE mpiexec_version ERROR_QUIET)
  if(mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(HOIL_MPIEXEC_IS_OPEN_MPI ON)
    set(HOIL_MPIEXEC_OPTIONS --allow-run-as-root --oversubscribe)
  endif()
endif()
