// Adam and SGD steps against values computed by hand from the textbook update rules, the
// learning-rate schedules, and refusal of bad settings and of gradients of the wrong length.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "hoil/core/optimizer.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/learning_rate.hpp"
#include "hoil/nn/sgd.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

static_assert(Optimizer<Adam<float>> && Optimizer<Adam<double, LinearDecay>> && Optimizer<Sgd<float>>);

// Two Adam steps on three parameters, the second with another gradient, against the unfused
// algorithm 1 of Kingma & Ba written out in long double.
void adam_matches_hand_computation() {
  const AdamSettings s{.learning_rate = 0.1, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8};
  Adam<double> adam(3, s);
  std::vector<double> p{1.0, -2.0, 0.5};
  const std::vector<std::vector<double>> g{{0.3, -1.0, 0.0}, {-0.2, 4.0, 1e-3}};

  std::vector<long double> ep(p.begin(), p.end()), m(3, 0), v(3, 0);
  for (int t = 1; t <= 2; ++t) {
    const std::vector<double> before = p;
    adam.step(p, g[t - 1]);
    if (t == 1) {
      // The first step moves each parameter with a non-zero gradient by almost exactly the
      // learning rate, against the gradient's sign (m_hat / sqrt(v_hat) = g / |g|), and leaves
      // the one whose gradient is zero where it was.
      HOIL_CHECK_CLOSE(p[0] - before[0], -0.1, 1e-7, 0);
      HOIL_CHECK_CLOSE(p[1] - before[1], 0.1, 1e-7, 0);
      HOIL_CHECK(p[2] == before[2]);
    }
    for (int i = 0; i < 3; ++i) {
      const long double gi = g[t - 1][i];
      m[i] = 0.9L * m[i] + 0.1L * gi;
      v[i] = 0.999L * v[i] + 0.001L * gi * gi;
      const long double mhat = m[i] / (1 - std::pow(0.9L, t));
      const long double vhat = v[i] / (1 - std::pow(0.999L, t));
      ep[i] -= 0.1L * mhat / (std::sqrt(vhat) + 1e-8L);
    }
    for (int i = 0; i < 3; ++i) HOIL_CHECK_CLOSE(p[i], static_cast<double>(ep[i]), 1e-12, 1e-14);
  }
  HOIL_CHECK(adam.steps() == 2);
}

void schedules() {
  const LinearDecay linear{.total_steps = 100, .final_fraction = 0.1};
  HOIL_CHECK_CLOSE(linear.rate(1.0, 0), 1.0, 1e-15, 0);
  HOIL_CHECK_CLOSE(linear.rate(1.0, 50), 0.55, 1e-15, 0);
  HOIL_CHECK_CLOSE(linear.rate(1.0, 100), 0.1, 1e-15, 0);
  HOIL_CHECK_CLOSE(linear.rate(1.0, 1000), 0.1, 1e-15, 0);
  const ExponentialDecay exponential{.gamma = 0.5};
  HOIL_CHECK_CLOSE(exponential.rate(2.0, 3), 0.25, 1e-15, 0);

  // With a linear schedule the second step uses rate(base, 1).
  Adam<double, LinearDecay> adam(1, {.learning_rate = 1.0}, LinearDecay{.total_steps = 2, .final_fraction = 0.0});
  HOIL_CHECK_CLOSE(adam.current_learning_rate(), 1.0, 1e-15, 0);
  std::vector<double> p{0.0};
  const std::vector<double> g{1.0};
  adam.step(p, g);
  HOIL_CHECK_CLOSE(adam.current_learning_rate(), 0.5, 1e-15, 0);
  // Adam's first step is -rate * sign(g) (up to epsilon): here -1.
  HOIL_CHECK_CLOSE(p[0], -1.0, 1e-7, 0);
}

// GCC 12 at -O3 warns (-Warray-bounds) that Eigen's 512-bit packet loop in Sgd::step would read
// past these 2-element vectors; with 2 elements that loop runs zero times (only the scalar tail
// does), and the test is clean under AddressSanitizer. A false positive of this inlining only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
void sgd_matches_hand_computation() {
  Sgd<double> sgd(2, {.learning_rate = 0.5, .momentum = 0.9});
  std::vector<double> p{1.0, 1.0};
  sgd.step(p, std::vector<double>{1.0, -2.0});  // u = g
  HOIL_CHECK_CLOSE(p[0], 0.5, 1e-15, 0);
  HOIL_CHECK_CLOSE(p[1], 2.0, 1e-15, 0);
  sgd.step(p, std::vector<double>{1.0, 0.0});  // u = 0.9 u + g = (1.9, -1.8)
  HOIL_CHECK_CLOSE(p[0], 0.5 - 0.95, 1e-14, 0);
  HOIL_CHECK_CLOSE(p[1], 2.0 + 0.9, 1e-14, 0);
}
#pragma GCC diagnostic pop

void bad_input() {
  HOIL_CHECK_THROWS(invalid_argument, Adam<float>(3, {.learning_rate = -1.0}), "learning_rate > 0");
  HOIL_CHECK_THROWS(invalid_argument, Adam<float>(3, {.beta1 = 1.0}), "beta1");
  HOIL_CHECK_THROWS(invalid_argument, Sgd<float>(3, {.momentum = 1.5}), "momentum");
  // A schedule that would make the rate negative (gradient ascent) or NaN.
  HOIL_CHECK_THROWS(invalid_argument, (Adam<float, LinearDecay>(3, {}, {.total_steps = 2, .final_fraction = -3.0})),
                    "LinearDecay's final_fraction -3 is outside [0, 1]");
  HOIL_CHECK_THROWS(invalid_argument, (Sgd<float, ExponentialDecay>(3, {}, {.gamma = -1.0})),
                    "ExponentialDecay's gamma -1 is outside (0, 1]");
  HOIL_CHECK_THROWS(invalid_argument, (Adam<float, ProgressDecay>(3, {}, {.fraction = std::nan("")})),
                    "learning-rate fraction nan is outside [0, 1]");
  HOIL_CHECK((Adam<float, LinearDecay>(3, {}, {.total_steps = 2, .final_fraction = 0.1}).current_learning_rate() > 0));
  Adam<float> adam(3);
  std::vector<float> p(3), g(2);
  HOIL_CHECK_THROWS(invalid_argument, adam.step(p, g), "gradient count: expected 3, got 2");
  HOIL_CHECK(adam.steps() == 0);
}

}  // namespace

int main() {
  return hoil::test::run("optimizer_test", [] {
    adam_matches_hand_computation();
    schedules();
    sgd_matches_hand_computation();
    bad_input();
  });
}
