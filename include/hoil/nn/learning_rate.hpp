// Learning-rate schedules, the decay policy of Adam and Sgd: rate(base, step) for the step-th
// update (0-based). The paper's appendix uses Adam at 3e-4 "with decay" without saying which;
// LinearDecay to zero over the run is what PPO implementations commonly use. A schedule may have
// validate(), which Adam and Sgd call on construction: no schedule may make a rate negative.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hoil/core/error.hpp"

namespace hoil::nn {

struct ConstantRate {
  static constexpr const char* name = "constant";
  [[nodiscard]] double rate(double base, std::uint64_t) const noexcept { return base; }
};

// From base to base * final_fraction, linearly over total_steps updates, then constant.
struct LinearDecay {
  static constexpr const char* name = "linear";
  std::uint64_t total_steps = 1;
  double final_fraction = 0.0;
  [[nodiscard]] double rate(double base, std::uint64_t step) const noexcept {
    const double progress =
        std::min(1.0, static_cast<double>(step) / static_cast<double>(std::max<std::uint64_t>(1, total_steps)));
    return base * (1.0 - progress * (1.0 - final_fraction));
  }
  void validate() const {
    if (!(final_fraction >= 0 && final_fraction <= 1)) {
      throw invalid_argument(hoil::detail::concat("hoil::nn: LinearDecay's final_fraction ", final_fraction, " is outside [0, 1]"));
    }
  }
};

// base * fraction, with the fraction set by the optimiser's owner (Adam::schedule()) from
// progress the optimiser cannot count: the HOIL discriminators decay with pi_2's environment
// steps, not with their own update count, which the queries make unpredictable.
struct ProgressDecay {
  static constexpr const char* name = "progress";
  double fraction = 1.0;
  [[nodiscard]] double rate(double base, std::uint64_t) const noexcept { return base * fraction; }
  void set_fraction(double f) {  // a refused fraction changes nothing
    require_fraction(f);
    fraction = f;
  }
  void validate() const { require_fraction(fraction); }

private:
  static void require_fraction(double f) {
    if (!(f >= 0 && f <= 1)) {
      throw invalid_argument(hoil::detail::concat("hoil::nn: learning-rate fraction ", f, " is outside [0, 1]"));
    }
  }
};

// base * gamma^step.
struct ExponentialDecay {
  static constexpr const char* name = "exponential";
  double gamma = 1.0;
  [[nodiscard]] double rate(double base, std::uint64_t step) const noexcept {
    return base * std::pow(gamma, static_cast<double>(step));
  }
  void validate() const {
    if (!(gamma > 0 && gamma <= 1)) {
      throw invalid_argument(hoil::detail::concat("hoil::nn: ExponentialDecay's gamma ", gamma, " is outside (0, 1]"));
    }
  }
};

namespace detail {
template <typename Schedule>
void validate_schedule(const Schedule& schedule) {
  if constexpr (requires { schedule.validate(); }) schedule.validate();
}
}  // namespace detail

}  // namespace hoil::nn
