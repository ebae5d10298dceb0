// The networks of a HOIL learner on the Atari setting (paper section 5.1: O_E the 84 x 84 x 4
// screen, O_L the 128-byte RAM, discrete actions), as one policy type like DefaultNetworks:
// - pi_2's policy and value networks: the baselines' MLP policy part (64-64 tanh; appendix),
//   on the RAM bytes as floating point (PPO standardises them), with a categorical head;
// - D2, g2 on (RAM; action index): the 100-100 tanh discriminator of the MuJoCo learners, the
//   action one-hot coded (nn::OneHotLastRow);
// - D1, g1 on (screen; action index): the Nature CNN (Mnih et al. 2015), the action carried past
//   the convolutions (nn::Beside) and one-hot coded for the first dense layer;
// - TPIL's encoder: E_E the same convolutions on (screen; action) into a 100 tanh layer, E_L a
//   100 tanh layer on (RAM; action), then the trunk and heads of the MuJoCo tasks (networks.hpp);
// - pi_1 on the screen, LBC's teacher (cloned_policy.hpp): the Nature CNN with a categorical head.
// The instances keep the action as its index, one row, as everywhere in the process; the codes
// exist only inside the networks (a Classifier and TPIL leave the index row unstandardised).
// GAMA would need a map from the RAM to screens; the paper omits it on Atari, and so does this.
#pragma once

#include <cstddef>
#include <type_traits>

#include "hoil/core/spaces/pixels.hpp"
#include "hoil/nn/activation.hpp"
#include "hoil/nn/beside.hpp"
#include "hoil/nn/conv2d.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/sequential.hpp"
#include "hoil/process/networks.hpp"
#include "hoil/rl/policy_head.hpp"

namespace hoil::process {

template <typename Env>
struct AtariNetworks : TpilTrunkAndHeads {
  static_assert(std::is_same_v<typename Env::expert_space, Pixels<84, 84, 4>>,
                "hoil::process::AtariNetworks: O_E must be the 84 x 84 x 4 frame stack");
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t actions = Env::action_space::size;

  using policy = nn::Mlp<float, nn::Tanh, learner_size, 64, 64, actions>;
  using value = nn::Mlp<float, nn::Tanh, learner_size, 64, 64, 1>;
  using head = rl::CategoricalHead<float, actions>;
  using learner_discriminator = nn::Sequential<nn::RealInput,  // D2, g2
                                               nn::OneHotLastRow<float, learner_size, actions>,
                                               nn::Dense<float, learner_size + actions, 100, nn::Tanh>,
                                               nn::Dense<float, 100, 100, nn::Tanh>,
                                               nn::Dense<float, 100, 1, nn::Identity>>;
  // The Nature CNN's convolutions, 84 x 84 x 4 -> 7 x 7 x 64.
  using nature_conv1 = nn::Conv2d<float, 84, 84, 4, 32, 8, 4, nn::Relu>;
  using nature_conv2 = nn::Conv2d<float, 20, 20, 32, 64, 4, 2, nn::Relu>;
  using nature_conv3 = nn::Conv2d<float, 9, 9, 64, 64, 3, 1, nn::Relu>;
  static constexpr std::size_t conv_features = 7 * 7 * 64;
  using expert_discriminator = nn::Sequential<nn::RealInput,  // D1, g1
                                              nn::Beside<nature_conv1, 1>, nn::Beside<nature_conv2, 1>,
                                              nn::Beside<nature_conv3, 1>,
                                              nn::OneHotLastRow<float, conv_features, actions>,
                                              nn::Dense<float, conv_features + actions, 512, nn::Relu>,
                                              nn::Dense<float, 512, 1, nn::Identity>>;

  using tpil_expert_input = nn::Sequential<nn::RealInput, nn::Beside<nature_conv1, 1>, nn::Beside<nature_conv2, 1>,
                                           nn::Beside<nature_conv3, 1>, nn::OneHotLastRow<float, conv_features, actions>,
                                           nn::Dense<float, conv_features + actions, 100, nn::Tanh>>;
  using tpil_learner_input = nn::Sequential<nn::RealInput, nn::OneHotLastRow<float, learner_size, actions>,
                                            nn::Dense<float, learner_size + actions, 100, nn::Tanh>>;

  using auxiliary_policy = nn::Sequential<nn::RealInput, nature_conv1, nature_conv2, nature_conv3,
                                          nn::Dense<float, conv_features, 512, nn::Relu>, nn::Dense<float, 512, actions, nn::Identity>>;
  using auxiliary_head = rl::CategoricalHead<float, actions>;
};

}  // namespace hoil::process
