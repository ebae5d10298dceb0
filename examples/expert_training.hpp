// Training a MuJoCo expert: PPO on the task's full observation with the true reward, evaluated
// deterministically every so many steps. Writes DIR/policy (the best evaluated policy: PPO's
// return on Hopper swings by 1000s between evaluations, and demonstrations should come from the
// best), DIR/policy_final, DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean,
// eval_return_std, train_return_mean) and DIR/summary.json. hoil-expert and hoil-mujoco's
// preparation both train experts with it.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/env/mujoco.hpp>

#include "output_folder.hpp"
#include "pipeline.hpp"
#include "ppo_defaults.hpp"

namespace hoil::examples {

struct ExpertRun {
  std::uint64_t steps = 1'000'000;
  std::uint64_t seed = 1;
  std::size_t copies = 1;
  std::size_t threads = 1;
  std::uint64_t eval_every = 50'000;
  std::size_t eval_episodes = 10;
  std::optional<bool> normalize_rewards;  // the task's default (ppo_defaults) when empty
  std::optional<double> learning_rate = std::nullopt;  // the same
  CheckpointOptions checkpoint;
  std::filesystem::path out;
  parallel::Communicator communicator{};  // the ranks training the expert together (default: alone)
};

template <typename Task>
TrainingResult train_expert(const ExpertRun& o) {
  using Env = FullView<mujoco::Environment<Task>>;
  using Agent = ExpertAgent<Task>;
  constexpr std::size_t n = Task::observation_size, a = Task::action_size;
  rl::PpoSettings settings = ppo_defaults(Task::name);
  // One PPO iteration steps every copy rollout_steps times: more copies than --steps fill would
  // run far past it (and take memory in proportion). One copy may run one short run past it.
  if (const std::uint64_t filled = std::max<std::uint64_t>(1, o.steps / settings.rollout_steps); o.copies > filled) {
    throw invalid_argument(hoil::detail::concat("--copies ", o.copies, ": one rollout of ", o.copies, " copies takes ",
                                                o.copies * settings.rollout_steps, " steps (", settings.rollout_steps,
                                                " each), more than --steps ", o.steps, " (which fills ", filled,
                                                "); give fewer copies or more steps"));
  }
  settings.threads = o.threads;
  if (o.normalize_rewards) settings.normalize_rewards = *o.normalize_rewards;
  if (o.learning_rate) settings.learning_rate = *o.learning_rate;
  settings.communicator = o.communicator;
  Agent agent(std::vector<Env>(o.copies), settings, o.seed, o.steps);

  std::printf("expert: PPO on %s (full observation %zu, actions %zu), %llu steps, seed %llu, %zu copies\n",
              std::string(Task::name).c_str(), n, a, static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.seed), o.copies);
  const Evaluations evaluations{.every = o.eval_every, .episodes = o.eval_episodes, .seed = evaluation_seed(o.seed)};
  // What the results depend on (threads do not), for the checkpoint and the summary.
  nlohmann::json run_settings = {{"task", Task::name},
                                 {"steps", o.steps},
                                 {"seed", o.seed},
                                 {"copies", o.copies},
                                 {"eval_every", o.eval_every},
                                 {"eval_episodes", o.eval_episodes},
                                 {"ppo", ppo_settings_json(settings)}};
  run_settings["ppo"].erase("threads");
  if (o.communicator.size() > 1) run_settings["ranks"] = o.communicator.size();  // absent: one process
  const TrainingResult r = train_ppo(
      agent, o.steps, evaluations, [&] { return agent.evaluate(Env{}, evaluations.episodes, evaluations.seed); }, o.out,
      o.checkpoint, run_settings);
  nlohmann::json summary = training_summary(r, agent.env_steps(), o.eval_episodes);
  summary.update({
      {"task", Task::name},
      {"seed", o.seed},
      {"copies", o.copies},
      {"threads", o.threads},
      {"ranks", o.communicator.size()},
      {"ppo", ppo_settings_json(settings)}});
  write_json(o.out / "summary.json", summary);
  std::printf("done: final eval return %.1f +- %.1f, best %.1f +- %.1f at %llu steps, %.0f steps/s;\n"
              "wrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
              r.last.mean, r.last.std, r.best.mean, r.best.std, static_cast<unsigned long long>(r.best_env_steps),
              double(agent.env_steps()) / r.wall_seconds, o.out.c_str());
  return r;
}

}  // namespace hoil::examples
