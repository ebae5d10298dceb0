// Weighting of a per-sample term: w * l with w a non-differentiable per-sample weight (importance
// weights, or any constant batch), and k * l with a scalar k owned by value.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/leaves.hpp"

namespace hoil::loss {

template <elementwise W, elementwise E>
struct weighted_node : elementwise_base {
  static_assert(W::slots == 0, "hoil::loss: weights are constants; a differentiable weight is not supported");
  using scalar = typename E::scalar;
  static constexpr std::uint64_t slots = E::slots;

  W weights;
  E term;

  [[nodiscard]] std::size_t size() const noexcept { return term.size(); }

  struct evaluator {
    typename W::evaluator weights;
    typename E::evaluator term;

    evaluator(const weighted_node& n, evaluation_context<scalar>& context)
        : weights(n.weights, context), term(n.term, context) {}
    HOIL_LOSS_INLINE void load(const block_range& r) {
      weights.load(r);
      term.load(r);
    }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const { return weights.values() * term.values(); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      term.backprop(upstream * weights.values(), sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    weights.for_each_leaf(f);
    term.for_each_leaf(f);
  }
};

template <elementwise E>
struct scaled_node : elementwise_base {
  using scalar = typename E::scalar;
  static constexpr std::uint64_t slots = E::slots;

  scalar k;
  E term;

  [[nodiscard]] std::size_t size() const noexcept { return term.size(); }

  struct evaluator {
    scalar k;
    typename E::evaluator term;

    evaluator(const scaled_node& n, evaluation_context<scalar>& context) : k(n.k), term(n.term, context) {}
    HOIL_LOSS_INLINE void load(const block_range& r) { term.load(r); }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const { return k * term.values(); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      term.backprop(upstream * k, sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    term.for_each_leaf(f);
  }
};

namespace detail {

// The name of the batch a per-sample term is over, for error messages.
template <typename E>
const char* describe(const E& e) {
  if constexpr (leaf<E>) {
    return e.name;
  } else if constexpr (requires { e.d1_logits; }) {
    return e.d1_logits.name;
  } else if constexpr (requires { e.z; }) {
    return describe(e.z);
  } else if constexpr (requires { e.term; }) {
    return describe(e.term);
  } else {
    return "a per-sample term";
  }
}

template <typename K>
void require_finite_factor(K k) {
  if (!std::isfinite(static_cast<double>(k))) {
    throw invalid_argument(detail::concat("hoil::loss: a scalar factor must be finite, got ", k));
  }
}

}  // namespace detail

// w * l: the weights must be constants (slots == 0); either operand order.
template <elementwise W, elementwise E>
  requires(W::slots == 0)
auto operator*(const W& weights, const E& term) {
  static_assert(std::is_same_v<typename W::scalar, typename E::scalar>,
                "hoil::loss: weights and term must share a scalar type");
  detail::require_same_length(weights.size(), detail::describe(weights), term.size(), detail::describe(term));
  return weighted_node<W, E>{{}, weights, term};
}

template <elementwise E, elementwise W>
  requires(W::slots == 0 && E::slots != 0)
auto operator*(const E& term, const W& weights) {
  return weights * term;
}

template <typename K, elementwise E>
  requires std::is_arithmetic_v<K>
auto operator*(K k, const E& term) {
  detail::require_finite_factor(k);
  return scaled_node<E>{{}, static_cast<typename E::scalar>(k), term};
}

template <elementwise E, typename K>
  requires std::is_arithmetic_v<K>
auto operator*(const E& term, K k) {
  return k * term;
}

}  // namespace hoil::loss
