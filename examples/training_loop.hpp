// The examples' training loop: iterations with periodic deterministic evaluations (progress on
// stdout, a row of metrics.csv each), the best policy kept, and whole-run checkpoints.
//
// Checkpoints are written atomically (archive.hpp) every `every` environment steps and when
// SIGINT or SIGTERM asks the run to stop, between iterations and after any evaluation due (the
// caller removes the last one when the run has written its results). A run resumed from one
// iterates before its next row, and continues bit for bit: the
// caller's state (the agent's networks, optimizers, generators, environments), the loop's own
// (next evaluation, best so far, elapsed time) and metrics.csv, cut back to the rows it had when
// the checkpoint was written, so a run killed at any moment and resumed writes the same rows and
// the same weights as one never interrupted (only wall_seconds differ).
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <hoil/core/archive.hpp>
#include <hoil/core/error.hpp>
#include <hoil/core/stop_request.hpp>
#include <hoil/parallel/communicator.hpp>

namespace hoil::examples {

struct Statistics {
  double mean = std::nan(""), std = std::nan("");
};

inline Statistics statistics(const std::vector<double>& x) {
  Statistics s{.mean = 0, .std = 0};
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  for (const double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / double(x.size()));
  return s;
}

// The episodes a run with `seed` is evaluated on are seeded from this: hoil-expert's, hoil-gail's,
// hoil-dagger's and every hoil-atari run's (hoil-mujoco's learners share one set, from 2'000'000).
[[nodiscard]] inline std::uint64_t evaluation_seed(std::uint64_t seed) noexcept { return 1'000'000 + seed; }

struct Evaluations {
  std::uint64_t every = 50'000;  // environment steps between evaluations
  std::size_t episodes = 10;
  std::uint64_t seed = 1'000'000;  // evaluation episodes are seeded from this, the same for every run
};

struct TrainingResult {
  Statistics last, best;
  std::uint64_t best_env_steps = 0;
  double wall_seconds = 0;  // the training's, over every process of the run
  // A resumed run: the processes before this one, from their TrainingLoop::process_start to
  // their last checkpoint (0 for a run never interrupted).
  double earlier_seconds = 0;
};

// The whole run's wall time, its data and pretraining included, over every process of a resumed
// run: the earlier processes' up to their checkpoint, and this one's since `process_start`.
inline double whole_run_seconds(const TrainingResult& r, std::chrono::steady_clock::time_point process_start) {
  return r.earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count();
}

inline std::string csv_number(double x) {
  if (std::isnan(x)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Thrown after a signal asked the run to stop and its checkpoint was written.
class Interrupted : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Where and how often a run checkpoints. `settings` describe the run (everything its results
// depend on); a resume refuses a checkpoint written with other settings, naming them.
struct Checkpoints {
  std::filesystem::path file;  // empty: no checkpoints
  std::uint64_t every = 0;     // environment steps between checkpoints; 0: only when a signal asks
  bool resume = false;         // continue from `file`
  nlohmann::json settings;
  std::function<void(ArchiveWriter&)> save;        // the caller's state, at an iteration boundary
  std::function<void(const ArchiveReader&)> load;  // checks everything before it changes anything
};

// The checkpoints of a run whose state is one Checkpointable part (saved under `prefix`) and
// one number the metrics' last column shows (saved as `column`).
template <typename Part>
Checkpoints part_checkpoints(Part& part, std::string prefix, double& column_value, std::string column,
                             const std::filesystem::path& file, std::uint64_t every, bool resume,
                             nlohmann::json settings) {
  return {.file = file,
          .every = every,
          .resume = resume,
          .settings = std::move(settings),
          .save =
              [&part, &column_value, prefix, column](ArchiveWriter& writer) {
                part.save_state(writer, prefix);
                writer.add_scalar<double>(column, column_value);
              },
          .load =
              [&part, &column_value, prefix, column](const ArchiveReader& reader) {
                const double value = reader.scalar<double>(column);
                part.load_state(reader, prefix);
                column_value = value;
              }};
}

// A fresh run would overwrite the unfinished run whose checkpoint `file` is: refused.
inline void refuse_unfinished_run(const std::filesystem::path& file) {
  if (std::filesystem::exists(file)) {
    throw invalid_argument("'" + file.string() +
                           "' holds the checkpoint of an unfinished run: continue it with --resume, or remove it to "
                           "start again");
  }
}

// What a command line says about checkpoints.
struct CheckpointOptions {
  std::uint64_t every = 100'000;  // environment steps; 0: only when a signal asks
  bool resume = false;
};

// The settings on which two runs differ, as "key: a vs b" lines (nested keys as ppo.clip).
inline std::string settings_differences(const nlohmann::json& saved, const nlohmann::json& current) {
  const nlohmann::json a = saved.flatten(), b = current.flatten();
  const auto name = [](std::string pointer) {
    std::ranges::replace(pointer, '/', '.');
    return pointer.substr(1);
  };
  std::string out;
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key)) out += "\n  " + name(key) + ": " + value.dump() + " vs (absent)";
    else if (b[key] != value) out += "\n  " + name(key) + ": " + value.dump() + " vs " + b[key].dump();
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) out += "\n  " + name(key) + ": (absent) vs " + value.dump();
  }
  return out;
}

