// Discrete<N>: actions 0 .. N-1 (Atari's minimal action sets).
#pragma once

#include <cstddef>
#include <cstdint>

namespace hoil {

template <std::size_t N>
struct Discrete {
  static_assert(N > 1, "hoil::Discrete<N>: at least two actions");
  using value_type = std::int32_t;
  static constexpr std::size_t size = N;

  [[nodiscard]] static constexpr bool contains(value_type action) noexcept {
    return action >= 0 && static_cast<std::size_t>(action) < N;
  }
};

}  // namespace hoil
