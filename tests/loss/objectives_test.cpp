// The IWRE and GAIL objectives: finite differences in every input (including the coupling of
// all samples through the coverage), one expression against several evaluated steps, D1/g1's
// stopped gradient, and finiteness at logits of +-100 in float.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "finite_difference.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

namespace {

std::vector<double> random_batch(hoil::Rng& rng, std::size_t n, double scale) {
  std::vector<double> v(n);
  for (auto& x : v) x = scale * rng.normal();
  return v;
}

}  // namespace

int main() {
  return hoil::test::run("test_loss_objectives", [] {
    hoil::Rng rng(7);
    std::vector<double> zp = random_batch(rng, 6, 1.5), zn = random_batch(rng, 5, 1.5);
    std::vector<double> sp = random_batch(rng, 6, 1.0), sn = random_batch(rng, 5, 1.0);
    std::vector<double> z1 = random_batch(rng, 6, 2.0);
    z1[0] = 5.0;  // beyond log 20: clipped
    std::vector<double> dzp(6), dzn(5), dsp(6), dsn(5);
    const auto zpl = hl::logits<0>(zp, dzp, "D2 on initial data");
    const auto znl = hl::logits<1>(zn, dzn, "D2 on pi_2 samples");
    const auto spl = hl::logits<2>(sp, dsp, "g2 on initial data");
    const auto snl = hl::logits<3>(sn, dsn, "g2 on pi_2 samples");

    // D2/g2 (eqs. 9 + 17) with both rejection forms.
    for (const auto rejection : {hl::rejection_options<double>{}, hl::selectivenet_options<double>()}) {
      const auto loss = hl::iwre_d2_g2_objective(zpl, znl, spl, snl, z1, {hl::default_weight_bound, rejection});
      const double value = loss.evaluate();
      const std::vector<double> a = dzp, b = dzn, c = dsp, d = dsn;
      const auto again = [&] { return loss.evaluate(); };
      hoil::test::check_finite_differences("D2 initial", zp, a, again);
      hoil::test::check_finite_differences("D2 learner", zn, b, again);
      hoil::test::check_finite_differences("g2 initial", sp, c, again);
      hoil::test::check_finite_differences("g2 learner", sn, d, again);

      // The same loss in several steps, each with its own gradient buffers, summed.
      std::vector<double> e9p(6), e9n(5), e17p(6), e17n(5), e17sp(6), e17sn(5);
      const auto w = hl::importance_weights(z1);
      const auto eq9 = hl::mean(w * hl::bce(hl::logits<0>(zp, e9p), hl::class_label::positive)) +
                       hl::mean(hl::bce(hl::logits<1>(zn, e9n), hl::class_label::negative));
      const auto eq17 = hl::rejection_loss(
          rejection, hl::covered(w * hl::bce(hl::logits<0>(zp, e17p), hl::class_label::positive), hl::logits<2>(sp, e17sp)),
          hl::covered(hl::bce(hl::logits<1>(zn, e17n), hl::class_label::negative), hl::logits<3>(sn, e17sn)));
      const double v9 = eq9.evaluate();
      const double v17 = eq17.evaluate();
      HOIL_CHECK_CLOSE(v9 + v17, value, 1e-14, 0);
      loss.evaluate();
      for (std::size_t i = 0; i < 6; ++i) {
        HOIL_CHECK_CLOSE(e9p[i] + e17p[i], dzp[i], 1e-13, 1e-16);
        HOIL_CHECK_CLOSE(e17sp[i], dsp[i], 1e-13, 1e-16);
      }
      for (std::size_t i = 0; i < 5; ++i) {
        HOIL_CHECK_CLOSE(e9n[i] + e17n[i], dzn[i], 1e-13, 1e-16);
        HOIL_CHECK_CLOSE(e17sn[i], dsn[i], 1e-13, 1e-16);
      }
    }

    // GAIL's discriminator against the closed form.
    {
      const auto loss = hl::gail_discriminator_objective(zpl, znl);
      double expected = 0;
      for (const double z : zp) expected += std::log1p(std::exp(-z)) / 6;
      for (const double z : zn) expected += std::log1p(std::exp(z)) / 5;
      HOIL_CHECK_CLOSE(loss.evaluate(), expected, 1e-13, 0);
      for (std::size_t i = 0; i < 5; ++i) HOIL_CHECK_CLOSE(dzn[i], 1 / (1 + std::exp(-zn[i])) / 5, 1e-13, 0);
    }

    // D1/g1: D1's gradient is eq. 5's alone (the rejection loss reads D1 detached), g1's is eq. 17's.
    {
      const auto loss = hl::iwre_d1_g1_objective(zpl, znl, spl, snl);
      loss.evaluate();
      const std::vector<double> d1p = dzp, g1p = dsp, g1n = dsn;
      std::vector<double> e5p(6), e5n(5);
      hl::gail_discriminator_objective(hl::logits<0>(zp, e5p), hl::logits<1>(zn, e5n)).evaluate();
      for (std::size_t i = 0; i < 6; ++i) HOIL_CHECK_CLOSE(d1p[i], e5p[i], 1e-14, 1e-17);
      const auto again = [&] { return loss.evaluate(); };
      hoil::test::check_finite_differences("g1 demonstrations", sp, g1p, again);
      hoil::test::check_finite_differences("g1 initial", sn, g1n, again);
    }

    // Float at +-100 everywhere: finite value and gradients.
    {
      std::vector<float> a{100.f, -100.f, 100.f, -100.f}, b{-100.f, 100.f, 100.f}, s1{100.f, -100.f, -100.f, 100.f},
          s2{-100.f, -100.f, 100.f}, d1{100.f, -100.f, -100.f, 100.f};
      std::vector<float> ga(4), gb(3), gs1(4), gs2(3);
      const auto loss = hl::iwre_d2_g2_objective(hl::logits<0>(a, ga), hl::logits<1>(b, gb), hl::logits<2>(s1, gs1),
                                                 hl::logits<3>(s2, gs2), d1);
      const float value = loss.evaluate();
      HOIL_CHECK(std::isfinite(value));
      HOIL_CHECK(hoil::test::all_finite(ga) && hoil::test::all_finite(gb) && hoil::test::all_finite(gs1) &&
                 hoil::test::all_finite(gs2));
      // Same numbers in double: float is exact in these limits up to rounding.
      std::vector<double> ad(a.begin(), a.end()), bd(b.begin(), b.end()), s1d(s1.begin(), s1.end()),
          s2d(s2.begin(), s2.end()), d1d(d1.begin(), d1.end()), gad(4), gbd(3), gs1d(4), gs2d(3);
      const double reference = hl::iwre_d2_g2_objective(hl::logits<0>(ad, gad), hl::logits<1>(bd, gbd), hl::logits<2>(s1d, gs1d),
                                                        hl::logits<3>(s2d, gs2d), d1d)
                                   .evaluate();
      HOIL_CHECK_CLOSE(value, reference, 1e-6, 0);
      for (std::size_t i = 0; i < 4; ++i) {
        HOIL_CHECK_CLOSE(ga[i], gad[i], 1e-5, 1e-30);
        HOIL_CHECK_CLOSE(gs1[i], gs1d[i], 1e-5, 1e-30);
      }
    }
  });
}
