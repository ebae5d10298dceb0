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
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <hoil/core/checkpoint.hpp>
#include <hoil/core/single_view.hpp>
#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/process/adversarial_imitation.hpp>
#include <hoil/process/hoil_data.hpp>
#include <hoil/process/learner_settings.hpp>

#include "output_folder.hpp"
#include "ppo_defaults.hpp"
#include "training_loop.hpp"

namespace hoil::examples {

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

// PPO's diagnostics of one iteration as two metrics.csv columns: approx_kl,clip_fraction.
inline std::string ppo_update_columns(const rl::PpoIteration& it) {
  return csv_number(it.approx_kl) + ',' + csv_number(it.clip_fraction);
}

// PPO trained with periodic deterministic evaluations (`evaluate()`: each episode's return), as
// hoil-expert and hoil-atari's PPO-RAM train: DIR/metrics.csv (env_steps, wall_seconds,
// eval_return_mean, eval_return_std, train_return_mean, then the approx_kl and clip_fraction of
// the iteration before the row, empty in the first), DIR/policy (the best evaluated),
// DIR/policy_final, and DIR/checkpoint (the agent's whole state; `settings` describe the run).
// `process_start`: where the caller's run began in this process (TrainingLoop::process_start).
template <typename Agent, typename Evaluate>
TrainingResult train_ppo(Agent& agent, std::uint64_t steps, const Evaluations& evaluations, Evaluate&& evaluate,
                         const std::filesystem::path& out, const CheckpointOptions& checkpoint,
                         const nlohmann::json& settings,
                         std::chrono::steady_clock::time_point process_start = std::chrono::steady_clock::now()) {
  ensure_folder(out, "--out");
  double train_return = std::nan("");
  rl::PpoIteration last;
  const TrainingLoop loop{.env_steps = [&] { return agent.env_steps(); },
                          .iterate =
                              [&] {
                                last = agent.iterate();
                                if (last.episodes_finished > 0) train_return = last.episode_return_mean;
                              },
                          .evaluate = evaluate,
                          .save_best = [&] { agent.save_policy(out / "policy"); },
                          .extra = [&] { return csv_number(train_return) + ',' + ppo_update_columns(last); },
                          .checkpoints = part_checkpoints(agent, "agent/", train_return, "train_return_mean",
                                                          out / "checkpoint", checkpoint.every, checkpoint.resume,
                                                          settings),
                          .process_start = process_start,
                          .ranks = agent.settings().communicator};
  const TrainingResult r =
      loop.run(steps, evaluations, out / "metrics.csv", "env_steps,wall_seconds,eval_return_mean,eval_return_std,train_return_mean,approx_kl,clip_fraction\n");
  agent.save_policy(out / "policy_final");
  std::filesystem::remove(out / "checkpoint");  // the run is complete: nothing left to resume
  return r;
}

// A run's steps and wall time, in every summary.json of a training run.
inline nlohmann::json throughput_summary(const TrainingResult& r, std::uint64_t env_steps) {
  return {{"env_steps", env_steps},
          {"wall_seconds", r.wall_seconds},
          {"env_steps_per_second", double(env_steps) / r.wall_seconds}};
}

// The fields of an expert's summary.json (hoil-expert).
inline nlohmann::json training_summary(const TrainingResult& r, std::uint64_t env_steps, std::size_t eval_episodes) {
  nlohmann::json summary = throughput_summary(r, env_steps);
  summary.update({{"eval_return_mean", r.last.mean},
                  {"eval_return_std", r.last.std},
                  {"eval_episodes", eval_episodes},
                  {"best_eval_return_mean", r.best.mean},
                  {"best_eval_return_std", r.best.std},
                  {"best_env_steps", r.best_env_steps}});
  return summary;
}

// The fields of a learner's summary.json that hoil-sweep gathers into results.csv, the same in
// hoil-mujoco and hoil-atari so that one runner and one plotting script serve both: the run's
// names, its throughput, the expert's and pi_1's returns beside its final one, and its queries.
inline nlohmann::json comparison_summary(std::string_view task, std::string_view algo, std::uint64_t seed,
                                         const TrainingResult& r, std::uint64_t env_steps, double expert_return,
                                         double pi1_return, std::uint64_t queries) {
  nlohmann::json summary = throughput_summary(r, env_steps);
  summary.update({{"task", task},
                  {"algo", algo},
                  {"seed", seed},
                  {"expert_return_mean", expert_return},
                  {"pi1_return_mean", pi1_return},
                  {"final_return_mean", r.last.mean},
                  {"final_return_std", r.last.std},
                  {"best_return_mean", r.best.mean},
                  {"best_env_steps", r.best_env_steps},
                  {"queries", queries},
                  {"query_ratio", env_steps > 0 ? double(queries) / double(env_steps) : 0.0}});
  return summary;
}

// The metrics.csv of a HOIL learner: the TrainingLoop's columns, then the queries so far and
// the H/O/N figures of the rollout before the row (accuracy and ratio of each region; empty
// before the first rollout, and for learners without D1 and g1). The figures are computed for
// the row (LearnerSettings::diagnostics_every 0), not every iteration; then PPO's approx_kl and
// clip_fraction in the update of the iteration before the row (`last`; empty before the first
// iteration, and for learners that run no PPO update). TrainingLoop writes a resumed run's rows
// after an iteration, so a checkpoint need not keep any of them.
inline constexpr const char* learner_metrics_header =
    "env_steps,wall_seconds,eval_return_mean,eval_return_std,queries,accuracy_H,accuracy_O,accuracy_N,ratio_H,"
    "ratio_O,ratio_N,approx_kl,clip_fraction\n";

template <typename L>
std::string learner_metrics_columns(L& learner, const rl::PpoIteration& last) {
  std::optional<process::RegionFigures> regions;
  if constexpr (requires { learner.last_rollout_regions(); }) regions = learner.last_rollout_regions();
  std::string row = std::to_string(learner.queries());
  for (std::size_t k = 0; k < 3; ++k) row += ',' + csv_number(regions ? regions->accuracy[k] : std::nan(""));
  for (std::size_t k = 0; k < 3; ++k) row += ',' + csv_number(regions ? regions->ratio[k] : std::nan(""));
  return row + ',' + ppo_update_columns(last);
}

// The checkpoints of a HOIL learner's run: the learner's state.
template <typename L>
Checkpoints learner_checkpoints(L& learner, const std::filesystem::path& out, const CheckpointOptions& options,
                                const nlohmann::json& settings) {
  static_assert(Checkpointable<L>, "learner_checkpoints: the learner needs save_state and load_state");
  return {.file = out / "checkpoint",
          .every = options.every,
          .resume = options.resume,
          .settings = settings,
          .save = [&learner](ArchiveWriter& writer) { learner.save_state(writer, "learner/"); },
          .load = [&learner](const ArchiveReader& reader) { learner.load_state(reader, "learner/"); }};
}

// What a summary.json records of PPO's settings and of a HOIL learner's.
inline nlohmann::json ppo_settings_json(const rl::PpoSettings& s) {
  return {{"rollout_steps", s.rollout_steps},
          {"minibatch_size", s.minibatch_size},
          {"epochs", s.epochs},
          {"gamma", s.gamma},
          {"gae_lambda", s.gae_lambda},
          {"clip", s.clip},
          {"value_coefficient", s.value_coefficient},
          {"entropy_coefficient", s.entropy_coefficient},
          {"learning_rate", s.learning_rate},
          {"decay_learning_rate", s.decay_learning_rate},
          {"max_gradient_norm", s.max_gradient_norm},
          {"normalize_observations", s.normalize_observations},
          {"normalize_rewards", s.normalize_rewards},
          {"threads", s.threads}};
}

inline nlohmann::json discriminator_settings_json(const process::DiscriminatorSettings& s) {
  return {{"learning_rate", s.learning_rate},
          {"minibatch_size", s.minibatch_size},
          {"discriminator_every", s.discriminator_every},
          {"decay_learning_rate", s.decay_learning_rate}};
}

inline nlohmann::json learner_settings_json(const process::LearnerSettings& s) {
  return {{"ppo", ppo_settings_json(s.ppo)},
          {"discriminator", discriminator_settings_json(s.discriminator)},
          {"budget", s.budget.describe()},
          {"weight_bound", s.weight_bound},
          {"coverage_target", s.rejection.coverage},
          {"coverage_lambda", s.rejection.lambda},
          {"expert_pretraining_epochs", s.expert_pretraining.epochs},
          {"policy_pretraining_epochs", s.policy_pretraining.epochs},
          {"d2_pretraining_epochs", s.d2_pretraining_epochs},
          {"query_buffer", s.query_buffer},
          {"query_epochs", s.query_epochs},
          {"query_threshold", s.query_threshold},
          {"adopt_latent_demonstrations", s.adopt_latent_demonstrations},
          {"query_fill_budget", s.query_fill_budget},
          {"diagnostics_every", s.diagnostics_every}};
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
