// The Eigen types hoil passes batches in: one column per sample, column-major, so a sample's
// features are contiguous and a batch of B samples of N features is an N x B matrix.
#pragma once

#include <Eigen/Core>

namespace hoil {

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

template <typename T>
using MatrixRef = Eigen::Ref<const Matrix<T>>;

}  // namespace hoil
