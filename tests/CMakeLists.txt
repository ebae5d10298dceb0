# Every test is a plain program: it exits non-zero and says what failed. No framework.

# hoil_add_test(NAME SOURCE [LABELS ...]): builds SOURCE (relative to the calling folder) and registers it with CTest.
function(hoil_add_test name source)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  hoil_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  add_test(NAME ${name} COMMAND ${name})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(nn)
add_subdirectory(loss)
add_subdirectory(env)
add_subdirectory(rl)
add_subdirectory(data)
add_subdirectory(process)
add_subdirectory(parallel)
add_subdirectory(compile_fail)
add_subdirectory(package)

# libFuzzer targets of the file loaders (tests/fuzz), for clang only: GCC has no libFuzzer.
option(HOIL_BUILD_FUZZERS "Build the libFuzzer targets of the file loaders (needs clang)" OFF)
if(HOIL_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_subdirectory(fuzz)
  else()
    message(WARNING "HOIL_BUILD_FUZZERS is ignored: the fuzz targets need clang, the compiler is "
                    "${CMAKE_CXX_COMPILER_ID} (configure with CXX=clang++)")
  endif()
endif()

# Every public header compiles on its own (and twice in one unit: its include guard works).
file(GLOB_RECURSE public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/hoil/*.hpp)
if(NOT ale_FOUND)
  list(FILTER public_headers EXCLUDE REGEX "/include/hoil/env/ale\\.hpp$")
endif()
if(NOT HOIL_WITH_MPI)
  list(FILTER public_headers EXCLUDE REGEX "/include/hoil/parallel/mpi\\.hpp$")
endif()
set(header_units)
foreach(header IN LISTS public_headers)
  file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR}/include ${header})
  string(MAKE_C_IDENTIFIER ${relative} unit)
  set(unit_file ${CMAKE_CURRENT_BINARY_DIR}/header_units/${unit}.cpp)
  file(CONFIGURE OUTPUT ${unit_file} CONTENT "#include <${relative}>\n#include <${relative}>\n")
  list(APPEND header_units ${unit_file})
endforeach()
add_library(hoil_header_units OBJECT EXCLUDE_FROM_ALL ${header_units})
target_link_libraries(hoil_header_units PRIVATE hoil::hoil $<TARGET_NAME_IF_EXISTS:hoil_ale>
                      $<TARGET_NAME_IF_EXISTS:hoil::mpi>)
target_compile_options(hoil_header_units PRIVATE ${HOIL_WARNINGS})
add_test(NAME headers_compile_alone
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target hoil_header_units --parallel 2)
