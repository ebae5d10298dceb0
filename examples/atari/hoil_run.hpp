// The HOIL process on a built-in arcade game (hoil-atari --algo iwre, gail, iw, gail-rand,
// iw-rand, bc): demonstrations of the scripted expert on O_E (the 84 x 84 x 4 screen), pi_1 and
// its initial data on both views, then pi_2 on the RAM with the chosen algorithm.
//
// pi_1 is "directly provided" (paper section 3.2: it "can be directly provided by any sources"):
// the scripted expert taking a uniformly random action with probability --pi1-epsilon, so that
// its occupancy is the paper's mixture of an expert part and a non-expert part. It reads the
// game's state, not the screen; the algorithms run here use pi_1 only through its data (LBC,
// which needs a teacher on pixels, is not offered). The data stay in memory (a frame stack is
// 28,224 values; 20 episodes of each kind come to a few GB as floats) and are made afresh from
// --data-seed by every run, in seconds.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <hoil/algorithms.hpp>
#include <hoil/env/arcade.hpp>
#include <hoil/process/atari_networks.hpp>
#include <hoil/process/hoil_data.hpp>

#include "../pipeline.hpp"
#include "atari_ppo.hpp"
#include "options.hpp"
#include "play.hpp"

namespace hoil::examples {

// What the demonstrations and the initial data may take in memory, in bytes: `gigabytes` when
// positive (--data-memory), else what the machine has available now (Linux's MemAvailable;
// unlimited where that cannot be read). A frame stack is 28 KB as bytes and 113 KB as floats, so
// a few hundred long lives fill the machine; past the limit the run stops with a message instead
// of being killed by the kernel.
inline double data_memory_limit(double gigabytes) {
  if (gigabytes > 0) return gigabytes * 1e9;
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kilobytes = 0;
  while (meminfo >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024;
  }
  return std::numeric_limits<double>::infinity();
}

// The bytes recorded data take until their matrices are built: the views as bytes, then as floats.
struct DataMemory {
  double limit;
  double used = 0;
};

// Episodes of the training environment (an episode ends with a life) played by `act` (RAM ->
// action) as instances (view; action) of each step, for the views asked for; the returns per
// episode. Episode e's game is seeded from (seed, e) when it starts a new game. `what` names the
// data in the error thrown when they would take more than `memory` has left.
template <typename Game, typename Act>
std::vector<double> record_instances(Act&& act, std::size_t episodes, std::uint64_t seed, Matrix<float>* expert,
                                     Matrix<float>* learner, const char* what, DataMemory& memory) {
  constexpr std::size_t pixels = arcade::FrameStack::size, ram = arcade::ram_size;
  const double bytes_per_step = double((expert ? pixels : 0) + (learner ? ram : 0)) * (1 + sizeof(float)) + 2 * sizeof(float);
  ArcadeEnvironment<Game> env;
  std::vector<std::uint8_t> frames, memories;
  std::vector<float> actions;
  std::vector<double> returns;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(Rng::derive(seed, e).next());
    double total = 0;
    for (;;) {
      const auto& state = env.state();
      memory.used += bytes_per_step;
      if (memory.used > memory.limit) {
        throw invalid_argument(hoil::detail::concat(
            "--episodes ", episodes, ": the ", what, " would take more than ", memory.limit / 1e9,
            " GB of memory (reached in life ", e + 1, ", after ", actions.size(), " steps); ask for fewer lives or "
            "set --data-memory (GB) higher"));
      }
      if (expert) frames.insert(frames.end(), state.frames.begin(), state.frames.end());
      if (learner) memories.insert(memories.end(), state.ram.begin(), state.ram.end());
      const int action = act(state.ram);
      actions.push_back(float(action));
      const StepResult r = env.step(action);
      total += r.reward;
      if (r.terminated || r.truncated) break;
    }
    returns.push_back(total);
  }
  const auto n = Eigen::Index(actions.size());
  const auto with_actions = [&](const std::vector<std::uint8_t>& values, std::size_t features, Matrix<float>& out) {
    out.resize(Eigen::Index(features + 1), n);
    out.topRows(Eigen::Index(features)) =
        Eigen::Map<const Matrix<std::uint8_t>>(values.data(), Eigen::Index(features), n).cast<float>();
    out.bottomRows(1) = Eigen::Map<const Matrix<float>>(actions.data(), 1, n);
  };
  if (expert) with_actions(frames, pixels, *expert);
  if (learner) with_actions(memories, ram, *learner);
  return returns;
}

