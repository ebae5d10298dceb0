cmake_minimum_required(VERSION 3.25)
project(hoil VERSION 0.1.0 DESCRIPTION "Heterogeneously observable imitation learning" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HOIL_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(HOIL_BUILD_TESTS "Build the test suite" ${HOIL_IS_TOP_LEVEL})
option(HOIL_BUILD_BENCHMARKS "Build the Google Benchmark targets" ${HOIL_IS_TOP_LEVEL})
option(HOIL_BUILD_EXAMPLES "Build the examples" ${HOIL_IS_TOP_LEVEL})
set(HOIL_SANITIZE "" CACHE STRING "Sanitizers for tests and examples, e.g. address,undefined")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian's MuJoCo 2.2.2 config names /usr/include/libqhull_r and calls find_dependency(OpenGL):
# libqhull-dev and libgl-dev must be installed (scripts/install-deps.sh does it).
find_package(mujoco 2.2 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# HDF5 (demonstration datasets) through pkg-config: Debian's libhdf5-dev ships no CMake package
# config, and CMake's FindHDF5 would make every project that uses hoil enable the C language.
find_package(PkgConfig REQUIRED)
pkg_check_modules(hoil_HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)

add_library(hoil INTERFACE)
add_library(hoil::hoil ALIAS hoil)
target_compile_features(hoil INTERFACE cxx_std_20)
target_include_directories(hoil INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hoil INTERFACE Eigen3::Eigen mujoco::mujoco Threads::Threads PkgConfig::hoil_HDF5)

# Optional MPI transport for data-parallel training (hoil/parallel/mpi.hpp): hoil::mpi is hoil::hoil
# plus MPI's C API, defined where find_package(MPI) finds MPI (Debian: libopenmpi-dev). The C++
# component is asked for only because the project compiles C++; MPI's C++ bindings are not used.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
set(HOIL_WITH_MPI ${MPI_CXX_FOUND})
if(HOIL_WITH_MPI)
  add_library(hoil_mpi INTERFACE)
  add_library(hoil::mpi ALIAS hoil_mpi)
  set_target_properties(hoil_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(hoil_mpi INTERFACE hoil MPI::MPI_CXX)
  target_compile_definitions(hoil_mpi INTERFACE HOIL_WITH_MPI=1)
  install(TARGETS hoil_mpi EXPORT hoilMpiTargets)
  install(EXPORT hoilMpiTargets NAMESPACE hoil:: DESTINATION ${CMAKE_INSTALL_DATADIR}/hoil/cmake)
endif()

# ---- install and package config: find_package(hoil CONFIG) gives hoil::hoil ----
install(TARGETS hoil EXPORT hoilTargets)
install(DIRECTORY include/hoil DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hoilTargets NAMESPACE hoil:: DESTINATION ${CMAKE_INSTALL_DATADIR}/hoil/cmake)
configure_package_config_file(cmake/hoilConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hoilConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/hoil/cmake)
# Header-only: the package fits any architecture.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hoilConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/hoilConfig.cmake ${PROJECT_BINARY_DIR}/hoilConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/hoil/cmake)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hoil)

# ---- our own targets ----
if(HOIL_BUILD_TESTS OR HOIL_BUILD_BENCHMARKS OR HOIL_BUILD_EXAMPLES)
  include(cmake/hoilTargets.cmake)
endif()
if(HOIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOIL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(HOIL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
