// The Network concept: a differentiable function of a batch (one column per sample) whose
// parameters and gradients are each one contiguous array, so that any Optimizer can step them.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <string>

#include "hoil/core/matrix.hpp"

namespace hoil {

namespace detail {
template <typename N>
concept has_network_types = requires {
  typename N::scalar_type;
  typename N::input_scalar;
  { N::input_size } -> std::convertible_to<std::size_t>;
  { N::output_size } -> std::convertible_to<std::size_t>;
};
template <typename N>
concept has_forward_backward = has_network_types<N> &&
    requires(N& net, const Matrix<typename N::input_scalar>& input,
             const Matrix<typename N::scalar_type>& output_gradient) {
      { net.forward(input) } -> std::convertible_to<const Matrix<typename N::scalar_type>&>;
      { net.backward(output_gradient) };
    };
template <typename N>
concept has_parameter_access = has_network_types<N> && requires(N& net, const N& cnet) {
  { net.parameters() } -> std::convertible_to<std::span<typename N::scalar_type>>;
  { cnet.parameters() } -> std::convertible_to<std::span<const typename N::scalar_type>>;
  { net.gradients() } -> std::convertible_to<std::span<typename N::scalar_type>>;
  { net.zero_gradients() };
};
template <typename N>
concept has_signature = requires {
  { N::signature() } -> std::convertible_to<std::string>;
};
}  // namespace detail

// forward(input) returns the output batch (output_size x B) and keeps what backward needs;
// backward(dLoss/dOutput) adds dLoss/dParameters into gradients(). signature() names the
// architecture, so a file saved from another shape is refused on load.
template <typename N>
concept Network = detail::has_network_types<N> && detail::has_forward_backward<N> &&
                  detail::has_parameter_access<N> && detail::has_signature<N>;

template <typename N>
consteval bool check_network() {
  static_assert(detail::has_network_types<N>,
                "hoil::Network: the type must name `scalar_type` and `input_scalar` and give "
                "`static constexpr std::size_t input_size, output_size`");
  static_assert(detail::has_forward_backward<N>,
                "hoil::Network: the type needs `forward(input batch) -> const Matrix&` and "
                "`backward(output gradient)`");
  static_assert(detail::has_parameter_access<N>,
                "hoil::Network: the type needs `parameters()` and `gradients()` as contiguous spans "
                "of scalar_type, and `zero_gradients()`");
  static_assert(detail::has_signature<N>,
                "hoil::Network: the type needs `static std::string signature()` naming its "
                "architecture (checked when parameters are loaded)");
  return true;
}

}  // namespace hoil
