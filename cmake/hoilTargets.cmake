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

# The optional ALE adapter (hoil/env/ale.hpp), where ALE's C++ library is installed (e.g.
# -DCMAKE_PREFIX_PATH=<ALE prefix>): hoil_ale links ALE for test_env_ale and for hoil-atari's
# --rom. ALE's config exports <prefix>/include/ale while its headers include "ale/...", so
# hoil_ale adds <prefix>/include too. hoil itself never builds or ships ALE (GPL-2.0).
find_package(ale CONFIG QUIET)
if(ale_FOUND)
  get_target_property(ale_include_dirs ale::ale-lib INTERFACE_INCLUDE_DIRECTORIES)
  set(ale_include_parents)
  foreach(dir IN LISTS ale_include_dirs)
    cmake_path(GET dir PARENT_PATH parent)
    list(APPEND ale_include_parents ${parent})
  endforeach()
  add_library(hoil_ale INTERFACE)
  target_link_libraries(hoil_ale INTERFACE ale::ale-lib)
  target_include_directories(hoil_ale SYSTEM INTERFACE ${ale_include_parents})
endif()
