// IW (GAIL with importance weighting, Fang et al. 2020; paper section 5.1): D2's positives, the
// initial data, weighted by alpha = exp(z1) from the pretrained D1 (eq. 9). IW-Rand adds random
// queries as GAIL-Rand does, the adopted samples weighted by their own D1 logit.
#pragma once

#include <string_view>

#include "hoil/process/adversarial_learner.hpp"

namespace hoil::algo {

struct IW : process::Adversarial<process::ImportanceWeighting, process::NoRejection, process::NeverQuery, process::NoLabels> {
  static constexpr std::string_view name = "iw";
};

struct IW_Rand : process::Adversarial<process::ImportanceWeighting, process::NoRejection, process::RandomQuery,
                                      process::ExpertLikePositives> {
  static constexpr std::string_view name = "iw-rand";
};

}  // namespace hoil::algo
