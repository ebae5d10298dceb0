// Binary cross-entropy on logits: closed forms, finite differences, saturation at |z| = 100.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "finite_difference.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

int main() {
  return hoil::test::run("test_loss_bce", [] {
    // Closed form: positives -log sigmoid(z) = log(1 + e^-z), negatives log(1 + e^z).
    std::vector<double> z{-2.0, -0.5, 0.0, 0.3, 1.7, 4.0};
    std::vector<double> dz(z.size());
    const auto zl = hl::logits<0>(z, dz, "z");
    {
      const auto loss = hl::mean(hl::bce(zl, hl::class_label::positive));
      const double value = loss.evaluate();
      double expected = 0;
      for (const double v : z) expected += std::log(1 + std::exp(-v)) / 6;
      HOIL_CHECK_CLOSE(value, expected, 1e-14, 0);
      for (std::size_t i = 0; i < z.size(); ++i) {
        HOIL_CHECK_CLOSE(dz[i], (1 / (1 + std::exp(-z[i])) - 1) / 6, 1e-13, 1e-16);
      }
    }
    {
      const auto loss = hl::mean(hl::bce(zl, hl::class_label::negative));
      const double value = loss.evaluate();
      double expected = 0;
      for (const double v : z) expected += std::log(1 + std::exp(v)) / 6;
      HOIL_CHECK_CLOSE(value, expected, 1e-14, 0);
      for (std::size_t i = 0; i < z.size(); ++i) {
        HOIL_CHECK_CLOSE(dz[i], 1 / (1 + std::exp(-z[i])) / 6, 1e-13, 1e-16);
      }
    }
    // Soft label, per-sample labels and a scalar factor, against finite differences.
    {
      const auto loss = 0.5 * hl::mean(hl::bce(zl, 0.3));
      loss.evaluate();
      const std::vector<double> analytic = dz;
      hoil::test::check_finite_differences("soft label", z, analytic, [&] { return loss.evaluate(); });
    }
    {
      const std::vector<double> y{0, 1, 0.25, 1, 0, 0.5};
      const auto loss = hl::mean(3.0 * hl::bce(zl, hl::constant(y, "labels")));
      const double value = loss.evaluate();
      double expected = 0;
      for (std::size_t i = 0; i < z.size(); ++i) {
        const double p = 1 / (1 + std::exp(-z[i]));
        expected += 3 * (-y[i] * std::log(p) - (1 - y[i]) * std::log(1 - p)) / 6;
      }
      HOIL_CHECK_CLOSE(value, expected, 1e-13, 0);
      const std::vector<double> analytic = dz;
      hoil::test::check_finite_differences("per-sample labels", z, analytic, [&] { return loss.evaluate(); });
    }
    // Saturation: in float, logits of +-100 give the exact limits (0 or |z|, slopes 0 or +-1/n).
    {
      std::vector<float> zf{100.f, -100.f, 100.f, -100.f};
      std::vector<float> g(4);
      const auto pos = hl::mean(hl::bce(hl::logits<0>(zf, g), hl::class_label::positive));
      const float value = pos.evaluate();
      HOIL_CHECK(std::isfinite(value) && hoil::test::all_finite(g));
      HOIL_CHECK_CLOSE(value, 50.0, 1e-6, 0);  // (0 + 100 + 0 + 100) / 4
      HOIL_CHECK_CLOSE(g[0], 0.0, 0, 1e-30);
      HOIL_CHECK_CLOSE(g[1], -0.25, 1e-7, 0);
      const auto neg = hl::mean(hl::bce(hl::logits<0>(zf, g), hl::class_label::negative));
      HOIL_CHECK_CLOSE(neg.evaluate(), 50.0, 1e-6, 0);
      HOIL_CHECK(hoil::test::all_finite(g));
      HOIL_CHECK_CLOSE(g[0], 0.25, 1e-7, 0);
      HOIL_CHECK_CLOSE(g[1], 0.0, 0, 1e-30);
    }
    // Far beyond: |z| = 1000 in double stays exact as well.
    {
      std::vector<double> big{1000, -1000};
      std::vector<double> g(2);
      const auto loss = hl::mean(hl::bce(hl::logits<0>(big, g), hl::class_label::positive));
      HOIL_CHECK_CLOSE(loss.evaluate(), 500.0, 1e-15, 0);
      HOIL_CHECK_CLOSE(g[1], -0.5, 1e-15, 0);
    }
  });
}
