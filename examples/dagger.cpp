// hoil-dagger: how much of an expert a policy on one view can imitate when the expert labels
// every state the policy visits (DAgger, Ross et al. 2011). It is a check of an observation
// split, not a HOIL method: the student reads the expert's action at every step, which no HOIL
// learner may. A HOIL learner sees less of the expert than this, so what a 64-64 policy on O_L
// reaches here bounds what following the expert's actions on O_L can give.
//
//   hoil-dagger --task Hopper --policy experts/Hopper/policy --view learner --iterations 20 --out runs/dagger-ol
//   hoil-dagger --game dodge --iterations 20 --steps-per-iteration 20000 --out runs/dagger-dodge
//
// On a MuJoCo task the teacher is the expert of --policy (hoil-expert's), acting by its mean on
// the full observation, and the student a 64-64 policy on --view. On a built-in arcade game the
// teacher is the game's scripted expert without its random share of actions, and the student
// pi_2's RAM policy (hoil-atari's); the view is the RAM (learner).
// Iteration 0 clones the teacher's own play: --steps-per-iteration steps. Each later iteration
// rolls out the student's most probable actions for as many steps, labels every visited state
// with the teacher's action, adds the pairs to all the earlier ones and trains the student on the
// whole aggregate for --epochs passes (behaviour_cloning.hpp: mean squared error of a Gaussian's
// mean, as LBC's updates on MuJoCo; cross-entropy of a game's action). After each iteration the
// student is evaluated, with the expert beside it: on a task on the episodes hoil-expert evaluates
// with this seed, on a game on the whole games that every hoil-atari run with this seed plays.
// Writes DIR/metrics.csv (iteration, pairs, loss, eval_return_mean, eval_return_std,
// wall_seconds), DIR/summary.json (with the expert's return on the same episodes) and
// DIR/policy (the last student, readable by the learners' policy loaders and hoil-atari --algo play).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/env/arcade.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/process/behaviour_cloning.hpp>

#include "atari/atari_ppo.hpp"
#include "atari/play.hpp"
#include "atari/tasks.hpp"
#include "cli_values.hpp"
#include "memory_limit.hpp"
#include "output_folder.hpp"
#include "ppo_defaults.hpp"
#include "training_loop.hpp"

namespace {

struct Options {
  std::string task;  // a MuJoCo task, or
  std::string game;  // a built-in arcade game
  std::filesystem::path policy;
  std::string view = "learner";
  std::size_t iterations = 20;
  std::size_t steps_per_iteration = 10'000;
  std::size_t epochs = 5;
  std::uint64_t seed = 1;
  std::size_t eval_episodes = 10;
  std::filesystem::path out;
};

// The (observation, teacher's action) pairs gathered so far, a column each. A continuous action
// is its values; a discrete one its index, one row (BehaviourCloning's two kinds of labels).
template <typename Input, typename T, std::size_t features, std::size_t action_rows>
struct Aggregate {
  std::vector<Input> observations;
  std::vector<T> actions;

