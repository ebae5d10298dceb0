// The ArcadeGame concept, what one of hoil's built-in games is: a type of static functions over
// its 128-byte RAM, which holds the whole game state (positions, score, lives, the random
// register). A frame is a function of the RAM and the action; the screen is a function of the
// RAM alone. BuiltinConsole<Game> runs one as a Console.
#pragma once

#include <array>
#include <concepts>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

// `frame` returns the frame's reward; `score` is the game's running total; `Expert` is the
// game's scripted player, which reads the RAM and plays well but not perfectly. `revision`
// counts the changes to the game's rules or RAM layout, so that a run can record which game it
// played (hoil-atari's summary.json) and refuse to resume on another.
template <typename G>
concept ArcadeGame = requires(RamBytes& ram, const RamBytes& const_ram, Screen& screen, std::uint64_t seed,
                              int action, typename G::Expert& expert) {
  { G::name } -> std::convertible_to<std::string_view>;
  { G::revision } -> std::convertible_to<int>;
  { G::action_count } -> std::convertible_to<std::size_t>;
  { G::action_names } -> std::convertible_to<std::array<std::string_view, G::action_count>>;
  { G::start(ram, seed) } -> std::same_as<void>;
  { G::frame(ram, action) } -> std::same_as<int>;
  { G::render(const_ram, screen) } -> std::same_as<void>;
  { G::lives(const_ram) } -> std::convertible_to<int>;
  { G::game_over(const_ram) } -> std::same_as<bool>;
  { G::score(const_ram) } -> std::convertible_to<int>;
  { typename G::Expert(seed) };
  { expert.act(const_ram) } -> std::same_as<int>;
};

template <ArcadeGame Game>
class BuiltinConsole {
public:
  using game_type = Game;
  static constexpr std::size_t action_count = Game::action_count;

  void reset(std::uint64_t seed) noexcept {
    ram_.fill(0);
    Game::start(ram_, seed);
  }
  int act(int action) {
    if (action < 0 || std::size_t(action) >= action_count) [[unlikely]] {
      throw invalid_argument(hoil::detail::concat(Game::name, ": action ", action, " outside [0, ",
                                                  action_count, ")"));
    }
    return Game::game_over(ram_) ? 0 : Game::frame(ram_, action);
  }
  [[nodiscard]] int lives() const noexcept { return Game::lives(ram_); }
  [[nodiscard]] bool game_over() const noexcept { return Game::game_over(ram_); }
  [[nodiscard]] int score() const noexcept { return Game::score(ram_); }
  void screen(Screen& out) const noexcept { Game::render(ram_, out); }
  // The screen is a function of the RAM (RamRenderedConsole): drawn when the frame stack is read.
  static void render(const RamBytes& ram, Screen& out) noexcept { Game::render(ram, out); }
  [[nodiscard]] const RamBytes& ram() const noexcept { return ram_; }
  // The game and its revision: a game whose RAM changed meaning has a new revision.
  [[nodiscard]] static std::string identity() {
    return hoil::detail::concat(Game::name, " (revision ", Game::revision, ")");
  }

  // The RAM is the whole state. Its bytes are checked by the archive's checksum, and by the
  // game's unreachable(ram) where it has one: a RAM that play cannot reach and that the game's
  // frame would index out of its tables with is refused.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    writer.add<std::uint8_t>(std::string(prefix) + "ram", ram_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const auto values = reader.values<std::uint8_t>(std::string(prefix) + "ram", ram_size);
    RamBytes ram{};
    std::ranges::copy(values, ram.begin());
    if constexpr (requires { Game::unreachable(ram); }) {
      if (const char* why = Game::unreachable(ram)) {
        throw file_error(hoil::detail::concat("'", reader.path().string(), "': ", prefix, "ram is not a RAM ", Game::name,
                                              " can reach (", why, ")"));
      }
    }
    ram_ = ram;
  }

private:
  RamBytes ram_{};
};

}  // namespace hoil::arcade
