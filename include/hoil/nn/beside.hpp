// Beside<L, Extra>: layer L applied to the first L::input_size rows of its input, with the last
// Extra rows carried past it unchanged and appended to L's output. A network on (image; action)
// instances convolves the image while the action rides along to the first dense layer:
//   Sequential<RealInput, Beside<Conv2d<...>, 1>, Beside<Conv2d<...>, 1>, Dense<..., 3136 + 1, 512>, ...>
// The parameters are L's. L's input and output are copied into contiguous workspaces (L needs
// whole columns), a small price next to a convolution.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/layer.hpp"

namespace hoil::nn {

template <Layer L, std::size_t Extra>
class Beside {
public:
  static_assert(Extra > 0, "hoil::nn::Beside: carry at least one row past the layer");
  using scalar_type = typename L::scalar_type;
  using T = scalar_type;
  static constexpr std::size_t input_size = L::input_size + Extra;
  static constexpr std::size_t output_size = L::output_size + Extra;
  static constexpr std::size_t parameter_count = L::parameter_count;

  static std::string signature() { return hoil::detail::concat("Beside(", L::signature(), ",+", Extra, ")"); }
  static void initialize(std::span<T> parameters, Rng& rng) { L::initialize(parameters, rng); }

  void forward(const T* parameters, const Matrix<T>& input, Matrix<T>& output) {
    inner_input_ = input.topRows(Eigen::Index(L::input_size));
    layer_.forward(parameters, inner_input_, inner_output_);
    output.resize(Eigen::Index(output_size), input.cols());
    output.topRows(Eigen::Index(L::output_size)) = inner_output_;
    output.bottomRows(Eigen::Index(Extra)) = input.bottomRows(Eigen::Index(Extra));
  }

  void backward(const T* parameters, T* gradients, const Matrix<T>& input, const Matrix<T>&,
                Matrix<T>& output_gradient, Matrix<T>* input_gradient) {
    inner_output_gradient_ = output_gradient.topRows(Eigen::Index(L::output_size));
    layer_.backward(parameters, gradients, inner_input_, inner_output_, inner_output_gradient_,
                    input_gradient != nullptr ? &inner_input_gradient_ : nullptr);
    if (input_gradient != nullptr) {
      input_gradient->resize(Eigen::Index(input_size), input.cols());
      input_gradient->topRows(Eigen::Index(L::input_size)) = inner_input_gradient_;
      input_gradient->bottomRows(Eigen::Index(Extra)) = output_gradient.bottomRows(Eigen::Index(Extra));
    }
  }

private:
  L layer_;
  Matrix<T> inner_input_, inner_output_, inner_output_gradient_, inner_input_gradient_;
};

}  // namespace hoil::nn
