// hoil-mujoco: the HOIL process on a MuJoCo task with one algorithm (paper section 5.1):
//
//   hoil-mujoco --task Hopper --algo iwre --seed 1 --steps 1000000 --budget 0.1 --out runs/hopper-iwre-1 --work runs/hopper
//
// prepares (or reuses, from --work) the expert, the demonstrations, pi_1 and the initial data,
// then trains pi_2 on O_L with the chosen algorithm, printing progress, and writes
// DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std, queries, the
// H/O/N figures, and PPO's approx_kl and clip_fraction), DIR/summary.json and DIR/policy. Names, the budget and the work folder are
// checked before anything trains. DIR/checkpoint is written every --checkpoint-every steps and
// on SIGINT/SIGTERM, and `--resume DIR` with the same options continues pi_2's run bit for bit;
// an interrupted expert or pi_1 training in the work folder continues from its own checkpoint
// when the command is run again.
//
// Under an MPI launcher (`mpirun -np N hoil-mujoco ...`, examples/process_group.hpp) the N
// processes train one pi_2 on N times the samples per update, --steps counting all of them:
// rank 0 prepares the work folder while the others wait, then every rank trains; rank 0 writes
// the run's files, rank k its own into DIR/rank-k. Only the adversarial family, PPO and their
// checkpoints support it; the other algorithms refuse several ranks.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include <hoil/algorithms.hpp>
#include <hoil/env/mujoco/tasks.hpp>
#include <hoil/process/query_budget.hpp>

#include "../checkpoint_cli.hpp"
#include "../cli_values.hpp"
#include "../learner_switch_options.hpp"
#include "options.hpp"

namespace hoil::examples {
int run_hopper(const MujocoOptions& o);
int run_walker2d(const MujocoOptions& o);
int run_swimmer(const MujocoOptions& o);
int run_reacher(const MujocoOptions& o);
int run_humanoid(const MujocoOptions& o);
}  // namespace hoil::examples

namespace {

int run(int argc, char** argv, const hoil::examples::ProcessGroup& group) {
  using namespace hoil::examples;
  MujocoOptions o;
  o.group = &group;
  std::string algorithms;
  for (const auto name : hoil::algorithm_names) algorithms += (algorithms.empty() ? "" : ", ") + std::string(name);
  CLI::App app{"The HOIL process on a MuJoCo task: expert, demonstrations, pi_1, initial data, then pi_2 with one algorithm."};
  bool list_tasks = false, list_algos = false;
  app.add_flag("--list-tasks", list_tasks, "print the tasks' names and exit");
  app.add_flag("--list-algos", list_algos, "print the algorithms' names and exit");
  app.add_option("--task", o.task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid (required)");
  app.add_option("--algo", o.algo, "one of " + algorithms + " (required)");
  app.add_option("--seed", o.seed, "pi_2's random seed");
  app.add_option("--steps", o.steps, "pi_2's environment steps")->check(hoil::examples::positive);
  app.add_option("--budget", o.budget, "query budget as a ratio of pi_2's samples, in (0, 1]");
  add_learning_rate(app, o.learning_rate, "pi_2 (where PPO trains it)", "the task's, 3e-4");
  app.add_option("--out", o.out, "this run's output folder");
  app.add_option("--work", o.work, "folder caching the expert, pi_1 and the datasets (default: --out)");
  app.add_option("--data-seed", o.data_seed, "seed of the expert, pi_1 and the datasets");
  app.add_option("--expert-steps", o.expert_steps, "expert PPO steps (default: the task's)")->check(hoil::examples::positive);
  app.add_option("--pi1-steps", o.pi1_steps, "pi_1's GAIL steps (default: a quarter of --steps)")->check(hoil::examples::positive);
  app.add_option("--episodes", o.episodes, "demonstration and initial-data episodes")->check(hoil::examples::positive);
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(hoil::examples::positive);
  app.add_option("--eval-episodes", o.eval_episodes, "episodes per evaluation")->check(hoil::examples::positive);
  app.add_option("--expert-eval-every", o.expert_eval_every,
                 "the expert's environment steps between evaluations (it keeps the best evaluated policy)")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  app.add_option("--expert-eval-episodes", o.expert_eval_episodes, "episodes per evaluation of the expert")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  app.add_option("--occupancy-episodes", o.occupancy_episodes,
                 "episodes of the final pi_2 recorded with every view into DIR/occupancy.h5 (0: none)")
      ->check(hoil::examples::non_negative);
  app.add_option("--threads", o.threads, "threads stepping environment copies; with two or more, D1 and g1 also learn and infer at once (results do not depend on it)")->check(hoil::examples::thread_count);
  add_learner_switches(app, o.learner);
  app.add_option("--expert-pretraining-epochs", o.expert_pretraining_epochs,
                 "passes of D1 and g1 (TPIL: of its encoder) over the demonstrations and the initial data")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  std::filesystem::path resume;
  add_checkpoint_options(app, o.checkpoint, resume);
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  if (list_tasks || list_algos) {  // for tools such as hoil_sweep.py, which check names before running anything
    for (const auto name : hoil::mujoco::task_names) {
      if (list_tasks) std::printf("%s\n", std::string(name).c_str());
    }
    for (const auto name : hoil::algorithm_names) {
      if (list_algos) std::printf("%s\n", std::string(name).c_str());
    }
    return 0;
  }
  if (o.task.empty() || o.algo.empty()) {
    std::fprintf(stderr, "hoil-mujoco: --task and --algo are required (or --list-tasks, --list-algos)\nRun with --help for more information.\n");
    return 2;
  }
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    resolve_output_folder(o.out, resume, o.checkpoint);
    if (o.work.empty()) o.work = o.out;
    // The work folder's cached expert and pi_1 would be overwritten by this run's policy.
    for (const char* cached : {"expert", "pi1"}) {
      const auto inside = std::filesystem::weakly_canonical(o.out).lexically_relative(std::filesystem::weakly_canonical(o.work / cached));
      if (!inside.empty() && *inside.begin() != "..") {
        throw hoil::invalid_argument("--out '" + o.out.string() + "' is inside the work folder's " + cached +
                               "/, which caches that policy: choose another --out");
      }
    }
    o.out = group.own_folder(o.out);
    // Every name and range before any training.
    hoil::with_algorithm(o.algo, [](auto) {});
    (void)hoil::process::QueryBudget::ratio(o.budget);
    check_learner_switches(o.learner);
    return hoil::mujoco::with_task(o.task, [&](auto task) {
      using Task = typename decltype(task)::type;
      if constexpr (std::is_same_v<Task, hoil::mujoco::HopperTask>) return run_hopper(o);
      else if constexpr (std::is_same_v<Task, hoil::mujoco::Walker2dTask>) return run_walker2d(o);
      else if constexpr (std::is_same_v<Task, hoil::mujoco::SwimmerTask>) return run_swimmer(o);
      else if constexpr (std::is_same_v<Task, hoil::mujoco::ReacherTask>) return run_reacher(o);
      else return run_humanoid(o);
    });
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "hoil-mujoco: %s\n", e.what());
    return 130;
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-mujoco: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return hoil::examples::run_in_process_group("hoil-mujoco", argc, argv, run); }
