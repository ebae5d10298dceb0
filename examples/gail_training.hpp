// Training GAIL on one view of a MuJoCo task from demonstration instances (observation in that
// view; action): hoil-gail's run, and how hoil-mujoco's preparation trains pi_1 on O_E (paper
// section 3.2). The policy never sees the environment's reward; evaluations report it. Writes
// DIR/policy (the best evaluated policy, or the final one: pi_1 is what its step budget buys,
// paper section 5.1), DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean,
// eval_return_std, mean_reward) and DIR/summary.json.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <hoil/core/crc32.hpp>
#include <hoil/core/single_view.hpp>
#include <hoil/env/mujoco.hpp>

#include "output_folder.hpp"
#include "pipeline.hpp"
#include "ppo_defaults.hpp"

namespace hoil::examples {

// D's settings for GAIL on one view (hoil-gail, and pi_1 in hoil-mujoco's preparation): a pass
// every 3 iterations at a constant rate, the recipe with which GAIL on Hopper's full view reaches
// the expert (3767 at 2M steps, seed 1). The HOIL learners' defaults (DiscriminatorSettings)
// pass less often with a decaying rate, which pi_2 on O_L needs; with those, pi_1 on Hopper's
// O_E ended at 288 after 500k steps where this recipe gives 1359 (data seed 1).
inline process::DiscriminatorSettings single_view_gail_discriminator() {
  return {.discriminator_every = 3, .decay_learning_rate = false};
}

struct GailRun {
  std::string view = "expert";  // for the summary: expert, learner or full
  std::uint64_t steps = 1'000'000;
  std::uint64_t seed = 1;
  std::uint64_t eval_every = 50'000;
  std::size_t eval_episodes = 10;
  bool keep_best = true;  // DIR/policy: the best evaluated policy (true) or the final one
  std::optional<double> learning_rate = std::nullopt;  // PPO's; the task's (learner_ppo_defaults) when empty
  process::DiscriminatorSettings discriminator = single_view_gail_discriminator();
  CheckpointOptions checkpoint;
  std::filesystem::path out;
  parallel::Communicator communicator{};  // the ranks training together (default: alone)
};

// The demonstrations' instances as a CRC-32 of their floats, in the run's settings: a resume
// whose --demos file was replaced by another with as many steps is refused.
inline std::uint32_t demonstration_crc32(const Matrix<float>& positives) {
  return crc32(std::as_bytes(std::span(positives.data(), static_cast<std::size_t>(positives.size()))));
}

template <typename Task, typename Side>
TrainingResult train_gail(const GailRun& o, const Matrix<float>& positives) {
  using Env = typename GailOnView<Task, Side>::Env;
  using Learner = typename GailOnView<Task, Side>::Learner;
  std::printf("GAIL on %s, %s view (%zu features), %lld demonstration steps, %llu steps, seed %llu\n",
              std::string(Task::name).c_str(), o.view.c_str(), Env::observation_space::flat_size(),
              static_cast<long long>(positives.cols()), static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.seed));
  rl::PpoSettings ppo = learner_ppo_defaults(Task::name);
  if (o.learning_rate) ppo.learning_rate = *o.learning_rate;
  ppo.communicator = o.communicator;
  Learner learner(std::vector<Env>(1), positives, ppo, o.discriminator, o.seed, o.steps);
  auto& agent = learner.agent();
  ensure_folder(o.out, "--out");
  double mean_reward = std::nan("");
  rl::PpoIteration last;  // approx_kl and clip_fraction of the iteration before each row
  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = evaluation_seed(o.seed)};
  nlohmann::json run_settings = {{"task", Task::name},
                                 {"view", o.view},
                                 {"steps", o.steps},
                                 {"seed", o.seed},
                                 {"demonstration_steps", positives.cols()},
                                 {"demonstration_crc32", demonstration_crc32(positives)},
                                 {"eval_every", o.eval_every},
                                 {"eval_episodes", o.eval_episodes},
                                 {"keep_best", o.keep_best},
                                 {"ppo", ppo_settings_json(agent.settings())},
                                 {"discriminator", discriminator_settings_json(o.discriminator)}};
  run_settings["ppo"].erase("threads");
  if (o.communicator.size() > 1) run_settings["ranks"] = o.communicator.size();  // absent: one process
  const TrainingLoop loop{.env_steps = [&] { return agent.env_steps(); },
                          .iterate =
                              [&] {
                                last = learner.iterate();
                                mean_reward = last.mean_reward;
                              },
                          .evaluate = [&] { return agent.evaluate(Env{}, evaluations.episodes, evaluations.seed); },
                          .save_best = [&] { if (o.keep_best) agent.save_policy(o.out / "policy"); },
                          .extra = [&] { return csv_number(mean_reward) + ',' + ppo_update_columns(last); },
                          .checkpoints = part_checkpoints(learner, "gail/", mean_reward, "mean_reward",
                                                          o.out / "checkpoint", o.checkpoint.every,
                                                          o.checkpoint.resume, run_settings),
                          .ranks = o.communicator};
  const TrainingResult r = loop.run(o.steps, evaluations, o.out / "metrics.csv", "env_steps,wall_seconds,eval_return_mean,eval_return_std,mean_reward,approx_kl,clip_fraction\n");
  if (!o.keep_best) agent.save_policy(o.out / "policy");
  const nlohmann::json summary = {{"task", Task::name},
                                  {"learner", "gail"},
                                  {"view", o.view},
                                  {"seed", o.seed},
                                  {"demonstration_steps", positives.cols()},
                                  {"env_steps", agent.env_steps()},
                                  {"wall_seconds", r.wall_seconds},
                                  {"env_steps_per_second", double(agent.env_steps()) / r.wall_seconds},
                                  {"ranks", o.communicator.size()},
                                  {"final_return_mean", r.last.mean},
                                  {"final_return_std", r.last.std},
                                  {"best_eval_return_mean", r.best.mean},
                                  {"policy", o.keep_best ? "best evaluated" : "final"}};
  write_json(o.out / "summary.json", summary);
  std::filesystem::remove(o.out / "checkpoint");  // the run is complete: nothing left to resume
  std::printf("done: final eval return %.1f +- %.1f (best %.1f); wrote %s\n", r.last.mean, r.last.std, r.best.mean,
              o.out.c_str());
  return r;
}

}  // namespace hoil::examples
