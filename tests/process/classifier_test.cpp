// The HOIL classifiers' decayed learning rate (DiscriminatorSettings::decay_learning_rate): a
// fraction of the base rate set by the learner. Adam's first step moves every parameter by
// about the rate (m / sqrt(v) = g / |g|), so the moves at fractions 1, 0.5 and 0 of the same
// gradient are in the ratio 1 : 0.5 : 0; a fraction outside [0, 1] is refused by name. And the
// standardisation of the inputs leaves an action index that the network one-hot codes alone. A
// classifier built from another's input statistics (as g1 from D1's) standardises as one built
// from the reference, and statistics of another feature count are refused.
#include <cmath>
#include <limits>
#include <vector>

#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/sequential.hpp"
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

// A network that one-hot codes an action index in its last row (nn/one_hot.hpp) gets the index
// as it is and the features standardised with the reference's statistics.
void an_action_index_is_not_standardised() {
  using OneHotNet = nn::Sequential<nn::RealInput, nn::OneHotLastRow<float, 3, 4>, nn::Dense<float, 7, 1, nn::Identity>>;
  Matrix<float> reference = random_matrix(4, 64, 4), batch = random_matrix(4, 8, 5);
  for (Eigen::Index c = 0; c < reference.cols(); ++c) reference(3, c) = float(c % 4);
  for (Eigen::Index c = 0; c < batch.cols(); ++c) batch(3, c) = float((c * 3) % 4);
  reference.topRows(3).array() = reference.topRows(3).array() * 3.0f + 5.0f;
  process::Classifier<OneHotNet> classifier(9, 1e-3, reference);
  Matrix<float> expected_input = batch;
  for (Eigen::Index r = 0; r < 3; ++r) {
    const double mean = reference.row(r).cast<double>().mean();
    const double variance = (reference.row(r).cast<double>().array() - mean).square().mean();
    expected_input.row(r) = ((batch.row(r).cast<double>().array() - mean) / std::sqrt(variance + 1e-8)).cast<float>().matrix();
  }
  OneHotNet same = classifier.network();
  const Matrix<float> expected = same.forward(expected_input);
  HOIL_CHECK_MSG(classifier.forward(batch).isApprox(expected, 1e-5f),
                 "the classifier did not pass the index raw and standardise the features");
}

void shared_input_statistics() {
  const Matrix<float> reference = random_matrix(3, 40, 4), batch = random_matrix(3, 6, 5);
  process::Classifier<Net> from_reference(11, 1e-3, reference);
  process::Classifier<Net> from_statistics(11, 1e-3, from_reference.input_statistics());
  const Matrix<float> expected = from_reference.forward(batch);
  HOIL_CHECK_MSG(from_statistics.forward(batch) == expected,
                 "a classifier from another's input statistics gave other logits than one from the reference");
  const rl::RunningNormalizer<float> four_features(4);
  HOIL_CHECK_THROWS(invalid_argument, process::Classifier<Net>(11, 1e-3, four_features), "feature count");
}

}  // namespace

int main() {
  return hoil::test::run("HOIL classifier learning rate", [] {
    moves_scale_with_the_fraction();
    fractions_outside_the_range_are_refused();
    an_action_index_is_not_standardised();
    shared_input_statistics();
  });
}
