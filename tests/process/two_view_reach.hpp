// A two-view task small enough to learn in seconds: reach a goal on a line. The state is
// (position, goal); the expert's view O_E is the state itself, the learner's view O_L the pair
// (goal - position, goal + position), the same information in coordinates the learner must find
// for itself. The action is a velocity in [-1, 1] moving 0.2 a per step; reward -|position -
// goal|; 30 steps. Walking straight to the goal scores about -3, standing still about -20.
//
// Scripted policies (on O_E): the expert walks to the goal; the deliberately sub-optimal pi_1
// does so in half of its episodes and walks away from the goal in the other half, so its initial
// data are half expert-like and half not, which D1 can tell apart on O_E.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/process/hoil_data.hpp"

namespace hoil::test {

class TwoViewReach {
public:
  using state_type = std::array<float, 2>;  // position, goal
  using expert_space = Box<2>;
  using learner_space = Box<2>;
  using action_space = Box<1>;

  void reset(std::uint64_t seed) {
    Rng rng(seed);
    state_ = {float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))};
    steps_ = 0;
  }
  StepResult step(const action_space::value_type& action) {
    state_[0] += 0.2f * std::clamp(action[0], -1.0f, 1.0f);
    ++steps_;
    return {.reward = -std::abs(double(state_[0]) - double(state_[1])), .terminated = false, .truncated = steps_ == 30};
  }
  [[nodiscard]] const state_type& state() const noexcept { return state_; }
  [[nodiscard]] expert_space::value_type expert_view(const state_type& s) const { return s; }
  [[nodiscard]] learner_space::value_type learner_view(const state_type& s) const {
    return {s[1] - s[0], s[1] + s[0]};
  }

private:
  state_type state_{};
  int steps_ = 0;
};

static_assert(HeterogeneousEnvironment<TwoViewReach>);

[[nodiscard]] inline float walk_to_goal(const TwoViewReach::state_type& s) {
  return std::clamp((s[1] - s[0]) / 0.2f, -1.0f, 1.0f);
}

// Demonstrations of the expert (O_E; action) and initial data of pi_1 in both views, 20
// episodes each; `mean_return` of the expert and of pi_1 are reported.
struct TwoViewReachData {
  process::HoilData data;
  double expert_return = 0;
  double pi1_return = 0;
};

inline TwoViewReachData two_view_reach_data(std::uint64_t seed, std::size_t episodes = 20) {
  TwoViewReachData out;
  std::vector<float> demos, initial_e, initial_l;
  TwoViewReach env;
  Rng rng(seed);
  for (std::size_t e = 0; e < 2 * episodes; ++e) {
    const bool demonstration = e < episodes;
    const bool walks_away = !demonstration && e % 2 == 1;
    env.reset(rng.next());
    double total = 0;
    for (;;) {
      const auto s = env.state();
      const float a = walks_away ? -walk_to_goal(s) : walk_to_goal(s);
      const auto l = env.learner_view(s);
      if (demonstration) {
        demos.insert(demos.end(), {s[0], s[1], a});
      } else {
        initial_e.insert(initial_e.end(), {s[0], s[1], a});
        initial_l.insert(initial_l.end(), {l[0], l[1], a});
      }
      const StepResult r = env.step({a});
      total += r.reward;
      if (r.truncated) break;
    }
    (demonstration ? out.expert_return : out.pi1_return) += total / double(episodes);
  }
  const auto matrix = [](std::vector<float>& v) {
    return Matrix<float>(Eigen::Map<Matrix<float>>(v.data(), 3, Eigen::Index(v.size() / 3)));
  };
  out.data.demonstrations = matrix(demos);
  out.data.initial_expert = matrix(initial_e);
  out.data.initial_learner = matrix(initial_l);
  out.data.auxiliary_policy = [](const Matrix<float>& observations, Matrix<float>& actions) {
    // pi_1 as a deterministic policy: the expert-like half of its behaviour.
    actions.resize(1, observations.cols());
    for (Eigen::Index b = 0; b < observations.cols(); ++b) {
      actions(0, b) = walk_to_goal({observations(0, b), observations(1, b)});
    }
  };
  return out;
}

}  // namespace hoil::test
