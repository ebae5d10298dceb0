// The HOIL process's preparation on a MuJoCo task (paper section 3.2 and 5.1), each step cached
// in the work folder so that runs of several algorithms and seeds share it:
//   WORK/expert/      PPO on the full observation with the true reward (hoil-expert's training)
//   WORK/demos.h5     20 deterministic expert episodes; the learners read their O_E view only
//   WORK/pi1/         pi_1: GAIL on O_E against the demonstrations for a quarter of pi_2's steps
//   WORK/initial.h5   20 deterministic pi_1 episodes with both views (the initial data)
//   WORK/prepare.json what the folder was prepared with; a later run with other settings is refused
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/process/hoil_data.hpp>

#include "../expert_training.hpp"
#include "../gail_training.hpp"
#include "../output_folder.hpp"
#include "../pipeline.hpp"
#include "../ppo_defaults.hpp"
#include "options.hpp"

namespace hoil::examples {

struct Prepared {
  process::HoilData data;
  double expert_return = 0;  // mean over the demonstrations
  double pi1_return = 0;     // mean over the initial data
};

namespace detail {

inline double mean_return(const data::Dataset& d) {
  double total = 0;
  for (const auto& e : d.episodes) total += e.rewards.sum();
  return total / double(d.episodes.size());
}

// The work folder's record of the settings that made its cached files (prepare.json): checked
// against `wanted` when it is there. A folder with cached files and no record cannot say what
// made them: refused.
inline void check_work_folder(const MujocoOptions& o, const nlohmann::json& wanted) {
  const std::filesystem::path record = o.work / "prepare.json";
  if (!std::filesystem::exists(record)) {
    for (const char* cached : {"demos.h5", "initial.h5", "expert", "pi1"}) {
      if (std::filesystem::exists(o.work / cached)) {
        throw invalid_argument(hoil::detail::concat("work folder '", o.work.string(), "' holds ", cached,
                                                    " but no prepare.json to say what made it; choose another --work "
                                                    "folder, or remove that one"));
      }
    }
    return;
  }
  nlohmann::json found;
  try {
    std::ifstream(record) >> found;
  } catch (const nlohmann::json::exception& e) {
    throw invalid_argument(hoil::detail::concat("'", record.string(), "' is not readable JSON (", e.what(),
                                                "); remove the work folder or choose another with --work"));
  }
  if (found != wanted) {
    throw invalid_argument(hoil::detail::concat("work folder '", o.work.string(),
                                                "' was prepared with other settings (the folder vs this run):",
                                                settings_differences(found, wanted), "\nchoose another --work folder"));
  }
}

// Records `wanted` as the work folder's settings, once its cached files have passed their checks.
inline void record_work_folder(const MujocoOptions& o, const nlohmann::json& wanted) {
  const std::filesystem::path record = o.work / "prepare.json";
  if (std::filesystem::exists(record)) return;
  ensure_folder(o.work, "--work");
  write_json(record, wanted);
}

// What a cached dataset must have been made with: its collection's seed (derived from
// --data-seed), the policy that acted and the number of episodes. The learners read its O_E
// view, and the initial data's O_L view too.
struct CachedDataset {
  std::filesystem::path path;
  bool learner_view;
  std::uint64_t seed;
  const char* policy;
  std::size_t episodes;
};

// A cached dataset of this task, made as this folder's settings make it: another folder's file
// (another --data-seed), or the other dataset put in its place, is refused.
template <typename Task>
data::Dataset read_cached(const CachedDataset& wanted) {
  using Env = mujoco::Environment<Task>;
  data::Dataset d = data::read_dataset(wanted.path, wanted.learner_view ? data::spec_for<Env>({data::View::expert, data::View::learner})
                                                                        : data::spec_for<Env>({data::View::expert}));
  const auto refuse = [&](const std::string& what) {
    throw invalid_argument(hoil::detail::concat("'", wanted.path.string(), "' ", what,
                                                ": it was not made by this work folder's settings; choose another --work "
                                                "folder, or remove that file to make it again"));
  };
  if (d.metadata.task != Task::name) refuse(hoil::detail::concat("holds episodes of ", d.metadata.task, ", not ", Task::name));
  if (d.metadata.policy != wanted.policy) {
    refuse(hoil::detail::concat("was recorded by '", d.metadata.policy, "', not '", wanted.policy, "'"));
  }
  if (d.metadata.seed != wanted.seed) refuse(hoil::detail::concat("has collection seed ", d.metadata.seed, ", not ", wanted.seed));
  if (d.episodes.size() != wanted.episodes) {
    refuse(hoil::detail::concat("holds ", d.episodes.size(), " episodes, not ", wanted.episodes));
  }
  return d;
}

}  // namespace detail

// A cached step (the expert, pi_1) checkpoints like the run; one stopped part-way continues from
// its checkpoint the next time the work folder is prepared.
inline CheckpointOptions cached_step_checkpoints(const MujocoOptions& o, const std::filesystem::path& dir) {
  return {.every = o.checkpoint.every, .resume = std::filesystem::exists(dir / "checkpoint")};
}

// How the expert is evaluated (it keeps its best evaluated policy): in prepare.json and in each
// run's summary.json.
inline nlohmann::json expert_evaluations_json(const MujocoOptions& o) {
  return {{"every", o.expert_eval_every}, {"episodes", o.expert_eval_episodes}};
}

template <typename Task>
Prepared prepare(const MujocoOptions& o) {
  using Env = mujoco::Environment<Task>;
  using View = data::View;
  const std::uint64_t expert_steps = o.expert_steps != 0 ? o.expert_steps : expert_steps_for(o.task);
  const std::uint64_t pi1_steps = o.pi1_steps != 0 ? o.pi1_steps : std::max<std::uint64_t>(o.steps / 4, 2048);
  const nlohmann::json work_settings = {{"task", Task::name},
                                {"data_seed", o.data_seed},
                                {"expert_steps", expert_steps},
                                {"expert_reward_scaling", ppo_defaults(Task::name).normalize_rewards},
                                {"expert_evaluations", expert_evaluations_json(o)},
                                {"pi1_steps", pi1_steps},
                                {"pi1_discriminator", discriminator_settings_json(single_view_gail_discriminator())},
                                {"episodes", o.episodes}};
  detail::check_work_folder(o, work_settings);

  // Cached datasets are checked (task, views, shapes, seal) before anything trains, and before
  // the folder's record is written: a refused run leaves the folder as it was.
  const std::filesystem::path demos_path = o.work / "demos.h5", initial_path = o.work / "initial.h5";
  const detail::CachedDataset cached_demos{.path = demos_path, .learner_view = false,
                                           .seed = Rng::derive(o.data_seed, 1).next(), .policy = "PPO expert (deterministic)",
                                           .episodes = o.episodes};
  const detail::CachedDataset cached_initial{.path = initial_path, .learner_view = true,
                                             .seed = Rng::derive(o.data_seed, 3).next(),
                                             .policy = "pi_1: GAIL on O_E (deterministic)", .episodes = o.episodes};
  if (std::filesystem::exists(demos_path)) (void)detail::read_cached<Task>(cached_demos);
  if (std::filesystem::exists(initial_path)) (void)detail::read_cached<Task>(cached_initial);
  ensure_folder(o.out, "--out");  // the run's own folder too, before the expert and pi_1 train
  detail::record_work_folder(o, work_settings);

  // The expert.
  const std::filesystem::path expert_dir = o.work / "expert";
  if (!std::filesystem::exists(expert_dir / "policy")) {
    std::printf("[1/4] expert -> %s\n", expert_dir.c_str());
    train_expert<Task>({.steps = expert_steps, .seed = o.data_seed, .copies = 1, .threads = o.threads,
                        .eval_every = o.expert_eval_every, .eval_episodes = o.expert_eval_episodes, .normalize_rewards = {},
                        .checkpoint = cached_step_checkpoints(o, expert_dir), .out = expert_dir});
  }
  const auto expert = load_expert<Task>(expert_dir / "policy");

  // The demonstrations.
  if (!std::filesystem::exists(demos_path)) {
    std::printf("[2/4] demonstrations: %zu expert episodes -> %s\n", o.episodes, demos_path.c_str());
    Rng unused(0);
    std::vector<double> returns;
    const data::Dataset demos = record_episodes<Task>(
        [&](const Env& env) { return expert->act(env.full_view(env.state()), true, unused); }, o.episodes,
        cached_demos.seed, cached_demos.policy, o.command_line, returns);
    data::write_dataset(demos_path, demos);
  }
  const data::Dataset demos = detail::read_cached<Task>(cached_demos);

  // pi_1: GAIL on O_E against the demonstrations, the policy at the end of its budget rather than
  // the best evaluated one: pi_1 is what a quarter of the training buys (paper section 5.1). So
  // pi_2's evaluation settings draw only pi_1's curve (pi1/metrics.csv), not pi_1.
  const std::filesystem::path pi1_dir = o.work / "pi1";
  const std::uint64_t pi1_seed = Rng::derive(o.data_seed, 2).next();
  if (!std::filesystem::exists(pi1_dir / "policy")) {
    std::printf("[3/4] pi_1 -> %s\n", pi1_dir.c_str());
    train_gail<Task, ExpertSide>({.view = "expert", .steps = pi1_steps, .seed = pi1_seed, .eval_every = o.eval_every,
                                  .eval_episodes = o.eval_episodes, .keep_best = false,
                                  .checkpoint = cached_step_checkpoints(o, pi1_dir), .out = pi1_dir},
                                 process::instances(demos, View::expert));
  }
  using Pi1 = typename GailOnView<Task, ExpertSide>::Learner;
  using Pi1Env = typename GailOnView<Task, ExpertSide>::Env;
  auto pi1 = std::make_shared<Pi1>(std::vector<Pi1Env>(1), process::instances(demos, View::expert),
                                   learner_ppo_defaults(Task::name), single_view_gail_discriminator(), pi1_seed, 1);
  pi1->agent().load_policy(pi1_dir / "policy");

  // The initial data: pi_1's episodes with both views.
  if (!std::filesystem::exists(initial_path)) {
    std::printf("[4/4] initial data: %zu pi_1 episodes -> %s\n", o.episodes, initial_path.c_str());
    Rng unused(0);
    std::vector<double> returns;
    const data::Dataset initial = record_episodes<Task>(
        [&](const Env& env) { return pi1->agent().act(env.expert_view(env.state()), true, unused); }, o.episodes,
        cached_initial.seed, cached_initial.policy, o.command_line, returns);
    data::write_dataset(initial_path, initial);
  }
  const data::Dataset initial = detail::read_cached<Task>(cached_initial);

  Prepared p{.data = process::hoil_data(demos, initial), .expert_return = detail::mean_return(demos),
             .pi1_return = detail::mean_return(initial)};
  // pi_1 as the teacher some baselines act through (LBC, GAMA): deterministic actions on O_E.
  p.data.auxiliary_policy = [pi1](const Matrix<float>& observations, Matrix<float>& actions) {
    Rng unused(0);
    actions.resize(Eigen::Index(Task::action_size), observations.cols());
    typename Env::expert_space::value_type observation{};
    for (Eigen::Index b = 0; b < observations.cols(); ++b) {
      std::copy_n(observations.col(b).data(), observation.size(), observation.begin());
      const auto a = pi1->agent().act(observation, true, unused);
      std::copy(a.begin(), a.end(), actions.col(b).data());
    }
  };
  std::printf("prepared %s: expert %.1f, pi_1 %.1f (mean returns of the demonstrations and the initial data)\n",
              std::string(Task::name).c_str(), p.expert_return, p.pi1_return);
  return p;
}

}  // namespace hoil::examples
