// The leaves of a loss expression: views of batch data. A network's output for B samples with one
// logit is a 1 x B column-major matrix, i.e. B contiguous values; a leaf views them as a
// std::span and, if it is differentiable, views a caller-owned buffer of B values that evaluation
// fills with dLoss/dLogit, ready to be mapped to 1 x B and passed to the network's backward.
//
// A differentiable leaf carries a compile-time slot number. Two leaves with the same slot are the
// same input (their gradients are summed per block and written once); evaluation checks that
// they view the same data and the same gradient buffer. Leaves own no data: the batch must
// outlive the expression, as with any view.
//
// As in Eigen, a node is only a description (views and scalars); evaluation builds, inside
// evaluate(), the node's nested `evaluator` from it: evaluator(node, context) takes what it needs
// (and makes the batch reductions it depends on), load(r) computes the node's per-block
// intermediates for the samples of block r (exponentials into the evaluator's block buffers),
// values() is then an Eigen expression of its per-sample values, and backprop(upstream, sink)
// sends upstream * dvalue/dinput down to the leaves. The block buffers thus live only for one
// evaluation, uninitialised until a block is loaded, and never in the user's object.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"

namespace hoil::loss {

// Base of every per-sample expression (leaves, cross-entropy, weighting, PPO terms).
struct elementwise_base {};

template <typename E>
concept elementwise = std::derived_from<E, elementwise_base>;

template <typename E>
concept leaf = elementwise<E> && requires(const E& e) {
  e.input;
  e.name;
};

// Evaluation-wide scratch that is not per sample; see importance_weights.hpp.
template <std::floating_point T>
struct evaluation_context;

namespace detail {

using hoil::detail::concat;

// Anything with data() and size() over contiguous memory: std::vector, std::array, std::span,
// Eigen vectors and 1 x B / B x 1 matrices (strided Eigen views are refused).
template <typename C>
concept contiguous_batch = requires(C& c) {
  { c.data() };
  { c.size() };
} && std::is_pointer_v<decltype(std::declval<C&>().data())>;

template <typename C>
void require_contiguous(const C& c, const char* what) {
  if constexpr (requires { c.innerStride(); c.outerStride(); c.rows(); c.cols(); }) {
    // Consecutive inner vectors must follow one another too: a 1 x B block of a column-major
    // 2 x B matrix (its topRows(1)) has inner stride 1 but its values 2 apart.
    if (c.innerStride() != 1 || (c.outerSize() > 1 && c.outerStride() != c.innerSize())) {
      throw invalid_argument(detail::concat("hoil::loss: ", what, " must be contiguous (inner stride 1)"));
    }
  }
}

}  // namespace detail

// A view of a batch as contiguous values.
template <detail::contiguous_batch C>
auto as_batch(const C& c) {
  using T = std::remove_cv_t<std::remove_pointer_t<decltype(c.data())>>;
  detail::require_contiguous(c, "batch");
  return std::span<const T>(c.data(), static_cast<std::size_t>(c.size()));
}

template <detail::contiguous_batch C>
  requires(!std::is_const_v<std::remove_pointer_t<decltype(std::declval<C&>().data())>>)
auto as_gradient(C& c) {
  using T = std::remove_pointer_t<decltype(c.data())>;
  detail::require_contiguous(c, "gradient buffer");
  return std::span<T>(c.data(), static_cast<std::size_t>(c.size()));
}

// A differentiable batch of logits (or log-probabilities, value predictions, entropies).
template <std::floating_point T, std::size_t Slot>
struct logits_leaf : elementwise_base {
  static_assert(Slot < 64, "hoil::loss: slot numbers must be below 64");
  using scalar = T;
  static constexpr std::uint64_t slots = std::uint64_t{1} << Slot;
  static constexpr std::size_t slot = Slot;

  std::span<const T> input;
  std::span<T> gradient;
  const char* name;

  [[nodiscard]] std::size_t size() const noexcept { return input.size(); }
  [[nodiscard]] batch_view<T> block(const block_range& r) const noexcept { return {input.data() + r.begin, r.size}; }

