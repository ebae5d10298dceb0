// DiagonalGaussian<T, A>: the policy head for continuous actions. The network gives the mean
// (A x B); the log standard deviations are A state-independent parameters of the head, as in
// PPO's usual parameterisation. log pi(a|s) = sum_j [ -(a_j - mu_j)^2 / (2 sigma_j^2)
// - log sigma_j - log(2 pi) / 2 ], entropy = sum_j [ log sigma_j + log(2 pi e) / 2 ].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::nn {

template <typename T, std::size_t A>
class DiagonalGaussian {
public:
  static_assert(A > 0, "hoil::nn::DiagonalGaussian: at least one action dimension");
  using scalar_type = T;
  static constexpr std::size_t action_size = A;
  static constexpr std::size_t parameter_count = A;

  explicit DiagonalGaussian(double initial_log_std = 0.0)
      : log_std_(A, T(initial_log_std)), gradients_(A, T(0)) {}

  static std::string signature() { return hoil::detail::concat("DiagonalGaussian(", A, ")"); }

  // actions = mean + sigma * standard normal noise
  void sample(const MatrixRef<T>& mean, Rng& rng, Matrix<T>& actions) const {
    check_mean(mean, "sample");
    actions.resize(A, mean.cols());
    for (Eigen::Index b = 0; b < mean.cols(); ++b) {
      for (std::size_t j = 0; j < A; ++j) {
        actions(Eigen::Index(j), b) = mean(Eigen::Index(j), b) + std::exp(log_std_[j]) * T(rng.normal());
      }
    }
  }

  // out (1 x B) = log pi(actions | mean)
  void log_prob(const MatrixRef<T>& mean, const MatrixRef<T>& actions, Matrix<T>& out) const {
    check_pair(mean, actions, "log_prob");
    const Eigen::Array<T, Eigen::Index(A), 1> sigma = log_std().array().exp();  // fixed size: no allocation
    const T constant = log_std().sum() + T(A) * T(0.5 * std::log(2 * std::numbers::pi));
    out = (-T(0.5) * ((actions - mean).array().colwise() / sigma).square().colwise().sum()) - constant;
  }

  // The entropy of each sample's action distribution (the same for all: sigma is state-free).
  [[nodiscard]] T entropy() const {
    return log_std().sum() + T(A) * T(0.5 * std::log(2 * std::numbers::pi * std::numbers::e));
  }

  // Backward of L = sum_b dlogp_b * log pi(a_b | mu_b): writes dL/dmean (A x B) and adds dL/dlog_std.
  void backward_log_prob(const MatrixRef<T>& mean, const MatrixRef<T>& actions,
                         const MatrixRef<T>& dlogp, Matrix<T>& dmean) {
    check_pair(mean, actions, "backward_log_prob");
    if (dlogp.rows() != 1 || dlogp.cols() != mean.cols()) {
      throw invalid_argument(hoil::detail::concat("DiagonalGaussian::backward_log_prob: dlogp is ", dlogp.rows(),
                                                  " x ", dlogp.cols(), ", expected 1 x ", mean.cols()));
    }
    const Eigen::Array<T, Eigen::Index(A), 1> inverse_variance = (-2 * log_std().array()).exp();
    // d log pi / d mu_j = (a_j - mu_j) / sigma_j^2 ; d log pi / d log sigma_j = (a_j - mu_j)^2 / sigma_j^2 - 1
    dmean = ((actions - mean).array().colwise() * inverse_variance).rowwise() * dlogp.array().row(0);
    const auto standardized_sq = ((actions - mean).array().square().colwise() * inverse_variance) - 1;
    gradient_map() += (standardized_sq.rowwise() * dlogp.array().row(0)).rowwise().sum().matrix();
  }

  // Backward of L = coefficient * entropy(): d entropy / d log_sigma_j = 1.
  void backward_entropy(T coefficient) { gradient_map().array() += coefficient; }

  [[nodiscard]] std::span<T> parameters() noexcept { return log_std_; }
  [[nodiscard]] std::span<const T> parameters() const noexcept { return log_std_; }
  [[nodiscard]] std::span<T> gradients() noexcept { return gradients_; }
  [[nodiscard]] std::span<const T> gradients() const noexcept { return gradients_; }
  void zero_gradients() noexcept { std::fill(gradients_.begin(), gradients_.end(), T(0)); }

private:
  using Vector = Eigen::Vector<T, Eigen::Dynamic>;
  [[nodiscard]] Eigen::Map<const Vector> log_std() const { return {log_std_.data(), Eigen::Index(A)}; }
  Eigen::Map<Vector> gradient_map() { return {gradients_.data(), Eigen::Index(A)}; }

  static void check_mean(const MatrixRef<T>& mean, const char* where) {
    if (static_cast<std::size_t>(mean.rows()) != A) {
      throw invalid_argument(hoil::detail::concat("DiagonalGaussian::", where, ": mean has ", mean.rows(),
                                                  " rows, expected ", A));
    }
  }
  static void check_pair(const MatrixRef<T>& mean, const MatrixRef<T>& actions, const char* where) {
    check_mean(mean, where);
    if (actions.rows() != mean.rows() || actions.cols() != mean.cols()) {
      throw invalid_argument(hoil::detail::concat("DiagonalGaussian::", where, ": actions are ", actions.rows(),
                                                  " x ", actions.cols(), ", expected ", mean.rows(), " x ",
                                                  mean.cols(), " like the mean"));
    }
  }

  std::vector<T> log_std_;
  std::vector<T> gradients_;
};

}  // namespace hoil::nn
