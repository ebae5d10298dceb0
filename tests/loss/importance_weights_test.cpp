// Importance weights alpha = exp(z1), clipped at the bound and normalised to mean 1; weighted
// cross-entropy against closed forms and finite differences; extreme D1 logits.
#include <algorithm>
#include <cmath>
#include <vector>

#include "check.hpp"
#include "finite_difference.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

int main() {
  return hoil::test::run("test_loss_importance_weights", [] {
    const std::vector<double> z1{-1.0, 0.5, 2.0, 4.0, 0.0};  // exp(4) = 54.6 is clipped at 20
    std::vector<double> expected(z1.size());
    double total = 0;
    for (std::size_t i = 0; i < z1.size(); ++i) total += expected[i] = std::min(std::exp(z1[i]), 20.0);
    for (auto& w : expected) w *= static_cast<double>(z1.size()) / total;

    // The default bound's clip point is its logarithm, kept as a constant.
    HOIL_CHECK(hl::default_log_weight_bound == std::log(hl::default_weight_bound));
    // The weights alone: mean(w * 1) through a constant batch of ones is 1.
    std::vector<double> z2{0.3, -0.8, 1.5, -2.0, 0.7}, dz2(5);
    const auto weights = hl::importance_weights(z1);
    {
      const std::vector<double> ones(5, 1.0);
      const auto loss = hl::mean(weights * hl::constant(ones, "ones"));
      HOIL_CHECK_CLOSE(loss.evaluate(), 1.0, 1e-14, 0);
    }
    // Weighted BCE: value and gradient w_i (sigmoid(z_i) - 1) / n; weights are constants in z2.
    {
      const auto loss = hl::mean(weights * hl::bce(hl::logits<0>(z2, dz2), hl::class_label::positive));
      const double value = loss.evaluate();
      double v = 0;
      for (std::size_t i = 0; i < 5; ++i) {
        v += expected[i] * std::log(1 + std::exp(-z2[i])) / 5;
        HOIL_CHECK_CLOSE(dz2[i], expected[i] * (1 / (1 + std::exp(-z2[i])) - 1) / 5, 1e-13, 0);
      }
      HOIL_CHECK_CLOSE(value, v, 1e-13, 0);
      const std::vector<double> analytic = dz2;
      hoil::test::check_finite_differences("weighted bce", z2, analytic, [&] { return loss.evaluate(); });
    }
    // Another bound; operand order does not matter.
    {
      const auto loss = hl::mean(hl::bce(hl::logits<0>(z2, dz2), hl::class_label::positive) * hl::importance_weights(z1, 2.0));
      double t = 0, v = 0;
      for (const double z : z1) t += std::min(std::exp(z), 2.0);
      for (std::size_t i = 0; i < 5; ++i) v += std::min(std::exp(z1[i]), 2.0) * 5 / t * std::log(1 + std::exp(-z2[i])) / 5;
      HOIL_CHECK_CLOSE(loss.evaluate(), v, 1e-13, 0);
    }
    // Extreme D1 logits in float: +-100 and a batch where every exp(z1) underflows.
    {
      std::vector<float> z2f{0.5f, -0.5f, 1.f, 2.f}, g(4);
      const std::vector<float> ones(4, 1.f);
      for (const std::vector<float>& z1f : {std::vector<float>{100.f, -100.f, 100.f, -100.f},
                                            std::vector<float>{-200.f, -201.f, -250.f, -200.f}}) {
        const auto loss = hl::mean(hl::importance_weights(z1f) * hl::bce(hl::logits<0>(z2f, g), hl::class_label::positive));
        const float value = loss.evaluate();
        HOIL_CHECK(std::isfinite(value) && hoil::test::all_finite(g));
        HOIL_CHECK_CLOSE(hl::mean(hl::importance_weights(z1f) * hl::constant(ones)).evaluate(), 1.0, 1e-6, 0);
      }
      // +-100: the clipped half shares the weight, w = (2, 0, 2, 0); -200/-201/-250/-200: the
      // ratios of exp(z1) survive, w_0 = w_3 = 4 / (2 + e^-1 + e^-50).
      const std::vector<float> plus_minus{100.f, -100.f, 100.f, -100.f};
      hl::mean(hl::importance_weights(plus_minus) * hl::bce(hl::logits<0>(z2f, g), hl::class_label::positive)).evaluate();
      for (std::size_t i = 0; i < 4; ++i) {  // dL/dz2_i = w_i (sigmoid(z2_i) - 1) / 4
        const double w = i % 2 == 0 ? 2.0 : 0.0;
        HOIL_CHECK_CLOSE(g[i], w * (1 / (1 + std::exp(-double(z2f[i]))) - 1) / 4, 1e-6, 1e-12);
      }
      const std::vector<float> z1f{-200.f, -201.f, -250.f, -200.f};
      const auto loss = hl::mean(hl::importance_weights(z1f) * hl::bce(hl::logits<0>(z2f, g), hl::class_label::positive));
      loss.evaluate();
      const double w0 = 4 / (2 + std::exp(-1.0) + std::exp(-50.0));
      HOIL_CHECK_CLOSE(g[0], w0 * (1 / (1 + std::exp(-0.5)) - 1) / 4, 1e-6, 0);
    }
    // The same weights in two terms are normalised once and identically.
    {
      std::vector<double> ds(5);
      std::vector<double> s{0.1, 0.2, -0.3, 0.4, 0.0};
      const auto l = weights * hl::bce(hl::logits<0>(z2, dz2), hl::class_label::positive);
      const auto loss = hl::mean(l) + hl::rejection_loss(hl::rejection_options<double>{}, hl::covered(l, hl::logits<1>(s, ds)));
      loss.evaluate();
      const std::vector<double> a = dz2, b = ds;
      hoil::test::check_finite_differences("shared weights, z", z2, a, [&] { return loss.evaluate(); });
      hoil::test::check_finite_differences("shared weights, s", s, b, [&] { return loss.evaluate(); });
    }
  });
}
