// Activation policies for Dense and Conv2d. Each is applied in place to a layer's output and
// differentiated from that output alone, so a layer keeps one buffer per batch, not two.
#pragma once

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace hoil::nn {

struct Identity {
  static constexpr const char* name = "identity";
  template <typename Output>
  static void apply(Output&) noexcept {}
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
  template <typename Output>
  static void apply(Output& y) {
    y.array() = y.array().tanh();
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
  template <typename Output>
  static void apply(Output& y) {
    y.array() = y.array().max(typename Output::Scalar(0));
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
