// Ram<N>: the N bytes of a console's memory (Atari 2600: 128), as the learner's view.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace hoil {

template <std::size_t N = 128>
struct Ram {
  static_assert(N > 0, "hoil::Ram<N>: N must be positive");
  using element_type = std::uint8_t;
  using value_type = std::array<std::uint8_t, N>;
  static constexpr std::size_t size = N;

  [[nodiscard]] static constexpr std::size_t flat_size() noexcept { return N; }
  [[nodiscard]] static constexpr std::array<std::size_t, 1> shape() noexcept { return {N}; }
};

}  // namespace hoil
