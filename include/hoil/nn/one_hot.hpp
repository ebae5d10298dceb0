// OneHotLastRow<T, Features, Classes>: (features; class index) -> (features; one-hot of the index).
// A discriminator on (observation; discrete action) instances gets the action as its index, one
// row; fed to a dense layer as a number, the index would make action 4 "twice" action 2 and make
// actions next in the list look alike. This layer turns the last row into Classes rows, a 1 at
// the action's row and 0 elsewhere, and passes the feature rows through:
//   Sequential<RealInput, OneHotLastRow<float, 128, 6>, Dense<float, 128 + 6, 100, Tanh>, ...>
// The one-hot rows are piecewise constant in the index, so no gradient reaches it; the features'
// gradient passes unchanged. An index must be within 1e-3 of an integer in [0, Classes) (the data
// hold exact small integers; the slack lets finite differences probe the row): anything else is
// an error naming the column.
//
// last_input_row_is_class_index<Net> tells whether a network's last input row reaches such a
// layer (directly or carried past convolutions by Beside), so that whoever standardises the
// network's inputs (process::Classifier) leaves that row as it is.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/beside.hpp"
#include "hoil/nn/sequential.hpp"

namespace hoil::nn {

template <typename T, std::size_t Features, std::size_t Classes>
class OneHotLastRow {
public:
  static_assert(Classes > 1, "hoil::nn::OneHotLastRow: a one-hot code needs at least two classes");
  using scalar_type = T;
  static constexpr std::size_t input_size = Features + 1;
  static constexpr std::size_t output_size = Features + Classes;
  static constexpr std::size_t parameter_count = 0;
  static constexpr double index_tolerance = 1e-3;

  static std::string signature() { return hoil::detail::concat("OneHotLastRow(", Features, ",", Classes, ")"); }
  static void initialize(std::span<T>, Rng&) noexcept {}

  void forward(const T*, const Matrix<T>& input, Matrix<T>& output) const {
    output.resize(Eigen::Index(output_size), input.cols());
    output.topRows(Eigen::Index(Features)) = input.topRows(Eigen::Index(Features));
    output.bottomRows(Eigen::Index(Classes)).setZero();
    for (Eigen::Index column = 0; column < input.cols(); ++column) {
      output(Eigen::Index(Features) + class_of(input(Eigen::Index(Features), column), column), column) = T(1);
    }
  }

  void backward(const T*, T*, const Matrix<T>& input, const Matrix<T>&, Matrix<T>& output_gradient,
                Matrix<T>* input_gradient) const {
    if (input_gradient == nullptr) return;
    input_gradient->resize(Eigen::Index(input_size), input.cols());
    input_gradient->topRows(Eigen::Index(Features)) = output_gradient.topRows(Eigen::Index(Features));
    input_gradient->bottomRows(1).setZero();
  }

private:
  static Eigen::Index class_of(T value, Eigen::Index column) {
    const double index = std::round(double(value));
    if (!(std::abs(double(value) - index) <= index_tolerance) || index < 0 || index >= double(Classes)) {
      throw invalid_argument(hoil::detail::concat("OneHotLastRow: column ", column, " has class index ", value,
                                                  " in its last row, not one of the integers 0 .. ", Classes - 1));
    }
    return Eigen::Index(index);
  }
};

namespace detail {
template <typename... Layers>
struct last_row_reaches_one_hot : std::false_type {};
template <typename L, std::size_t Extra, typename... Rest>
struct last_row_reaches_one_hot<Beside<L, Extra>, Rest...> : last_row_reaches_one_hot<Rest...> {};
template <typename T, std::size_t Features, std::size_t Classes, typename... Rest>
struct last_row_reaches_one_hot<OneHotLastRow<T, Features, Classes>, Rest...> : std::true_type {};
}  // namespace detail

template <typename Net>
inline constexpr bool last_input_row_is_class_index = false;
template <typename Input, typename... Layers>
inline constexpr bool last_input_row_is_class_index<Sequential<Input, Layers...>> =
    detail::last_row_reaches_one_hot<Layers...>::value;

}  // namespace hoil::nn
