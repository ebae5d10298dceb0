// hoil-mujoco's command-line settings (main.cpp parses them; the per-task units run them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <hoil/process/learner_settings.hpp>

#include "../process_group.hpp"
#include "../learner_switches.hpp"
#include "../training_loop.hpp"

namespace hoil::examples {

struct MujocoOptions {
  std::string task;
  std::string algo;
  std::uint64_t seed = 1;            // pi_2's learner
  std::uint64_t steps = 1'000'000;   // pi_2's environment steps
  double budget = 0.1;               // query budget, a ratio of pi_2's samples
  std::optional<double> learning_rate;  // PPO's for pi_2; the task's (learner_ppo_defaults) when empty
  std::filesystem::path out;         // this run's metrics, summary and policy
  std::filesystem::path work;        // cached expert, demonstrations, pi_1 and initial data (default: out)
  std::uint64_t data_seed = 1;       // expert, pi_1 and both datasets
  std::uint64_t expert_steps = 0;    // 0 (not given; a given 0 is refused): the task's default (expert_steps_for)
  std::uint64_t pi1_steps = 0;       // 0 (not given; a given 0 is refused): a quarter of `steps` (paper section 5.1)
  std::size_t episodes = 20;         // demonstrations and initial-data trajectories (paper: 20 each)
  std::uint64_t eval_every = 50'000;    // pi_2's evaluations (and pi_1's curve)
  std::size_t eval_episodes = 10;
  // The expert's evaluations: it keeps its best evaluated policy, so these choose the expert and
  // are recorded in the work folder, apart from pi_2's (--eval-every must not change the expert).
  std::uint64_t expert_eval_every = 50'000;
  std::size_t expert_eval_episodes = 10;
  std::size_t occupancy_episodes = 20;  // of the final pi_2 into DIR/occupancy.h5 (0: none; paper: 20)
  std::size_t threads = 1;
  LearnerSwitches learner;            // IWRE's query rule, the weights' bound, D2 and g2's cadence and rate
  std::size_t expert_pretraining_epochs = process::LearnerSettings{}.expert_pretraining.epochs;  // D1 and g1's passes
  CheckpointOptions checkpoint;      // pi_2's run; the expert's and pi_1's training resume by themselves
  std::string command_line;
  const ProcessGroup* group = nullptr;  // the ranks training pi_2 together (main's; one process without a launcher)
};

// Full-observation PPO steps for a task's expert: what reached each task's target in the PPO
// issue's measurements on this machine (Hopper and Walker2d 2M, Swimmer and Reacher 1M).
inline std::uint64_t expert_steps_for(const std::string& task) {
  if (task == "Hopper" || task == "Walker2d" || task == "Humanoid") return 2'000'000;
  return 1'000'000;
}

}  // namespace hoil::examples
