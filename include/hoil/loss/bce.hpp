// Binary cross-entropy on logits, l_i = -y_i log sigmoid(z_i) - (1 - y_i) log(1 - sigmoid(z_i)).
//
// Sign convention (DESIGN.md): sigmoid(z) is the probability that a sample is expert-like, the
// positive class. The paper maximises eqs. 1, 5 and 9 with the classes named the other way round;
// minimising bce(z, positive) on one set and bce(z, negative) on the other is the same problem
// with our labels: positives are D1's demonstrations and D2's (weighted) initial data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/leaves.hpp"

namespace hoil::loss {

enum class class_label { negative, positive };

// One label for the whole batch, owned by value.
template <std::floating_point T>
struct scalar_label {
  T y;

  struct evaluator {
    T y;
    Eigen::Index size = 0;

    evaluator(const scalar_label& l, evaluation_context<T>&) noexcept : y(l.y) {}
    HOIL_LOSS_INLINE void load(const block_range& r) noexcept { size = r.size; }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const noexcept { return block_array<T>::Constant(size, y); }
  };
};

template <leaf Z, typename Y>
struct bce_node : elementwise_base {
  using scalar = typename Z::scalar;
  static constexpr std::uint64_t slots = Z::slots;

  Z z;
  Y y;  // scalar_label or constant_leaf (soft or per-sample labels); never differentiated

  [[nodiscard]] std::size_t size() const noexcept { return z.size(); }

  struct evaluator {
    typename Z::evaluator z;
    typename Y::evaluator y;
    block_array<scalar> e;  // exp(-|z|) of the current block

    evaluator(const bce_node& n, evaluation_context<scalar>& context) : z(n.z, context), y(n.y, context) {}
    HOIL_LOSS_INLINE void load(const block_range& r) {
      z.load(r);
      y.load(r);
      e = (-z.values().abs()).exp();
    }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const { return detail::bce_values(z.values(), e, y.values()); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      z.backprop(upstream * (detail::logistic(z.values(), e) - y.values()), sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    z.for_each_leaf(f);
    if constexpr (leaf<Y>) y.for_each_leaf(f);
  }
};

template <leaf Z>
auto bce(const Z& z, class_label label) {
  using T = typename Z::scalar;
  return bce_node<Z, scalar_label<T>>{{}, z, {label == class_label::positive ? T(1) : T(0)}};
}

// A soft label y in [0, 1] for the whole batch.
template <leaf Z>
auto bce(const Z& z, std::type_identity_t<typename Z::scalar> y) {
  if (!(y >= 0 && y <= 1)) {
    throw invalid_argument(detail::concat("hoil::loss: bce label of ", z.name, " must lie in [0, 1], got ", y));
  }
  return bce_node<Z, scalar_label<typename Z::scalar>>{{}, z, {y}};
}

// Per-sample labels in [0, 1] (e.g. the three-way labels of queried samples turned into targets).
template <leaf Z, std::floating_point T>
auto bce(const Z& z, const constant_leaf<T>& labels) {
  static_assert(std::is_same_v<T, typename Z::scalar>, "hoil::loss: labels and logits must share a scalar type");
  detail::require_same_length(z.size(), z.name, labels.size(), labels.name);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!(labels.input[i] >= 0 && labels.input[i] <= 1)) {  // -1/0/+1 labels passed as they are, say
      throw invalid_argument(detail::concat("hoil::loss: bce label ", i, " of ", labels.name, " (for ", z.name,
                                            ") must lie in [0, 1], got ", labels.input[i]));
    }
  }
  return bce_node<Z, constant_leaf<T>>{{}, z, labels};
}

}  // namespace hoil::loss
