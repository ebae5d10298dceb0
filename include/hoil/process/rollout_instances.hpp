// The instances x = (view; action) a HOIL learner makes of pi_2's rollout: on O_L for its
// discriminator and for the rewards r = softplus(z) it gives PPO, and on O_E for the samples it
// queries through the coexistence channel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/expert_view_store.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/reward_normalizer.hpp"
#include "hoil/rl/ppo.hpp"

namespace hoil::process {

// The bound executed actions are clipped to: PPO's action clip for continuous actions (Gaussian
// samples are clipped when stepping), none for discrete ones, whose row holds the index.
template <typename Head>
[[nodiscard]] double executed_action_clip(const rl::PpoSettings& settings) noexcept {
  return Head::continuous ? settings.action_clip : std::numeric_limits<double>::infinity();
}

// (O_L; executed action), one column per sample in the rollout's order; the actions clipped to
// [-clip, clip] as the environment received them (executed_action_clip).
template <typename Rollout, typename T>
void rollout_instances(const Rollout& rollout, double action_clip, Matrix<T>& instances) {
  const Eigen::Index features = rollout.observations.rows(), action_rows = rollout.actions.rows();
  instances.resize(features + action_rows, rollout.observations.cols());
  instances.topRows(features) = rollout.observations.template cast<T>();
  const T clip = T(action_clip);
  instances.bottomRows(action_rows) = rollout.actions.array().max(-clip).min(clip).matrix();
}

// r = softplus(z) = -log(1 - sigmoid(z)) of a discriminator's logits (1 x B; DESIGN.md), then
// normalised into [0, 1] by `normalizer` (appendix).
template <typename T>
void softplus_rewards(const Matrix<T>& logits, std::span<T> rewards, RewardNormalizer& normalizer,
                      const parallel::Communicator& communicator = {}) {
  require_size("HOIL learner: rewards for the discriminator's logits", rewards.size(), std::size_t(logits.cols()));
  for (Eigen::Index i = 0; i < logits.cols(); ++i) {
    const T zi = logits(0, i);  // softplus(z), stably
    rewards[std::size_t(i)] = zi > 0 ? zi + std::log1p(std::exp(-zi)) : std::log1p(std::exp(zi));
  }
  normalizer.normalize(rewards, communicator);
}

// Queries the O_E views of the samples `chosen` (indices into the rollout last handed over) in
// order while the budget lasts. The answered samples' instances (O_E view; the sample's column
// of `actions`) become the columns of `instances`; returns how many were answered.
template <typename Env, typename T>
std::size_t query_instances(CoexistingRollouts<Env>& rollouts, std::span<const std::size_t> chosen,
                            const MatrixRef<T>& actions, Matrix<T>& instances) {
  constexpr auto expert_size = Eigen::Index(Env::expert_space::flat_size());
  std::vector<ExpertViewHandle> handles;
  handles.reserve(chosen.size());
  for (const std::size_t i : chosen) handles.push_back(rollouts.handles()[i]);
  std::vector<typename Env::expert_space::value_type> answers;
  const std::size_t answered = rollouts.channel().query(handles, answers);
  instances.resize(expert_size + actions.rows(), Eigen::Index(answered));
  for (std::size_t k = 0; k < answered; ++k) {
    std::ranges::copy(answers[k], instances.col(Eigen::Index(k)).data());
    // The environment's O_E view is checked here, where it reaches the learner (its O_L view is
    // checked where PPO collects it): a NaN would become a label of D2 and g2.
    const auto view = instances.col(Eigen::Index(k)).head(expert_size);
    if (!view.allFinite()) [[unlikely]] {
      const Eigen::Index bad = first_non_finite(view);
      throw numeric_error(hoil::detail::concat("the environment gave a non-finite expert view (O_E) for queried sample ",
                                               chosen[k], " of the rollout (entry ", bad, " is ", view(bad), ")"));
    }
    instances.col(Eigen::Index(k)).tail(actions.rows()) = actions.col(Eigen::Index(chosen[k]));
  }
  return answered;
}

}  // namespace hoil::process
