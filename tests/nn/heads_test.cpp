// Policy heads: closed-form values, finite-difference gradients of log-probabilities and
// entropies, and sample statistics against the distributions they claim to draw from.
#include <cmath>
#include <numbers>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/nn/categorical.hpp"
#include "hoil/nn/diagonal_gaussian.hpp"
#include "hoil/rl/policy_head.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

void gaussian_closed_forms() {
  DiagonalGaussian<double, 3> head(0.0);
  Matrix<double> lp;
  head.log_prob(Matrix<double>::Zero(3, 1), Matrix<double>::Zero(3, 1), lp);
  HOIL_CHECK_CLOSE(lp(0, 0), -1.5 * std::log(2 * std::numbers::pi), 1e-14, 0);
  HOIL_CHECK_CLOSE(head.entropy(), 1.5 * std::log(2 * std::numbers::pi * std::numbers::e), 1e-14, 0);
  // sigma = e^0.5 for every dimension; a - mu = (1, -2, 0)
  DiagonalGaussian<double, 3> wide(0.5);
  Matrix<double> a(3, 1);
  a << 1, -2, 0;
  wide.log_prob(Matrix<double>::Zero(3, 1), a, lp);
  const double expected = -0.5 * (1 + 4) / std::exp(1.0) - 3 * 0.5 - 1.5 * std::log(2 * std::numbers::pi);
  HOIL_CHECK_CLOSE(lp(0, 0), expected, 1e-14, 0);
}

void gaussian_gradients() {
  DiagonalGaussian<double, 2> head(0.0);
  Rng rng(5);
  head.parameters()[0] = -0.3;
  head.parameters()[1] = 0.4;
  Matrix<double> mean = test::random_matrix(2, 4, rng);
  const Matrix<double> actions = test::random_matrix(2, 4, rng);
  const Matrix<double> weights = test::random_matrix(1, 4, rng);
  const double entropy_coefficient = 0.7;
  const auto loss = [&] {
    Matrix<double> lp;
    head.log_prob(mean, actions, lp);
    return (lp.array() * weights.array()).sum() + entropy_coefficient * head.entropy();
  };
  head.zero_gradients();
  Matrix<double> dmean;
  head.backward_log_prob(mean, actions, weights, dmean);
  head.backward_entropy(entropy_coefficient);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    const double saved = mean.data()[i];
    mean.data()[i] = saved + h;
    const double plus = loss();
    mean.data()[i] = saved - h;
    const double minus = loss();
    mean.data()[i] = saved;
    HOIL_CHECK_CLOSE(dmean.data()[i], (plus - minus) / (2 * h), 1e-6, 1e-9);
  }
  for (std::size_t j = 0; j < 2; ++j) {
    const double saved = head.parameters()[j];
    head.parameters()[j] = saved + h;
    const double plus = loss();
    head.parameters()[j] = saved - h;
    const double minus = loss();
    head.parameters()[j] = saved;
    HOIL_CHECK_CLOSE(head.gradients()[j], (plus - minus) / (2 * h), 1e-6, 1e-9);
  }
}

void gaussian_samples() {
  DiagonalGaussian<double, 2> head(std::log(0.5));
  Rng rng(6);
  Matrix<double> mean(2, 20000);
  mean.row(0).setConstant(1.0);
  mean.row(1).setConstant(-3.0);
  Matrix<double> actions;
  head.sample(mean, rng, actions);
  const Eigen::VectorXd m = actions.rowwise().mean();
  const Eigen::VectorXd sd = ((actions.colwise() - m).array().square().rowwise().mean()).sqrt();
  // standard error of the mean 0.5/sqrt(20000) = 0.0035; of the sd about 0.0025
  HOIL_CHECK_CLOSE(m(0), 1.0, 0, 0.02);
  HOIL_CHECK_CLOSE(m(1), -3.0, 0, 0.02);
  HOIL_CHECK_CLOSE(sd(0), 0.5, 0, 0.015);
  HOIL_CHECK_CLOSE(sd(1), 0.5, 0, 0.015);
}

