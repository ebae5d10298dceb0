// The two kinds of action distribution PPO samples from, behind one interface: a network's output
// batch `out` (A x B) parameterises the distribution, actions are stored as a matrix
// (action_rows x B; a discrete action is its index as a number), and backward turns dLoss/dlogp
// and dLoss/dentropy (1 x B each) into dLoss/dout, adding any head parameters' gradient.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/nn/categorical.hpp"
#include "hoil/nn/diagonal_gaussian.hpp"

namespace hoil::rl {

// Continuous actions: a diagonal Gaussian around the network's output, state-independent log std.
template <typename T, std::size_t A>
class GaussianHead {
public:
  using scalar_type = T;
  using action_space = Box<A>;
  static constexpr std::size_t output_size = A;
  static constexpr std::size_t action_rows = A;
  static constexpr bool continuous = true;

  explicit GaussianHead(double initial_log_std = 0.0) : distribution_(initial_log_std) {}

  void sample(const MatrixRef<T>& out, Rng& rng, Matrix<T>& actions) const { distribution_.sample(out, rng, actions); }
  void mode(const MatrixRef<T>& out, Matrix<T>& actions) const { actions = out; }
  void log_prob(const MatrixRef<T>& out, const MatrixRef<T>& actions, Matrix<T>& logp) const {
    distribution_.log_prob(out, actions, logp);
  }
  void entropy(const MatrixRef<T>& out, Matrix<T>& entropies) const {
    entropies.setConstant(1, out.cols(), distribution_.entropy());
  }
  void backward(const MatrixRef<T>& out, const MatrixRef<T>& actions, const MatrixRef<T>& dlogp,
                const MatrixRef<T>& dentropy, Matrix<T>& dout) {
    distribution_.backward_log_prob(out, actions, dlogp, dout);
    distribution_.backward_entropy(dentropy.sum());  // every sample's entropy is the same function of log std
  }
  // The environment's action for column b, clipped to [-clip, clip] (actions are stored unclipped).
  [[nodiscard]] typename action_space::value_type to_action(const Matrix<T>& actions, Eigen::Index b, double clip) const {
    typename action_space::value_type a{};
    for (std::size_t j = 0; j < A; ++j) {
      a[j] = static_cast<float>(std::clamp<double>(actions(Eigen::Index(j), b), -clip, clip));
    }
    return a;
  }

  [[nodiscard]] std::span<T> parameters() noexcept { return distribution_.parameters(); }
  [[nodiscard]] std::span<const T> parameters() const noexcept { return distribution_.parameters(); }
  [[nodiscard]] std::span<T> gradients() noexcept { return distribution_.gradients(); }
  void zero_gradients() noexcept { distribution_.zero_gradients(); }
  static std::string signature() { return nn::DiagonalGaussian<T, A>::signature(); }

private:
  nn::DiagonalGaussian<T, A> distribution_;
};

// Discrete actions: a softmax over the network's output logits.
template <typename T, std::size_t A>
class CategoricalHead {
public:
  using scalar_type = T;
  using action_space = Discrete<A>;
  using Distribution = nn::Categorical<T, A>;
  static constexpr std::size_t output_size = A;
  static constexpr std::size_t action_rows = 1;
  static constexpr bool continuous = false;

  void sample(const MatrixRef<T>& out, Rng& rng, Matrix<T>& actions) {
    Distribution::sample(out, rng, indices_);
    store(actions);
  }
  void mode(const MatrixRef<T>& out, Matrix<T>& actions) {
    Distribution::mode(out, indices_);
    store(actions);
  }
  void log_prob(const MatrixRef<T>& out, const MatrixRef<T>& actions, Matrix<T>& logp) {
    load(actions);
    Distribution::log_prob(out, indices_, logp);
  }
  void entropy(const MatrixRef<T>& out, Matrix<T>& entropies) const { Distribution::entropy(out, entropies); }
  void backward(const MatrixRef<T>& out, const MatrixRef<T>& actions, const MatrixRef<T>& dlogp,
                const MatrixRef<T>& dentropy, Matrix<T>& dout) {
    load(actions);
    Distribution::backward_log_prob(out, indices_, dlogp, dout);
    Distribution::backward_entropy(out, dentropy, dout);
  }
  [[nodiscard]] typename action_space::value_type to_action(const Matrix<T>& actions, Eigen::Index b, double) const {
    return static_cast<typename action_space::value_type>(actions(0, b));
  }

  [[nodiscard]] std::span<T> parameters() noexcept { return {}; }
  [[nodiscard]] std::span<const T> parameters() const noexcept { return {}; }
  [[nodiscard]] std::span<T> gradients() noexcept { return {}; }
  void zero_gradients() noexcept {}
  static std::string signature() { return Distribution::signature(); }

private:
  void store(Matrix<T>& actions) const {
    actions.resize(1, Eigen::Index(indices_.size()));
    for (std::size_t b = 0; b < indices_.size(); ++b) actions(0, Eigen::Index(b)) = T(indices_[b]);
  }
  // The stored actions back to indices; a value that is not one of A's indices is refused before
  // the cast (a NaN or huge float cast to an integer is undefined).
  void load(const MatrixRef<T>& actions) {
    if (actions.rows() != 1) {
      throw invalid_argument(hoil::detail::concat("CategoricalHead: actions have ", actions.rows(), " rows, expected 1"));
    }
    indices_.resize(static_cast<std::size_t>(actions.cols()));
    for (std::size_t b = 0; b < indices_.size(); ++b) {
      const T a = actions(0, Eigen::Index(b));
      if (!(a >= 0 && a < T(A) && a == std::floor(a))) {
        throw invalid_argument(hoil::detail::concat("CategoricalHead: action ", a, " of sample ", b, " is not one of the ", A,
                                                    " actions' indices"));
      }
      indices_[b] = static_cast<typename Distribution::action_type>(a);
    }
  }

  std::vector<typename Distribution::action_type> indices_;
};

}  // namespace hoil::rl
