// Mlp<T, Activation, Sizes...>: a multi-layer perceptron with compile-time layer sizes, e.g.
// Mlp<float, Tanh, 17, 64, 64, 1> is 17 -> 64 -> 64 -> 1 with tanh on the hidden layers and a
// linear output (logits, means or values). ByteMlp takes bytes scaled to [0, 1] (Atari RAM).
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "hoil/nn/activation.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/input.hpp"
#include "hoil/nn/sequential.hpp"

namespace hoil::nn {

namespace detail {
template <typename Input, typename T, typename Activation, typename Indices, std::size_t... Sizes>
struct MlpBuilder;

template <typename Input, typename T, typename Activation, std::size_t... I, std::size_t... Sizes>
struct MlpBuilder<Input, T, Activation, std::index_sequence<I...>, Sizes...> {
  static constexpr std::array<std::size_t, sizeof...(Sizes)> sizes{Sizes...};
  static constexpr std::size_t last = sizeof...(I) - 1;
  using type = Sequential<Input, Dense<T, sizes[I], sizes[I + 1],
                                       std::conditional_t<I == last, Identity, Activation>>...>;
};
}  // namespace detail

template <typename Input, typename T, typename Activation, std::size_t... Sizes>
using BasicMlp = typename detail::MlpBuilder<Input, T, Activation,
                                             std::make_index_sequence<sizeof...(Sizes) - 1>,
                                             Sizes...>::type;

template <typename T, typename Activation, std::size_t... Sizes>
  requires(sizeof...(Sizes) >= 2)
using Mlp = BasicMlp<RealInput, T, Activation, Sizes...>;

template <typename T, typename Activation, std::size_t... Sizes>
  requires(sizeof...(Sizes) >= 2)
using ByteMlp = BasicMlp<ByteInput, T, Activation, Sizes...>;

}  // namespace hoil::nn
