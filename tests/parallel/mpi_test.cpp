// Data-parallel training over MPI: run by mpiexec on 1 and on 2 ranks (tests/parallel/CMakeLists.txt),
// every rank runs the checks of data_parallel_checks.hpp on MPI_COMM_WORLD; a rank exits non-zero
// when one of its checks failed.
#include "check.hpp"
#include "hoil/parallel/mpi.hpp"
#include "parallel/data_parallel_checks.hpp"

int main(int argc, char** argv) {
  hoil::parallel::MpiSession mpi(argc, argv);
  const hoil::parallel::Communicator world = mpi.world();
  const std::string name = "test_parallel_mpi (rank " + std::to_string(world.rank()) + " of " + std::to_string(world.size()) + ")";
  const int status = hoil::test::run(name.c_str(), [&] {
    if (world.alone()) hoil::test::check_alone_is_default(world);
    hoil::test::run_data_parallel_checks(world);
  });
  // A rank that failed alone (an exception between collectives) must not leave the others waiting.
  if (status != 0 && !world.alone()) mpi.abort(status);
  return status;
}
