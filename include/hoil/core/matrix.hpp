// The Eigen types hoil passes batches in: one column per sample, column-major, so a sample's
// features are contiguous and a batch of B samples of N features is an N x B matrix.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace hoil {

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

template <typename T>
using MatrixRef = Eigen::Ref<const Matrix<T>>;

// The index of the first entry of `values` (a vector expression) that is not finite, for the
// message of a check that found !values.allFinite() (a matrix: its reshaped(), column-major).
template <typename Vector>
[[nodiscard]] Eigen::Index first_non_finite(const Vector& values) {
  Eigen::Index i = 0;
  while (i + 1 < values.size() && std::isfinite(double(values(i)))) ++i;
  return i;
}

}  // namespace hoil
