// PPO on a game's RAM (O_L) with the game's own reward: the paper's PPO-RAM contender, as
// hoil-atari's --algo ppo runs it (on a ROM, also how its expert is trained; tasks.hpp). The networks are the baselines' MLP policy part
// (64-64 tanh; paper appendix), fed the 128 RAM bytes as floating point and standardised by
// PPO's running normaliser: bytes scaled to [0, 1] alone left a ball's or a paddle's position a
// few thousandths apart and PPO and behaviour cloning learned next to nothing from them.
// The PPO settings are the PPO paper's Atari ones (Schulman et al. 2017, table 5: 8 actors x 128
// steps, 4 epochs of minibatch 256, Adam 2.5e-4 decayed, clip 0.1, entropy 0.01), with rewards
// scaled by the running std of the return instead of clipped to their sign.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include <hoil/core/single_view.hpp>
#include <hoil/env/arcade.hpp>
#include <hoil/nn/mlp.hpp>
#include <hoil/rl/ppo.hpp>

namespace hoil::examples {

template <typename Task>
using RamPpo = rl::Ppo<LearnerView<typename Task::Env>,
                       nn::Mlp<float, nn::Tanh, arcade::ram_size, 64, 64, Task::action_count>,
                       nn::Mlp<float, nn::Tanh, arcade::ram_size, 64, 64, 1>,
                       rl::CategoricalHead<float, Task::action_count>>;

inline constexpr std::size_t atari_copies = 8;

inline rl::PpoSettings atari_ppo_defaults() {
  rl::PpoSettings s{.rollout_steps = 128, .minibatch_size = 256, .epochs = 4, .gamma = 0.99, .gae_lambda = 0.95,
                    .clip = 0.1, .value_coefficient = 0.5, .entropy_coefficient = 0.01, .learning_rate = 2.5e-4,
                    .decay_learning_rate = true, .max_gradient_norm = 0.5, .normalize_advantages = true,
                    .normalize_observations = true};
  s.normalize_rewards = true;
  return s;
}

// A RAM policy that only acts (and learns by supervision, as hoil-dagger's student): one copy of
// the game, no PPO rollout; its networks are initialised from `seed`.
template <typename Task>
std::unique_ptr<RamPpo<Task>> ram_policy(const Task& task, std::uint64_t seed) {
  rl::PpoSettings settings = atari_ppo_defaults();
  settings.rollout_steps = 1;
  settings.minibatch_size = 1;
  using View = LearnerView<typename Task::Env>;
  return std::make_unique<RamPpo<Task>>(std::vector<View>(1, View(task.environment())), settings, seed, 1);
}

// A RAM policy read from a policy file (DIR/policy or DIR/policy_final of a ppo or HOIL run: pi_2
// is a RamPpo's policy), to act with; a file of another game or architecture is refused.
template <typename Task>
std::unique_ptr<RamPpo<Task>> load_ram_policy(const Task& task, const std::filesystem::path& path) {
  auto policy = ram_policy(task, 0);
  policy->load_policy(path);
  return policy;
}

}  // namespace hoil::examples
