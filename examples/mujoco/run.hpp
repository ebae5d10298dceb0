// One learner run of hoil-mujoco: Learner<Algorithm, Env> trained on the prepared data, with
// evaluations on O_L, DIR/metrics.csv, DIR/summary.json and DIR/policy (the final policy).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <hoil/algorithms.hpp>
#include <hoil/env/mujoco.hpp>

#include "../output_folder.hpp"
#include "../pipeline.hpp"
#include "../ppo_defaults.hpp"
#include "options.hpp"
#include "prepare.hpp"

namespace hoil::examples {

inline process::LearnerSettings learner_settings(const MujocoOptions& o) {
  process::LearnerSettings s;
  s.ppo = learner_ppo_defaults(o.task);
  if (o.learning_rate) s.ppo.learning_rate = *o.learning_rate;
  s.ppo.threads = o.threads;
  s.ppo.communicator = o.group->communicator();
  s.budget = process::QueryBudget::ratio(o.budget);
  apply_learner_switches(o.learner, s);
  s.expert_pretraining.epochs = o.expert_pretraining_epochs;
  s.diagnostics_every = 0;  // the H/O/N figures of each metrics row's rollout only (learner_metrics_columns)
  return s;
}


// The row of the root's x velocity (qvel[0]) in a locomotion task's full observation, Gymnasium's
// v4 layout: the planar walkers' and the swimmer's observation ends with qvel; Humanoid's begins
// with qpos without the root's x and y, then qvel. Reacher does not move forward.
template <typename Task>
constexpr std::optional<Eigen::Index> forward_velocity_row() {
  if constexpr (std::is_base_of_v<mujoco::detail::ForwardLocomotion<Task>, Task>) {
    return Eigen::Index(Task::observation_size) - Task::nv;
  } else if constexpr (std::is_same_v<Task, mujoco::HumanoidTask>) {
    return Task::nq - 2;
  } else {
    return std::nullopt;
  }
}
// The rows examples/sweep/hoil_episodes.py reads (FORWARD_VELOCITY_INDEX).
static_assert(forward_velocity_row<mujoco::HopperTask>() == 5 && forward_velocity_row<mujoco::Walker2dTask>() == 8 &&
              forward_velocity_row<mujoco::SwimmerTask>() == 3 && forward_velocity_row<mujoco::HumanoidTask>() == 22 &&
              !forward_velocity_row<mujoco::ReacherTask>());

// What the recorded episodes of the final pi_2 did: their mean return and length, and for a
// locomotion task the mean forward speed, the root's x velocity after each action averaged over
// every step of every episode. On Hopper and Walker2d, which pay 1 a step for staying up, the
// return alone cannot tell a walker that stands still from one that moves forward.
struct OccupancyFigures {
  double return_mean = 0;
  double length_mean = 0;
  std::optional<double> forward_speed_mean;
};

template <typename Task>
OccupancyFigures occupancy_figures(const data::Dataset& occupancy, const std::vector<double>& returns) {
  OccupancyFigures figures;
  figures.return_mean = std::accumulate(returns.begin(), returns.end(), 0.0) / double(returns.size());
  constexpr std::optional<Eigen::Index> row = forward_velocity_row<Task>();
  double steps = 0;
  double speed_sum = 0;  // over the observations after each action (column 0 is the reset's)
  for (const data::Episode& episode : occupancy.episodes) {
    steps += double(episode.steps());
    if constexpr (row) {
      const Matrix<float>& full = episode.view(data::View::full);
      for (Eigen::Index t = 1; t <= episode.steps(); ++t) speed_sum += double(full(*row, t));
    }
  }
  figures.length_mean = steps / double(occupancy.episodes.size());
  if constexpr (row) figures.forward_speed_mean = speed_sum / steps;
  return figures;
}

// DIR/occupancy.h5: episodes of the final pi_2 (deterministic, acting on O_L) with every view of
// every step, like the demonstrations and the initial data, so that its O_E occupancy can be set
// beside theirs (paper figures 5 and 6; examples/sweep/hoil_tsne.py). The O_E views come from the
// environment, for evaluation only: pi_2 has finished learning and never reads them.
template <typename Task, typename Algorithm, typename LearnerType>
OccupancyFigures record_occupancy(LearnerType& learner, const MujocoOptions& o) {
  using Env = mujoco::Environment<Task>;
  std::printf("occupancy: %zu episodes of the final pi_2 -> %s\n", o.occupancy_episodes, (o.out / "occupancy.h5").c_str());
  std::vector<double> returns;
  const data::Dataset occupancy = record_episodes<Task>(
      [&](const Env& env) { return learner.act(env.learner_view(env.state())); }, o.occupancy_episodes,
      Rng::derive(o.seed, 4).next(), hoil::detail::concat(Algorithm::name, ": pi_2 on O_L (deterministic, final)"),
      o.command_line, returns);
  data::write_dataset(o.out / "occupancy.h5", occupancy);
  const OccupancyFigures figures = occupancy_figures<Task>(occupancy, returns);
  std::printf("occupancy: mean return %.1f, mean length %.1f steps", figures.return_mean, figures.length_mean);
  if (figures.forward_speed_mean) std::printf(", mean forward speed %.2f m/s", *figures.forward_speed_mean);
  std::printf("\n");
  return figures;
}

// What a checkpoint of this run records of its settings, and a resume must match.
template <typename Task, typename Algorithm>
nlohmann::json run_settings_json(const MujocoOptions& o, const process::LearnerSettings& settings) {
  nlohmann::json run_settings = {{"task", Task::name},
                                 {"algo", Algorithm::name},
                                 {"seed", o.seed},
                                 {"steps", o.steps},
                                 {"data_seed", o.data_seed},
                                 {"work", std::filesystem::absolute(o.work).lexically_normal().string()},
                                 {"expert_steps", o.expert_steps},
                                 {"expert_evaluations", expert_evaluations_json(o)},
                                 {"pi1_steps", o.pi1_steps},
                                 {"episodes", o.episodes},
                                 {"eval_every", o.eval_every},
                                 {"eval_episodes", o.eval_episodes},
                                 {"settings", learner_settings_json(settings)}};
  run_settings["settings"]["ppo"].erase("threads");  // results do not depend on it
  if (const int ranks = settings.ppo.communicator.size(); ranks > 1) run_settings["ranks"] = ranks;     // absent: one process
  return run_settings;
}

template <typename Task, typename Algorithm>
int run_learner(const MujocoOptions& o, const Prepared& prepared) {
  using Env = mujoco::Environment<Task>;
  const process::LearnerSettings settings = learner_settings(o);
  const int ranks = settings.ppo.communicator.size();
  std::printf("%s on %s: O_E %zu features, O_L %zu, %llu steps, seed %llu, budget %s%s\n",
              std::string(Algorithm::name).c_str(), std::string(Task::name).c_str(), Env::expert_space::flat_size(),
              Env::learner_space::flat_size(), static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.seed), settings.budget.describe().c_str(),
              ranks > 1 ? hoil::detail::concat(", rank ", settings.ppo.communicator.rank(), " of ", ranks).c_str() : "");
  Learner<Algorithm, Env> learner(std::vector<Env>(1), prepared.data, settings, o.seed, o.steps);

