// PPO_TrueReward (PPO-RAM in the paper, section 5.1): reinforcement learning by PPO on O_L with
// the environment's own reward, which no imitation learner is given.
#pragma once

#include <string_view>

#include "hoil/process/true_reward_learner.hpp"

namespace hoil::algo {

struct PPO_TrueReward {
  static constexpr std::string_view name = "ppo";
  template <typename Algorithm, typename Env, typename Networks>
  using learner = process::TrueRewardLearner<Env, Networks>;
};

}  // namespace hoil::algo
