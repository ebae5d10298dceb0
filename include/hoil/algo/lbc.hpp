// LBC (Learning by Cheating, Chen et al. 2019; paper section 5.1): pi_1 on O_E teaches pi_2 on
// O_L DAgger-style on pi_2's own rollouts, with O_E available throughout (no query budget).
#pragma once

#include <string_view>

#include "hoil/process/lbc_learner.hpp"

namespace hoil::algo {

struct LBC {
  static constexpr std::string_view name = "lbc";
  template <typename Algorithm, typename Env, typename Networks>
  using learner = process::LbcLearner<Env, Networks>;
};

}  // namespace hoil::algo