// Settings a run records since a later version (hoil-gail's demonstrations' CRC): a checkpoint
// written before lacks the key and continues as it did.
inline constexpr std::array<std::string_view, 1> settings_recorded_later = {"demonstration_crc32"};

// A checkpoint continues only the run whose settings it records (every key alike, but for those
// it predates): refused otherwise, with the keys on which they differ.
inline void refuse_other_settings(const ArchiveReader& checkpoint, nlohmann::json settings) {
  const nlohmann::json saved = nlohmann::json::parse(checkpoint.text("run/settings"), nullptr, false);
  if (saved.is_discarded()) checkpoint.fail_field("run/settings", "is not JSON");
  for (const std::string_view key : settings_recorded_later) {
    if (saved.is_object() && !saved.contains(key)) settings.erase(std::string(key));
  }
  if (saved != settings) {
    throw invalid_argument("'" + checkpoint.path().string() +
                           "' was written by a run with other settings (checkpoint vs this command line):" +
                           settings_differences(saved, settings));
  }
}

// Runs `iterate` until `env_steps()` reaches `steps` (or `finished()`), evaluating before the
// first iteration, every `evaluations.every` steps and at the end. Each evaluation becomes a row
// of the metrics file: env_steps, wall_seconds, eval_return_mean, eval_return_std, then
// `extra()`'s text (comma-separated, matching `header`). `save_best` is called whenever an
// evaluation beats every earlier one. Prints one progress line per evaluation.
struct TrainingLoop {
  std::function<std::uint64_t()> env_steps;
  std::function<void()> iterate;
  std::function<std::vector<double>()> evaluate;
  std::function<void()> save_best;
  std::function<std::string()> extra = [] { return std::string(); };
  Checkpoints checkpoints = {};
  // Where this process's share of the whole run began (the caller's data and pretraining come
  // before the loop): a checkpoint records the whole run's time up to it, for whole_run_seconds.
  std::chrono::steady_clock::time_point process_start = std::chrono::steady_clock::now();
  // The ranks of a data-parallel run stop together: a signal seen by any stops every one after
  // the same iteration (each writes its checkpoint). Default: this process alone.
  parallel::Communicator ranks = {};

