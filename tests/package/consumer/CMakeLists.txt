# A separate project that uses an installed hoil the way a user would.
cmake_minimum_required(VERSION 3.25)
project(hoil_consumer LANGUAGES CXX)
find_package(hoil 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hoil::hoil)
# Where hoil was installed with MPI: hoil::mpi gives the MPI transport (run alone here).
if(TARGET hoil::mpi)
  add_executable(consumer_mpi mpi_main.cpp)
  target_link_libraries(consumer_mpi PRIVATE hoil::mpi)
endif()
