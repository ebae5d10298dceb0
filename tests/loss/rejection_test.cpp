// Rejection (eqs. 17-19): values against the closed forms, gradients against finite differences
// (they couple every sample through the coverage mean(g)), both forms, saturation, composition.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "finite_difference.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

namespace {

double sigmoid(double s) { return 1 / (1 + std::exp(-s)); }
double softplus(double z) { return std::log(1 + std::exp(z)); }

struct closed_form {
  double value;
};

// Eq. 17 over segments of (z, s, label) computed the direct way.
double reference(const std::vector<double>& zp, const std::vector<double>& sp, const std::vector<double>& zn,
                 const std::vector<double>& sn, double c, double lambda, bool divide) {
  double g = 0, lg = 0;
  for (std::size_t i = 0; i < zp.size(); ++i) {
    g += sigmoid(sp[i]);
    lg += softplus(-zp[i]) * sigmoid(sp[i]);
  }
  for (std::size_t i = 0; i < zn.size(); ++i) {
    g += sigmoid(sn[i]);
    lg += softplus(zn[i]) * sigmoid(sn[i]);
  }
  const double m = static_cast<double>(zp.size() + zn.size());
  const double h = std::max(0.0, c - g / m);
  return (divide ? lg / g : lg / m) + lambda * h * h;
}

}  // namespace

