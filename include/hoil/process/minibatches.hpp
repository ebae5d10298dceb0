// The shuffled minibatch passes the HOIL learners make over their samples (a last short
// minibatch is dropped): every shuffle is the same Fisher-Yates draw, so a learner's random
// stream is the same whichever helper it goes through.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"

namespace hoil::process {

// Shuffles `order` in place.
inline void shuffle(std::vector<std::size_t>& order, Rng& rng) {
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
}

// 0, 1, ..., n - 1 in a shuffled order.
[[nodiscard]] inline std::vector<std::size_t> shuffled_order(std::size_t n, Rng& rng) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  shuffle(order, rng);
  return order;
}

// The draws by which D1 and g1 (and TPIL's encoder) learn the demonstrations against the initial
// data: `steps` minibatches of `size` columns drawn with replacement from each set, `size` the
// smaller of minibatch_size and either set's count, and an epoch as many minibatches as the
// larger set fills (at least one). minibatch_size must be positive (check_expert_pretraining).
struct ExpertSideDraws {
  std::size_t size = 0, steps = 0;
};
[[nodiscard]] inline ExpertSideDraws expert_side_draws(std::size_t epochs, std::size_t minibatch_size, std::size_t demos,
                                                       std::size_t initial) noexcept {
  const std::size_t m = std::min(minibatch_size, std::min(demos, initial));
  return {.size = m, .steps = epochs * std::max<std::size_t>(1, std::max(demos, initial) / m)};
}

// `epochs` passes over paired views (column k of `first` and of `second` are one sample), each
// pass a new shuffle of the last: step(first's minibatch, second's minibatch) for every
// minibatch of min(minibatch_size, samples) pairs.
template <typename T, typename Step>
void paired_epochs(const Matrix<T>& first, const Matrix<T>& second, std::size_t epochs, std::size_t minibatch_size,
                   Rng& rng, Step&& step) {
  const auto n = std::size_t(first.cols());
  const std::size_t m = std::min(minibatch_size, n);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  Matrix<T> a(first.rows(), Eigen::Index(m)), b(second.rows(), Eigen::Index(m));
  for (std::size_t epoch = 0; epoch < epochs; ++epoch) {
    shuffle(order, rng);
    for (std::size_t start = 0; start + m <= n; start += m) {
      for (std::size_t k = 0; k < m; ++k) {
        a.col(Eigen::Index(k)) = first.col(Eigen::Index(order[start + k]));
        b.col(Eigen::Index(k)) = second.col(Eigen::Index(order[start + k]));
      }
      step(std::as_const(a), std::as_const(b));
    }
  }
}

}  // namespace hoil::process
