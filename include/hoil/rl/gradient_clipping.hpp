// Clipping by the global gradient norm over several parameter groups (policy, head, value):
// if ||g|| > max_norm, every gradient is scaled by max_norm / ||g||, which keeps its direction.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <span>

#include "hoil/core/error.hpp"

namespace hoil::rl {

namespace detail {

// sum g_i^2 in double over `lanes` independent partial sums (lane i % lanes), added at the end:
// one serial chain of additions is bound by their latency (~15 us per minibatch for PPO's 10k
// parameters, 3% of a Hopper iteration); separate lanes vectorise, and the order stays fixed,
// so the result is the same on every run.
template <typename T>
double squared_norm(std::span<const T> g) {
  constexpr std::size_t lanes = 16;
  std::array<double, lanes> partial{};
  std::size_t i = 0;
  for (; i + lanes <= g.size(); i += lanes) {
    for (std::size_t j = 0; j < lanes; ++j) partial[j] += double(g[i + j]) * double(g[i + j]);
  }
  for (std::size_t j = 0; i < g.size(); ++i, ++j) partial[j] += double(g[i]) * double(g[i]);
  double sum = 0;
  for (const double p : partial) sum += p;
  return sum;
}

}  // namespace detail

// Returns the norm before clipping. max_norm must be positive and finite (a negative one would
// flip the gradient, a NaN one clip nothing).
template <typename T>
double clip_gradient_norm(std::initializer_list<std::span<T>> groups, double max_norm) {
  if (!(max_norm > 0 && std::isfinite(max_norm))) {
    throw invalid_argument(hoil::detail::concat("hoil::rl::clip_gradient_norm: max_norm must be positive and finite, got ", max_norm));
  }
  double squared = 0.0;
  for (const auto group : groups) squared += detail::squared_norm<T>(group);
  const double norm = std::sqrt(squared);
  if (norm > max_norm && norm > 0) {
    const T scale = T(max_norm / norm);
    for (const auto group : groups) {
      for (T& g : group) g *= scale;
    }
  }
  return norm;
}

}  // namespace hoil::rl
