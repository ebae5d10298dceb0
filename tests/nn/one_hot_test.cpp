// OneHotLastRow: its output against a hand-built one-hot input (a dense layer after it must see
// exactly what it sees on that input), finite-difference gradients through it, and clear errors
// for an index that is not a class.
#include <algorithm>
#include <cmath>
#include <limits>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/nn/beside.hpp"
#include "hoil/nn/conv2d.hpp"
#include "hoil/nn/dense.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/sequential.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;

constexpr std::size_t features = 5, classes = 3;

// (features; index) columns with the indices given.
Matrix<double> instances(std::initializer_list<double> indices, Rng& rng) {
  Matrix<double> x = test::random_matrix(features + 1, Eigen::Index(indices.size()), rng);
  Eigen::Index column = 0;
  for (const double index : indices) x(Eigen::Index(features), column++) = index;
  return x;
}

void expands_the_last_row() {
  Rng rng(1);
  const Matrix<double> x = instances({2, 0, 1, 2}, rng);
  OneHotLastRow<double, features, classes> layer;
  Matrix<double> y;
  layer.forward(nullptr, x, y);
  HOIL_CHECK(y.rows() == Eigen::Index(features + classes) && y.cols() == x.cols());
  HOIL_CHECK(y.topRows(features) == x.topRows(features));
  Matrix<double> code(classes, 4);
  code << 0, 1, 0, 0,  //
      0, 0, 1, 0,      //
      1, 0, 0, 1;
  HOIL_CHECK_MSG(y.bottomRows(classes) == code, "the one-hot rows are not the indices' codes");
}

void a_dense_layer_after_it_sees_the_code() {
  using OnIndex = Sequential<RealInput, OneHotLastRow<double, features, classes>, Dense<double, features + classes, 2, Tanh>>;
  using OnCode = Sequential<RealInput, Dense<double, features + classes, 2, Tanh>>;
  static_assert(OnIndex::input_size == features + 1 && OnIndex::parameter_count == OnCode::parameter_count);
  OnIndex on_index(3);
  OnCode on_code(4);
  std::ranges::copy(on_index.parameters(), on_code.parameters().begin());
  Rng rng(5);
  const Matrix<double> x = instances({1, 2, 0}, rng);
  Matrix<double> coded = Matrix<double>::Zero(features + classes, x.cols());
  coded.topRows(features) = x.topRows(features);
  for (Eigen::Index c = 0; c < x.cols(); ++c) coded(Eigen::Index(features) + Eigen::Index(x(features, c)), c) = 1;
  const Matrix<double> expected = on_code.forward(coded);
  HOIL_CHECK_MSG(on_index.forward(x).isApprox(expected, 1e-14), "the index and its hand-made code give different outputs");
}

void gradients() {
  using Head = Sequential<RealInput, OneHotLastRow<double, features, classes>, Dense<double, features + classes, 4, Tanh>,
                          Dense<double, 4, 2, Identity>>;
  Head head(8);
  Rng rng(7);
  const Matrix<double> x = instances({0, 1, 2}, rng);
  test::check_parameter_gradients("one-hot head: parameters", head, x, rng);
  // Features get their gradient through; the index row gets none (finite differences of +-1e-6
  // leave the code unchanged).
  test::check_input_gradients("one-hot head: inputs", head, x, rng);
  head.forward(x);
  const Matrix<double> input_gradient = head.backward_to_input(test::random_matrix(2, x.cols(), rng));
  HOIL_CHECK(input_gradient.bottomRows(1).isZero() && !input_gradient.topRows(features).isZero());
}

void a_dense_layer_before_it_makes_no_indices() {
  // The first net's last row is a tanh, not an index: the layer says which column is wrong.
  using Net = Sequential<RealInput, Dense<double, features + 1, features + 1, Tanh>, OneHotLastRow<double, features, classes>>;
  Net net(9);
  Rng rng(10);
  const Matrix<double> x = test::random_matrix(features + 1, 2, rng);
  HOIL_CHECK_THROWS(invalid_argument, net.forward(x), "column 0 has class index");
}

// Which networks' last input row is a class index: a Classifier leaves exactly that row unscaled.
void knows_which_networks_read_an_index() {
  using Conv = Conv2d<double, 6, 6, 1, 2, 3, 3, Relu>;
  static_assert(last_input_row_is_class_index<Sequential<RealInput, OneHotLastRow<double, 4, 3>, Dense<double, 7, 1, Identity>>>);
  static_assert(last_input_row_is_class_index<
                Sequential<RealInput, Beside<Conv, 1>, OneHotLastRow<double, 8, 3>, Dense<double, 11, 1, Identity>>>);
  static_assert(!last_input_row_is_class_index<Sequential<RealInput, Dense<double, 5, 1, Identity>>>);
  static_assert(!last_input_row_is_class_index<
                Sequential<RealInput, Dense<double, 5, 5, Tanh>, OneHotLastRow<double, 4, 3>, Dense<double, 7, 1, Identity>>>);
  static_assert(!last_input_row_is_class_index<Sequential<RealInput, Beside<Conv, 1>, Dense<double, 9, 1, Identity>>>);
}

void refuses_what_is_not_a_class() {
  OneHotLastRow<double, features, classes> layer;
  Matrix<double> y;
  Rng rng(11);
  HOIL_CHECK_THROWS(invalid_argument, layer.forward(nullptr, instances({0, 3}, rng), y),
                    "column 1 has class index 3 in its last row, not one of the integers 0 .. 2");
  HOIL_CHECK_THROWS(invalid_argument, layer.forward(nullptr, instances({-1}, rng), y), "class index -1");
  HOIL_CHECK_THROWS(invalid_argument, layer.forward(nullptr, instances({1, 1, 1.5}, rng), y), "column 2 has class index 1.5");
  HOIL_CHECK_THROWS(invalid_argument, layer.forward(nullptr, instances({std::numeric_limits<double>::quiet_NaN()}, rng), y),
                    "class index nan");
  // Within the tolerance an index is its integer.
  layer.forward(nullptr, instances({2.0005}, rng), y);
  HOIL_CHECK(y(features + 2, 0) == 1.0);
}

}  // namespace

int main() {
  return hoil::test::run("one_hot_test", [] {
    expands_the_last_row();
    a_dense_layer_after_it_sees_the_code();
    gradients();
    a_dense_layer_before_it_makes_no_indices();
    knows_which_networks_read_an_index();
    refuses_what_is_not_a_class();
  });
}
