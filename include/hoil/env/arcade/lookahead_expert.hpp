// The built-in games' scripted experts: a one-step lookahead through the game's own frame
// function. The RAM is the whole state and the game is deterministic given it, so the expert can
// try each action on a copy: hold it for `Horizon` frames (or for one agent step, then wait),
// and score the copy by the reward
// gained, a large penalty per life lost, and the game's `potential` (how promising the position
// is: the paddle under the ball's landing point, the distance to the next fruit). It plays well,
// not perfectly: the horizon is short and an `epsilon` share of its actions is random.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "hoil/core/random.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

template <typename Game, int Horizon = 16>
class LookaheadExpert {
public:
  static constexpr double life_penalty = 1000.0;
  static constexpr double default_epsilon = 0.05;

  explicit LookaheadExpert(std::uint64_t seed, double epsilon = default_epsilon) : rng_(seed), epsilon_(epsilon) {}

  int act(const RamBytes& ram) {
    if (rng_.uniform() < epsilon_) return int(rng_.below(Game::action_count));
    int best = 0;
    double best_value = 0.0;
    for (int action = 0; action < int(Game::action_count); ++action) {
      const double value = outcome(ram, action);
      if (action == 0 || value > best_value) {
        best = action;
        best_value = value;
      }
    }
    return best;
  }

private:
  // The better of two plans: `action` for the whole horizon, or for one agent step (4 frames)
  // and then NOOP (walk up to the ladder, then wait).
  static double outcome(const RamBytes& ram, int action) {
    return std::max(rollout(ram, action, Horizon), rollout(ram, action, 4));
  }

  static double rollout(const RamBytes& ram, int action, int held) {
    RamBytes trial = ram;
    const int lives = Game::lives(trial);
    double reward = 0.0;
    for (int frame = 0; frame < Horizon && !Game::game_over(trial); ++frame) {
      reward += Game::frame(trial, frame < held ? action : 0);
      if (Game::lives(trial) < lives) break;
    }
    return reward - life_penalty * (lives - Game::lives(trial)) + Game::potential(trial);
  }

  Rng rng_;
  double epsilon_;
};

}  // namespace hoil::arcade
