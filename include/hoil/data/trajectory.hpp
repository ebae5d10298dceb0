// One episode in memory, in hoil's batch convention (one column per step, hoil/core/matrix.hpp).
//
// An episode of T steps has T + 1 observations per view, as Minari stores them: the T observations
// the actions were taken from, then the final one (reached by the last action; truncation
// bootstraps from it). Actions, rewards and the two end flags have T entries each: entry t is what
// happened on the step from observation t to observation t + 1.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "hoil/core/matrix.hpp"
#include "hoil/data/spec.hpp"

namespace hoil::data {

using ActionIndices = Eigen::Matrix<std::int64_t, 1, Eigen::Dynamic>;
using Rewards = Eigen::Matrix<double, Eigen::Dynamic, 1>;
// 0 or 1 per step; a byte rather than bool so that any value read from a file can be held and
// checked instead of being undefined behaviour.
using Flags = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>;

struct Episode {
  // The seed the episode's reset was given (Minari's episode attribute `seed`).
  std::uint64_t seed = 0;
  // Indexed by index(View): features x (T + 1); a view the dataset does not have stays 0 x 0.
  std::array<Matrix<float>, view_count> observations;
  // Continuous actions: action size x T, and `action_indices` stays empty. Discrete actions:
  // `action_indices` (1 x T) and `actions` stays empty.
  Matrix<float> actions;
  ActionIndices action_indices;
  Rewards rewards;
  Flags terminations;
  Flags truncations;

  [[nodiscard]] Eigen::Index steps() const noexcept { return rewards.size(); }
  [[nodiscard]] Matrix<float>& view(View v) noexcept { return observations[index(v)]; }
  [[nodiscard]] const Matrix<float>& view(View v) const noexcept { return observations[index(v)]; }
};

}  // namespace hoil::data
