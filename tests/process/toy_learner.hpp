// The learners' side of the two-view toy task (two_view_reach.hpp), shared by the learner tests:
// small networks for every algorithm, the settings they train with, and the runs' sizes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <ratio>
#include <vector>

#include "hoil/nn/activation.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/gradient_reversal.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/sequential.hpp"
#include "hoil/process/learner.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/rl/policy_head.hpp"
#include "process/two_view_reach.hpp"

namespace hoil::test {

// TPIL's networks (tpil_model.hpp) for (view; action) instances of ExpertInstance and
// LearnerInstance rows: a tanh input layer of Hidden units per view, a tanh trunk to Features, a
// linear class head, and the domain head behind a 0.2 gradient reversal with DomainHidden tanh units.
template <typename T, std::size_t ExpertInstance, std::size_t LearnerInstance, std::size_t Hidden, std::size_t Features,
          std::size_t DomainHidden>
struct TpilNetworks {
  using tpil_expert_input = nn::Sequential<nn::RealInput, nn::Dense<T, ExpertInstance, Hidden, nn::Tanh>>;
  using tpil_learner_input = nn::Sequential<nn::RealInput, nn::Dense<T, LearnerInstance, Hidden, nn::Tanh>>;
  using tpil_trunk = nn::Sequential<nn::RealInput, nn::Dense<T, Hidden, Features, nn::Tanh>>;
  using tpil_class_head = nn::Mlp<T, nn::Tanh, Features, 1>;
  using tpil_domain_head = nn::Sequential<nn::RealInput, nn::GradientReversal<T, Features, std::ratio<1, 5>>,
                                          nn::Dense<T, Features, DomainHidden, nn::Tanh>, nn::Dense<T, DomainHidden, 1>>;
};

// Every algorithm's networks on the toy task (O_E and O_L of 2 features, 1 action), 32 tanh units wide.
struct ToyNetworks : TpilNetworks<float, 3, 3, 32, 32, 32> {
  using policy = nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>;
  using value = nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>;
  using head = rl::GaussianHead<float, 1>;
  using learner_discriminator = nn::Mlp<float, nn::Tanh, 3, 32, 32, 1>;
  using expert_discriminator = nn::Mlp<float, nn::Tanh, 3, 32, 32, 1>;
  using gama_map = nn::Mlp<float, nn::Tanh, 2, 32, 32, 2>;
  using gama_discriminator = nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>;
};

template <typename Algorithm>
using ToyLearner = Learner<Algorithm, TwoViewReach, ToyNetworks>;

// The runs' environment copies, PPO's rollout steps per copy, and so the env steps an iteration takes.
inline constexpr std::size_t toy_copies = 4, toy_rollout_steps = 128;
inline constexpr std::uint64_t toy_iteration_steps = toy_copies * toy_rollout_steps;

// The settings the learner tests train with: short rollouts, fast learning rates, a budget of a
// fifth of the samples, and short pretraining of D1/g1 and pi_2.
inline process::LearnerSettings toy_settings() {
  process::LearnerSettings s;
  s.ppo = {.rollout_steps = toy_rollout_steps, .minibatch_size = 64, .epochs = 4, .gamma = 0.95, .learning_rate = 3e-3,
           .initial_log_std = -0.5};
  s.discriminator = {.learning_rate = 3e-3, .minibatch_size = 64, .discriminator_every = 1};
  s.budget = process::QueryBudget::ratio(0.2);
  s.query_buffer = 500;
  s.expert_pretraining = {.epochs = 30, .minibatch_size = 64, .learning_rate = 3e-3};
  s.policy_pretraining = {.epochs = 20, .minibatch_size = 64, .learning_rate = 1e-3};
  return s;
}

[[nodiscard]] inline double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

}  // namespace hoil::test
