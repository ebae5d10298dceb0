// hoil-expert: trains an expert with PPO on a MuJoCo task's full observation and true reward.
//
//   hoil-expert --task Hopper --steps 1000000 --seed 1 --out experts/Hopper
//
// writes DIR/policy (network, action head and observation normaliser: the best evaluated policy
// of the run, the one to take demonstrations from; PPO's return on Hopper swings by 1000s between
// evaluations), DIR/policy_final (the policy at the end), DIR/metrics.csv (env_steps,
// wall_seconds, eval_return_mean, eval_return_std, train_return_mean, approx_kl,
// clip_fraction) and DIR/summary.json with
// both, and prints progress while it runs. Evaluation is deterministic (the Gaussian's mean)
// over --eval-episodes episodes with fixed seeds. DIR/checkpoint is written every
// --checkpoint-every steps and on SIGINT/SIGTERM; `--resume DIR` with the same options continues
// the run bit for bit. Under an MPI launcher (`mpirun -np N hoil-expert ...`) the N processes
// train one expert on N times the samples per update (examples/process_group.hpp); --steps
// counts all of them.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include <hoil/env/mujoco/tasks.hpp>

#include "checkpoint_cli.hpp"
#include "cli_values.hpp"
#include "expert_training.hpp"
#include "process_group.hpp"

namespace {

int run(int argc, char** argv, const hoil::examples::ProcessGroup& group) {
  hoil::examples::ExpertRun o;
  std::string task;
  CLI::App app{"Train an expert with PPO on a MuJoCo task's full observation."};
  app.add_option("--task", task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid")->required();
  app.add_option("--steps", o.steps, "environment steps")->check(hoil::examples::positive);
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--copies", o.copies, "environment copies per rollout")->check(hoil::examples::positive);
  app.add_option("--threads", o.threads, "threads stepping the copies (results do not depend on it)")
      ->check(hoil::examples::thread_count);
  app.add_option("--eval-every", o.eval_every, "environment steps between evaluations")->check(hoil::examples::positive);
  app.add_option("--eval-episodes", o.eval_episodes, "episodes per evaluation")->check(hoil::examples::positive);
  app.add_option("--normalize-rewards", o.normalize_rewards,
                 "1: scale rewards by the running std of the discounted return, 0: do not (default: the task's)");
  hoil::examples::add_learning_rate(app, o.learning_rate, "the expert", "the task's, 3e-4");
  app.add_option("--out", o.out, "output folder");
  std::filesystem::path resume;
  hoil::examples::add_checkpoint_options(app, o.checkpoint, resume);
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  try {
    hoil::examples::resolve_output_folder(o.out, resume, o.checkpoint);
    o.out = group.own_folder(o.out);
    o.communicator = group.communicator();
    hoil::mujoco::with_task(task, [&](auto t) { hoil::examples::train_expert<typename decltype(t)::type>(o); });
    return 0;
  } catch (const hoil::examples::Interrupted& e) {
    std::fprintf(stderr, "hoil-expert: %s\n", e.what());
    return 130;
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-expert: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return hoil::examples::run_in_process_group("hoil-expert", argc, argv, run); }
