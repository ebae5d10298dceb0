// Numerically stable scalar pieces shared by the loss terms (and by hand-written loops that want
// the same arithmetic). Everything goes through exp(-|z|), which lies in (0, 1] for every finite z,
// so no intermediate overflows: binary cross-entropy and the logistic function stay finite and
// exact in the limit for logits of any magnitude (|z| = 100 and beyond).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>

namespace hoil::loss::detail {

// Sums over a batch are kept in double: a float accumulator over 2^20 samples loses digits.
template <std::floating_point T>
using accumulator_t = double;

template <std::floating_point T>
struct value_and_slope {
  T value;
  T slope;
};

// sigmoid(z) and its derivative sigmoid(z) * (1 - sigmoid(z)) from one exponential.
template <std::floating_point T>
inline value_and_slope<T> logistic(T z) noexcept {
  const T e = std::exp(-std::abs(z));
  const T inv = T(1) / (T(1) + e);
  return {z >= T(0) ? inv : e * inv, e * inv * inv};
}

// Binary cross-entropy on a logit, l = -y log sigmoid(z) - (1 - y) log(1 - sigmoid(z))
// = softplus(z) - y z, written max(z, 0) - y z + log1p(exp(-|z|)); dl/dz = sigmoid(z) - y.
template <std::floating_point T>
inline T bce_value(T z, T y) noexcept {
  return std::max(z, T(0)) - y * z + std::log1p(std::exp(-std::abs(z)));
}

template <std::floating_point T>
inline value_and_slope<T> bce(T z, T y) noexcept {
  const T e = std::exp(-std::abs(z));
  const T inv = T(1) / (T(1) + e);
  const T p = z >= T(0) ? inv : e * inv;
  return {std::max(z, T(0)) - y * z + std::log1p(e), p - y};
}

}  // namespace hoil::loss::detail
