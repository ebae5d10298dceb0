// hoil::mpi from the installed package: one process joins MPI_COMM_WORLD alone and sums.
#include <cstdio>
#include <vector>

#include <hoil/parallel/mpi.hpp>

int main(int argc, char** argv) {
  hoil::parallel::MpiSession mpi(argc, argv);
  const hoil::parallel::Communicator world = mpi.world();
  std::vector<double> values{1.5, -2.0};
  world.sum(std::span<double>(values));
  if (world.size() != 1 || values[0] != 1.5 || values[1] != -2.0) {
    std::fprintf(stderr, "consumer_mpi: a world of %d ranks summed to %g, %g; expected 1 rank and 1.5, -2\n",
                 world.size(), values[0], values[1]);
    return 1;
  }
  std::puts("consumer_mpi: hoil::mpi works");
  return 0;
}
