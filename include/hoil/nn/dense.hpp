// Dense<T, In, Out, Activation>: y = act(W x + b) over a batch (one column per sample).
// Parameters, in the layer's slice: W (Out x In, column-major), then b (Out).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/activation.hpp"
#include "hoil/nn/layer.hpp"

namespace hoil::nn {

template <typename T, std::size_t In, std::size_t Out, typename Activation = Identity>
class Dense {
public:
  static_assert(In > 0 && Out > 0, "hoil::nn::Dense: sizes must be positive");
  using scalar_type = T;
  static constexpr std::size_t input_size = In;
  static constexpr std::size_t output_size = Out;
  static constexpr std::size_t parameter_count = Out * In + Out;

  static std::string signature() {
    return hoil::detail::concat("Dense(", In, "->", Out, ",", Activation::name, ")");
  }

  static void initialize(std::span<T> parameters, Rng& rng) {
    detail::fill_uniform(parameters.first(Out * In), Activation::init_bound(In, Out), rng);
    std::ranges::fill(parameters.subspan(Out * In), T(0));
  }

  void forward(const T* parameters, const Matrix<T>& input, Matrix<T>& output) const {
    output.resize(Out, input.cols());
    output.noalias() = weights(parameters) * input;
    output.colwise() += bias(parameters);
    output.array() = Activation::of(output.array());
  }

  void backward(const T* parameters, T* gradients, const Matrix<T>& input, const Matrix<T>& output,
                Matrix<T>& output_gradient, Matrix<T>* input_gradient) const {
    Activation::backward(output_gradient, output);
    weight_gradient(gradients).noalias() += output_gradient * input.transpose();
    bias_gradient(gradients) += output_gradient.rowwise().sum();
    if (input_gradient != nullptr) {
      input_gradient->resize(In, input.cols());
      input_gradient->noalias() = weights(parameters).transpose() * output_gradient;
    }
  }

private:
  static auto weights(const T* p) { return Eigen::Map<const Matrix<T>>(p, Out, In); }
  static auto bias(const T* p) { return Eigen::Map<const Eigen::Vector<T, Eigen::Dynamic>>(p + Out * In, Out); }
  static auto weight_gradient(T* g) { return Eigen::Map<Matrix<T>>(g, Out, In); }
  static auto bias_gradient(T* g) { return Eigen::Map<Eigen::Vector<T, Eigen::Dynamic>>(g + Out * In, Out); }
};

}  // namespace hoil::nn
