// Adam (Kingma & Ba 2015, algorithm 1) with a learning-rate schedule as a policy:
//   m <- b1 m + (1 - b1) g,  v <- b2 v + (1 - b2) g^2,
//   p <- p - rate_t * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/nn/learning_rate.hpp"

namespace hoil::nn {

struct AdamSettings {
  double learning_rate = 3e-4;  // paper appendix
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <typename T, typename Schedule = ConstantRate>
class Adam {
public:
  using scalar_type = T;

  Adam(std::size_t parameter_count, AdamSettings settings = {}, Schedule schedule = {})
      : settings_(settings), schedule_(schedule), m_(parameter_count, T(0)), v_(parameter_count, T(0)) {
    if (!(settings.learning_rate > 0) || !(settings.beta1 >= 0 && settings.beta1 < 1) ||
        !(settings.beta2 >= 0 && settings.beta2 < 1) || !(settings.epsilon > 0)) {
      throw invalid_argument(hoil::detail::concat(
          "Adam: need learning_rate > 0, 0 <= beta1, beta2 < 1 and epsilon > 0; got learning_rate ",
          settings.learning_rate, ", beta1 ", settings.beta1, ", beta2 ", settings.beta2, ", epsilon ",
          settings.epsilon));
    }
    detail::validate_schedule(schedule_);
  }

  void step(std::span<T> parameters, std::span<const T> gradients) {
    require_size("Adam::step parameter count", parameters.size(), m_.size());
    require_size("Adam::step gradient count", gradients.size(), m_.size());
    const double rate = schedule_.rate(settings_.learning_rate, steps_);
    ++steps_;
    const double t = static_cast<double>(steps_);
    const T b1 = T(settings_.beta1), b2 = T(settings_.beta2);
    // Bias corrections folded into the step size and epsilon (the paper's "efficient version").
    const T step_size = T(rate * std::sqrt(1 - std::pow(settings_.beta2, t)) / (1 - std::pow(settings_.beta1, t)));
    const T epsilon_hat = T(settings_.epsilon * std::sqrt(1 - std::pow(settings_.beta2, t)));
    const auto n = static_cast<Eigen::Index>(m_.size());
    Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>> p(parameters.data(), n), m(m_.data(), n), v(v_.data(), n);
    const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> g(gradients.data(), n);
    m = b1 * m + (1 - b1) * g;
    v = b2 * v + (1 - b2) * g.square();
    p -= step_size * m / (v.sqrt() + epsilon_hat);
  }

  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  [[nodiscard]] double current_learning_rate() const noexcept {
    return schedule_.rate(settings_.learning_rate, steps_);
  }
  [[nodiscard]] const AdamSettings& settings() const noexcept { return settings_; }
  // The schedule, for one whose state its owner sets (ProgressDecay).
  [[nodiscard]] Schedule& schedule() noexcept { return schedule_; }

  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    writer.add_text(p + "kind", kind());
    writer.add_scalar<std::uint64_t>(p + "steps", steps_);
    writer.add<T>(p + "m", m_);
    writer.add<T>(p + "v", v_);
  }

  // All fields are checked before any is used: on a bad file the optimizer is unchanged.
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    reader.expect_text(p + "kind", kind());
    auto steps = reader.scalar<std::uint64_t>(p + "steps");
    auto m = reader.finite_values<T>(p + "m", m_.size());
    auto v = reader.finite_values<T>(p + "v", v_.size());
    // v averages squared gradients; a negative one would make the next step's sqrt(v) NaN.
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0) reader.fail_field(p + "v", hoil::detail::concat("[", i, "] is ", v[i], "; expected >= 0"));
    }
    steps_ = steps;
    m_ = std::move(m);
    v_ = std::move(v);
  }

private:
  static std::string kind() { return std::string("Adam/") + hoil::detail::dtype_name(hoil::detail::dtype_of<T>()); }

  AdamSettings settings_;
  Schedule schedule_;
  std::vector<T> m_;
  std::vector<T> v_;
  std::uint64_t steps_ = 0;
};

}  // namespace hoil::nn
