// hoil-expert: trains an expert with PPO on a MuJoCo task's full observation and true reward.
//
//   hoil-expert --task Hopper --steps 1000000 --seed 1 --out experts/Hopper
//
// writes DIR/policy (network, action head and observation normaliser: the best evaluated policy
// of the run, the one to take demonstrations from; PPO's return on Hopper swings by 1000s between
// evaluations), DIR/policy_final (the policy at the end), DIR/metrics.csv (env_steps,
// wall_seconds, eval_return_mean, eval_return_std, train_return_mean) and DIR/summary.json with
// both, and prints progress while it runs. Evaluation is deterministic (the Gaussian's mean)
// over --eval-episodes episodes with fixed seeds.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/rl/ppo.hpp>

#include "ppo_defaults.hpp"

namespace {

struct Options {
  std::string task;
  std::uint64_t steps = 1'000'000;
  std::uint64_t seed = 1;
  std::size_t copies = 1;
  std::size_t threads = 1;
  std::uint64_t eval_every = 50'000;
  std::size_t eval_episodes = 10;
  std::filesystem::path out;
};

struct Statistics {
  double mean = 0, std = 0;
};

Statistics statistics(const std::vector<double>& x) {
  Statistics s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  for (const double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / double(x.size()));
  return s;
}

template <typename Task>
int train(const Options& o) {
  using Env = hoil::FullView<hoil::mujoco::Environment<Task>>;
  using Agent = hoil::examples::ExpertAgent<Task>;
  constexpr std::size_t n = Task::observation_size, a = Task::action_size;
  hoil::rl::PpoSettings settings = hoil::examples::ppo_defaults(Task::name);
  settings.threads = o.threads;
  Agent agent(std::vector<Env>(o.copies), settings, o.seed, o.steps);

  std::filesystem::create_directories(o.out);
  std::ofstream csv(o.out / "metrics.csv");
  csv << "env_steps,wall_seconds,eval_return_mean,eval_return_std,train_return_mean\n";
  std::printf("hoil-expert: PPO on %s (full observation %zu, actions %zu), %llu steps, seed %llu, %zu copies\n",
              std::string(Task::name).c_str(), n, a, static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.seed), o.copies);
  Statistics last_eval{}, best_eval{.mean = -std::numeric_limits<double>::infinity(), .std = 0};
  std::uint64_t best_env_steps = 0;
  double train_return = std::nan("");
  std::uint64_t next_eval = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (true) {
    if (agent.env_steps() >= next_eval || agent.env_steps() >= o.steps) {
      last_eval = statistics(agent.evaluate(Env{}, o.eval_episodes, /*seed=*/1'000'000 + o.seed));
      csv << agent.env_steps() << ',' << seconds() << ',' << last_eval.mean << ',' << last_eval.std << ','
          << train_return << '\n';
      csv.flush();
      std::printf("  %9llu steps  %7.1f s  %6.0f steps/s  eval return %8.1f +- %6.1f  train return %8.1f\n",
                  static_cast<unsigned long long>(agent.env_steps()), seconds(),
                  double(agent.env_steps()) / std::max(seconds(), 1e-9), last_eval.mean, last_eval.std, train_return);
      std::fflush(stdout);
      next_eval += o.eval_every;
      if (last_eval.mean > best_eval.mean) {
        best_eval = last_eval;
        best_env_steps = agent.env_steps();
        agent.save_policy(o.out / "policy");
      }
    }
    if (agent.env_steps() >= o.steps) break;
    const hoil::rl::PpoIteration it = agent.iterate();
    if (it.episodes_finished > 0) train_return = it.episode_return_mean;
  }
  agent.save_policy(o.out / "policy_final");
  const double wall = seconds();
  const nlohmann::json summary = {
      {"task", Task::name},
      {"seed", o.seed},
      {"env_steps", agent.env_steps()},
      {"wall_seconds", wall},
      {"env_steps_per_second", double(agent.env_steps()) / wall},
      {"eval_return_mean", last_eval.mean},
      {"eval_return_std", last_eval.std},
      {"eval_episodes", o.eval_episodes},
      {"best_eval_return_mean", best_eval.mean},
      {"best_eval_return_std", best_eval.std},
      {"best_env_steps", best_env_steps},
      {"copies", o.copies},
      {"threads", o.threads},
      {"ppo",
       {{"rollout_steps", settings.rollout_steps},
        {"minibatch_size", settings.minibatch_size},
        {"epochs", settings.epochs},
        {"gamma", settings.gamma},
        {"gae_lambda", settings.gae_lambda},
        {"clip", settings.clip},
        {"learning_rate", settings.learning_rate},
        {"entropy_coefficient", settings.entropy_coefficient},
        {"max_gradient_norm", settings.max_gradient_norm}}}};
  std::ofstream(o.out / "summary.json") << summary.dump(2) << '\n';
  std::printf("done: final eval return %.1f +- %.1f, best %.1f +- %.1f at %llu steps, %.0f steps/s;\n"
              "wrote %s/{policy (best),policy_final,metrics.csv,summary.json}\n",
              last_eval.mean, last_eval.std, best_eval.mean, best_eval.std,
              static_cast<unsigned long long>(best_env_steps), double(agent.env_steps()) / wall, o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Train an expert with PPO on a MuJoCo task's full observation."};
  app.add_option("--task", o.task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid")->required();
  app.add_option("--steps", o.steps, "environment steps")->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--copies", o.copies, "environment copies per rollout")->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "threads stepping the copies (results do not depend on it)")
      ->check(CLI::PositiveNumber);
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(CLI::PositiveNumber);
  app.add_option("--eval-episodes", o.eval_episodes, "episodes per evaluation")->check(CLI::PositiveNumber);
  app.add_option("--out", o.out, "output folder")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    return hoil::mujoco::with_task(o.task, [&](auto task) { return train<typename decltype(task)::type>(o); });
  } catch (const hoil::error& e) {
    std::fprintf(stderr, "hoil-expert: %s\n", e.what());
    return 2;
  }
}
