// Rewards into [0, 1] (appendix: "the reward signals of all methods were normalized into [0, 1]").
// The paper does not say how; we use the running minimum and maximum of every reward seen so
// far, r' = (r - min) / (max - min): monotone, so it keeps the order of the rewards within and
// across batches, needs no scale assumption, and is 0.5 while all rewards seen are equal. The
// bounds only widen, so the normalised gap between two rewards can only shrink over time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/parallel/communicator.hpp"

namespace hoil::process {

class RewardNormalizer {
public:
  // Widens the bounds with `rewards` (with every rank's, under data-parallel training: the bounds
  // then stay the same on every rank; collective), then rewrites them normalised. Throws
  // numeric_error on a non-finite reward.
  template <typename T>
  void normalize(std::span<T> rewards, const parallel::Communicator& communicator = {}) {
    for (const T r : rewards) {
      if (!std::isfinite(static_cast<double>(r))) {
        throw numeric_error(hoil::detail::concat("RewardNormalizer: a reward (from the discriminator's logit) is not finite: ", r));
      }
      low_ = std::min(low_, static_cast<double>(r));
      high_ = std::max(high_, static_cast<double>(r));
    }
    if (!communicator.alone()) {
      double bounds[2] = {-low_, high_};
      communicator.max(std::span<double>(bounds));
      low_ = -bounds[0];
      high_ = bounds[1];
    }
    const double range = high_ - low_;
    for (T& r : rewards) r = static_cast<T>(range > 0 ? (static_cast<double>(r) - low_) / range : 0.5);
  }

  [[nodiscard]] double low() const noexcept { return low_; }
  [[nodiscard]] double high() const noexcept { return high_; }

  // For checkpoints. The bounds are infinite until the first reward, and low <= high after.
  void save_state(ArchiveWriter& writer, std::string_view name) const {
    writer.add<double>(name, std::vector<double>{low_, high_});
  }
  void load_state(const ArchiveReader& reader, std::string_view name) {
    const auto bounds = reader.values<double>(name, 2);
    const bool unset = bounds[0] == std::numeric_limits<double>::infinity() && bounds[1] == -bounds[0];
    if (!unset && !(std::isfinite(bounds[0]) && std::isfinite(bounds[1]) && bounds[0] <= bounds[1])) {
      reader.fail_field(name, hoil::detail::concat("is [", bounds[0], ", ", bounds[1], "]; expected finite bounds, low <= high"));
    }
    low_ = bounds[0];
    high_ = bounds[1];
  }

private:
  double low_ = std::numeric_limits<double>::infinity();
  double high_ = -std::numeric_limits<double>::infinity();
};

}  // namespace hoil::process