  ensure_folder(o.out, "--out");
  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = 2'000'000};
  const nlohmann::json run_settings = run_settings_json<Task, Algorithm>(o, settings);
  rl::PpoIteration last;  // PPO's diagnostics of the iteration before each metrics row
  const TrainingLoop loop{
      .env_steps = [&] { return learner.env_steps(); },
      .iterate = [&] { last = learner.iterate().ppo; },
      .evaluate = [&] { return learner.evaluate(Env{}, evaluations.episodes, evaluations.seed); },
      .save_best = {},
      .extra = [&] { return learner_metrics_columns(learner, last); },
      .checkpoints = learner_checkpoints(learner, o.out, o.checkpoint, run_settings),
      .ranks = settings.ppo.communicator};
  const TrainingResult r = loop.run(o.steps, evaluations, o.out / "metrics.csv", learner_metrics_header, [&] { return learner.finished(); });
  learner.save_policy(o.out / "policy");
  std::optional<OccupancyFigures> occupancy;
  if (o.occupancy_episodes > 0 && o.group->leader()) occupancy = record_occupancy<Task, Algorithm>(learner, o);

  nlohmann::json summary = comparison_summary(Task::name, Algorithm::name, o.seed, r, learner.env_steps(),
                                              prepared.expert_return, prepared.pi1_return, learner.queries());
  summary.update({{"data_seed", o.data_seed},
                  {"ranks", ranks},
                  {"seconds_in_collectives", o.group->seconds_in_collectives()},
                  {"eval_episodes", o.eval_episodes},
                  {"expert_evaluations", expert_evaluations_json(o)},
                  {"settings", learner_settings_json(settings)},
                  {"command_line", o.command_line}});
  summary["occupancy_episodes"] = occupancy ? o.occupancy_episodes : 0;
  if (occupancy) {
    summary["occupancy_return_mean"] = occupancy->return_mean;
    summary["occupancy_length_mean"] = occupancy->length_mean;
    if (occupancy->forward_speed_mean) summary["occupancy_forward_speed_mean"] = *occupancy->forward_speed_mean;
  }
  write_json(o.out / "summary.json", summary);
  std::filesystem::remove(o.out / "checkpoint");  // the run is complete: nothing left to resume
  std::printf("done: %s on %s, final eval return %.1f +- %.1f (expert %.1f, pi_1 %.1f), %llu queries, %.0f s; wrote %s\n",
              std::string(Algorithm::name).c_str(), std::string(Task::name).c_str(), r.last.mean, r.last.std,
              prepared.expert_return, prepared.pi1_return, static_cast<unsigned long long>(learner.queries()),
              r.wall_seconds, o.out.c_str());
  return 0;
}

// hoil-mujoco for one task: preparation, then the chosen algorithm.
template <typename Task>
int run_task(const MujocoOptions& o) {
  // Rank 0 prepares (or checks) the work folder; the other ranks then read what it holds.
  return with_algorithm(o.algo, [&](auto algorithm) {
    using Algorithm = typename decltype(algorithm)::type;
    // A resume with other settings is refused before the work folder is prepared (which may
    // train an expert and pi_1), not after.
    if (o.checkpoint.resume) {
      refuse_other_settings(ArchiveReader(o.out / "checkpoint"), run_settings_json<Task, Algorithm>(o, learner_settings(o)));
    }
    std::optional<Prepared> prepared;
    if (o.group->leader()) prepared = prepare<Task>(o);
    o.group->communicator().barrier();
    if (!prepared) prepared = prepare<Task>(o);
    return run_learner<Task, Algorithm>(o, *prepared);
  });
}

}  // namespace hoil::examples
