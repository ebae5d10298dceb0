// hoil-gail: GAIL on one view of a MuJoCo task, from a demonstration file of hoil-collect.
//
//   hoil-gail --task Hopper --demos demos/Hopper.h5 --view expert --steps 1000000 --seed 1 --out runs/gail
//
// With --view expert this is how the HOIL process trains its auxiliary policy pi_1 on O_E (paper
// section 3.2: "trained by GAIL"); with --view learner it is GAIL with demonstrations in the
// learner's own view (the homogeneous setting, an upper reference for HOIL). The policy never
// sees the environment's reward; the evaluation reports it. Writes DIR/policy (the best evaluated
// policy), DIR/metrics.csv (env_steps, wall_seconds, eval_return_mean, eval_return_std,
// mean_reward, approx_kl, clip_fraction) and DIR/summary.json; DIR/checkpoint every --checkpoint-every steps and on
// SIGINT/SIGTERM, from which `--resume DIR` (with the same options) continues bit for bit. Under
// an MPI launcher (`mpirun -np N hoil-gail ...`) the N processes train one policy and one D on N
// times the samples per update (examples/process_group.hpp); --steps counts all of them.
// D passes over the rollout every 3 PPO iterations at a constant rate (gail_training.hpp);
// --discriminator-every and --discriminator-decay change that as hoil-mujoco's do for D2, so that
// GAIL on O_L can be run with the HOIL learners' recipe (every 9, decaying).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include <hoil/data.hpp>
#include <hoil/env/mujoco.hpp>
#include <hoil/process/hoil_data.hpp>

#include "checkpoint_cli.hpp"
#include "cli_switch.hpp"
#include "cli_values.hpp"
#include "gail_training.hpp"
#include "process_group.hpp"

namespace {

struct Options {
  std::string task;
  std::filesystem::path demos;
  std::size_t episodes = 20;
  hoil::examples::GailRun run;
};

template <typename Task, typename Side>
int run(const Options& o, hoil::data::View view) {
  using Base = hoil::mujoco::Environment<Task>;
  auto demos = hoil::data::read_dataset(o.demos, hoil::data::spec_for<Base>({view}));
  if (demos.metadata.task != Task::name) {
    throw hoil::invalid_argument(hoil::detail::concat("'", o.demos.string(), "' holds demonstrations of ",
                                                      demos.metadata.task, ", not ", Task::name));
  }
  if (demos.episodes.size() < o.episodes) {
    throw hoil::invalid_argument(hoil::detail::concat("--episodes ", o.episodes, ": '", o.demos.string(), "' holds ",
                                                      demos.episodes.size(), " episodes"));
  }
  demos = hoil::data::first_episodes(std::move(demos), o.episodes);
  hoil::examples::train_gail<Task, Side>(o.run, hoil::process::instances(demos, view));
  return 0;
}

int run_gail(int argc, char** argv, const hoil::examples::ProcessGroup& group) {
  Options o;
  CLI::App app{"GAIL on one view of a MuJoCo task, from a demonstration file."};
  app.add_option("--task", o.task, "Hopper, Walker2d, Swimmer, Reacher or Humanoid")->required();
  app.add_option("--demos", o.demos, "demonstrations written by hoil-collect")->required();
  app.add_option("--view", o.run.view, "expert (O_E, as pi_1 is trained), learner (O_L) or full")
      ->check(CLI::IsMember({"expert", "learner", "full"}));
  app.add_option("--episodes", o.episodes, "demonstration episodes to use (the paper: 20)")->check(hoil::examples::positive);
  app.add_option("--steps", o.run.steps, "environment steps")->check(hoil::examples::positive);
  app.add_option("--seed", o.run.seed, "random seed");
  app.add_option("--eval-every", o.run.eval_every, "environment steps between evaluations")->check(hoil::examples::positive);
  app.add_option("--eval-episodes", o.run.eval_episodes, "episodes per evaluation")->check(hoil::examples::positive);
  app.add_option("--discriminator-every", o.run.discriminator.discriminator_every,
                 "PPO iterations per pass of D over the rollout (hoil-mujoco's learners default to " +
                     std::to_string(hoil::process::DiscriminatorSettings{}.discriminator_every) + ")")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  hoil::examples::add_switch(app, "--discriminator-decay", o.run.discriminator.decay_learning_rate,
                             std::string("D learns at a rate decayed linearly to zero over the run (1) or at a constant one (0); ") +
                                 "hoil-mujoco's learners default to " +
                                 (hoil::process::DiscriminatorSettings{}.decay_learning_rate ? "1" : "0"));
  hoil::examples::add_learning_rate(app, o.run.learning_rate, "the policy", "the task's, 3e-4");
  app.add_option("--out", o.run.out, "output folder");
  std::filesystem::path resume;
  hoil::examples::add_checkpoint_options(app, o.run.checkpoint, resume);
  hoil::examples::check_values(app);
  CLI11_PARSE(app, argc, argv);
  using View = hoil::data::View;
  try {
    hoil::examples::resolve_output_folder(o.run.out, resume, o.run.checkpoint);
    o.run.out = group.own_folder(o.run.out);
    o.run.communicator = group.communicator();
    return hoil::mujoco::with_task(o.task, [&](auto task) {
      using Task = typename decltype(task)::type;
      if (o.run.view == "expert") return run<Task, hoil::ExpertSide>(o, View::expert);
      if (o.run.view == "learner") return run<Task, hoil::LearnerSide>(o, View::learner);
      return run<Task, hoil::FullSide>(o, View::full);
    });
  } catch (const hoil::examples::Interrupted& e) {
    std::fprintf(stderr, "hoil-gail: %s\n", e.what());
    return 130;
  } catch (const std::exception& e) {  // hoil::error, and the file system's or the allocator's refusals
    std::fprintf(stderr, "hoil-gail: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return hoil::examples::run_in_process_group("hoil-gail", argc, argv, run_gail); }