void categorical_closed_forms() {
  using Head = Categorical<double, 4>;
  Matrix<double> h;
  Head::entropy(Matrix<double>::Zero(4, 2), h);
  HOIL_CHECK_CLOSE(h(0, 0), std::log(4.0), 1e-14, 0);
  // Logits far apart stay finite: log pi of the dominant action ~ 0, the others ~ -200.
  Matrix<double> z(4, 1);
  z << 100, -100, 0, 50;
  Matrix<double> lp;
  const std::vector<std::int32_t> actions{1};
  Head::log_prob(z, actions, lp);
  HOIL_CHECK(std::isfinite(lp(0, 0)));
  HOIL_CHECK_CLOSE(lp(0, 0), -200.0, 1e-12, 0);
  Head::entropy(z, h);
  HOIL_CHECK(std::isfinite(h(0, 0)) && h(0, 0) >= 0);
  std::vector<std::int32_t> best;
  Head::mode(z, best);
  HOIL_CHECK(best.size() == 1 && best[0] == 0);
  HOIL_CHECK_THROWS(invalid_argument, Head::log_prob(z, std::vector<std::int32_t>{4}, lp), "action 4");
  HOIL_CHECK_THROWS(invalid_argument, Head::log_prob(Matrix<double>::Zero(3, 1), actions, lp), "logits have 3 rows");
}

void categorical_gradients() {
  using Head = Categorical<double, 3>;
  Rng rng(7);
  Matrix<double> logits = test::random_matrix(3, 5, rng, 2.0);
  const std::vector<std::int32_t> actions{0, 2, 1, 1, 0};
  const Matrix<double> wlp = test::random_matrix(1, 5, rng);
  const Matrix<double> went = test::random_matrix(1, 5, rng);
  const auto loss = [&] {
    Matrix<double> lp, h;
    Head::log_prob(logits, actions, lp);
    Head::entropy(logits, h);
    return (lp.array() * wlp.array()).sum() + (h.array() * went.array()).sum();
  };
  Matrix<double> dlogits;
  Head::backward_log_prob(logits, actions, wlp, dlogits);
  Head::backward_entropy(logits, went, dlogits);
  const double step = 1e-6;
  for (Eigen::Index i = 0; i < logits.size(); ++i) {
    const double saved = logits.data()[i];
    logits.data()[i] = saved + step;
    const double plus = loss();
    logits.data()[i] = saved - step;
    const double minus = loss();
    logits.data()[i] = saved;
    HOIL_CHECK_CLOSE(dlogits.data()[i], (plus - minus) / (2 * step), 1e-6, 1e-9);
  }
}

void categorical_samples() {
  using Head = Categorical<double, 3>;
  Matrix<double> logits(3, 30000);
  logits.row(0).setConstant(std::log(0.2));
  logits.row(1).setConstant(std::log(0.5));
  logits.row(2).setConstant(std::log(0.3));
  Rng rng(8);
  std::vector<std::int32_t> actions;
  Head::sample(logits, rng, actions);
  double counts[3] = {0, 0, 0};
  for (const auto a : actions) counts[a] += 1.0 / 30000;
  HOIL_CHECK_CLOSE(counts[0], 0.2, 0, 0.015);
  HOIL_CHECK_CLOSE(counts[1], 0.5, 0, 0.015);
  HOIL_CHECK_CLOSE(counts[2], 0.3, 0, 0.015);
}

// PPO's categorical head stores actions as floats in its rollout matrix and reads them back as
// indices: a value that is not an index is refused before the cast (NaN or a huge float cast to
// an integer is undefined behaviour), and an index reads back as itself.
void categorical_policy_head_actions() {
  rl::CategoricalHead<double, 3> head;
  const Matrix<double> logits = Matrix<double>::Zero(3, 1);
  Matrix<double> logp;
  for (const double bad : {std::nan(""), -1.0, 3.0, 1.5, 1e30}) {
    HOIL_CHECK_THROWS(invalid_argument, head.log_prob(logits, Matrix<double>::Constant(1, 1, bad), logp),
                      "is not one of the 3 actions' indices");
  }
  HOIL_CHECK_THROWS(invalid_argument, head.log_prob(logits, Matrix<double>::Zero(2, 1), logp), "actions have 2 rows, expected 1");
  head.log_prob(logits, Matrix<double>::Constant(1, 1, 2.0), logp);
  HOIL_CHECK_CLOSE(logp(0, 0), -std::log(3.0), 1e-12, 0);
}

}  // namespace

int main() {
  return hoil::test::run("heads_test", [] {
    gaussian_closed_forms();
    gaussian_gradients();
    gaussian_samples();
    categorical_closed_forms();
    categorical_gradients();
    categorical_samples();
    categorical_policy_head_actions();
  });
}
