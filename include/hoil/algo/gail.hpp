// GAIL (Ho & Ermon 2016) on O_L against the initial data, and GAIL-Rand: the same with random
// queries whose O_E view D1 calls expert-like (> 0.5) joining D2's positives (paper appendix,
// query efficiency).
#pragma once

#include <string_view>

#include "hoil/process/adversarial_learner.hpp"

namespace hoil::algo {

struct GAIL : process::Adversarial<process::NoWeighting, process::NoRejection, process::NeverQuery, process::NoLabels> {
  static constexpr std::string_view name = "gail";
};

struct GAIL_Rand
    : process::Adversarial<process::NoWeighting, process::NoRejection, process::RandomQuery, process::ExpertLikePositives> {
  static constexpr std::string_view name = "gail-rand";
};

}  // namespace hoil::algo
