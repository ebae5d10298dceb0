// The Console concept: what the Atari preprocessing (environment.hpp) needs of an emulator, one
// frame at a time. Modelled by the built-in games (BuiltinConsole<Game>, game.hpp) and, when ALE
// is installed, by hoil::ale::Console (hoil/env/ale.hpp).
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>

#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

// `act` advances one emulated frame under action index `a` in [0, action_count) and returns that
// frame's reward; `reset(seed)` starts a new game; `screen` renders the current frame.
template <typename C>
concept Console = requires(C& console, const C& const_console, std::uint64_t seed, int action, Screen& screen) {
  { C::action_count } -> std::convertible_to<std::size_t>;
  { console.reset(seed) } -> std::same_as<void>;
  { console.act(action) } -> std::convertible_to<double>;
  { const_console.lives() } -> std::convertible_to<int>;
  { const_console.game_over() } -> std::convertible_to<bool>;
  { const_console.screen(screen) } -> std::same_as<void>;
  { const_console.ram() } -> std::convertible_to<const RamBytes&>;
};

}  // namespace hoil::arcade
