// PPO settings for training experts on the MuJoCo tasks' full observation. The common values are
// those of the PPO paper's MuJoCo benchmark (Schulman et al. 2017, table 3: 2048 steps per
// rollout, 10 epochs, minibatch 64, Adam 3e-4, gamma 0.99, lambda 0.95, clip 0.2, 64-64 tanh
// networks, learning rate annealed to zero), which Stable-Baselines3 also uses as its defaults.
// Per-task changes say where they come from.
#pragma once

#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/env/mujoco/environment.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/rl/ppo.hpp>

namespace hoil::examples {

inline rl::PpoSettings ppo_defaults(std::string_view task) {
  rl::PpoSettings s{.rollout_steps = 2048, .minibatch_size = 64, .epochs = 10, .gamma = 0.99, .gae_lambda = 0.95,
                    .clip = 0.2, .value_coefficient = 0.5, .entropy_coefficient = 0.0, .learning_rate = 3e-4,
                    .decay_learning_rate = true, .max_gradient_norm = 0.5, .normalize_advantages = true,
                    .normalize_observations = true, .action_clip = 1.0, .initial_log_std = 0.0};
  // Hopper: rl-baselines3-zoo's tuned PPO for Hopper normalises rewards as well as observations
  // (VecNormalize, "normalize: true"). Measured here (hoil-expert, 2M steps, seeds 1-3, final
  // deterministic return over 10 episodes): 1501 / 2496 / 1280 without it, 3804 / 3084 / 3102
  // with it.
  if (task == "Hopper") s.normalize_rewards = true;
  // Swimmer rewards long horizons: rl-baselines3-zoo's tuned PPO for Swimmer uses gamma 0.9999.
  if (task == "Swimmer") s.gamma = 0.9999;
  // Humanoid's actions are gear-scaled torques in [-0.4, 0.4] (its control range).
  if (task == "Humanoid") s.action_clip = 0.4;
  return s;
}

// PPO inside the imitation learners (pi_1, pi_2, hoil-gail): the same, but on the learners' own
// rewards, which the appendix normalises into [0, 1]; they are not rescaled again.
inline rl::PpoSettings learner_ppo_defaults(std::string_view task) {
  rl::PpoSettings s = ppo_defaults(task);
  s.normalize_rewards = false;
  return s;
}

// The expert of a task: PPO on the full observation with 64-64 tanh policy and value networks.
template <typename Task>
using ExpertAgent = rl::Ppo<FullView<mujoco::Environment<Task>>,
                            nn::Mlp<float, nn::Tanh, Task::observation_size, 64, 64, Task::action_size>,
                            nn::Mlp<float, nn::Tanh, Task::observation_size, 64, 64, 1>,
                            rl::GaussianHead<float, Task::action_size>>;

// A trained expert (hoil-expert's DIR/policy), to act with; a file of another task or network is refused.
template <typename Task>
std::unique_ptr<ExpertAgent<Task>> load_expert(const std::filesystem::path& path) {
  auto expert = std::make_unique<ExpertAgent<Task>>(std::vector<FullView<mujoco::Environment<Task>>>(1),
                                                    ppo_defaults(Task::name), 0, 1);
  expert->load_policy(path);
  return expert;
}

}  // namespace hoil::examples
