// IWRE (the paper's algorithm): importance weighting of the initial data by D1 (eq. 9), D2 and g2
// trained together with rejection (eq. 17), and queries of the samples D2 and g2 take for latent
// demonstrations (algorithm 2, line 6), whose H/O/N labels from D1 and g1 train D2 and g2.
#pragma once

#include <string_view>

#include "hoil/process/adversarial_learner.hpp"

namespace hoil::algo {

struct IWRE : process::Adversarial<process::ImportanceWeighting, process::SelectiveRejection, process::RejectionQuery,
                                   process::RegionLabels> {
  static constexpr std::string_view name = "iwre";
};

}  // namespace hoil::algo
