// Whether this process was started by an MPI launcher (mpirun/mpiexec of Open MPI or MPICH, srun
// with PMI), read from the variables the launchers set; needs no MPI. A program can then join the
// launcher's group (hoil/parallel/mpi.hpp), and otherwise run alone without initialising MPI.
#pragma once

#include <cstdlib>
#include <string>

namespace hoil::parallel {

[[nodiscard]] inline bool started_by_mpi_launcher() noexcept {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

// The number of processes the launcher started (1 when it says nothing).
[[nodiscard]] inline int launcher_size() noexcept {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(variable)) {
      const int n = std::atoi(value);
      return n > 0 ? n : 1;
    }
  }
  return 1;
}

}  // namespace hoil::parallel
