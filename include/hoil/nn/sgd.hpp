// Stochastic gradient descent with optional (heavy-ball) momentum and a learning-rate schedule:
//   u <- momentum * u + g,  p <- p - rate_t * u.
#pragma once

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

struct SgdSettings {
  double learning_rate = 1e-2;
  double momentum = 0.0;
};

template <typename T, typename Schedule = ConstantRate>
class Sgd {
public:
  using scalar_type = T;

  Sgd(std::size_t parameter_count, SgdSettings settings = {}, Schedule schedule = {})
      : settings_(settings), schedule_(schedule), velocity_(parameter_count, T(0)) {
    if (!(settings.learning_rate > 0) || !(settings.momentum >= 0 && settings.momentum < 1)) {
      throw invalid_argument(hoil::detail::concat("Sgd: need learning_rate > 0 and 0 <= momentum < 1; got ",
                                                  settings.learning_rate, " and ", settings.momentum));
    }
    detail::validate_schedule(schedule_);
  }

  void step(std::span<T> parameters, std::span<const T> gradients) {
    require_size("Sgd::step parameter count", parameters.size(), velocity_.size());
    require_size("Sgd::step gradient count", gradients.size(), velocity_.size());
    const T rate = T(schedule_.rate(settings_.learning_rate, steps_));
    ++steps_;
    const auto n = static_cast<Eigen::Index>(velocity_.size());
    Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>> p(parameters.data(), n), u(velocity_.data(), n);
    const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> g(gradients.data(), n);
    u = T(settings_.momentum) * u + g;
    p -= rate * u;
  }

  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }

  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    writer.add_text(p + "kind", kind());
    writer.add_scalar<std::uint64_t>(p + "steps", steps_);
    writer.add<T>(p + "velocity", velocity_);
  }

  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    reader.expect_text(p + "kind", kind());
    auto steps = reader.scalar<std::uint64_t>(p + "steps");
    auto velocity = reader.finite_values<T>(p + "velocity", velocity_.size());
    steps_ = steps;
    velocity_ = std::move(velocity);
  }

private:
  static std::string kind() { return std::string("Sgd/") + hoil::detail::dtype_name(hoil::detail::dtype_of<T>()); }

  SgdSettings settings_;
  Schedule schedule_;
  std::vector<T> velocity_;
  std::uint64_t steps_ = 0;
};

}  // namespace hoil::nn
