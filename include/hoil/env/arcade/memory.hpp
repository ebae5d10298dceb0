// How the built-in games keep their state in the 128-byte RAM: 16-bit words (little-endian, as
// the 2600's 6507 stores them) and a 16-bit Galois linear-feedback shift register for the game's
// randomness, so that a game's next frame is a function of its RAM and the action alone.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

[[nodiscard]] inline std::uint16_t read_word(const RamBytes& ram, std::size_t address) noexcept {
  return static_cast<std::uint16_t>(ram[address] | (ram[address + 1] << 8));
}

inline void write_word(RamBytes& ram, std::size_t address, std::uint16_t value) noexcept {
  ram[address] = static_cast<std::uint8_t>(value & 0xFF);
  ram[address + 1] = static_cast<std::uint8_t>(value >> 8);
}

inline void add_to_word(RamBytes& ram, std::size_t address, int amount) noexcept {
  write_word(ram, address, static_cast<std::uint16_t>(read_word(ram, address) + amount));
}

// Seeds the register at `address` from a 64-bit seed; the register is never zero (zero is the
// LFSR's one fixed point).
inline void seed_random(RamBytes& ram, std::size_t address, std::uint64_t seed) noexcept {
  std::uint64_t folded = seed ^ (seed >> 16) ^ (seed >> 32) ^ (seed >> 48);
  auto value = static_cast<std::uint16_t>(folded & 0xFFFF);
  if (value == 0) value = 0xACE1;
  write_word(ram, address, value);
}

// Eight steps of the maximal-length Galois LFSR x^16 + x^14 + x^13 + x^11 + 1 (taps 0xB400);
// returns the register's low byte.
inline std::uint8_t next_random(RamBytes& ram, std::size_t address) noexcept {
  std::uint16_t value = read_word(ram, address);
  for (int i = 0; i < 8; ++i) {
    const bool out = value & 1u;
    value = static_cast<std::uint16_t>(value >> 1);
    if (out) value ^= 0xB400;
  }
  write_word(ram, address, value);
  return static_cast<std::uint8_t>(value & 0xFF);
}

// A number in [0, n) from the register (n <= 256; slightly uneven unless n divides 256).
[[nodiscard]] inline int random_below(RamBytes& ram, std::size_t address, int n) noexcept {
  return next_random(ram, address) * n / 256;
}

}  // namespace hoil::arcade
