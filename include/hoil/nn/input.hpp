// Input policies of a Sequential network: how the caller's batch becomes the first layer's
// input. The network keeps this converted copy for its backward pass, so the caller's batch may
// go out of scope after forward().
#pragma once

#include <cstdint>

#include "hoil/core/matrix.hpp"

namespace hoil::nn {

// Real-valued features, used as they are.
struct RealInput {
  template <typename T>
  using scalar = T;
  static constexpr const char* name = "real";
  static constexpr bool differentiable = true;

  template <typename T>
  static void convert(const MatrixRef<T>& batch, Matrix<T>& out) {
    out = batch;
  }
};

// Bytes (pixels, RAM) scaled from [0, 255] to [0, 1].
struct ByteInput {
  template <typename T>
  using scalar = std::uint8_t;
  static constexpr const char* name = "bytes/255";
  static constexpr bool differentiable = false;

  template <typename T>
  static void convert(const MatrixRef<std::uint8_t>& batch, Matrix<T>& out) {
    out = batch.template cast<T>() * T(1.0 / 255.0);
  }
};

}  // namespace hoil::nn
