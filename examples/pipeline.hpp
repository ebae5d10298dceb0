// The steps the example programs share: training a policy with periodic deterministic
// evaluations (progress on stdout, DIR/metrics.csv, the best policy kept), rolling a policy out
// into a dataset, and the HOIL process's preparation on a MuJoCo task (expert, demonstrations,
// pi_1 by GAIL on O_E, initial data), each step cached in a work folder.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/process/adversarial_imitation.hpp>
#include <hoil/process/hoil_data.hpp>

#include "ppo_defaults.hpp"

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

struct Evaluations {
  std::uint64_t every = 50'000;  // environment steps between evaluations
  std::size_t episodes = 10;
  std::uint64_t seed = 1'000'000;  // evaluation episodes are seeded from this, the same for every run
};

struct TrainingResult {
  Statistics last, best;
  std::uint64_t best_env_steps = 0;
  double wall_seconds = 0;
};

// Runs `iterate` until `env_steps()` reaches `steps`, evaluating before the first iteration,
// every `evaluations.every` steps and at the end. Each evaluation becomes a row of `csv`: the
// columns env_steps, wall_seconds, eval_return_mean, eval_return_std, then `extra()`'s text
// (comma-separated, matching the header the caller wrote). `save_best` is called whenever an
// evaluation beats every earlier one. Prints one progress line per evaluation.
struct TrainingLoop {
  std::function<std::uint64_t()> env_steps;
  std::function<void()> iterate;
  std::function<std::vector<double>()> evaluate;
  std::function<void()> save_best;
  std::function<std::string()> extra = [] { return std::string(); };

  TrainingResult run(std::uint64_t steps, const Evaluations& evaluations, std::ostream& csv,
                     const std::function<bool()>& finished = {}) const {
    TrainingResult result;
    result.best.mean = -std::numeric_limits<double>::infinity();
    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    std::uint64_t next = 0;
    const auto done = [&] { return finished ? finished() : env_steps() >= steps; };
    for (;;) {
      const bool last = done();
      if (env_steps() >= next || last) {
        result.last = statistics(evaluate());
        const std::string more = extra();
        csv << env_steps() << ',' << seconds() << ',' << result.last.mean << ',' << result.last.std
            << (more.empty() ? "" : ",") << more << '\n';
        csv.flush();
        std::printf("  %9llu steps  %7.1f s  %6.0f steps/s  eval return %8.1f +- %6.1f  %s\n",
                    static_cast<unsigned long long>(env_steps()), seconds(),
                    double(env_steps()) / std::max(seconds(), 1e-9), result.last.mean, result.last.std, more.c_str());
        std::fflush(stdout);
        if (result.last.mean > result.best.mean) {
          result.best = result.last;
          result.best_env_steps = env_steps();
          if (save_best) save_best();
        }
        next = env_steps() + evaluations.every;
      }
      if (last) break;
      iterate();
    }
    result.wall_seconds = seconds();
    return result;
  }
};

inline std::string csv_number(double x) {
  if (std::isnan(x)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Rolls `act` (the environment -> its action) out for `episodes` episodes of a MuJoCo task and
// records every view of every step, printing a line per episode; `returns` receives each
// episode's return. Episode e is reset with a seed derived from (seed, 1000 + e).
template <typename Task, typename Act>
data::Dataset record_episodes(Act&& act, std::size_t episodes, std::uint64_t seed, std::string policy,
                              std::string settings, std::vector<double>& returns) {
  using Env = mujoco::Environment<Task>;
  using View = data::View;
  data::Dataset dataset;
  dataset.spec = data::spec_for<Env>({View::expert, View::learner, View::full});
  dataset.metadata = {.dataset_id = "", .task = std::string(Task::name), .seed = seed, .policy = std::move(policy),
                      .settings = std::move(settings), .hoil_version = ""};
  Env env;
  for (std::size_t e = 0; e < episodes; ++e) {
    const std::uint64_t episode_seed = Rng::derive(seed, 1000 + e).next();
    env.reset(episode_seed);
    data::EpisodeRecorder recorder(dataset.spec, episode_seed);
    const auto observe = [&] {
      const auto expert = env.expert_view(env.state());
      const auto learner = env.learner_view(env.state());
      recorder.observe({std::span<const float>(expert), std::span<const float>(learner), std::span<const float>(env.state())});
    };
    observe();
    double total = 0;
    for (;;) {
      const auto action = act(env);
      const StepResult r = env.step(action);
      total += r.reward;
      recorder.act(action, r.reward, r.terminated, r.truncated);
      observe();
      if (r.terminated || r.truncated) break;
    }
    dataset.episodes.push_back(std::move(recorder).finish());
    returns.push_back(total);
    std::printf("  episode %3zu/%zu  return %8.1f  steps %zu\n", e + 1, episodes, total,
                static_cast<std::size_t>(dataset.episodes.back().rewards.size()));
    std::fflush(stdout);
  }
  return dataset;
}

// GAIL on one view of a MuJoCo task: how the HOIL process trains pi_1 on O_E (paper section 3.2),
// and hoil-gail's learner.
template <typename Task, typename Side>
struct GailOnView {
  using Base = mujoco::Environment<Task>;
  using Env = SingleView<Base, Side>;
  static constexpr std::size_t features = Env::observation_space::flat_size(), actions = Task::action_size;
  using Learner = process::AdversarialImitation<Env, nn::Mlp<float, nn::Tanh, features, 64, 64, actions>,
                                                nn::Mlp<float, nn::Tanh, features, 64, 64, 1>,
                                                rl::GaussianHead<float, actions>,
                                                nn::Mlp<float, nn::Tanh, features + actions, 100, 100, 1>>;
};

}  // namespace hoil::examples
