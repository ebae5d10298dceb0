// The networks and optimizers learn: a 2-16-16-1 tanh MLP fits y = sin(3 x1) * x2 with Adam,
// and a ReLU MLP separates two interleaved classes, each in well under a second. A broken
// backward pass or optimizer step leaves the loss near its starting value.
#include <cmath>

#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/sgd.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

void fit_regression() {
  Mlp<float, Tanh, 2, 16, 16, 1> net(1);
  Adam<float> adam(net.parameter_count, {.learning_rate = 1e-2});
  Rng rng(2);
  Matrix<float> x(2, 256), y(1, 256);
  const auto draw = [&] {
    for (Eigen::Index b = 0; b < x.cols(); ++b) {
      x(0, b) = float(rng.uniform(-1, 1));
      x(1, b) = float(rng.uniform(-1, 1));
      y(0, b) = std::sin(3 * x(0, b)) * x(1, b);
    }
  };
  const auto mse = [&] { return (net.forward(x) - y).squaredNorm() / float(x.cols()); };
  draw();
  const float initial = mse();
  for (int step = 0; step < 1500; ++step) {
    draw();
    net.zero_gradients();
    const Matrix<float>& prediction = net.forward(x);
    net.backward(2 * (prediction - y) / float(x.cols()));  // d mean((p - y)^2) / dp
    adam.step(net.parameters(), net.gradients());
  }
  draw();
  const float final_loss = mse();
  std::printf("regression: mse %.5f -> %.5f\n", initial, final_loss);
  // The target's variance is about 0.16; a useful fit explains nearly all of it.
  HOIL_CHECK_MSG(final_loss < 0.01f && final_loss < initial / 10,
                 "MLP + Adam failed to fit: mse " + std::to_string(initial) + " -> " + std::to_string(final_loss));
}

// Two spirals' worth of structure in one dimension: class = sign(sin(4 x)), fit by logistic loss with SGD.
void fit_classification() {
  Mlp<float, Relu, 1, 32, 32, 1> net(3);
  Sgd<float> sgd(net.parameter_count, {.learning_rate = 0.1, .momentum = 0.9});
  Rng rng(4);
  Matrix<float> x(1, 256), label(1, 256);
  const auto draw = [&] {
    for (Eigen::Index b = 0; b < x.cols(); ++b) {
      x(0, b) = float(rng.uniform(-1, 1));
      label(0, b) = std::sin(4 * x(0, b)) > 0 ? 1.0f : 0.0f;
    }
  };
  const auto accuracy = [&] {
    const Matrix<float>& z = net.forward(x);
    int right = 0;
    for (Eigen::Index b = 0; b < x.cols(); ++b) right += (z(0, b) > 0) == (label(0, b) > 0.5f);
    return double(right) / double(x.cols());
  };
  draw();
  const double initial = accuracy();
  for (int step = 0; step < 2000; ++step) {
    draw();
    net.zero_gradients();
    const Matrix<float>& z = net.forward(x);
    const Matrix<float> p = (1 / (1 + (-z.array()).exp())).matrix();
    net.backward((p - label) / float(x.cols()));  // d mean(BCE(sigmoid(z), label)) / dz
    sgd.step(net.parameters(), net.gradients());
  }
  draw();
  const double final_accuracy = accuracy();
  std::printf("classification: accuracy %.3f -> %.3f\n", initial, final_accuracy);
  HOIL_CHECK_MSG(final_accuracy > 0.93, "ReLU MLP + SGD reached only " + std::to_string(final_accuracy));
}

}  // namespace

int main() {
  return hoil::test::run("learning_test", [] {
    fit_regression();
    fit_classification();
  });
}
