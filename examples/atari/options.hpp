// hoil-atari's command-line settings (main.cpp parses them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "../learner_switches.hpp"
#include "../process_group.hpp"
#include "../training_loop.hpp"
#include "atari_ppo.hpp"

namespace hoil::examples {

struct AtariOptions {
  std::string game;                   // a built-in game, or
  std::filesystem::path rom;          // an Atari ROM (built with ALE), with
  std::filesystem::path expert_policy;  // its expert: a --algo ppo run's policy file
  std::string algo;
  std::filesystem::path policy;       // --algo play: a RAM policy file (a run's DIR/policy or DIR/policy_final),
  std::size_t frames = 0;             // and the first game's first steps whose screens it writes
  std::uint64_t seed = 1;             // the learner's (PPO's) seed
  std::uint64_t steps = 2'000'000;    // the learner's environment steps
  double budget = 0.1;                // query budget, a ratio of pi_2's samples
  std::uint64_t data_seed = 1;        // demonstrations and initial data
  std::size_t episodes = 20;          // demonstration and initial-data episodes (lives), paper: 20 each
  double pi1_epsilon = 0.5;           // pi_1: the scripted expert acting at random this often
  std::size_t pretrain_epochs = 3;    // D1 and g1 on the pixels
  double learning_rate = atari_ppo_defaults().learning_rate;  // PPO's on the RAM (pi_2, PPO-RAM), decayed to zero
  LearnerSwitches learner;            // IWRE's query rule, the weights' bound, D2 and g2's cadence and rate
  std::uint64_t teacher_steps = 100'000;  // LBC's teacher: steps of pi_1's play it is cloned from,
  std::size_t teacher_epochs = 2;          // and the epochs over each chunk of them
  std::size_t teacher_minibatch = 64;
  double data_memory_gb = 0;          // the most the HOIL data may take (0: what the machine has available)
  std::uint64_t eval_every = 100'000;
  std::size_t eval_episodes = 10;
  std::size_t threads = 1;
  CheckpointOptions checkpoint;
  std::filesystem::path out;
  std::string command_line;
  const ProcessGroup* group = nullptr;  // the ranks training together (main's; one process without a launcher)
};

}  // namespace hoil::examples