  struct evaluator {
    const T* data;
    block_range current{};  // the block being evaluated

    evaluator(const logits_leaf& l, evaluation_context<T>&) noexcept : data(l.input.data()) {}
    HOIL_LOSS_INLINE void load(const block_range& r) noexcept { current = r; }
    HOIL_LOSS_INLINE [[nodiscard]] batch_view<T> values() const noexcept { return {data + current.begin, current.size}; }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      sink.template add<Slot>(upstream);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    f(*this);
  }
};

// A batch that the loss reads but does not differentiate: labels, advantages, old log-probs,
// D1's logits behind the importance weights, or a detached copy of a logit batch.
template <std::floating_point T>
struct constant_leaf : elementwise_base {
  using scalar = T;
  static constexpr std::uint64_t slots = 0;

  std::span<const T> input;
  const char* name;

  [[nodiscard]] std::size_t size() const noexcept { return input.size(); }
  [[nodiscard]] batch_view<T> block(const block_range& r) const noexcept { return {input.data() + r.begin, r.size}; }

  struct evaluator {
    const T* data;
    block_range current{};

    evaluator(const constant_leaf& l, evaluation_context<T>&) noexcept : data(l.input.data()) {}
    HOIL_LOSS_INLINE void load(const block_range& r) noexcept { current = r; }
    HOIL_LOSS_INLINE [[nodiscard]] batch_view<T> values() const noexcept { return {data + current.begin, current.size}; }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>&, Sink&) const noexcept {}
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    f(*this);
  }
};

namespace detail {

template <typename T>
void require_nonempty(std::span<const T> s, const char* name) {
  if (s.empty()) throw invalid_argument(concat("hoil::loss: ", name, ": empty batch"));
}

// Both operands of a per-sample operation must be batches of one length.
inline void require_same_length(std::size_t a, const char* a_name, std::size_t b, const char* b_name) {
  if (a != b) {
    throw invalid_argument(concat("hoil::loss: batches of different lengths: ", a_name, " has ", a,
                                  " samples, ", b_name, " has ", b));
  }
}

}  // namespace detail

// logits<Slot>(values, gradient_buffer, name): a differentiable input. The buffer receives
// dLoss/dvalue (overwritten, not accumulated) each time an expression holding it is evaluated.
template <std::size_t Slot, typename In, typename Out>
auto logits(const In& values, Out& gradient, const char* name = "logits") {
  const auto in = as_batch(values);
  const auto grad = as_gradient(gradient);
  using T = typename decltype(in)::element_type;
  static_assert(std::is_same_v<std::remove_const_t<T>, typename decltype(grad)::element_type>,
                "hoil::loss: a batch and its gradient buffer must have the same scalar type");
  detail::require_nonempty(in, name);
  // The message is built only on failure: this runs once per leaf per minibatch.
  if (grad.size() != in.size()) {
    require_size(detail::concat("hoil::loss: gradient buffer of ", name), grad.size(), in.size());
  }
  return logits_leaf<std::remove_const_t<T>, Slot>{{}, in, grad, name};
}

// A span names its buffer without owning it, so a temporary span (a slice of a larger buffer) is
// a valid gradient buffer too.
template <std::size_t Slot, typename In, typename T, std::size_t Extent>
auto logits(const In& values, std::span<T, Extent>&& gradient, const char* name = "logits") {
  std::span<T, Extent>& buffer = gradient;
  return logits<Slot>(values, buffer, name);
}

template <typename In>
auto constant(const In& values, const char* name = "constant batch") {
  const auto in = as_batch(values);
  detail::require_nonempty(in, name);
  return constant_leaf<std::remove_const_t<typename decltype(in)::element_type>>{{}, in, name};
}

// The same batch with its gradient stopped: read by a term whose gradient must not reach it
// (g1's rejection loss reads D1's cross-entropy, but D1 is trained by eq. 5 alone).
template <std::floating_point T, std::size_t Slot>
constant_leaf<T> detach(const logits_leaf<T, Slot>& l) {
  return {{}, l.input, l.name};
}

}  // namespace hoil::loss