int main() {
  return hoil::test::run("test_loss_rejection", [] {
    std::vector<double> zp{0.4, -1.2, 2.0, 0.1}, sp{-0.3, 1.5, -2.0, 0.2};
    std::vector<double> zn{-0.7, 1.1, 0.5}, sn{0.9, -1.4, -0.6};
    std::vector<double> dzp(4), dsp(4), dzn(3), dsn(3);
    const auto zpl = hl::logits<0>(zp, dzp, "zp");
    const auto spl = hl::logits<1>(sp, dsp, "sp");
    const auto znl = hl::logits<2>(zn, dzn, "zn");
    const auto snl = hl::logits<3>(sn, dsn, "sn");
    const auto lp = hl::bce(zpl, hl::class_label::positive);
    const auto ln = hl::bce(znl, hl::class_label::negative);

    // Coverage here is about 0.43 < c = 0.8, so the penalty is active and its gradient matters.
    for (const auto options : {hl::rejection_options<double>{}, hl::selectivenet_options<double>(),
                               hl::rejection_options<double>{0.3, 2.0, hl::rejection_form::paper}}) {
      const bool divide = options.form == hl::rejection_form::paper;
      const auto loss = hl::rejection_loss(options, hl::covered(lp, spl), hl::covered(ln, snl));
      const double value = loss.evaluate();
      HOIL_CHECK_CLOSE(value, reference(zp, sp, zn, sn, options.coverage, options.lambda, divide), 1e-13, 0);
      const std::vector<double> gzp = dzp, gsp = dsp, gzn = dzn, gsn = dsn;
      const auto again = [&] { return loss.evaluate(); };
      hoil::test::check_finite_differences("d/dzp", zp, gzp, again);
      hoil::test::check_finite_differences("d/dsp", sp, gsp, again);
      hoil::test::check_finite_differences("d/dzn", zn, gzn, again);
      hoil::test::check_finite_differences("d/dsn", sn, gsn, again);
    }

    // Closed-form gradient of one sample (paper form, penalty inactive with c = 0.1):
    // dL/ds_i = (l_i - Q/G) / G * g_i (1 - g_i), dL/dz_i = g_i / G * (sigmoid(z_i) - 1).
    {
      const auto loss = hl::rejection_loss(hl::rejection_options<double>{0.1, 1.0}, hl::covered(lp, spl));
      loss.evaluate();
      double g = 0, lg = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        g += sigmoid(sp[i]);
        lg += softplus(-zp[i]) * sigmoid(sp[i]);
      }
      const double gi = sigmoid(sp[2]);
      HOIL_CHECK_CLOSE(dsp[2], (softplus(-zp[2]) - lg / g) / g * gi * (1 - gi), 1e-12, 0);
      HOIL_CHECK_CLOSE(dzp[2], gi / g * (sigmoid(zp[2]) - 1), 1e-12, 0);
    }

    // Eq. 17 in one term equals eq. 19 plus the penalty as two terms, and as two evaluations.
    {
      const hl::rejection_options<double> options{};
      const auto one = hl::rejection_loss(options, hl::covered(lp, spl), hl::covered(ln, snl));
      const double v1 = one.evaluate();
      const std::vector<double> a = dsp, b = dzn, a_z = dzp, b_s = dsn;
      const auto two = hl::covered_risk(hl::covered(lp, spl), hl::covered(ln, snl)) + hl::coverage_penalty(options, spl, snl);
      const double v2 = two.evaluate();
      HOIL_CHECK_CLOSE(v2, v1, 1e-15, 0);
      for (std::size_t i = 0; i < 4; ++i) HOIL_CHECK_CLOSE(dsp[i], a[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 4; ++i) HOIL_CHECK_CLOSE(dzp[i], a_z[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 3; ++i) HOIL_CHECK_CLOSE(dzn[i], b[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 3; ++i) HOIL_CHECK_CLOSE(dsn[i], b_s[i], 1e-14, 1e-17);
      std::vector<double> risk_sp(4), risk_sn(3), pen_sp(4), pen_sn(3), rzp(4), rzn(3);
      const auto risk = hl::covered_risk(hl::covered(hl::bce(hl::logits<0>(zp, rzp), hl::class_label::positive),
                                                     hl::logits<1>(sp, risk_sp)),
                                         hl::covered(hl::bce(hl::logits<2>(zn, rzn), hl::class_label::negative),
                                                     hl::logits<3>(sn, risk_sn)));
      const auto penalty = hl::coverage_penalty(options, hl::logits<1>(sp, pen_sp), hl::logits<3>(sn, pen_sn));
      HOIL_CHECK_CLOSE(risk.evaluate() + penalty.evaluate(), v1, 1e-15, 0);
      for (std::size_t i = 0; i < 4; ++i) HOIL_CHECK_CLOSE(risk_sp[i] + pen_sp[i], a[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 4; ++i) HOIL_CHECK_CLOSE(rzp[i], a_z[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 3; ++i) HOIL_CHECK_CLOSE(risk_sn[i] + pen_sn[i], b_s[i], 1e-14, 1e-17);
      for (std::size_t i = 0; i < 3; ++i) HOIL_CHECK_CLOSE(rzn[i], b[i], 1e-14, 1e-17);
    }

    // Saturated rejection logits in float: everything rejected (s = -100) and everything
    // covered (s = +100) keep value and gradients finite, with the limits of the closed form.
    {
      std::vector<float> z{100.f, -100.f, 3.f, -3.f}, s(4), gz(4), gs(4);
      const auto zl = hl::logits<0>(z, gz);
      const auto sl = hl::logits<1>(s, gs);
      const auto loss = hl::rejection_loss(hl::rejection_options<float>{}, hl::covered(hl::bce(zl, hl::class_label::positive), sl));
      for (const float level : {100.f, -100.f}) {
        for (auto& v : s) v = level;
        const float value = loss.evaluate();
        HOIL_CHECK(std::isfinite(value) && hoil::test::all_finite(gz) && hoil::test::all_finite(gs));
        // All g equal: the covered risk is the plain mean of the losses; coverage 1 or 0.
        double mean_l = 0;
        for (const float v : z) mean_l += std::log1p(std::exp(-static_cast<double>(v))) / 4;
        const double h = level > 0 ? 0.0 : 0.8;
        HOIL_CHECK_CLOSE(value, mean_l + h * h, 1e-5, 0);
        HOIL_CHECK_CLOSE(gz[1], -0.25, 1e-5, 0);
      }
    }
    // Nearly everything rejected (s around -60): float takes the rescaled path, double does not;
    // both must agree with each other to float precision.
    {
      const std::vector<double> zd{0.5, -1.0, 2.0, 0.0}, sd{-60.0, -62.5, -65.0, -61.0};
      std::vector<double> zdd = zd, sdd = sd, gzd(4), gsd(4);
      std::vector<float> zf(zd.begin(), zd.end()), sf(sd.begin(), sd.end()), gzf(4), gsf(4);
      const auto ld = hl::rejection_loss(hl::rejection_options<double>{},
                                         hl::covered(hl::bce(hl::logits<0>(zdd, gzd), hl::class_label::positive), hl::logits<1>(sdd, gsd)));
      const auto lf = hl::rejection_loss(hl::rejection_options<float>{},
                                         hl::covered(hl::bce(hl::logits<0>(zf, gzf), hl::class_label::positive), hl::logits<1>(sf, gsf)));
      HOIL_CHECK_CLOSE(lf.evaluate(), ld.evaluate(), 1e-5, 0);
      for (std::size_t i = 0; i < 4; ++i) {
        HOIL_CHECK_CLOSE(gzf[i], gzd[i], 1e-5, 1e-30);
        HOIL_CHECK_CLOSE(gsf[i], gsd[i], 1e-4, 1e-30);
      }
      const std::vector<double> analytic = gsd;
      hoil::test::check_finite_differences("d/ds rejected", sdd, analytic, [&] { return ld.evaluate(); }, 1e-5, 1e-5, 1e-12);
    }
  });
}
