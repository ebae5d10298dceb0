// GAMA (generative adversarial MDP alignment, Kim et al. 2020; paper section 5.1): pi_2 acts as
// pi_1(psi(o_L)), with the map psi: O_L -> O_E learnt adversarially and on paired views; it
// interacts with the environment and queries like TPIL.
#pragma once

#include <string_view>

#include "hoil/process/gama_learner.hpp"

namespace hoil::algo {

struct GAMA {
  static constexpr std::string_view name = "gama";
  template <typename Algorithm, typename Env, typename Networks>
  using learner = process::GamaLearner<Env, Networks>;
};

}  // namespace hoil::algo
