// Conv2d against a direct convolution loop (an independent reference for the im2col layout),
// finite-difference checks of small conv stacks, and the Nature CNN's shapes and gradients.
#include <algorithm>
#include <vector>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/nn/beside.hpp"
#include "hoil/nn/conv2d.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/nature_cnn.hpp"
#include "hoil/nn/sequential.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

// out[(oy*OW + ox)*F + f] = b[f] + sum_{ky,kx,c} W[f, (ky*K + kx)*C + c] * in[((oy*S+ky)*Wd + ox*S+kx)*C + c]
template <std::size_t H, std::size_t Wd, std::size_t C, std::size_t F, std::size_t K, std::size_t S>
void conv_matches_direct_loop() {
  using L = Conv2d<double, H, Wd, C, F, K, S, Identity>;
  Sequential<RealInput, L> net(11);
  Rng rng(12);
  const Matrix<double> x = test::random_matrix(L::input_size, 2, rng);
  const Matrix<double>& y = net.forward(x);
  const double* w = net.parameters().data();
  const double* bias = w + F * K * K * C;
  double worst = 0;
  for (Eigen::Index b = 0; b < x.cols(); ++b) {
    for (std::size_t oy = 0; oy < L::output_height; ++oy) {
      for (std::size_t ox = 0; ox < L::output_width; ++ox) {
        for (std::size_t f = 0; f < F; ++f) {
          double sum = bias[f];
          for (std::size_t ky = 0; ky < K; ++ky)
            for (std::size_t kx = 0; kx < K; ++kx)
              for (std::size_t c = 0; c < C; ++c)
                sum += w[((ky * K + kx) * C + c) * F + f] * x(Eigen::Index(((oy * S + ky) * Wd + ox * S + kx) * C + c), b);
          worst = std::max(worst, std::abs(sum - y(Eigen::Index((oy * L::output_width + ox) * F + f), b)));
        }
      }
    }
  }
  HOIL_CHECK_MSG(worst < 1e-12, "Conv2d differs from the direct loop by " + std::to_string(worst));
}

void conv_stack_gradients() {
  // Two convolutions (with an uneven stride remainder: (9 - 3) / 2 + 1 = 4) and a dense head.
  using Net = Sequential<RealInput, Conv2d<double, 9, 8, 3, 4, 3, 2, Relu>, Conv2d<double, 4, 3, 4, 5, 2, 1, Tanh>,
                         Dense<double, 3 * 2 * 5, 2, Identity>>;
  Net net(21);
  Rng rng(22);
  // 3 then 1: a batch smaller than the last runs in the first part of the kept workspaces.
  for (const Eigen::Index batch : {Eigen::Index(2), Eigen::Index(3), Eigen::Index(1)}) {
    const Matrix<double> x = test::random_matrix(Net::input_size, batch, rng);
    test::check_parameter_gradients("conv stack parameters", net, x, rng);
    test::check_input_gradients("conv stack inputs", net, x, rng);
  }
}

// A network that has seen a larger batch computes a smaller one's outputs and gradients to the
// bit as a fresh copy does (the convolutions keep their workspaces' memory, workspace.hpp).
void smaller_batch_after_larger() {
  using Net = Sequential<RealInput, Conv2d<double, 9, 8, 3, 4, 3, 2, Relu>, Conv2d<double, 4, 3, 4, 5, 2, 1, Tanh>,
                         Dense<double, 3 * 2 * 5, 2, Identity>>;
  Net used(25);
  Net fresh = used;
  Rng rng(26);
  const Matrix<double> large = test::random_matrix(Net::input_size, 5, rng);
  const Matrix<double> small = test::random_matrix(Net::input_size, 2, rng);
  const Matrix<double> projection = test::random_matrix(2, 2, rng);
  used.forward(large);
  used.backward(test::random_matrix(2, 5, rng));
  used.zero_gradients();
  const Matrix<double> used_output = used.forward(small);
  const Matrix<double> used_input_gradient = used.backward_to_input(projection);
  const Matrix<double> fresh_output = fresh.forward(small);
  const Matrix<double> fresh_input_gradient = fresh.backward_to_input(projection);
  HOIL_CHECK(used_output == fresh_output);
  HOIL_CHECK(used_input_gradient == fresh_input_gradient);
  HOIL_CHECK(std::ranges::equal(used.gradients(), fresh.gradients()));
}

