// Rewards into [0, 1] (appendix: "the reward signals of all methods were normalized into [0, 1]").
// The paper does not say how; we use the running minimum and maximum of every reward seen so
// far, r' = (r - min) / (max - min): monotone, so it keeps the order of the rewards within and
// across batches, needs no scale assumption, and is 0.5 while all rewards seen are equal. The
// bounds only widen, so a reward's normalised value can only move towards the middle over time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "hoil/core/error.hpp"

namespace hoil::process {

class RewardNormalizer {
public:
  // Widens the bounds with `rewards`, then rewrites them normalised. Throws on a non-finite reward.
  template <typename T>
  void normalize(std::span<T> rewards) {
    for (const T r : rewards) {
      if (!std::isfinite(static_cast<double>(r))) throw error("RewardNormalizer: a reward is not finite");
      low_ = std::min(low_, static_cast<double>(r));
      high_ = std::max(high_, static_cast<double>(r));
    }
    const double range = high_ - low_;
    for (T& r : rewards) r = static_cast<T>(range > 0 ? (static_cast<double>(r) - low_) / range : 0.5);
  }

  [[nodiscard]] double low() const noexcept { return low_; }
  [[nodiscard]] double high() const noexcept { return high_; }

private:
  double low_ = std::numeric_limits<double>::infinity();
  double high_ = -std::numeric_limits<double>::infinity();
};

}  // namespace hoil::process
