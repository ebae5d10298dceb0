// MPI as the transport of hoil::parallel::Communicator (optional: link hoil::mpi, which the
// package provides when CMake's find_package(MPI) found MPI at install time).
//
//   int main(int argc, char** argv) {
//     hoil::parallel::MpiSession mpi(argc, argv);   // MPI_Init ... MPI_Finalize
//     settings.ppo.communicator = mpi.world();      // every rank trains the same model
//
// Only the C API is used (MPI_Allgather on bytes), from the thread that initialised MPI; the
// environment pools' threads never call MPI (MPI_THREAD_FUNNELED). An MPI error becomes a
// hoil::error naming the call, instead of MPI's default abort. The session counts the time spent
// in its collectives (which includes waiting for slower ranks).
#pragma once

#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/parallel/launcher.hpp"

namespace hoil::parallel {

namespace detail {
inline void check_mpi(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw error(hoil::detail::concat("hoil::parallel: ", call, " failed: ", std::string(text, std::size_t(length))));
}

// A communicator of the session and the wall time its collectives took.
struct MpiGroup {
  MPI_Comm comm = MPI_COMM_NULL;
  double seconds = 0;
};

inline void mpi_all_gather(void* handle, const void* mine, void* all, std::size_t bytes) {
  if (bytes > std::size_t(INT_MAX)) {
    throw invalid_argument(hoil::detail::concat("hoil::parallel: an all-gather of ", bytes, " bytes per rank is past MPI's int count"));
  }
  auto& group = *static_cast<MpiGroup*>(handle);
  const auto start = std::chrono::steady_clock::now();
  check_mpi(MPI_Allgather(mine, int(bytes), MPI_BYTE, all, int(bytes), MPI_BYTE, group.comm), "MPI_Allgather");
  group.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace detail

// MPI for the lifetime of the object: MPI_Init_thread on construction (unless MPI is already
// initialised) and MPI_Finalize on destruction (if it initialised). world() is a duplicate of
// MPI_COMM_WORLD, so hoil's collectives never match a user's messages.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      detail::check_mpi(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
      owns_mpi_ = true;
    }
    world_ = std::make_unique<detail::MpiGroup>();
    detail::check_mpi(MPI_Comm_dup(MPI_COMM_WORLD, &world_->comm), "MPI_Comm_dup");
    detail::check_mpi(MPI_Comm_set_errhandler(world_->comm, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
    detail::check_mpi(MPI_Comm_rank(world_->comm, &rank_), "MPI_Comm_rank");
    detail::check_mpi(MPI_Comm_size(world_->comm, &size_), "MPI_Comm_size");
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession() {
    MPI_Comm_free(&world_->comm);
    if (owns_mpi_) MPI_Finalize();
  }

  // Every rank of MPI_COMM_WORLD; valid while this session lives.
  [[nodiscard]] Communicator world() const { return Communicator(rank_, size_, &detail::mpi_all_gather, world_.get()); }

  // Ends every rank with `status` (MPI_Abort). For a rank that fails on its own: its
  // MPI_Finalize would wait for ranks that wait in a collective for it.
  [[noreturn]] void abort(int status) const {
    MPI_Abort(world_->comm, status);
    std::abort();  // MPI_Abort does not return
  }

  // Wall time in world()'s collectives so far.
  [[nodiscard]] double seconds_in_collectives() const noexcept { return world_->seconds; }

private:
  bool owns_mpi_ = false;
  std::unique_ptr<detail::MpiGroup> world_;  // on the heap: communicators point at it
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace hoil::parallel
