// The Layer concept: a stage of a Sequential network. A layer does not own its parameters; it
// reads them from (and writes gradients to) its slice of the network's one contiguous array, so
// copying a network copies a plain vector and every optimizer sees one span.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <string>

#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::nn {

template <typename L>
concept Layer = requires(L& layer, const typename L::scalar_type* parameters,
                         typename L::scalar_type* gradients,
                         std::span<typename L::scalar_type> parameter_slice, Rng& rng,
                         const Matrix<typename L::scalar_type>& input,
                         Matrix<typename L::scalar_type>& output,
                         Matrix<typename L::scalar_type>& output_gradient,
                         Matrix<typename L::scalar_type>* input_gradient) {
  { L::input_size } -> std::convertible_to<std::size_t>;
  { L::output_size } -> std::convertible_to<std::size_t>;
  { L::parameter_count } -> std::convertible_to<std::size_t>;
  { L::signature() } -> std::convertible_to<std::string>;
  { L::initialize(parameter_slice, rng) };
  // output = f(input); keeps nothing but its own workspace
  { layer.forward(parameters, input, output) };
  // output_gradient may be overwritten; input_gradient is skipped when null
  { layer.backward(parameters, gradients, input, output, output_gradient, input_gradient) };
};

namespace detail {
// Fills `parameters` uniformly in [-bound, bound].
template <typename T>
void fill_uniform(std::span<T> parameters, double bound, Rng& rng) {
  for (T& p : parameters) p = static_cast<T>(rng.uniform(-bound, bound));
}
}  // namespace detail

}  // namespace hoil::nn