void convolution_beside_extra_rows() {
  // (image; two extra rows): the convolutions see the image, the extra rows reach the dense layer.
  using Net = Sequential<RealInput, Beside<Conv2d<double, 9, 8, 3, 4, 3, 2, Relu>, 2>,
                         Beside<Conv2d<double, 4, 3, 4, 5, 2, 1, Tanh>, 2>, Dense<double, 3 * 2 * 5 + 2, 2, Identity>>;
  static_assert(Net::input_size == 9 * 8 * 3 + 2);
  Net net(23);
  Rng rng(24);
  const Matrix<double> x = test::random_matrix(Net::input_size, 3, rng);
  test::check_parameter_gradients("convolutions beside extra rows: parameters", net, x, rng);
  test::check_input_gradients("convolutions beside extra rows: inputs", net, x, rng);
  // The extra rows pass unchanged: the first stage's output ends with them.
  Beside<Conv2d<double, 9, 8, 3, 4, 3, 2, Relu>, 2> stage;
  std::vector<double> parameters(decltype(stage)::parameter_count, 0.1);
  Matrix<double> out;
  stage.forward(parameters.data(), x, out);
  HOIL_CHECK(out.rows() == Eigen::Index(4 * 3 * 4 + 2) && out.bottomRows(2) == x.bottomRows(2));
  // Changing an extra row changes nothing the convolution computed.
  Matrix<double> y = x, out_y;
  y.bottomRows(2).setConstant(7.0);
  stage.forward(parameters.data(), y, out_y);
  HOIL_CHECK(out_y.topRows(48) == out.topRows(48));
}

void nature_cnn() {
  using Cnn = NatureCnn<double, 3>;
  static_assert(Cnn::input_size == 84 * 84 * 4);
  // conv1 32*(8*8*4)+32, conv2 64*(4*4*32)+64, conv3 64*(3*3*64)+64, fc 512*3136+512, out 3*512+3
  static_assert(Cnn::parameter_count == 8224 + 32832 + 36928 + 1606144 + 1539);
  Cnn cnn(31);
  Rng rng(32);
  Matrix<std::uint8_t> frames(Cnn::input_size, 2);
  for (Eigen::Index i = 0; i < frames.size(); ++i) frames.data()[i] = static_cast<std::uint8_t>(rng.below(256));
  const Matrix<double>& out = cnn.forward(frames);
  HOIL_CHECK(out.rows() == 3 && out.cols() == 2);
  HOIL_CHECK(out.allFinite());
  // A sample of 10 parameters from each of the five layers (the net has 1.7M, 95% of them in fc,
  // which a sample of the whole would be nearly all of).
  test::check_parameter_gradients("NatureCnn parameters", cnn, frames, rng,
                                  {.step = 1e-5, .relative_tolerance = 1e-4, .absolute_tolerance = 1e-7,
                                   .max_parameters = 10,
                                   .layer_starts = {0, 8224, 8224 + 32832, 8224 + 32832 + 36928, 8224 + 32832 + 36928 + 1606144}});
  // The first conv's weights and biases specifically (they see the byte scaling).
  const Matrix<double> projection = test::random_matrix(3, 2, rng);
  cnn.zero_gradients();
  cnn.forward(frames);
  cnn.backward(projection);
  for (const std::size_t i : {std::size_t(0), std::size_t(1000), std::size_t(8200)}) {
    auto p = cnn.parameters();
    const double saved = p[i];
    p[i] = saved + 1e-5;
    const double plus = (cnn.forward(frames).array() * projection.array()).sum();
    p[i] = saved - 1e-5;
    const double minus = (cnn.forward(frames).array() * projection.array()).sum();
    p[i] = saved;
    HOIL_CHECK_CLOSE(cnn.gradients()[i], (plus - minus) / 2e-5, 1e-4, 1e-7);
  }
}

}  // namespace

int main() {
  return hoil::test::run("conv_gradient_test", [] {
    conv_matches_direct_loop<6, 5, 2, 3, 3, 1>();
    conv_matches_direct_loop<9, 9, 3, 2, 4, 2>();
    conv_matches_direct_loop<12, 10, 1, 4, 5, 3>();
    conv_stack_gradients();
    smaller_batch_after_larger();
    convolution_beside_extra_rows();
    nature_cnn();
  });
}
