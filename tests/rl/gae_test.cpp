// GAE against a case computed by hand: two copies over three steps, one episode terminating,
// one truncated (bootstrapping from the final observation's value), and the last step
// bootstrapping from the value after the rollout.
#include <vector>

#include "check.hpp"
#include "hoil/rl/gae.hpp"

int main() {
  return hoil::test::run("gae_test", [] {
    using hoil::rl::compute_gae;
    const double g = 0.9, l = 0.8;
    // time-major: index t * 2 + n
    const std::vector<double> rewards{1, 2, 3, 4, 5, 6};
    const std::vector<double> values{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
    const std::vector<std::uint8_t> terminated{0, 0, 1, 0, 0, 0};  // copy 0 terminates at t = 1
    const std::vector<std::uint8_t> truncated{0, 1, 0, 0, 0, 0};   // copy 1 truncated at t = 0
    const std::vector<double> truncation_values{0, 7.0, 0, 0, 0, 0};
    const std::vector<double> last{10.0, 20.0};
    std::vector<double> adv(6), ret(6);
    compute_gae<double>({.steps = 3, .copies = 2, .rewards = rewards, .values = values, .terminated = terminated,
                         .truncated = truncated, .truncation_values = truncation_values, .last_values = last},
                        {.gamma = g, .lambda = l}, adv, ret);
    // copy 0: t2 delta = 5 + g*10 - 2.5; t1 terminates: delta = 3 - 1.5, no recursion; t0 delta = 1 + g*1.5 - 0.5
    const double c0_t2 = 5 + g * 10 - 2.5;
    const double c0_t1 = 3 - 1.5;
    const double c0_t0 = (1 + g * 1.5 - 0.5) + g * l * c0_t1;
    // copy 1: t2 delta = 6 + g*20 - 3; t1 = (4 + g*3 - 2) + gl*t2; t0 truncated: 2 + g*7 - 1, no recursion
    const double c1_t2 = 6 + g * 20 - 3;
    const double c1_t1 = (4 + g * 3 - 2) + g * l * c1_t2;
    const double c1_t0 = 2 + g * 7 - 1;
    const std::vector<double> expected{c0_t0, c1_t0, c0_t1, c1_t1, c0_t2, c1_t2};
    for (std::size_t i = 0; i < 6; ++i) {
      HOIL_CHECK_CLOSE(adv[i], expected[i], 1e-14, 1e-14);
      HOIL_CHECK_CLOSE(ret[i], expected[i] + values[i], 1e-14, 1e-14);
    }
    std::vector<double> short_buffer(5);
    HOIL_CHECK_THROWS(hoil::invalid_argument,
                      compute_gae<double>({.steps = 3, .copies = 2, .rewards = rewards, .values = values,
                                           .terminated = terminated, .truncated = truncated,
                                           .truncation_values = truncation_values, .last_values = last},
                                          {}, short_buffer, ret),
                      "compute_gae: advantages: expected 6, got 5");
  });
}
