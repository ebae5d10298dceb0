# libFuzzer targets, one per loader (HOIL_BUILD_FUZZERS=ON, clang only): every input must load or
# throw a hoil::error naming the file; a crash, another exception or a sanitizer report is a
# finding, and the input that caused it is saved under artifacts/. hoil_fuzz_seeds writes the seed
# corpora (small valid files from our own writers) into seeds/ at build time; `ctest -L fuzz` runs
# each target for HOIL_FUZZ_SECONDS, growing corpus/<target>/ from them.
include(CheckCXXSourceCompiles)

set(HOIL_FUZZ_SECONDS 60 CACHE STRING "How long ctest -L fuzz runs each fuzz target, in seconds")
set(HOIL_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
check_cxx_source_compiles([[
  #include <cstddef>
  #include <cstdint>
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] HOIL_HAS_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT HOIL_HAS_LIBFUZZER)
  message(FATAL_ERROR "HOIL_BUILD_FUZZERS: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer; on Debian 12 "
                      "install libclang-rt-14-dev (clang 14's runtime libraries)")
endif()

# Our warnings, less GCC's own options that clang does not know.
set(fuzz_warnings ${HOIL_WARNINGS})
list(REMOVE_ITEM fuzz_warnings -Wno-maybe-uninitialized)

set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_executable(hoil_fuzz_seeds seeds.cpp)
target_link_libraries(hoil_fuzz_seeds PRIVATE hoil::hoil)
target_compile_options(hoil_fuzz_seeds PRIVATE ${fuzz_warnings})
add_custom_command(OUTPUT ${seeds}/written
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${seeds}
  COMMAND hoil_fuzz_seeds ${seeds}
  COMMAND ${CMAKE_COMMAND} -E touch ${seeds}/written
  DEPENDS hoil_fuzz_seeds
  COMMENT "Writing the fuzz targets' seed corpora")
add_custom_target(hoil_fuzz_corpus DEPENDS ${seeds}/written)

function(hoil_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hoil::hoil)
  target_compile_options(${name} PRIVATE ${fuzz_warnings} ${HOIL_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${HOIL_FUZZ_FLAGS})
  add_dependencies(${name} hoil_fuzz_corpus)
endfunction()

# Forged seals: dataset files sealed again after mutation, so that the mutations reach libhdf5's
# parser. Built for runs by hand (README, "Fuzzing"), not run by ctest: what it finds is mostly
# inside libhdf5, which is not robust against crafted files.
hoil_fuzz_target(hoil_fuzz_dataset_hdf5 dataset_fuzz.cpp)
target_compile_definitions(hoil_fuzz_dataset_hdf5 PRIVATE HOIL_FUZZ_RESEAL)

# The seeds of each target: its own folder, or (the structure-aware dataset target, whose input
# is a recipe, not a file) none.
set(seeds_archive ${seeds}/archive)
set(seeds_parameters ${seeds}/parameters)
set(seeds_dataset ${seeds}/dataset)
set(seeds_checkpoint ${seeds}/checkpoint)
set(seeds_dataset_structure)
foreach(loader archive parameters dataset dataset_structure checkpoint)
  set(target hoil_fuzz_${loader})
  hoil_fuzz_target(${target} ${loader}_fuzz.cpp)
  # The working corpus comes first: libFuzzer adds what it finds there, never to the seeds.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${loader} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  add_test(NAME fuzz_${loader}
           COMMAND ${target} -max_total_time=${HOIL_FUZZ_SECONDS} -timeout=30 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${loader}-
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus/${loader} ${seeds_${loader}})
  math(EXPR limit "${HOIL_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz_${loader} PROPERTIES LABELS fuzz TIMEOUT ${limit})
endforeach()
