// Global gradient-norm clipping against a direct computation: the norm it returns, the scaled
// gradients (direction kept, norm = max_norm), and gradients under the bound left untouched.
#include "hoil/rl/gradient_clipping.hpp"

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "check.hpp"
#include "hoil/core/random.hpp"

namespace {

double direct_squared_norm(const std::vector<std::vector<float>>& groups) {
  double s = 0;
  for (const auto& g : groups) {
    for (const float x : g) s += double(x) * double(x);
  }
  return s;
}

}  // namespace

int main() {
  return hoil::test::run("gradient_clipping_test", [] {
    hoil::Rng rng(7);
    // Sizes that are not multiples of the lane count, and an empty group (a head without parameters).
    std::vector<std::vector<float>> groups{std::vector<float>(4545), std::vector<float>(0), std::vector<float>(37),
                                           std::vector<float>(4417)};
    for (auto& g : groups) {
      for (float& x : g) x = float(rng.normal());
    }
    const std::vector<std::vector<float>> original = groups;
    const double expected = std::sqrt(direct_squared_norm(groups));

    // Under the bound: the norm is reported and nothing changes.
    {
      auto copy = groups;
      const double norm = hoil::rl::clip_gradient_norm<float>(
          {std::span<float>(copy[0]), std::span<float>(copy[1]), std::span<float>(copy[2]), std::span<float>(copy[3])},
          2 * expected);
      HOIL_CHECK(std::abs(norm - expected) <= 1e-12 * expected);
      HOIL_CHECK(copy == original);
    }
    // Over the bound: scaled to norm 0.5, every component by the same factor.
    {
      const double norm =
          hoil::rl::clip_gradient_norm<float>({std::span<float>(groups[0]), std::span<float>(groups[1]),
                                               std::span<float>(groups[2]), std::span<float>(groups[3])},
                                              0.5);
      HOIL_CHECK(std::abs(norm - expected) <= 1e-12 * expected);
      HOIL_CHECK(std::abs(std::sqrt(direct_squared_norm(groups)) - 0.5) < 1e-5);
      const double factor = 0.5 / expected;
      for (std::size_t k = 0; k < groups.size(); ++k) {
        for (std::size_t i = 0; i < groups[k].size(); ++i) {
          HOIL_CHECK(std::abs(double(groups[k][i]) - factor * double(original[k][i])) <=
                     1e-6 * std::abs(original[k][i]) + 1e-12);
        }
      }
    }
    // A bound that is not positive and finite is refused (a negative one flipped the gradient, a
    // NaN one clipped nothing), and the gradient is left as it was.
    for (const double bad : {-1.0, 0.0, std::nan(""), HUGE_VAL}) {
      auto copy = original;
      HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::rl::clip_gradient_norm<float>({std::span<float>(copy[0])}, bad),
                        "max_norm must be positive and finite");
      HOIL_CHECK(copy == original);
    }
  });
}