// The algorithms hoil-atari runs through the HOIL process.
using AtariAlgorithms = AlgorithmList<algo::IWRE, algo::GAIL, algo::IW, algo::GAIL_Rand, algo::IW_Rand, algo::BC>;

template <typename Game, typename Algorithm>
int run_hoil(const AtariOptions& o) {
  using Env = ArcadeEnvironment<Game>;
  using Networks = process::AtariNetworks<Env>;
  std::filesystem::create_directories(o.out);
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  process::HoilData data;
  DataMemory memory{.limit = data_memory_limit(o.data_memory_gb)};
  typename Game::Expert expert(Rng::derive(o.data_seed, 1).next());
  const std::vector<double> demo_returns = record_instances<Game>(
      [&](const arcade::RamBytes& ram) { return expert.act(ram); }, o.episodes, Rng::derive(o.data_seed, 2).next(),
      &data.demonstrations, nullptr, "demonstrations", memory);
  typename Game::Expert pi1(Rng::derive(o.data_seed, 3).next(), o.pi1_epsilon);
  const std::vector<double> initial_returns = record_instances<Game>(
      [&](const arcade::RamBytes& ram) { return pi1.act(ram); }, o.episodes, Rng::derive(o.data_seed, 4).next(),
      &data.initial_expert, &data.initial_learner, "demonstrations and the initial data", memory);
  const Statistics demo = statistics(demo_returns), initial = statistics(initial_returns);
  const auto demo_steps = static_cast<long long>(data.demonstrations.cols());
  const auto initial_steps = static_cast<long long>(data.initial_expert.cols());
  std::printf("[1/3] data: %zu demonstration lives (%lld steps, %.1f +- %.1f a life), %zu of pi_1 with epsilon %.2f "
              "(%lld steps, %.1f +- %.1f a life), %.1f s\n",
              o.episodes, demo_steps, demo.mean, demo.std, o.episodes, o.pi1_epsilon, initial_steps, initial.mean,
              initial.std, seconds());
  std::fflush(stdout);

  process::LearnerSettings settings;
  settings.ppo = atari_ppo_defaults();
  settings.ppo.normalize_rewards = false;  // the learners' rewards are normalised into [0, 1] (appendix)
  settings.ppo.threads = o.threads;
  settings.ppo.communicator = o.group->communicator();
  settings.budget = process::QueryBudget::ratio(o.budget);
  settings.expert_pretraining.epochs = o.pretrain_epochs;
  // The H/O/N figures cost two CNN passes over a rollout's screens: every 50th iteration.
  settings.diagnostics_every = 50;
  {
    using Learner = hoil::Learner<Algorithm, Env, Networks>;
    // A look at what D1 learned: its mean probability on the first samples of each set.
    const Matrix<float> demo_probe = data.demonstrations.leftCols(std::min<Eigen::Index>(512, data.demonstrations.cols()));
    const Matrix<float> initial_probe = data.initial_expert.leftCols(std::min<Eigen::Index>(512, data.initial_expert.cols()));
    Learner learner(std::vector<Env>(atari_copies), std::move(data), settings, o.seed, o.steps);
    std::printf("[2/3] %s: pretrained (D1 and g1 on the screens for %zu epochs, pi_2 on the RAM), %.1f s\n",
                std::string(Algorithm::name).c_str(), o.pretrain_epochs, seconds());
    if constexpr (requires(std::vector<float>& p) { learner.expert_side(demo_probe, p, p); }) {
      std::vector<float> d1, g1;
      const auto mean = [](const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
      learner.expert_side(demo_probe, d1, g1);
      const double on_demos = mean(d1);
      learner.expert_side(initial_probe, d1, g1);
      std::printf("      sigmoid(D1): %.3f on demonstrations, %.3f on initial data (training samples)\n", on_demos, mean(d1));
    }
    std::printf("[3/3] %s on %s's RAM, %llu steps, seed %llu, budget %.3g\n", std::string(Algorithm::name).c_str(),
                std::string(Game::name).c_str(), static_cast<unsigned long long>(o.steps),
                static_cast<unsigned long long>(o.seed), o.budget);
    std::fflush(stdout);
    std::optional<process::RegionFigures> regions;
    const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = 1'000'000 + o.seed};
    nlohmann::json run_settings = {{"game", Game::name},
                                   {"algo", Algorithm::name},
                                   {"seed", o.seed},
                                   {"steps", o.steps},
                                   {"data_seed", o.data_seed},
                                   {"episodes", o.episodes},
                                   {"pi1_epsilon", o.pi1_epsilon},
                                   {"eval_every", o.eval_every},
                                   {"eval_episodes", o.eval_episodes},
                                   {"settings", learner_settings_json(settings)}};
    run_settings["settings"]["ppo"].erase("threads");  // results do not depend on it
    const int ranks = settings.ppo.communicator.size();
    if (ranks > 1) run_settings["ranks"] = ranks;  // absent: one process
    const TrainingLoop loop{.env_steps = [&] { return learner.env_steps(); },
                            .iterate =
                                [&] {
                                  const process::LearnerIteration it = learner.iterate();
                                  if (it.regions) regions = it.regions;
                                },
                            .evaluate = [&] { return learner.evaluate(whole_games<Game>(), evaluations.episodes, evaluations.seed); },
                            .save_best = [&] { learner.save_policy(o.out / "policy"); },
                            .extra = [&] { return learner_metrics_columns(learner.queries(), regions); },
                            .checkpoints = learner_checkpoints(learner, regions, o.out, o.checkpoint, run_settings),
                            .ranks = settings.ppo.communicator};
    const TrainingResult r = loop.run(o.steps, evaluations, o.out / "metrics.csv", learner_metrics_header, [&] { return learner.finished(); });
    learner.save_policy(o.out / "policy_final");
    const Statistics expert_score = statistics(play_expert<Game>(o.eval_episodes, evaluations.seed).scores);
    const Statistics pi1_score = statistics(play_pi1<Game>(o.data_seed, o.pi1_epsilon, o.eval_episodes, evaluations.seed).scores);
    // A game's "return" is its score over whole games, as in the paper's Atari tables.
    nlohmann::json summary = comparison_summary(Game::name, Algorithm::name, o.seed, r, learner.env_steps(),
                                                expert_score.mean, pi1_score.mean, learner.queries());
    summary.update({
        {"data_seed", o.data_seed},
        {"budget", o.budget},
        {"eval_episodes", o.eval_episodes},
        {"total_wall_seconds", seconds()},
        {"expert_return_std", expert_score.std},
        {"pi1_epsilon", o.pi1_epsilon},
        {"demonstrations", {{"episodes", o.episodes}, {"steps", demo_steps}, {"return_per_life", demo.mean}}},
        {"initial_data", {{"episodes", o.episodes}, {"steps", initial_steps}, {"return_per_life", initial.mean}}},
        {"copies", atari_copies},
        {"ranks", ranks},
        {"seconds_in_collectives", o.group->seconds_in_collectives()},
        {"settings", learner_settings_json(settings)},
        {"environment", environment_settings(arcade::AtariSettings{})},
        {"command_line", o.command_line}});
    std::ofstream(o.out / "summary.json") << summary.dump(2) << '\n';
    std::filesystem::remove(o.out / "checkpoint");  // the run is complete: nothing left to resume
    std::printf("done: %s on %s, final eval score %.1f +- %.1f (expert %.1f, pi_1 %.1f, ratio %.2f), best %.1f at %llu "
                "steps, %llu queries, %.0f s;\nwrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
                std::string(Algorithm::name).c_str(), std::string(Game::name).c_str(), r.last.mean, r.last.std,
                expert_score.mean, pi1_score.mean, r.last.mean / expert_score.mean, r.best.mean,
                static_cast<unsigned long long>(r.best_env_steps), static_cast<unsigned long long>(learner.queries()),
                seconds(), o.out.c_str());
    return 0;
  }
}

}  // namespace hoil::examples
