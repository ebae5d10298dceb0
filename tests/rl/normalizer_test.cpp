// The running normaliser merges batches exactly as one batch of all the data would give, and
// standardises and clips.
#include <array>
#include <cmath>
#include <string>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/rl/running_normalizer.hpp"

int main() {
  return hoil::test::run("normalizer_test", [] {
    hoil::Rng rng(1);
    hoil::Matrix<double> all = hoil::test::random_matrix(3, 50, rng, 2.0);
    all.row(1).array() += 5.0;
    hoil::rl::RunningNormalizer<double> normalizer(3);
    normalizer.update(all.leftCols(7));
    normalizer.update(all.middleCols(7, 30));
    normalizer.update(all.rightCols(13));
    HOIL_CHECK(normalizer.count() == 50);
    for (int i = 0; i < 3; ++i) {
      const double mean = all.row(i).mean();
      const double variance = (all.row(i).array() - mean).square().mean();
      HOIL_CHECK_CLOSE(normalizer.mean(std::size_t(i)), mean, 1e-12, 1e-12);
      HOIL_CHECK_CLOSE(normalizer.variance(std::size_t(i)), variance, 1e-12, 1e-12);
    }
    hoil::Matrix<double> out;
    normalizer.normalize(all, out);
    HOIL_CHECK_CLOSE(out.row(1).mean(), 0.0, 0, 1e-9);
    HOIL_CHECK_CLOSE((out.row(1).array().square()).mean(), 1.0, 1e-6, 0);
    hoil::Matrix<double> far = hoil::Matrix<double>::Constant(3, 1, 1e6);
    normalizer.normalize(far, out);
    HOIL_CHECK(out.maxCoeff() == 10.0);  // clipped
    HOIL_CHECK_THROWS(hoil::invalid_argument, normalizer.update(hoil::Matrix<double>::Zero(2, 1)), "feature count");

    // Parts are one batch of their columns in order: the statistics of the concatenation, to the bit.
    hoil::rl::RunningNormalizer<double> in_parts(3), whole(3);
    const hoil::Matrix<double> none(3, 0);
    const std::array<hoil::MatrixRef<double>, 4> parts{all.leftCols(7), none, all.middleCols(7, 30), all.rightCols(13)};
    in_parts.update(parts);
    whole.update(all);
    HOIL_CHECK(in_parts.count() == 50);
    for (std::size_t i = 0; i < 3; ++i) {
      HOIL_CHECK_MSG(in_parts.mean(i) == whole.mean(i) && in_parts.variance(i) == whole.variance(i),
                     "feature " + std::to_string(i) + ": parts differ from their concatenation");
    }
    const hoil::Matrix<double> narrow = hoil::Matrix<double>::Zero(2, 4);
    const std::array<hoil::MatrixRef<double>, 2> mismatched{all, narrow};
    HOIL_CHECK_THROWS(hoil::invalid_argument, in_parts.update(mismatched), "feature count");
    HOIL_CHECK_MSG(in_parts.count() == 50, "a refused update changed the statistics");

    // An epsilon of 0 made a constant feature NaN (0 * 1/sqrt(0)); a clip of 0 or NaN clips all.
    using Settings = hoil::rl::RunningNormalizer<double>::Settings;
    for (const Settings bad : {Settings{.clip = 10.0, .epsilon = 0.0}, Settings{.clip = 10.0, .epsilon = std::nan("")},
                               Settings{.clip = 0.0, .epsilon = 1e-8}, Settings{.clip = std::nan(""), .epsilon = 1e-8}}) {
      HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::rl::RunningNormalizer<double>(3, bad), "need clip > 0 and a finite epsilon > 0");
    }
  });
}
