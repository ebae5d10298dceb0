// What hoil-atari plays: a built-in game, whose expert is its scripted player, or (built with ALE)
// an Atari 2600 ROM, whose expert is a policy on its RAM that `--algo ppo` trained. Everything else
// in hoil-atari (PPO on the RAM, the data, the HOIL process, the scores) is written once over a
// task:
//   Task::Env, Task::action_count                   the environment type and its actions
//   task.name()                                     "bricks", or the ROM's file stem
//   task.environment(settings)                      a new environment (episodes end at a life lost)
//   task.whole_games()                              one that plays whole games, for scores
//   task.expert(seed[, epsilon])                    a player of RAM -> action: the expert, or the
//                                                   expert acting at random with probability epsilon
//   task.has_expert()                               whether there is an expert to play
//   task.expert_epsilon()                           the expert's own share of random actions
//   task.describe()                                 what summary.json records of the task
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <hoil/env/arcade.hpp>

namespace hoil::examples {

template <arcade::ArcadeGame Game>
struct BuiltinTask {
  using Env = arcade::Environment<arcade::BuiltinConsole<Game>>;
  using Expert = typename Game::Expert;
  static constexpr std::size_t action_count = Game::action_count;

  [[nodiscard]] std::string name() const { return std::string(Game::name); }
  [[nodiscard]] Env environment(arcade::AtariSettings settings = {}) const {
    return Env(arcade::BuiltinConsole<Game>{}, settings);
  }
  [[nodiscard]] Env whole_games() const { return environment({.terminal_on_life_loss = false}); }
  [[nodiscard]] Expert expert(std::uint64_t seed) const { return Expert(seed); }
  [[nodiscard]] Expert expert(std::uint64_t seed, double epsilon) const { return Expert(seed, epsilon); }
  [[nodiscard]] bool has_expert() const { return true; }
  [[nodiscard]] double expert_epsilon() const { return Expert::default_epsilon; }
  [[nodiscard]] nlohmann::json describe() const { return {{"game", name()}, {"game_revision", Game::revision}}; }
};

}  // namespace hoil::examples
