// Sequential<Input, Layers...>: a network that chains layers whose sizes are fixed at compile
// time, over a batch whose size is chosen at run time. It owns one contiguous parameter array and
// one gradient array (each layer works on its slice) and the per-layer buffers of the last
// forward pass, which are reused from batch to batch: no allocation while the batch size stays.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/aligned_allocator.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/layer.hpp"

namespace hoil::nn {

namespace detail {
template <typename... Layers>
constexpr bool adjacent_sizes_match() {
  constexpr std::array<std::size_t, sizeof...(Layers)> inputs{Layers::input_size...};
  constexpr std::array<std::size_t, sizeof...(Layers)> outputs{Layers::output_size...};
  for (std::size_t i = 1; i < sizeof...(Layers); ++i) {
    if (outputs[i - 1] != inputs[i]) return false;
  }
  return true;
}
}  // namespace detail

template <typename Input, typename... Layers>
class Sequential {
  static_assert(sizeof...(Layers) > 0, "hoil::nn::Sequential: needs at least one layer");
  static_assert((Layer<Layers> && ...),
                "hoil::nn::Sequential: every stage must model hoil::nn::Layer (input_size, "
                "output_size, parameter_count, signature, initialize, forward, backward)");
  using First = std::tuple_element_t<0, std::tuple<Layers...>>;
  using Last = std::tuple_element_t<sizeof...(Layers) - 1, std::tuple<Layers...>>;
  static_assert((std::is_same_v<typename Layers::scalar_type, typename First::scalar_type> && ...),
                "hoil::nn::Sequential: all layers must use the same scalar type");
  static_assert(detail::adjacent_sizes_match<Layers...>(),
                "hoil::nn::Sequential: a layer's output_size differs from the next layer's input_size");

public:
  using scalar_type = typename First::scalar_type;
  using input_scalar = typename Input::template scalar<scalar_type>;
  static constexpr std::size_t input_size = First::input_size;
  static constexpr std::size_t output_size = Last::output_size;
  static constexpr std::size_t layer_count = sizeof...(Layers);

  // Where layer I's slice starts in parameters() and gradients(): each slice starts on a 64-byte
  // boundary (the gaps, if any, hold zeros that no layer reads and whose gradient stays zero).
  static constexpr std::array<std::size_t, layer_count> offsets = [] {
    constexpr std::size_t alignment = 64 / sizeof(scalar_type);
    const std::array<std::size_t, layer_count> counts{Layers::parameter_count...};
    std::array<std::size_t, layer_count> o{};
    for (std::size_t i = 1; i < layer_count; ++i) {
      o[i] = (o[i - 1] + counts[i - 1] + alignment - 1) / alignment * alignment;
    }
    return o;
  }();
  static constexpr std::size_t parameter_count = offsets.back() + Last::parameter_count;

  // Parameters drawn from a generator seeded with `seed` (one sub-stream per layer).
  explicit Sequential(std::uint64_t seed)
      : parameters_(parameter_count, scalar_type(0)), gradients_(parameter_count, scalar_type(0)) {
    initialize(seed);
  }

  void initialize(std::uint64_t seed) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (initialize_layer<I>(seed), ...);
    }(std::make_index_sequence<layer_count>{});
  }

  static std::string signature() {
    std::string s = std::string("Sequential[") + Input::name;
    ((s += ", " + Layers::signature()), ...);
    return s + "]";
  }

  // Output batch (output_size x B) for an input batch (input_size x B).
  const Matrix<scalar_type>& forward(const MatrixRef<input_scalar>& input) {
    if (static_cast<std::size_t>(input.rows()) != input_size) {
      throw invalid_argument(hoil::detail::concat("network forward: input has ", input.rows(),
                                                  " rows, expected ", input_size, " (", signature(), ")"));
    }
    Input::convert(input, input_);
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (std::get<I>(layers_).forward(parameters_.data() + offsets[I], layer_input<I>(), outputs_[I]), ...);
    }(std::make_index_sequence<layer_count>{});
    return outputs_.back();
  }

  // Adds dLoss/dParameters, for the batch of the last forward pass, into gradients().
  void backward(const MatrixRef<scalar_type>& output_gradient) {
    backward_through(output_gradient, nullptr);
  }

  // As backward, and returns dLoss/dInput (input_size x B).
  const Matrix<scalar_type>& backward_to_input(const MatrixRef<scalar_type>& output_gradient)
    requires Input::differentiable
  {
    backward_through(output_gradient, &input_gradient_);
    return input_gradient_;
  }

  [[nodiscard]] const Matrix<scalar_type>& output() const noexcept { return outputs_.back(); }
  [[nodiscard]] std::span<scalar_type> parameters() noexcept { return parameters_; }
  [[nodiscard]] std::span<const scalar_type> parameters() const noexcept { return parameters_; }
  [[nodiscard]] std::span<scalar_type> gradients() noexcept { return gradients_; }
  [[nodiscard]] std::span<const scalar_type> gradients() const noexcept { return gradients_; }
  void zero_gradients() noexcept { std::fill(gradients_.begin(), gradients_.end(), scalar_type(0)); }

private:
  template <std::size_t I>
  void initialize_layer(std::uint64_t seed) {
    using L = std::tuple_element_t<I, std::tuple<Layers...>>;
    Rng rng = Rng::derive(seed, I);
    L::initialize(std::span(parameters_).subspan(offsets[I], L::parameter_count), rng);
  }

  template <std::size_t I>
  const Matrix<scalar_type>& layer_input() const {
    if constexpr (I == 0) return input_;
    else return outputs_[I - 1];
  }

  template <std::size_t I>
  void backward_layer(Matrix<scalar_type>* input_gradient) {
    Matrix<scalar_type>* previous = nullptr;
    if constexpr (I > 0) previous = &output_gradients_[I - 1];
    else previous = input_gradient;
    std::get<I>(layers_).backward(parameters_.data() + offsets[I], gradients_.data() + offsets[I],
                                  layer_input<I>(), outputs_[I], output_gradients_[I], previous);
  }

  void backward_through(const MatrixRef<scalar_type>& output_gradient, Matrix<scalar_type>* input_gradient) {
    const Matrix<scalar_type>& out = outputs_.back();
    if (out.size() == 0) throw invalid_argument("network backward: called before forward");
    if (output_gradient.rows() != out.rows() || output_gradient.cols() != out.cols()) {
      throw invalid_argument(hoil::detail::concat(
          "network backward: output gradient is ", output_gradient.rows(), " x ", output_gradient.cols(),
          ", expected ", out.rows(), " x ", out.cols(), " (the output of the last forward pass)"));
    }
    output_gradients_.back() = output_gradient;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (backward_layer<layer_count - 1 - I>(input_gradient), ...);
    }(std::make_index_sequence<layer_count>{});
  }

  // On 64-byte boundaries: weights and gradients at malloc's 16-byte alignment were measured to
  // cost about 10% of a training step of a 17-64-64-1 MLP with AVX-512.
  std::vector<scalar_type, AlignedAllocator<scalar_type>> parameters_;
  std::vector<scalar_type, AlignedAllocator<scalar_type>> gradients_;
  std::tuple<Layers...> layers_;
  Matrix<scalar_type> input_;
  std::array<Matrix<scalar_type>, layer_count> outputs_;
  std::array<Matrix<scalar_type>, layer_count> output_gradients_;
  Matrix<scalar_type> input_gradient_;
};

}  // namespace hoil::nn
