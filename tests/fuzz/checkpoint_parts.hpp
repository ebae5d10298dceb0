// The parts whose checkpoints hoil_fuzz_checkpoint loads, made the same way by the fuzz target
// and by the seed writer (seeds.cpp): a small PPO agent on MuJoCo Hopper (Gaussian head), one
// on an arcade game's RAM (categorical head), and the adversarial learner's own pieces (a
// classifier, the reward bounds, the coexistence channel's counts).
#pragma once

#include <cstdint>
#include <vector>

#include "hoil/core/single_view.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/env/arcade.hpp"
#include "hoil/env/mujoco.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/process/classifier.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/query_budget.hpp"
#include "hoil/process/reward_normalizer.hpp"
#include "hoil/rl/ppo.hpp"

namespace hoil::fuzz {

using HopperEnv = FullView<mujoco::Environment<mujoco::HopperTask>>;
using HopperAgent = rl::Ppo<HopperEnv, nn::Mlp<float, nn::Tanh, 11, 4, 3>, nn::Mlp<float, nn::Tanh, 11, 4, 1>,
                            rl::GaussianHead<float, 3>>;
using BricksEnv = LearnerView<arcade::Environment<arcade::BuiltinConsole<arcade::Bricks>>>;
using BricksAgent = rl::Ppo<BricksEnv, nn::Mlp<float, nn::Tanh, 128, 4, 3>, nn::Mlp<float, nn::Tanh, 128, 4, 1>,
                            rl::CategoricalHead<float, 3>>;
using Discriminator = process::Classifier<nn::Mlp<float, nn::Tanh, 3, 4, 1>>;
using Channel = process::CoexistenceChannel<Box<2>>;

inline const rl::PpoSettings& checkpoint_ppo_settings() {
  static const rl::PpoSettings settings{.rollout_steps = 8, .minibatch_size = 8, .epochs = 1};
  return settings;
}
inline HopperAgent hopper_agent() { return HopperAgent(std::vector<HopperEnv>(1), checkpoint_ppo_settings(), 1, 1000); }
inline BricksAgent bricks_agent() { return BricksAgent(std::vector<BricksEnv>(1), checkpoint_ppo_settings(), 2, 1000); }
inline Discriminator discriminator() {
  Matrix<float> reference(3, 5);
  for (Eigen::Index i = 0; i < reference.size(); ++i) reference.data()[i] = float(i % 7) - 3.0F;
  return Discriminator(3, 1e-3, reference);
}
inline Channel channel() { return Channel(process::QueryBudget::ratio(0.5)); }

}  // namespace hoil::fuzz
