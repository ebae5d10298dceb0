// How many O_E observations the learner may query: a fixed number, or a ratio of the samples
// pi_2 has collected so far (the paper's budget ratios, appendix budget figure).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "hoil/core/error.hpp"

namespace hoil::process {

class QueryBudget {
public:
  // At most `queries` over the whole run.
  [[nodiscard]] static QueryBudget absolute(std::uint64_t queries) noexcept { return QueryBudget(queries, 0.0); }

  // At any time, at most floor(fraction * samples collected by pi_2); fraction in (0, 1].
  [[nodiscard]] static QueryBudget ratio(double fraction) {
    if (!(fraction > 0.0 && fraction <= 1.0)) {
      throw invalid_argument(hoil::detail::concat("query budget ratio ", fraction,
                                                  " is outside (0, 1]: it is a fraction of pi_2's samples"));
    }
    return QueryBudget(0, fraction);
  }

  // No queries at all (the baselines that never look at O_E while training).
  [[nodiscard]] static QueryBudget none() noexcept { return QueryBudget(0, 0.0); }

  [[nodiscard]] std::uint64_t allowed(std::uint64_t learner_samples) const noexcept {
    if (fraction_ == 0.0) return count_;
    return static_cast<std::uint64_t>(std::floor(fraction_ * static_cast<double>(learner_samples)));
  }

  [[nodiscard]] bool is_ratio() const noexcept { return fraction_ != 0.0; }
  [[nodiscard]] double fraction() const noexcept { return fraction_; }

  [[nodiscard]] std::string describe() const {
    return is_ratio() ? hoil::detail::concat("ratio ", fraction_, " of pi_2's samples")
                      : hoil::detail::concat(count_, " queries");
  }

private:
  QueryBudget(std::uint64_t count, double fraction) noexcept : count_(count), fraction_(fraction) {}

  std::uint64_t count_;
  double fraction_;
};

}  // namespace hoil::process
