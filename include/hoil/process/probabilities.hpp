// sigmoid of a discriminator's logits (1 x B), the probabilities that the query strategies and
// the H/O/N labels read (DESIGN.md: D = sigmoid(z)); used by Classifier, TPIL's and GAMA's models.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "hoil/core/matrix.hpp"

namespace hoil::process {

template <typename T>
void sigmoid_probabilities(const Matrix<T>& logits, std::vector<float>& out) {
  out.resize(std::size_t(logits.cols()));
  for (Eigen::Index i = 0; i < logits.cols(); ++i) out[std::size_t(i)] = float(T(1) / (T(1) + std::exp(-logits(0, i))));
}

}  // namespace hoil::process
