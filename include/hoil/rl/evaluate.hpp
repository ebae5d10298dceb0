// The evaluation every learner reports: a policy's return on fixed episodes of an environment.
// Episode e is reset with Rng::derive(seed, e).next() and runs until it terminates, is
// truncated, or has taken `max_steps` steps; the return is the environment's own reward.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"

namespace hoil::rl {

inline constexpr std::size_t max_evaluation_steps = 100000;

// Each episode's return when `act(env)` gives the action for the environment's current state.
template <typename Env, typename Act>
std::vector<double> episode_returns(Env& env, std::size_t episodes, std::uint64_t seed, Act&& act,
                                    std::size_t max_steps = max_evaluation_steps) {
  std::vector<double> returns;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(Rng::derive(seed, e).next());
    double total = 0;
    for (std::size_t t = 0; t < max_steps; ++t) {
      const StepResult r = env.step(act(std::as_const(env)));
      if (!std::isfinite(r.reward)) [[unlikely]] {
        throw numeric_error(hoil::detail::concat("evaluation episode ", e, ", step ", t, ": the environment's reward is ", r.reward));
      }
      total += r.reward;
      if (r.terminated || r.truncated) break;
    }
    returns.push_back(total);
  }
  return returns;
}

}  // namespace hoil::rl