  template <typename Observation, typename Action>
  void add(const Observation& observation, const Action& action) {
    observations.insert(observations.end(), observation.begin(), observation.end());
    if constexpr (std::is_arithmetic_v<Action>) actions.push_back(T(action));
    else actions.insert(actions.end(), action.begin(), action.end());
  }
  [[nodiscard]] std::size_t pairs() const { return actions.size() / action_rows; }
  [[nodiscard]] auto observation_matrix() const {
    return Eigen::Map<const hoil::Matrix<Input>>(observations.data(), Eigen::Index(features), Eigen::Index(pairs()));
  }
  [[nodiscard]] auto action_matrix() const {
    return Eigen::Map<const hoil::Matrix<T>>(actions.data(), Eigen::Index(action_rows), Eigen::Index(pairs()));
  }
};

struct DaggerResult {
  hoil::examples::Statistics last, best;
  std::size_t best_iteration = 0, pairs = 0;
};

// DAgger's loop (the file's comment) on `env`, a training environment that `label(env)` (the
// teacher's action) and `observe(env)` (the student's observation) read; `evaluate()` gives the
// student's returns. Writes DIR/metrics.csv and DIR/policy.
template <typename Student, typename Env, typename Label, typename Observe, typename Evaluate>
DaggerResult train_dagger(Student& student, Env env, const Options& o, Label&& label, Observe&& observe,
                          Evaluate&& evaluate) {
  using Input = typename Student::Input;
  constexpr std::size_t features = Student::features;
  constexpr std::size_t action_rows = std::remove_cvref_t<decltype(std::declval<Student&>().head())>::action_rows;
  // The aggregate keeps every pair as floats; a run whose pairs would not fit is refused before
  // anything is written.
  const double pairs = double(o.iterations + 1) * double(o.steps_per_iteration);
  hoil::examples::require_memory(pairs * double(features + action_rows) * sizeof(float),
                                 hoil::detail::concat("--iterations ", o.iterations, " and --steps-per-iteration ",
                                                      o.steps_per_iteration, " would keep ", pairs, " pairs"));
  hoil::process::BehaviourCloning<Student> cloning({}, hoil::Rng::derive(o.seed, 2).next());
  Aggregate<Input, typename Student::T, features, action_rows> aggregate;
  hoil::examples::ensure_folder(o.out, "--out");
  std::ofstream metrics(o.out / "metrics.csv");
  metrics << "iteration,pairs,loss,eval_return_mean,eval_return_std,wall_seconds\n";
  hoil::Rng resets = hoil::Rng::derive(o.seed, 3), unused(0);
  env.reset(resets.next());
  const auto start = std::chrono::steady_clock::now();
  DaggerResult result;
  hoil::Matrix<Input> fresh(Eigen::Index(features), Eigen::Index(o.steps_per_iteration));  // the rollout's, for the normaliser
  for (std::size_t iteration = 0; iteration <= o.iterations; ++iteration) {
    // One rollout of the teacher (iteration 0) or of the student, every state labelled by the teacher.
    for (std::size_t t = 0; t < o.steps_per_iteration; ++t) {
      const auto action = label(std::as_const(env));
      const auto& observation = observe(std::as_const(env));
      std::ranges::copy(observation, fresh.col(Eigen::Index(t)).data());
      aggregate.add(observation, action);
      const hoil::StepResult r = env.step(iteration == 0 ? action : student.act(observation, true, unused));
      if (r.terminated || r.truncated) env.reset(resets.next());
    }
    student.observe(fresh);
    const double loss = cloning.train(student, aggregate.observation_matrix(), aggregate.action_matrix(), o.epochs);
    result.last = hoil::examples::statistics(evaluate());
    if (iteration == 0 || result.last.mean > result.best.mean) result.best = result.last, result.best_iteration = iteration;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    metrics << iteration << ',' << aggregate.pairs() << ',' << loss << ',' << result.last.mean << ','
            << result.last.std << ',' << seconds << '\n'
            << std::flush;
    std::printf("  iteration %3zu  %8zu pairs  loss %.5f  eval return %9.1f +- %7.1f  %6.1f s\n", iteration,
                aggregate.pairs(), loss, result.last.mean, result.last.std, seconds);
    std::fflush(stdout);
  }
  student.save_policy(o.out / "policy");
  result.pairs = aggregate.pairs();
  return result;
}

void write_summary(const Options& o, const DaggerResult& r, const hoil::examples::Statistics& expert, std::string_view task,
                   std::size_t view_size, nlohmann::json teacher, const std::string& command_line) {
  const nlohmann::json summary = {
      {"task", task},
      {"view", o.view},
      {"view_size", view_size},
      {"seed", o.seed},
      {"teacher", std::move(teacher)},
      {"iterations", o.iterations},
      {"steps_per_iteration", o.steps_per_iteration},
      {"epochs", o.epochs},
      {"pairs", r.pairs},
      {"eval_episodes", o.eval_episodes},
      {"expert_return_mean", expert.mean},
      {"expert_return_std", expert.std},
      {"final_return_mean", r.last.mean},
      {"final_return_std", r.last.std},
      {"best_return_mean", r.best.mean},
      {"best_iteration", r.best_iteration},
      {"command_line", command_line}};
  hoil::examples::write_json(o.out / "summary.json", summary);
  std::printf("done: student %.1f (best %.1f at iteration %zu), expert %.1f; wrote %s/{metrics.csv,summary.json,policy}\n",
              r.last.mean, r.best.mean, r.best_iteration, expert.mean, o.out.c_str());
}

// A MuJoCo task: the teacher is the expert's deterministic policy on the full observation.
template <typename Task, typename Side>
int run_task(const Options& o, const std::string& command_line) {
  namespace ex = hoil::examples;
  using Base = hoil::mujoco::Environment<Task>;
  using View = hoil::SingleView<Base, Side>;
  constexpr std::size_t features = View::observation_space::flat_size(), actions = Task::action_size;
  // The student has the expert's networks (examples/ppo_defaults.hpp), on the chosen view.
  using Student = hoil::rl::Ppo<View, hoil::nn::Mlp<float, hoil::nn::Tanh, features, 64, 64, actions>,
                                hoil::nn::Mlp<float, hoil::nn::Tanh, features, 64, 64, 1>,
                                hoil::rl::GaussianHead<float, actions>>;
  const auto expert = ex::load_expert<Task>(o.policy);  // before anything is written: a foreign file leaves DIR alone
  Student student(std::vector<View>(1), ex::ppo_defaults(Task::name), hoil::Rng::derive(o.seed, 1).next(), 1);
  // hoil-expert's evaluation episodes, so that the expert's return is the one it reported.
  const std::uint64_t eval_seed = ex::evaluation_seed(o.seed);
  const ex::Statistics expert_return = ex::statistics(expert->evaluate(hoil::FullView<Base>{}, o.eval_episodes, eval_seed));
  std::printf("dagger: %s, student on the %s view (%zu features), expert %s: %.1f +- %.1f\n",
              std::string(Task::name).c_str(), o.view.c_str(), features, o.policy.c_str(), expert_return.mean,
              expert_return.std);
  hoil::Rng unused(0);
  const DaggerResult r = train_dagger(
      student, Base{}, o, [&](const Base& env) { return expert->act(env.full_view(env.state()), true, unused); },
      [](const Base& env) { return Side::observe(env); },
      [&] { return student.evaluate(View{}, o.eval_episodes, eval_seed); });
  write_summary(o, r, expert_return, Task::name, features, {{"policy", o.policy.string()}}, command_line);
  return 0;
}

// A built-in arcade game: the student is pi_2's RAM policy (hoil-atari's), the teacher the
// game's scripted expert acting without its random share (epsilon 0). The expert's score beside
// it is the expert's as every hoil-atari run reports it, with its own epsilon, on the same games.
template <typename Game>
int run_game(const Options& o, const std::string& command_line) {
  namespace ex = hoil::examples;
  using Task = ex::BuiltinTask<Game>;
  using View = hoil::LearnerView<typename Task::Env>;
  const Task task;
  const auto student = ex::ram_policy(task, hoil::Rng::derive(o.seed, 1).next());
  const std::uint64_t eval_seed = ex::evaluation_seed(o.seed);
  const ex::Statistics expert_score = ex::statistics(ex::play_expert(task, o.eval_episodes, eval_seed).scores);
  std::printf("dagger: %s, student on the RAM (%zu bytes), the scripted expert as teacher (expert %.1f +- %.1f)\n",
              task.name().c_str(), hoil::arcade::ram_size, expert_score.mean, expert_score.std);
  auto teacher = task.expert(hoil::Rng::derive(o.seed, 4).next(), 0.0);
  const DaggerResult r = train_dagger(
      *student, task.environment(), o, [&](const typename Task::Env& env) { return teacher.act(env.state().ram); },
      [](const typename Task::Env& env) -> const auto& { return env.learner_view(env.state()); },
      [&] { return student->evaluate(View(task.whole_games()), o.eval_episodes, eval_seed); });
  write_summary(o, r, expert_score, task.name(), hoil::arcade::ram_size, {{"scripted_expert_epsilon", 0.0}}, command_line);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"DAgger with an expert as the teacher: what a policy on one view can imitate."};
  app.add_option("--task", o.task, "a MuJoCo task: Hopper, Walker2d, Swimmer, Reacher or Humanoid");
  app.add_option("--game", o.game, "instead of --task: a built-in arcade game (hoil-atari --list-games)");
  app.add_option("--policy", o.policy, "with --task: the expert, a policy file written by hoil-expert");
  app.add_option("--view", o.view, "the student's view: learner (O_L), expert (O_E) or full; a game's is learner (the RAM)")
      ->check(CLI::IsMember({"expert", "learner", "full"}))
      ->capture_default_str();
  app.add_option("--iterations", o.iterations, "DAgger iterations after the first cloning")->capture_default_str();
  app.add_option("--steps-per-iteration", o.steps_per_iteration, "environment steps labelled per iteration")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  app.add_option("--epochs", o.epochs, "passes over all the pairs so far after each iteration")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed (student, shuffling, resets; evaluation episodes)");
  app.add_option("--eval-episodes", o.eval_episodes, "episodes (whole games) per evaluation")->check(hoil::examples::positive);
  app.add_option("--out", o.out, "output folder")->required();
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    if (o.task.empty() == o.game.empty()) throw hoil::invalid_argument("give one of --task and --game");
    hoil::examples::refuse_occupied_folder(o.out);
    if (!o.game.empty()) {
      if (!o.policy.empty()) throw hoil::invalid_argument("--policy is for --task; a game's teacher is its scripted expert");
      if (o.view != "learner") {
        throw hoil::invalid_argument("--view " + o.view + ": on a game the student acts on the RAM (learner); "
                                     "a student on the screens is not offered");
      }
      return hoil::arcade::with_game(o.game, [&](auto game) { return run_game<typename decltype(game)::type>(o, command_line); });
    }
    if (o.policy.empty()) throw hoil::invalid_argument("--task needs --policy, the expert's policy file (hoil-expert's DIR/policy)");
    return hoil::mujoco::with_task(o.task, [&](auto task) {
      using Task = typename decltype(task)::type;
      if (o.view == "expert") return run_task<Task, hoil::ExpertSide>(o, command_line);
      if (o.view == "learner") return run_task<Task, hoil::LearnerSide>(o, command_line);
      return run_task<Task, hoil::FullSide>(o, command_line);
    });
  } catch (const std::exception& e) {  // hoil::error, and a file system's refusal of --out
    std::fprintf(stderr, "hoil-dagger: %s\n", e.what());
    return 2;
  }
}
