// Clipping by the global gradient norm over several parameter groups (policy, head, value):
// if ||g|| > max_norm, every gradient is scaled by max_norm / ||g||, which keeps its direction.
#pragma once

#include <cmath>
#include <initializer_list>
#include <span>

namespace hoil::rl {

// Returns the norm before clipping.
template <typename T>
double clip_gradient_norm(std::initializer_list<std::span<T>> groups, double max_norm) {
  double squared = 0.0;
  for (const auto group : groups) {
    for (const T g : group) squared += double(g) * double(g);
  }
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