  TrainingResult run(std::uint64_t steps, const Evaluations& evaluations, const std::filesystem::path& metrics,
                     std::string_view header, const std::function<bool()>& finished = {}) const {
    State state;
    state.result.best.mean = -std::numeric_limits<double>::infinity();
    std::ofstream csv;
    if (!checkpoints.resume && !checkpoints.file.empty()) refuse_unfinished_run(checkpoints.file);
    if (checkpoints.resume) {
      resume(state, metrics);
      csv.open(metrics, std::ios::app);
    } else {
      csv.open(metrics, std::ios::trunc);
      csv << header;
    }
    if (!csv) throw file_error("cannot write '" + metrics.string() + "'");
    const bool checkpointing = !checkpoints.file.empty();
    if (checkpointing) StopRequest::install();
    const std::uint64_t every = checkpoints.every;
    std::uint64_t next_checkpoint = every > 0 ? (env_steps() / every + 1) * every : 0;

    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] {
      return state.seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    const auto done = [&] { return finished ? finished() : env_steps() >= steps; };
    TrainingResult& result = state.result;
    for (;;) {
      const bool last = done();
      if (env_steps() >= state.next_evaluation || last) {
        result.last = statistics(evaluate());
        const std::string more = extra();
        csv << env_steps() << ',' << seconds() << ',' << result.last.mean << ',' << result.last.std
            << (more.empty() ? "" : ",") << more << '\n';
        csv.flush();
        if (!csv) throw file_error("cannot write '" + metrics.string() + "'");
        std::printf("  %9llu steps  %7.1f s  %6.0f steps/s  eval return %8.1f +- %6.1f  %s\n",
                    static_cast<unsigned long long>(env_steps()), seconds(),
                    double(env_steps()) / std::max(seconds(), 1e-9), result.last.mean, result.last.std, more.c_str());
        std::fflush(stdout);
        if (result.last.mean > result.best.mean) {
          result.best = result.last;
          result.best_env_steps = env_steps();
          if (save_best) save_best();
        }
        state.next_evaluation = env_steps() + evaluations.every;
      }
      if (last) break;
      // After the evaluation its steps were due for, so that a resumed run's next row comes
      // after an iteration, as the uninterrupted run's does.
      const bool stop = checkpointing && any_rank_asked_to_stop();
      if (checkpointing && (stop || (every > 0 && env_steps() >= next_checkpoint))) {
        write_checkpoint(state, seconds(), std::filesystem::file_size(metrics));
        if (every > 0) next_checkpoint = (env_steps() / every + 1) * every;
        if (stop) {
          throw Interrupted(hoil::detail::concat("stopped by signal ", StopRequest::signal_number(), " after ", env_steps(),
                                                 " steps; the checkpoint is ", checkpoints.file.string(),
                                                 "; continue with the same command and --resume"));
        }
      }
      iterate();
    }
    result.wall_seconds = seconds();
    return result;
  }

private:
  [[nodiscard]] bool any_rank_asked_to_stop() const {
    double asked = StopRequest::requested() ? 1 : 0;
    ranks.max(std::span<double>(&asked, 1));
    return asked != 0;
  }

  struct State {
    TrainingResult result;
    std::uint64_t next_evaluation = 0;
    double seconds_before = 0;  // wall time before this process took the run over
  };

  void write_checkpoint(const State& state, double seconds, std::uint64_t metrics_bytes) const {
    ArchiveWriter writer;
    writer.add_text("run/settings", checkpoints.settings.dump());
    const TrainingResult& r = state.result;
    writer.add<double>("loop/statistics", std::vector<double>{r.last.mean, r.last.std, r.best.mean, r.best.std});
    writer.add<std::uint64_t>("loop/counters",
                              std::vector<std::uint64_t>{state.next_evaluation, r.best_env_steps, metrics_bytes});
    writer.add_scalar<double>("loop/seconds", seconds);
    writer.add_scalar<double>("loop/whole_seconds", whole_run_seconds(r, process_start));
    checkpoints.save(writer);
    writer.write(checkpoints.file);
  }

  void resume(State& state, const std::filesystem::path& metrics) const {
    const ArchiveReader reader(checkpoints.file);
    refuse_other_settings(reader, checkpoints.settings);
    const auto statistics = reader.values<double>("loop/statistics", 4);
    const auto counters = reader.values<std::uint64_t>("loop/counters", 3);
    const double seconds = reader.finite_values<double>("loop/seconds", 1).front();
    // Checkpoints written before the field existed: their training time, what is known of it.
    const double whole_seconds =
        reader.contains("loop/whole_seconds") ? reader.finite_values<double>("loop/whole_seconds", 1).front() : seconds;
    std::error_code ec;
    const auto size = std::filesystem::file_size(metrics, ec);
    if (ec || size < counters[2]) {
      throw file_error(hoil::detail::concat("'", metrics.string(), "' ", ec ? "is missing" : "is shorter than", " the ",
                                            counters[2], " bytes it had at the checkpoint '", checkpoints.file.string(),
                                            "'; restore it or start the run again"));
    }
    checkpoints.load(reader);
    std::filesystem::resize_file(metrics, counters[2]);
    state.result.last = {statistics[0], statistics[1]};
    state.result.best = {statistics[2], statistics[3]};
    state.next_evaluation = counters[0];
    state.result.best_env_steps = counters[1];
    state.seconds_before = seconds;
    state.result.earlier_seconds = whole_seconds;
    std::printf("resumed from %s at %llu steps (%.1f s of training before)\n", checkpoints.file.c_str(),
                static_cast<unsigned long long>(env_steps()), seconds);
    std::fflush(stdout);
  }
};

}  // namespace hoil::examples
