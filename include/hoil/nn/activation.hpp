// Activation policies for Dense and Conv2d. of(u) is the activation as an Eigen array expression,
// evaluated in place over a layer's output; backward differentiates from that output alone, so a
// layer keeps one buffer per batch, not two. (Fusing the bias broadcast into the same expression
// was measured 2x slower: Eigen then evaluates tanh without packets.)
#pragma once

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace hoil::nn {

struct Identity {
  static constexpr const char* name = "identity";
  template <typename Preactivation>
  static auto of(const Preactivation& u) {
    return u;
  }
  // gradient (dLoss/dOutput on entry, dLoss/dPreactivation on exit), output
  template <typename Gradient, typename Output>
  static void backward(Gradient&, const Output&) noexcept {}
  // Glorot/Xavier uniform bound: keeps the variance of activations and gradients near 1.
  static double init_bound(std::size_t fan_in, std::size_t fan_out) noexcept {
    return std::sqrt(6.0 / static_cast<double>(fan_in + fan_out));
  }
};

struct Tanh {
  static constexpr const char* name = "tanh";
  template <typename Preactivation>
  static auto of(const Preactivation& u) {
    return u.tanh();
  }
  // d tanh(u)/du = 1 - tanh(u)^2
  template <typename Gradient, typename Output>
  static void backward(Gradient& g, const Output& y) {
    g.array() *= (1 - y.array().square());
  }
  static double init_bound(std::size_t fan_in, std::size_t fan_out) noexcept {
    return Identity::init_bound(fan_in, fan_out);
  }
};

struct Relu {
  static constexpr const char* name = "relu";
  template <typename Preactivation>
  static auto of(const Preactivation& u) {
    return u.max(typename Preactivation::Scalar(0));
  }
  template <typename Gradient, typename Output>
  static void backward(Gradient& g, const Output& y) {
    using T = typename Gradient::Scalar;
    g.array() = (y.array() > T(0)).select(g.array(), T(0));
  }
  // He/Kaiming uniform bound: ReLU zeroes half the inputs, so the fan-in variance is doubled.
  static double init_bound(std::size_t fan_in, std::size_t) noexcept {
    return std::sqrt(6.0 / static_cast<double>(fan_in));
  }
};

}  // namespace hoil::nn
