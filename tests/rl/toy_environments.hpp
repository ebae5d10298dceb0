// Two small tasks on which PPO must clearly beat a random policy within seconds.
#pragma once

#include <cmath>
#include <cstdint>

#include "hoil/core/environment.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"

namespace hoil::test {

// Reach a goal on a line: observation (position, goal), action a velocity in [-1, 1] moving
// 0.2 a per step, reward -|position - goal|, 30 steps. A random policy scores about -20, one
// that walks straight to the goal about -3.
class ReachGoal {
public:
  using observation_space = Box<2>;
  using action_space = Box<1>;

  void reset(std::uint64_t seed) {
    Rng rng(seed);
    position_ = rng.uniform(-1, 1);
    goal_ = rng.uniform(-1, 1);
    steps_ = 0;
  }
  StepResult step(const action_space::value_type& action) {
    position_ += 0.2 * std::clamp<double>(action[0], -1, 1);
    ++steps_;
    return {.reward = -std::abs(position_ - goal_), .terminated = false, .truncated = steps_ == 30};
  }
  [[nodiscard]] observation_space::value_type observation() const { return {float(position_), float(goal_)}; }

private:
  double position_ = 0, goal_ = 0;
  int steps_ = 0;
};

// A corridor of 8 cells: start at 0, actions left and right, +1 for reaching cell 7 (the episode
// terminates), 20 steps at most. A random walk rarely gets there in time; the best policy
// scores 1 every episode.
class Corridor {
public:
  using observation_space = Box<2>;
  using action_space = Discrete<2>;

  void reset(std::uint64_t) {
    cell_ = 0;
    steps_ = 0;
  }
  StepResult step(action_space::value_type action) {
    cell_ = std::clamp(cell_ + (action == 1 ? 1 : -1), 0, 7);
    ++steps_;
    const bool arrived = cell_ == 7;
    return {.reward = arrived ? 1.0 : 0.0, .terminated = arrived, .truncated = !arrived && steps_ == 20};
  }
  [[nodiscard]] observation_space::value_type observation() const { return {float(cell_) / 7, float(steps_) / 20}; }

private:
  int cell_ = 0;
  int steps_ = 0;
};

static_assert(SingleViewEnvironment<ReachGoal> && SingleViewEnvironment<Corridor>);

}  // namespace hoil::test
