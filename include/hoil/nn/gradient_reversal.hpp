// GradientReversal<T, N, Factor>: the gradient-reversal layer of domain-adversarial training
// (Ganin & Lempitsky 2015), as TPIL (Stadie et al. 2017) puts it between the shared features and
// the domain head. Forward it is the identity; backward it sends -Factor * dLoss/dOutput to its
// input. Layers after it (the domain head) learn to tell the domains apart, while everything
// before it (the encoder) receives the reversed gradient and so learns to confuse them. Factor is
// a std::ratio (a Sequential default-constructs its layers, so the factor is part of the type);
// TPIL uses about 0.2 (DESIGN.md).
#pragma once

#include <cstddef>
#include <ratio>
#include <span>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::nn {

template <typename T, std::size_t N, typename Factor = std::ratio<1, 5>>
class GradientReversal {
public:
  static_assert(N > 0, "hoil::nn::GradientReversal: the size must be positive");
  static_assert(Factor::num > 0 && Factor::den > 0, "hoil::nn::GradientReversal: the factor must be positive");
  using scalar_type = T;
  static constexpr std::size_t input_size = N;
  static constexpr std::size_t output_size = N;
  static constexpr std::size_t parameter_count = 0;
  static constexpr double factor = double(Factor::num) / double(Factor::den);

  static std::string signature() { return hoil::detail::concat("GradientReversal(", N, ",x", factor, ")"); }

  static void initialize(std::span<T>, Rng&) noexcept {}

  void forward(const T*, const Matrix<T>& input, Matrix<T>& output) const { output = input; }

  void backward(const T*, T*, const Matrix<T>&, const Matrix<T>&, Matrix<T>& output_gradient,
                Matrix<T>* input_gradient) const {
    if (input_gradient != nullptr) *input_gradient = output_gradient * T(-factor);
  }
};

}  // namespace hoil::nn
