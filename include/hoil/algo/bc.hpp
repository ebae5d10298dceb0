// BC (behavioural cloning, Bain & Sammut 1996; paper section 5.1): pi_2 learns pi_1's actions on
// the initial data's O_L view by supervised learning, without the environment or queries.
#pragma once

#include <string_view>

#include "hoil/process/behaviour_cloning_learner.hpp"

namespace hoil::algo {

struct BC {
  static constexpr std::string_view name = "bc";
  template <typename Algorithm, typename Env, typename Networks>
  using learner = process::BehaviourCloningLearner<Env, Networks>;
};

}  // namespace hoil::algo
