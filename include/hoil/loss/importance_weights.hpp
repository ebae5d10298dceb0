// Importance weights from D1's logits (paper eqs. 8-9, with DESIGN.md's classes):
// the optimal D1 is rho_E / (rho_E + rho_1), so alpha = rho_E / rho_1 = D1 / (1 - D1) = exp(z1).
// Each alpha is clipped at a bound and the batch is normalised to mean 1:
//   w_i = min(exp(z1_i), bound) / mean_j min(exp(z1_j), bound).
//
// The weights are constants: no gradient reaches z1 (D1 is pretrained and frozen while D2 trains,
// DESIGN.md "weights are constants w.r.t. the D2 gradient"), so the normalisation couples no
// samples in D2's gradient. The node holds a view of z1 and the bound by value; the mean is a
// reduction over the batch, computed in one pass (by the node's evaluator) before the passes
// that read the weights.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/leaves.hpp"

namespace hoil::loss {

// Default clip bound for alpha = exp(z1), i.e. D1 = 20/21 ~ 0.95. D1 separates 20 demonstration
// trajectories from 20 initial-data trajectories almost perfectly, so its large logits measure
// overfitting rather than a density ratio; unclipped, a few samples of a 256-sample batch would
// carry nearly all the weight of eq. 9's second expectation and its variance would explode. A
// bound of 20 still lets a clearly expert-like sample count twenty times a doubtful one. Clipping
// in log space (min(z1, log bound)) before the exponential also keeps exp finite for any z1.
inline constexpr double default_weight_bound = 20.0;
// Its logarithm, the clip point of z1, as a constant: a loss is built afresh for every minibatch,
// and a logarithm per build was about 1% of a 256-sample IWRE loss (hoil_bench_losses).
inline constexpr double default_log_weight_bound = 2.99573227355399099344;  // log(20)

// Normalisations computed during one evaluation, keyed by the batch they came from, so that a
// weight node copied into several terms (eq. 9's mean and eq. 17's covered risk) costs one pass.
template <std::floating_point T>
struct evaluation_context {
  struct normalisation {
    const T* data;
    std::size_t size;
    T log_bound;
    T shift;
    T scale;
  };
  std::array<normalisation, 8> cache;  // entries [0, cached) only; left uninitialised
  std::size_t cached = 0;
};

template <std::floating_point T>
struct importance_weights_node : elementwise_base {
  using scalar = T;
  static constexpr std::uint64_t slots = 0;

  constant_leaf<T> d1_logits;
  T log_bound;

  [[nodiscard]] std::size_t size() const noexcept { return d1_logits.size(); }

  // w_i = exp(min(z1_i, log_bound) - shift) * scale, with shift and scale from one pass over the
  // batch when the evaluator is built.
  struct evaluator {
    const T* z1;
    T log_bound;
    T shift;
    T scale;
    block_array<T> w;  // the current block's weights

    evaluator(const importance_weights_node& n, evaluation_context<T>& context)
        : z1(n.d1_logits.input.data()), log_bound(n.log_bound) {
      normalise(n.d1_logits, context);
    }
    HOIL_LOSS_INLINE void load(const block_range& r) { w = (batch_view<T>(z1 + r.begin, r.size).min(log_bound) - shift).exp() * scale; }
    HOIL_LOSS_INLINE [[nodiscard]] const block_array<T>& values() const noexcept { return w; }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>&, Sink&) const noexcept {}

  private:
    void normalise(const constant_leaf<T>& leaf, evaluation_context<T>& context) {
      const std::span<const T> z = leaf.input;
      for (std::size_t k = 0; k < context.cached; ++k) {
        const auto& c = context.cache[k];
        if (c.data == z.data() && c.size == z.size() && c.log_bound == log_bound) {
          shift = c.shift;
          scale = c.scale;
          return;
        }
      }
      // One pass with a running maximum as the shift (as in a streaming softmax): the largest
      // clipped alpha contributes exp(0) = 1, so the sum cannot underflow even when every z1 is
      // very negative, and no exponential overflows. Each block is shifted by the maximum so far,
      // including its own, and the earlier blocks' sum is rescaled when the maximum grows.
      T m = -std::numeric_limits<T>::infinity();
      detail::accumulator_t sum = 0;
      detail::for_each_block(z.size(), [&](const block_range& r) {
        const block_array<T> a = leaf.block(r).min(log_bound);
        const T grown = std::max(m, a.maxCoeff());
        if (grown > m) sum *= std::exp(static_cast<detail::accumulator_t>(m) - static_cast<detail::accumulator_t>(grown));
        m = grown;
        sum += (a - m).exp().sum();
      });
      shift = m;
      scale = static_cast<T>(static_cast<detail::accumulator_t>(z.size()) / sum);
      if (context.cached < context.cache.size()) context.cache[context.cached++] = {z.data(), z.size(), log_bound, shift, scale};
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    d1_logits.for_each_leaf(f);
  }
};

// Weights from a batch of D1 logits (one per positive sample of D2's batch).
template <typename In>
auto importance_weights(const In& d1_logits, double bound = default_weight_bound,
                        const char* name = "D1 logits (importance weights)") {
  if (!(bound > 0) || !std::isfinite(bound)) {
    throw invalid_argument(detail::concat("hoil::loss: importance-weight clip bound must be positive and finite, got ", bound));
  }
  auto z = constant(d1_logits, name);
  using T = typename decltype(z)::scalar;
  const double log_bound = bound == default_weight_bound ? default_log_weight_bound : std::log(bound);
  return importance_weights_node<T>{{}, z, static_cast<T>(log_bound)};
}

}  // namespace hoil::loss
