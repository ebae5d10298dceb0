// Finite-difference checks of Dense (identity, tanh, ReLU) and of MLPs built from them, for
// parameter and input gradients, at two batch sizes (buffers are resized between them).
#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/sequential.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

template <typename Net>
void check_network(const std::string& name, std::uint64_t seed) {
  Rng rng(seed);
  Net net(seed);
  for (const Eigen::Index batch : {Eigen::Index(3), Eigen::Index(1), Eigen::Index(5)}) {
    const Matrix<double> input = test::random_matrix(Net::input_size, batch, rng);
    test::check_parameter_gradients(name + " parameters, batch " + std::to_string(batch), net, input, rng);
    test::check_input_gradients(name + " inputs, batch " + std::to_string(batch), net, input, rng);
  }
}

// Dense against its definition, y = act(W x + b), with W and b read from the parameter layout.
void dense_matches_definition() {
  using L = Dense<double, 3, 2, Tanh>;
  Sequential<RealInput, L> net(7);
  Rng rng(8);
  const Matrix<double> x = test::random_matrix(3, 4, rng);
  const auto p = net.parameters();
  const Eigen::Map<const Matrix<double>> w(p.data(), 2, 3);
  const Eigen::Map<const Eigen::VectorXd> b(p.data() + 6, 2);
  const Matrix<double> expected = ((w * x).colwise() + b).array().tanh().matrix();
  HOIL_CHECK((net.forward(x) - expected).cwiseAbs().maxCoeff() < 1e-15);
}

// Backward accumulates into the gradients until zero_gradients().
void backward_accumulates() {
  Mlp<double, Tanh, 4, 3, 2> net(3);
  Rng rng(4);
  const Matrix<double> x = test::random_matrix(4, 2, rng);
  const Matrix<double> dy = test::random_matrix(2, 2, rng);
  net.zero_gradients();
  net.forward(x);
  net.backward(dy);
  const std::vector<double> once(net.gradients().begin(), net.gradients().end());
  net.forward(x);
  net.backward(dy);
  for (std::size_t i = 0; i < once.size(); ++i) HOIL_CHECK_CLOSE(net.gradients()[i], 2 * once[i], 1e-12, 1e-15);
  net.zero_gradients();
  HOIL_CHECK(std::ranges::all_of(net.gradients(), [](double g) { return g == 0.0; }));
}

void wrong_sizes_are_refused() {
  Mlp<double, Tanh, 4, 3, 2> net(3);
  HOIL_CHECK_THROWS(invalid_argument, net.backward(Matrix<double>::Zero(2, 1)), "before forward");
  HOIL_CHECK_THROWS(invalid_argument, net.forward(Matrix<double>::Zero(5, 2)), "input has 5 rows, expected 4");
  net.forward(Matrix<double>::Zero(4, 2));
  HOIL_CHECK_THROWS(invalid_argument, net.backward(Matrix<double>::Zero(2, 3)), "expected 2 x 2");
  HOIL_CHECK_THROWS(invalid_argument, net.backward(Matrix<double>::Zero(1, 2)), "output gradient is 1 x 2");
}

void same_seed_same_network() {
  Mlp<float, Tanh, 17, 64, 64, 1> a(42), b(42), c(43);
  HOIL_CHECK(std::ranges::equal(a.parameters(), b.parameters()));
  HOIL_CHECK(!std::ranges::equal(a.parameters(), c.parameters()));
  // Glorot-uniform weights lie within their bound, biases start at zero.
  const double bound = std::sqrt(6.0 / (17 + 64));
  HOIL_CHECK(std::ranges::all_of(a.parameters().first(17 * 64), [&](float w) { return std::abs(w) <= bound; }));
  HOIL_CHECK(std::ranges::all_of(a.parameters().subspan(17 * 64, 64), [](float w) { return w == 0.0f; }));
}

// Layer slices start on 64-byte boundaries; the gaps stay zero through training.
void slices_are_aligned() {
  using Net = Mlp<double, Tanh, 3, 5, 2>;  // Dense(3->5) has 20 parameters: the next slice starts at 24
  static_assert(Net::offsets[1] == 24 && Net::parameter_count == 24 + 12);
  Net net(1);
  HOIL_CHECK(reinterpret_cast<std::uintptr_t>(net.parameters().data()) % 64 == 0);
  HOIL_CHECK(reinterpret_cast<std::uintptr_t>(net.gradients().data()) % 64 == 0);
  Rng rng(2);
  const Matrix<double> x = test::random_matrix(3, 4, rng);
  net.zero_gradients();
  net.forward(x);
  net.backward(test::random_matrix(2, 4, rng));
  for (std::size_t i = 20; i < 24; ++i) HOIL_CHECK(net.parameters()[i] == 0.0 && net.gradients()[i] == 0.0);
}

}  // namespace

int main() {
  return hoil::test::run("dense_mlp_gradient_test", [] {
    check_network<Sequential<RealInput, Dense<double, 5, 4, Identity>>>("Dense identity", 1);
    check_network<Sequential<RealInput, Dense<double, 5, 4, Tanh>>>("Dense tanh", 2);
    check_network<Sequential<RealInput, Dense<double, 5, 4, Relu>>>("Dense relu", 3);
    check_network<Mlp<double, Tanh, 7, 6, 5, 3>>("Mlp tanh 7-6-5-3", 4);
    check_network<Mlp<double, Relu, 7, 8, 2>>("Mlp relu 7-8-2", 5);
    dense_matches_definition();
    backward_accumulates();
    wrong_sizes_are_refused();
    same_seed_same_network();
    slices_are_aligned();
  });
}
