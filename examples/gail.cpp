// hoil-gail: GAIL on one view of a MuJoCo task, from a demonstration file of hoil-collect.
//
//   hoil-gail --task Hopper --demos demos/Hopper.h5 --view expert --steps 1000000 --seed 1 --out runs/gail
//
// With --view expert this is how the HOIL process trains its auxiliary policy pi_1 on O_E (paper
// section 3.2: "trained by GAIL"); with --view learner it is GAIL with demonstrations in the
// learner's own view (the homogeneous setting, an upper reference for HOIL). The policy never
// sees the environment's reward; the evaluation reports it. Writes DIR/policy (the best evaluated
// policy), DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std,
// mean_reward) and DIR/summary.json.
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
#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/process/adversarial_imitation.hpp>

#include "ppo_defaults.hpp"

namespace {

struct Options {
  std::string task;
  std::filesystem::path demos;
  std::string view = "expert";
  std::size_t episodes = 20;
  std::uint64_t steps = 1'000'000;
  std::uint64_t seed = 1;
  std::uint64_t eval_every = 50'000;
  std::size_t eval_episodes = 10;
  std::filesystem::path out;
};

// The demonstrations' instances (observation in `view`, action), one column per step.
hoil::Matrix<float> instances(const hoil::data::Dataset& demos, hoil::data::View view) {
  Eigen::Index columns = 0;
  for (const auto& e : demos.episodes) columns += e.actions.cols();
  const Eigen::Index features = demos.episodes.front().view(view).rows();
  const Eigen::Index actions = demos.episodes.front().actions.rows();
  hoil::Matrix<float> out(features + actions, columns);
  Eigen::Index at = 0;
  for (const auto& e : demos.episodes) {
    const Eigen::Index t = e.actions.cols();
    out.block(0, at, features, t) = e.view(view).leftCols(t);
    out.block(features, at, actions, t) = e.actions;
    at += t;
  }
  return out;
}

template <typename Task, typename Side>
int run(const Options& o, hoil::data::View view) {
  using Base = hoil::mujoco::Environment<Task>;
  using Env = hoil::SingleView<Base, Side>;
  constexpr std::size_t n = Env::observation_space::flat_size(), a = Task::action_size;
  using Learner = hoil::process::AdversarialImitation<
      Env, hoil::nn::Mlp<float, hoil::nn::Tanh, n, 64, 64, a>, hoil::nn::Mlp<float, hoil::nn::Tanh, n, 64, 64, 1>,
      hoil::rl::GaussianHead<float, a>, hoil::nn::Mlp<float, hoil::nn::Tanh, n + a, 100, 100, 1>>;

  auto demos = hoil::data::read_dataset(o.demos, hoil::data::spec_for<Base>({view}));
  if (demos.metadata.task != Task::name) {
    throw hoil::invalid_argument(hoil::detail::concat("'", o.demos.string(), "' holds demonstrations of ",
                                                      demos.metadata.task, ", not ", Task::name));
  }
  demos = hoil::data::first_episodes(std::move(demos), o.episodes);
  const hoil::Matrix<float> positives = instances(demos, view);
  std::printf("hoil-gail: %s, %s view (%zu features), %zu demonstrations (%lld steps), %llu steps, seed %llu\n",
              std::string(Task::name).c_str(), o.view.c_str(), n, demos.episodes.size(),
              static_cast<long long>(positives.cols()), static_cast<unsigned long long>(o.steps),
              static_cast<unsigned long long>(o.seed));
  Learner learner(std::vector<Env>(1), positives, hoil::examples::ppo_defaults(Task::name), {}, o.seed, o.steps);

  std::filesystem::create_directories(o.out);
  std::ofstream csv(o.out / "metrics.csv");
  csv << "env_steps,wall_seconds,eval_return_mean,eval_return_std,mean_reward\n";
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  double best = -std::numeric_limits<double>::infinity(), last_mean = 0, last_std = 0, mean_reward = std::nan("");
  std::uint64_t next_eval = 0;
  for (;;) {
    auto& agent = learner.agent();
    if (agent.env_steps() >= next_eval || agent.env_steps() >= o.steps) {
      const std::vector<double> returns = agent.evaluate(Env{}, o.eval_episodes, 1'000'000 + o.seed);
      last_mean = std::accumulate(returns.begin(), returns.end(), 0.0) / double(returns.size());
      last_std = 0;
      for (const double r : returns) last_std += (r - last_mean) * (r - last_mean) / double(returns.size());
      last_std = std::sqrt(last_std);
      csv << agent.env_steps() << ',' << seconds() << ',' << last_mean << ',' << last_std << ',' << mean_reward << '\n';
      csv.flush();
      std::printf("  %9llu steps  %7.1f s  eval return %8.1f +- %6.1f  (D reward %.3f)\n",
                  static_cast<unsigned long long>(agent.env_steps()), seconds(), last_mean, last_std, mean_reward);
      std::fflush(stdout);
      if (last_mean > best) {
        best = last_mean;
        agent.save_policy(o.out / "policy");
      }
      next_eval += o.eval_every;
    }
    if (agent.env_steps() >= o.steps) break;
    mean_reward = learner.iterate().mean_reward;
  }
  const double wall = seconds();
  const nlohmann::json summary = {{"task", Task::name},
                                  {"algo", "gail"},
                                  {"view", o.view},
                                  {"seed", o.seed},
                                  {"demonstrations", demos.episodes.size()},
                                  {"env_steps", learner.agent().env_steps()},
                                  {"wall_seconds", wall},
                                  {"env_steps_per_second", double(learner.agent().env_steps()) / wall},
                                  {"final_return_mean", last_mean},
                                  {"final_return_std", last_std},
                                  {"best_eval_return_mean", best}};
  std::ofstream(o.out / "summary.json") << summary.dump(2) << '\n';
  std::printf("done: final eval return %.1f +- %.1f (best %.1f); wrote %s\n", last_mean, last_std, best, o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"GAIL on one view of a MuJoCo task, from a demonstration file."};
  app.add_option("--task", o.task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid")->required();
  app.add_option("--demos", o.demos, "demonstrations written by hoil-collect")->required();
  app.add_option("--view", o.view, "expert (O_E, as pi_1 is trained), learner (O_L) or full")
      ->check(CLI::IsMember({"expert", "learner", "full"}));
  app.add_option("--episodes", o.episodes, "demonstration episodes to use (the paper: 20)")->check(CLI::PositiveNumber);
  app.add_option("--steps", o.steps, "environment steps")->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(CLI::PositiveNumber);
  app.add_option("--eval-episodes", o.eval_episodes, "episodes per evaluation")->check(CLI::PositiveNumber);
  app.add_option("--out", o.out, "output folder")->required();
  CLI11_PARSE(app, argc, argv);
  using View = hoil::data::View;
  try {
    return hoil::mujoco::with_task(o.task, [&](auto task) {
      using Task = typename decltype(task)::type;
      if (o.view == "expert") return run<Task, hoil::ExpertSide>(o, View::expert);
      if (o.view == "learner") return run<Task, hoil::LearnerSide>(o, View::learner);
      return run<Task, hoil::FullSide>(o, View::full);
    });
  } catch (const hoil::error& e) {
    std::fprintf(stderr, "hoil-gail: %s\n", e.what());
    return 2;
  }
}
