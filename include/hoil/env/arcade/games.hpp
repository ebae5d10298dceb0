// The built-in arcade games, and a run-time choice among them by name (hoil-atari's --game):
// with_game("bricks", f) calls f(std::type_identity<Bricks>{}).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/env/arcade/bricks.hpp"
#include "hoil/env/arcade/climb.hpp"
#include "hoil/env/arcade/dodge.hpp"

namespace hoil::arcade {

inline constexpr std::array<std::string_view, 3> game_names{Bricks::name, Dodge::name, Climb::name};

// Every call of f must return the same type. Throws invalid_argument for an unknown name.
template <typename F>
std::invoke_result_t<F, std::type_identity<Bricks>> with_game(std::string_view name, F&& f) {
  if (name == Bricks::name) return f(std::type_identity<Bricks>{});
  if (name == Dodge::name) return f(std::type_identity<Dodge>{});
  if (name == Climb::name) return f(std::type_identity<Climb>{});
  std::string all;
  for (const std::string_view n : game_names) all += (all.empty() ? "" : ", ") + std::string(n);
  throw invalid_argument(hoil::detail::concat("unknown built-in game '", name, "'; the games are ", all));
}

}  // namespace hoil::arcade
