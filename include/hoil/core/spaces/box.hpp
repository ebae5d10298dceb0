// Box<N>: N real-valued features (MuJoCo observations, continuous actions).
#pragma once

#include <array>
#include <cstddef>

namespace hoil {

template <std::size_t N>
struct Box {
  static_assert(N > 0, "hoil::Box<N>: N must be positive");
  using element_type = float;
  using value_type = std::array<float, N>;
  static constexpr std::size_t size = N;

  [[nodiscard]] static constexpr std::size_t flat_size() noexcept { return N; }
  [[nodiscard]] static constexpr std::array<std::size_t, 1> shape() noexcept { return {N}; }
};

}  // namespace hoil
