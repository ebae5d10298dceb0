// TrainingLoop's whole-run time over a resume: a run whose process began 1000 s before its loop
// (its data and pretraining, as hoil-atari's) checkpoints, and the loop that resumes from that
// checkpoint reports those 1000 s among the earlier processes' time (whole_run_seconds), while
// the training's wall_seconds stays the loops' own.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "check.hpp"
#include "training_loop.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A loop of one env step per iteration that checkpoints after every step (its caller's state is
// the step count alone).
hoil::examples::TrainingResult run_loop(const fs::path& dir, std::uint64_t steps, bool resume, Clock::time_point start,
                                        std::uint64_t& env_steps) {
  const hoil::examples::TrainingLoop loop{
      .env_steps = [&] { return env_steps; },
      .iterate = [&] { ++env_steps; },
      .evaluate = [] { return std::vector<double>{1.0}; },
      .save_best = [] {},
      .checkpoints = {.file = dir / "checkpoint",
                      .every = 1,
                      .resume = resume,
                      .settings = {{"test", "training_loop"}},
                      .save = [&](hoil::ArchiveWriter& w) { w.add_scalar<std::uint64_t>("steps", env_steps); },
                      .load = [&](const hoil::ArchiveReader& r) { env_steps = r.scalar<std::uint64_t>("steps"); }},
      .process_start = start};
  return loop.run(steps, {.every = 1, .episodes = 1, .seed = 1}, dir / "metrics.csv", "env_steps,wall_seconds,eval_return_mean,eval_return_std\n");
}

}  // namespace

int main(int argc, char** argv) {
  return hoil::test::run("training_loop", [&] {
    const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "hoil_training_loop_test";
    fs::remove_all(dir);
    fs::create_directories(dir);

    std::uint64_t steps = 0;
    const hoil::examples::TrainingResult first = run_loop(dir, 3, false, Clock::now() - std::chrono::seconds(1000), steps);
    HOIL_CHECK_MSG(first.earlier_seconds == 0, "a run never resumed has earlier_seconds " + std::to_string(first.earlier_seconds));
    HOIL_CHECK(fs::exists(dir / "checkpoint"));  // the caller, not the loop, removes the last one

    steps = 0;
    const Clock::time_point start = Clock::now();
    const hoil::examples::TrainingResult second = run_loop(dir, 6, true, start, steps);
    const double whole = hoil::examples::whole_run_seconds(second, start);
    std::printf("resumed: earlier processes %.3f s, whole run %.3f s, training %.3f s, %llu steps\n",
                second.earlier_seconds, whole, second.wall_seconds, static_cast<unsigned long long>(steps));
    HOIL_CHECK(steps == 6);
    HOIL_CHECK_MSG(second.earlier_seconds >= 1000 && second.earlier_seconds < 1100,
                   "the earlier process began 1000 s before its loop; earlier_seconds is " + std::to_string(second.earlier_seconds));
    HOIL_CHECK_MSG(whole >= second.earlier_seconds, "whole_run_seconds leaves out the earlier processes");
    HOIL_CHECK_MSG(second.wall_seconds < 100, "the training's wall_seconds counts the earlier process's setup: " +
                                                  std::to_string(second.wall_seconds));
    fs::remove_all(dir);
  });
}
