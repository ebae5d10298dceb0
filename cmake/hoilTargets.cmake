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
