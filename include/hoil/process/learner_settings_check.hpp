// The checks of LearnerSettings that every HOIL learner with a discriminator makes before it
// trains (IWRE and its contenders, TPIL, GAMA): a bad value is refused with its name.
#pragma once

#include <cmath>

#include "hoil/core/error.hpp"
#include "hoil/process/learner_settings.hpp"

namespace hoil::process {

[[nodiscard]] inline LearnerSettings checked_learner_settings(const LearnerSettings& s) {
  const auto& d = s.discriminator;
  if (d.minibatch_size == 0 || d.discriminator_every == 0 || !(d.learning_rate > 0)) {
    throw invalid_argument("HOIL learner: discriminator minibatch_size, discriminator_every and learning_rate must be positive");
  }
  if (s.query_buffer == 0 || s.query_epochs == 0) {
    throw invalid_argument("HOIL learner: query_buffer and query_epochs must be positive");
  }
  if (!(s.query_threshold > 0 && s.query_threshold < 1)) {
    throw invalid_argument(hoil::detail::concat("HOIL learner: query_threshold ", s.query_threshold, " is outside (0, 1)"));
  }
  if (!(s.weight_bound > 0) || !std::isfinite(s.weight_bound)) {
    throw invalid_argument(hoil::detail::concat("HOIL learner: weight_bound ", s.weight_bound, " must be positive and finite"));
  }
  return s;
}

// The pretraining on the demonstrations against the initial data (expert_side_draws): D1 and g1
// take its minibatches and learning rate (`with_rate`), TPIL's encoder its minibatches only.
inline void check_expert_pretraining(const LearnerSettings& s, bool with_rate) {
  if (s.expert_pretraining.minibatch_size == 0 || (with_rate && !(s.expert_pretraining.learning_rate > 0))) {
    throw invalid_argument(with_rate ? "HOIL learner: expert_pretraining minibatch_size and learning_rate must be "
                                       "positive (D1 and g1 on the demonstrations against the initial data)"
                                     : "HOIL learner: expert_pretraining minibatch_size must be positive (TPIL's "
                                       "encoder on the demonstrations against the initial data)");
  }
}

// The learners whose own models (TPIL's encoder, GAMA's psi, LBC's and BC's supervised steps) do
// not yet exchange anything across ranks refuse a group of several: each rank would train a
// different model. Run them one process per cell.
inline void require_single_process(const rl::PpoSettings& ppo, const char* learner) {
  if (!ppo.communicator.alone()) {
    throw invalid_argument(hoil::detail::concat(
        learner, ": data-parallel training over ", ppo.communicator.size(),
        " ranks is not supported for this algorithm (only PPO, PPO_TrueReward and the adversarial family: IWRE, GAIL, "
        "IW, GAIL-Rand, IW-Rand); run it in one process"));
  }
}

}  // namespace hoil::process
