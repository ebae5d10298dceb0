// Bad input gives hoil::invalid_argument naming what was wrong.
#include <cmath>
#include <limits>
#include <vector>

#include "check.hpp"
#include "hoil/loss.hpp"

namespace hl = hoil::loss;

int main() {
  return hoil::test::run("test_loss_errors", [] {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<float> z(4, 0.5f), dz(4), s(4, 0.f), ds(4), short_batch(3, 0.f), dshort(3), empty;
    const auto zl = hl::logits<0>(z, dz, "D2 logits");
    const auto sl = hl::logits<1>(s, ds, "g2 logits");

    // Batches of different lengths.
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::covered(hl::bce(zl, hl::class_label::positive), hl::logits<1>(short_batch, dshort, "g2 short")),
                      "different lengths: D2 logits has 4 samples, g2 short has 3");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::importance_weights(short_batch) * hl::bce(zl, hl::class_label::positive),
                      "different lengths");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::bce(zl, hl::constant(short_batch, "labels")), "labels has 3");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::logits<0>(z, dshort, "D2 logits"), "gradient buffer of D2 logits: expected 4, got 3");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::ppo_surrogate(zl, short_batch, z), "old log-probabilities has 3");

    // Empty batches.
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::logits<0>(empty, empty, "pi_2 logits"), "pi_2 logits: empty batch");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::importance_weights(empty), "empty batch");

    // c outside (0, 1], a negative lambda, a non-positive clip bound, a bad soft label or clip range.
    for (const float c : {0.f, -0.5f, 1.5f, nan}) {
      HOIL_CHECK_THROWS(hoil::invalid_argument,
                        hl::rejection_loss(hl::rejection_options<float>{c, 1.f}, hl::covered(hl::bce(zl, hl::class_label::positive), sl)),
                        "target coverage c must lie in (0, 1]");
    }
    HOIL_CHECK(hl::rejection_loss(hl::rejection_options<float>{1.f, 1.f}, hl::covered(hl::bce(zl, hl::class_label::positive), sl))
                   .evaluate() > 0);
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::coverage_penalty(hl::rejection_options<float>{0.8f, -1.f}, sl), "lambda");
    for (const double bound : {0.0, -3.0, std::nan("")}) {
      HOIL_CHECK_THROWS(hoil::invalid_argument, hl::importance_weights(z, bound), "clip bound must be positive");
    }
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::bce(zl, 1.5f), "bce label of D2 logits must lie in [0, 1]");
    // Per-sample labels too: three-way labels (-1, 0, +1) passed as they are would make the loss
    // unbounded below.
    const std::vector<float> three_way{1.f, -1.f, 0.f, 1.f}, soft{1.f, 0.25f, 0.f, 1.f};
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::bce(zl, hl::constant(three_way, "query labels")),
                      "bce label 1 of query labels (for D2 logits) must lie in [0, 1], got -1");
    HOIL_CHECK(std::isfinite(hl::mean(hl::bce(zl, hl::constant(soft, "query labels"))).evaluate()));
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::ppo_surrogate(zl, z, z, 0.0), "clip range");
    HOIL_CHECK_THROWS(hoil::invalid_argument, std::numeric_limits<double>::infinity() * hl::mean(hl::bce(zl, 1.f)), "finite");

    // NaN inputs, found when the value is not finite, named in the message.
    std::vector<float> d1(4, 0.f);
    std::vector<float> zn(3, 0.f), dzn(3), sn(3, 0.f), dsn(3);
    HOIL_CHECK_THROWS(hoil::invalid_argument,
                      hl::iwre_d2_g2_objective(zl, hl::logits<2>(zn, dzn), sl, hl::logits<3>(sn, dsn), short_batch),
                      "D1 logits (importance weights) has 3 samples, D2 logits has 4");
    const auto good = hl::iwre_d2_g2_objective(zl, hl::logits<2>(zn, dzn, "D2 on pi_2"), sl, hl::logits<3>(sn, dsn, "g2 on pi_2"), d1);
    HOIL_CHECK(std::isfinite(good.evaluate()));
    d1[2] = nan;
    HOIL_CHECK_THROWS(hoil::invalid_argument, good.evaluate(), "D1 logits (importance weights) is NaN at index 2");
    d1[2] = 0.f;
    z[1] = nan;
    HOIL_CHECK_THROWS(hoil::invalid_argument, good.evaluate(), "D2 logits is NaN at index 1");
    z[1] = 0.5f;
    sn[0] = nan;
    HOIL_CHECK_THROWS(hoil::invalid_argument, good.evaluate(), "g2 on pi_2 is NaN at index 0");
    sn[0] = 0.f;
    std::vector<float> w{1.f, nan, 1.f, 1.f};
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::mean(hl::constant(w, "sample weights") * hl::bce(zl, 1.f)).evaluate(),
                      "sample weights is NaN at index 1");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::coverage_penalty(hl::rejection_options<float>{}, hl::constant(w, "coverage logits")).evaluate(),
                      "coverage logits is NaN at index 1");

    // Strided Eigen views: a row of a column-major 2 x 4 output, as a Block with one row (topRows)
    // or as a row expression; both have their values 2 apart. Its column and the whole matrix are
    // contiguous.
    {
      Eigen::MatrixXf out = Eigen::MatrixXf::Zero(2, 4), gradient = Eigen::MatrixXf::Zero(2, 4);
      auto top = out.topRows(1);
      auto top_gradient = gradient.topRows(1);
      HOIL_CHECK_THROWS(hoil::invalid_argument, hl::logits<0>(top, top_gradient, "top row"), "must be contiguous");
      auto row = out.row(0);
      auto row_gradient = gradient.row(0);
      HOIL_CHECK_THROWS(hoil::invalid_argument, hl::logits<0>(row, row_gradient, "row 0"), "must be contiguous");
      auto column = out.col(1);
      auto column_gradient = gradient.col(1);
      HOIL_CHECK(std::isfinite(hl::mean(hl::bce(hl::logits<0>(column, column_gradient, "column 1"), 1.f)).evaluate()));
      Eigen::MatrixXf one_row = Eigen::MatrixXf::Zero(1, 4), one_row_gradient = Eigen::MatrixXf::Zero(1, 4);
      HOIL_CHECK(std::isfinite(hl::mean(hl::bce(hl::logits<0>(one_row, one_row_gradient, "1 x 4"), 1.f)).evaluate()));
    }

    // Inconsistent slots and aliasing buffers.
    HOIL_CHECK_THROWS(hoil::invalid_argument,
                      (hl::mean(hl::bce(zl, 1.f)) + hl::mean(hl::bce(hl::logits<0>(s, ds, "other"), 1.f))).evaluate(),
                      "slot 0 is bound to two different batches or gradient buffers ('D2 logits' and 'other')");
    HOIL_CHECK_THROWS(hoil::invalid_argument,
                      (hl::mean(hl::bce(zl, 1.f)) + hl::mean(hl::bce(hl::logits<1>(s, dz, "shares dz"), 1.f))).evaluate(),
                      "gradient buffers of 'D2 logits' and 'shares dz' overlap");
    HOIL_CHECK_THROWS(hoil::invalid_argument, hl::mean(hl::bce(hl::logits<0>(z, z, "in place"), 1.f)).evaluate(),
                      "gradient buffer of 'in place' overlaps the batch 'in place'");
  });
}
