// Pixels<H, W, C>: uint8 frames stored height-major, width, then channel (HWC), where the C
// channels are the stacked frames (Atari preprocessing stacks 4 grayscale 84x84 frames).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace hoil {

template <std::size_t H, std::size_t W, std::size_t C>
struct Pixels {
  static_assert(H > 0 && W > 0 && C > 0, "hoil::Pixels<H, W, C>: dimensions must be positive");
  using element_type = std::uint8_t;
  using value_type = std::array<std::uint8_t, H * W * C>;
  static constexpr std::size_t height = H, width = W, channels = C;
  static constexpr std::size_t size = H * W * C;

  [[nodiscard]] static constexpr std::size_t flat_size() noexcept { return size; }
  [[nodiscard]] static constexpr std::array<std::size_t, 3> shape() noexcept { return {H, W, C}; }
  // Index of pixel (row, column, channel) in the flat array.
  [[nodiscard]] static constexpr std::size_t index(std::size_t row, std::size_t column,
                                                   std::size_t channel) noexcept {
    return (row * W + column) * C + channel;
  }
};

}  // namespace hoil
