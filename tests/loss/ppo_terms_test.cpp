// PPO terms: clipped surrogate on both sides of the clip range, value error, entropy bonus.
#include <algorithm>
#include <cmath>
#include <vector>

#include "check.hpp"
#include "finite_difference.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

int main() {
  return hoil::test::run("test_loss_ppo_terms", [] {
    // Ratios exp(logp - old): 1.5 and 0.6 (clipped unless the sign of A makes them the minimum),
    // 1.05 (inside the range).
    std::vector<double> logp{std::log(1.5), std::log(1.5), std::log(0.6), std::log(0.6), std::log(1.05)};
    const std::vector<double> old(5, 0.0);
    const std::vector<double> adv{2.0, -1.0, 1.5, -0.5, 3.0};
    std::vector<double> dlogp(5);
    const auto loss = hl::mean(hl::ppo_surrogate(hl::logits<0>(logp, dlogp, "logp"), old, adv, 0.2));
    const double value = loss.evaluate();
    // -min(rA, clip(r)A): 1.5*2 vs 1.2*2 -> -2.4 (clipped, slope 0); 1.5*-1 vs 1.2*-1 -> 1.5 (slope 1.5);
    // 0.6*1.5 vs 0.8*1.5 -> -0.9 (slope -0.9); 0.6*-0.5 vs 0.8*-0.5 -> 0.4 (clipped); 1.05*3 -> -3.15.
    HOIL_CHECK_CLOSE(value, (-2.4 + 1.5 - 0.9 + 0.4 - 3.15) / 5, 1e-13, 0);
    const double slopes[] = {0.0, 1.5, -0.9, 0.0, -3.15};
    for (std::size_t i = 0; i < 5; ++i) HOIL_CHECK_CLOSE(dlogp[i], slopes[i] / 5, 1e-13, 1e-16);
    const std::vector<double> analytic = dlogp;
    hoil::test::check_finite_differences("surrogate", logp, analytic, [&] { return loss.evaluate(); });

    // The whole PPO loss, against finite differences in each input.
    std::vector<double> v{0.5, -1.0, 2.0, 0.0, 1.0}, dv(5), h{1.2, 0.8, 1.0, 1.5, 0.9}, dh(5);
    const std::vector<double> ret{1.0, -0.5, 1.0, 0.5, 1.0};
    const auto ppo = hl::ppo_objective(hl::logits<0>(logp, dlogp), old, adv, hl::logits<1>(v, dv), ret, hl::logits<2>(h, dh),
                                       hl::ppo_options<double>{0.2, 0.5, 0.01});
    const double total = ppo.evaluate();
    double expected = value;
    for (std::size_t i = 0; i < 5; ++i) expected += 0.5 * 0.5 * (v[i] - ret[i]) * (v[i] - ret[i]) / 5 - 0.01 * h[i] / 5;
    HOIL_CHECK_CLOSE(total, expected, 1e-13, 0);
    for (std::size_t i = 0; i < 5; ++i) {
      HOIL_CHECK_CLOSE(dv[i], 0.5 * (v[i] - ret[i]) / 5, 1e-13, 1e-16);
      HOIL_CHECK_CLOSE(dh[i], -0.01 / 5, 1e-13, 0);
    }
    const std::vector<double> a = dlogp, b = dv, c = dh;
    const auto again = [&] { return ppo.evaluate(); };
    hoil::test::check_finite_differences("ppo logp", logp, a, again);
    hoil::test::check_finite_differences("ppo values", v, b, again);
    hoil::test::check_finite_differences("ppo entropies", h, c, again);
  });
}
