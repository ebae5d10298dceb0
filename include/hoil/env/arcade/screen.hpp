// The console screen of the built-in arcade games and of the ALE adapter: 210 rows of 160
// grayscale pixels, row-major (the Atari 2600's frame as ALE's getScreenGrayscale gives it), and
// the few drawing primitives the games render their RAM with.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace hoil::arcade {

inline constexpr int screen_height = 210;
inline constexpr int screen_width = 160;
using Screen = std::array<std::uint8_t, std::size_t(screen_height) * screen_width>;

// The console's memory: the whole state of a built-in game (ALE: the 2600's 128 bytes).
inline constexpr std::size_t ram_size = 128;
using RamBytes = std::array<std::uint8_t, ram_size>;

// Fills the rectangle of width w and height h at column x, row y, clipped to the screen.
inline void fill_rect(Screen& screen, int x, int y, int w, int h, std::uint8_t shade) noexcept {
  // Clipped to the screen on both sides (a RAM loaded from a crafted file may place things off it).
  const int x0 = std::clamp(x, 0, screen_width), x1 = std::clamp(x + w, 0, screen_width);
  const int y0 = std::clamp(y, 0, screen_height), y1 = std::clamp(y + h, 0, screen_height);
  for (int row = y0; row < y1; ++row) {
    std::fill(screen.begin() + row * screen_width + x0, screen.begin() + row * screen_width + std::max(x0, x1), shade);
  }
}

// A 3 x 5 pixel font of the digits, one bit a pixel, the top row in the highest three bits.
inline constexpr std::array<std::uint16_t, 10> digit_glyphs = {
    0b111'101'101'101'111, 0b010'110'010'010'111, 0b111'001'111'100'111, 0b111'001'111'001'111,
    0b101'101'111'001'001, 0b111'100'111'001'111, 0b111'100'111'101'111, 0b111'001'001'001'001,
    0b111'101'111'101'111, 0b111'101'111'001'111};

// Draws `value` as `digits` decimal digits (leading zeros shown) with 2 x 2 pixels a font pixel,
// so a digit is 6 x 10 pixels and the next starts 8 columns to the right.
inline void draw_number(Screen& screen, int x, int y, unsigned value, int digits, std::uint8_t shade) noexcept {
  for (int d = digits - 1; d >= 0; --d, value /= 10) {
    const std::uint16_t glyph = digit_glyphs[value % 10];
    for (int bit = 0; bit < 15; ++bit) {
      if ((glyph >> (14 - bit)) & 1u) fill_rect(screen, x + d * 8 + (bit % 3) * 2, y + (bit / 3) * 2, 2, 2, shade);
    }
  }
}

}  // namespace hoil::arcade
