// The training examples under an MPI launcher: `mpirun -np N hoil-mujoco ...` trains one model on
// N processes (hoil/parallel). Rank 0 writes the run's files into the output folder as a single
// process would; rank k writes its own metrics and its own checkpoint into OUT/rank-k, and its
// progress lines into OUT/rank-k/log.txt. Started without a launcher, a program is one process and
// MPI is never initialised. Built without MPI, a launch of several processes is refused.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <hoil/core/error.hpp>
#include <hoil/parallel/communicator.hpp>
#include <hoil/parallel/launcher.hpp>
#ifdef HOIL_WITH_MPI
#include <hoil/parallel/mpi.hpp>
#endif

namespace hoil::examples {

class ProcessGroup {
public:
  ProcessGroup(int& argc, char**& argv, const char* program) {
    if (!parallel::started_by_mpi_launcher()) return;
#ifdef HOIL_WITH_MPI
    (void)program;
    session_.emplace(argc, argv);
    communicator_ = session_->world();
#else
    (void)argc, (void)argv;
    if (parallel::launcher_size() > 1) {
      throw invalid_argument(std::string(program) + " was built without MPI (CMake did not find it), so it cannot train "
                             "over " + std::to_string(parallel::launcher_size()) + " processes; install libopenmpi-dev and rebuild");
    }
#endif
  }

  [[nodiscard]] const parallel::Communicator& communicator() const noexcept { return communicator_; }
  [[nodiscard]] bool leader() const noexcept { return communicator_.rank() == 0; }

  // Wall time this process spent in collectives (waiting for the other ranks included).
  [[nodiscard]] double seconds_in_collectives() const noexcept {
#ifdef HOIL_WITH_MPI
    if (session_) return session_->seconds_in_collectives();
#endif
    return 0;
  }

  // A program's exit status, after every rank has settled it: a failure (other than a stop that
  // every rank made together, 130) ends the other ranks too, which may be waiting for this one.
  [[nodiscard]] int finish(int status) const {
#ifdef HOIL_WITH_MPI
    if (session_ && !communicator_.alone() && status != 0 && status != 130) session_->abort(status);
#endif
    return status;
  }

  // This rank's output folder inside the run's `out`; a follower's progress goes to its log.
  [[nodiscard]] std::filesystem::path own_folder(const std::filesystem::path& out) const {
    if (leader()) return out;
    const std::filesystem::path folder = out / ("rank-" + std::to_string(communicator_.rank()));
    std::filesystem::create_directories(folder);
    if (std::freopen((folder / "log.txt").c_str(), "a", stdout) == nullptr) {
      throw file_error("cannot write '" + (folder / "log.txt").string() + "'");
    }
    return folder;
  }

private:
#ifdef HOIL_WITH_MPI
  std::optional<parallel::MpiSession> session_;
#endif
  parallel::Communicator communicator_;
};

// A training example's main(): joins the launcher's group (if any), then returns
// group.finish(run(argc, argv, group)); a group that cannot be joined is reported as `program`'s
// error (status 2).
template <typename Run>
int run_in_process_group(const char* program, int argc, char** argv, Run&& run) {
  try {
    const ProcessGroup group(argc, argv, program);
    return group.finish(run(argc, argv, group));
  } catch (const hoil::error& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
}

}  // namespace hoil::examples
