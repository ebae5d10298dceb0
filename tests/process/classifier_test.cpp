// The HOIL classifiers' decayed learning rate (DiscriminatorSettings::decay_learning_rate): a
// fraction of the base rate set by the learner. Adam's first step moves every parameter by
// about the rate (m / sqrt(v) = g / |g|), so the moves at fractions 1, 0.5 and 0 of the same
// gradient are in the ratio 1 : 0.5 : 0; a fraction outside [0, 1] is refused by name.
#include <cmath>
#include <limits>
#include <vector>

#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/process/classifier.hpp"

namespace {

using namespace hoil;
using Net = nn::Mlp<float, nn::Tanh, 3, 8, 1>;

Matrix<float> random_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  Rng rng(seed);
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(rng.normal());
  return m;
}

// The parameters' moves of one learn() step at `fraction` (-1: never set) from the same start.
std::vector<double> moves(double fraction) {
  const Matrix<float> reference = random_matrix(3, 32, 1), batch = random_matrix(3, 16, 2);
  process::Classifier<Net> classifier(7, 1e-3, reference);
  if (fraction >= 0) classifier.set_learning_rate_fraction(fraction);
  const auto before = classifier.network().parameters();
  const std::vector<float> start(before.begin(), before.end());
  const Matrix<float>& z = classifier.forward(batch);
  std::vector<float> gradient(std::size_t(z.cols()));
  for (std::size_t b = 0; b < gradient.size(); ++b) gradient[b] = (b % 2 ? 1.0f : -1.0f) / float(gradient.size());
  classifier.learn(gradient);
  const auto after = classifier.network().parameters();
  std::vector<double> out(start.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = double(after[i]) - double(start[i]);
  return out;
}

void moves_scale_with_the_fraction() {
  const std::vector<double> unset = moves(-1), full = moves(1.0), half = moves(0.5), none = moves(0.0);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    HOIL_CHECK_MSG(unset[i] == full[i], "a classifier whose fraction was never set does not step at the full rate");
    HOIL_CHECK_MSG(none[i] == 0.0, "fraction 0 moved a parameter");
    if (std::abs(full[i]) > 1e-4) {  // parameters with a non-vanishing gradient move by about the rate, 1e-3
      ++moved;
      HOIL_CHECK_CLOSE(half[i], 0.5 * full[i], 1e-3, 1e-9);
    }
  }
  HOIL_CHECK_MSG(moved > full.size() / 2, "too few parameters moved to compare the rates");
}

void fractions_outside_the_range_are_refused() {
  process::Classifier<Net> classifier(7, 1e-3, random_matrix(3, 8, 3));
  HOIL_CHECK_THROWS(invalid_argument, classifier.set_learning_rate_fraction(1.5), "fraction 1.5 is outside [0, 1]");
  HOIL_CHECK_THROWS(invalid_argument, classifier.set_learning_rate_fraction(-0.1), "fraction -0.1");
  HOIL_CHECK_THROWS(invalid_argument, classifier.set_learning_rate_fraction(std::numeric_limits<double>::quiet_NaN()),
                    "fraction nan");
  HOIL_CHECK_CLOSE(classifier.learning_rate(), 1e-3, 1e-12, 0);  // a refused fraction changes nothing
  classifier.set_learning_rate_fraction(0.25);
  HOIL_CHECK_CLOSE(classifier.learning_rate(), 0.25e-3, 1e-12, 0);
}

}  // namespace

int main() {
  return hoil::test::run("HOIL classifier learning rate", [] {
    moves_scale_with_the_fraction();
    fractions_outside_the_range_are_refused();
  });
}
