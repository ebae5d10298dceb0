// Generalised advantage estimation (Schulman et al. 2016, eq. 16) over a rollout of T steps of N
// environment copies, stored time-major (index t * N + n).
//
//   delta_t = r_t + gamma * V_next - V(s_t),  A_t = delta_t + gamma * lambda * (1 - done_t) * A_{t+1}
//
// where V_next is V(s_{t+1}) inside an episode, 0 after a termination (the task ended: nothing
// follows), and the value of the final observation after a truncation (the time limit cut off an
// episode that would have gone on, so its future is bootstrapped, not zero). Returns = A + V.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hoil/core/error.hpp"

namespace hoil::rl {

struct GaeSettings {
  double gamma = 0.99;
  double lambda = 0.95;
};

template <typename T>
struct GaeInputs {
  std::size_t steps = 0;   // T
  std::size_t copies = 0;  // N
  std::span<const T> rewards;           // T * N
  std::span<const T> values;            // T * N: V(s_t)
  std::span<const std::uint8_t> terminated;  // T * N
  std::span<const std::uint8_t> truncated;   // T * N
  std::span<const T> truncation_values;      // T * N: V(final observation) where truncated, else unused
  std::span<const T> last_values;            // N: V(s_T), the observation after the last step
};

// Writes advantages and returns (T * N each).
template <typename T>
void compute_gae(const GaeInputs<T>& in, const GaeSettings& settings, std::span<T> advantages, std::span<T> returns) {
  const std::size_t total = in.steps * in.copies;
  for (const auto& [what, size] : {std::pair{"rewards", in.rewards.size()}, std::pair{"values", in.values.size()},
                                   std::pair{"terminated", in.terminated.size()},
                                   std::pair{"truncated", in.truncated.size()},
                                   std::pair{"truncation_values", in.truncation_values.size()},
                                   std::pair{"advantages", advantages.size()}, std::pair{"returns", returns.size()}}) {
    require_size(size, total, "compute_gae: ", what);
  }
  require_size("compute_gae: last_values", in.last_values.size(), in.copies);
  const T gamma = T(settings.gamma), gamma_lambda = T(settings.gamma * settings.lambda);
  for (std::size_t n = 0; n < in.copies; ++n) {
    T next_advantage = 0;
    T next_value = in.last_values[n];
    for (std::size_t t = in.steps; t-- > 0;) {
      const std::size_t i = t * in.copies + n;
      const bool done = in.terminated[i] != 0 || in.truncated[i] != 0;
      T bootstrap = next_value;
      if (in.terminated[i] != 0) bootstrap = 0;
      else if (in.truncated[i] != 0) bootstrap = in.truncation_values[i];
      const T delta = in.rewards[i] + gamma * bootstrap - in.values[i];
      next_advantage = delta + (done ? T(0) : gamma_lambda * next_advantage);
      advantages[i] = next_advantage;
      returns[i] = next_advantage + in.values[i];
      next_value = in.values[i];
    }
  }
}

}  // namespace hoil::rl
