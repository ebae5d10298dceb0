// TPIL (third-person imitation learning, Stadie et al. 2017; paper section 5.1): a shared encoder
// feeds a class head, whose output rewards pi_2, and through a gradient-reversal layer a domain
// head; pi_2's samples that the domain head sees through are queried to align the encoder.
#pragma once

#include <string_view>

#include "hoil/process/tpil_learner.hpp"

namespace hoil::algo {

struct TPIL {
  static constexpr std::string_view name = "tpil";
  template <typename Algorithm, typename Env, typename Networks>
  using learner = process::TpilLearner<Env, Networks>;
};

}  // namespace hoil::algo
