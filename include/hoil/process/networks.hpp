// The networks a HOIL learner uses, as one policy type: pi_2's policy and value networks and
// action head (on O_L), D2/g2 (on O_L instances) and D1/g1 (on O_E instances). The defaults are
// the baselines' MuJoCo networks (paper appendix: "network architectures of the policy part the
// same as Dhariwal et al.": 64-64 tanh) and the 100-100 tanh discriminator of the baselines' GAIL.
// TPIL's encoder and heads and GAMA's map and discriminator follow the same sizes.
#pragma once

#include <cstddef>
#include <ratio>
#include <type_traits>

#include "hoil/core/environment.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/nn/activation.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/gradient_reversal.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/sequential.hpp"
#include "hoil/rl/policy_head.hpp"

namespace hoil::process {

// TPIL's shared trunk and heads (tpil_model.hpp) on the 100 features of each task's input layers
// (DefaultNetworks below, AtariNetworks): a 100 tanh trunk, so that an input layer and the trunk
// are the discriminators' 100-100 tanh; a linear class head; the domain head behind the gradient
// reversal (factor 0.2, DESIGN.md) with a 100 tanh layer.
struct TpilTrunkAndHeads {
  using tpil_trunk = nn::Sequential<nn::RealInput, nn::Dense<float, 100, 100, nn::Tanh>>;
  using tpil_class_head = nn::Mlp<float, nn::Tanh, 100, 1>;
  using tpil_domain_head = nn::Sequential<nn::RealInput, nn::GradientReversal<float, 100, std::ratio<1, 5>>,
                                          nn::Dense<float, 100, 100, nn::Tanh>, nn::Dense<float, 100, 1>>;
};

namespace detail {
template <typename Space>
concept continuous_space = requires { typename Space::element_type; } && std::is_floating_point_v<typename Space::element_type>;
}  // namespace detail

template <typename Env>
struct DefaultNetworks : TpilTrunkAndHeads {
  static_assert(detail::continuous_space<typename Env::action_space>,
                "hoil::process::DefaultNetworks: continuous actions only; give a Networks type for others");
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t action_size = Env::action_space::flat_size();

  using policy = nn::Mlp<float, nn::Tanh, learner_size, 64, 64, action_size>;
  using value = nn::Mlp<float, nn::Tanh, learner_size, 64, 64, 1>;
  using head = rl::GaussianHead<float, action_size>;
  using learner_discriminator = nn::Mlp<float, nn::Tanh, learner_size + action_size, 100, 100, 1>;  // D2, g2
  using expert_discriminator = nn::Mlp<float, nn::Tanh, expert_size + action_size, 100, 100, 1>;    // D1, g1

  // TPIL (tpil_model.hpp): one input layer per view into the shared trunk (TpilTrunkAndHeads).
  using tpil_expert_input = nn::Sequential<nn::RealInput, nn::Dense<float, expert_size + action_size, 100, nn::Tanh>>;
  using tpil_learner_input = nn::Sequential<nn::RealInput, nn::Dense<float, learner_size + action_size, 100, nn::Tanh>>;
  // GAMA (gama_model.hpp): psi, O_L -> O_E, 64-64 tanh as the policy part; D on O_E observations.
  using gama_map = nn::Mlp<float, nn::Tanh, learner_size, 64, 64, expert_size>;
  using gama_discriminator = nn::Mlp<float, nn::Tanh, expert_size, 100, 100, 1>;
};

}  // namespace hoil::process
