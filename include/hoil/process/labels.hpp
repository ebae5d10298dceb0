// The three-way label of a sample from a discriminator D and a rejection model g (DESIGN.md):
// I[D] * g with I[D] = +1 if D > 0.5 else -1 and g thresholded at 0.5:
//   +1  H, a latent demonstration (expert-like and covered),
//    0  O, an observed demonstration region (not covered: the model abstains),
//   -1  N, non-expert (covered, not expert-like).
#pragma once

#include <cstdint>

namespace hoil::process {

enum class Region : std::int8_t { non_expert = -1, observed = 0, latent = 1 };

// d and g are probabilities (sigmoids of the logits).
[[nodiscard]] constexpr Region region_of(double d, double g, double d_threshold = 0.5, double g_threshold = 0.5) noexcept {
  if (!(g > g_threshold)) return Region::observed;
  return d > d_threshold ? Region::latent : Region::non_expert;
}

}  // namespace hoil::process
