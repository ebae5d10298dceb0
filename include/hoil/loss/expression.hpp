// Loss expressions: a sum of scalar terms (means of per-sample terms, rejection losses), built
// with +, - and scalar *, and evaluated in the fewest passes over the batch.
//
// Every scalar term is made of segments: a per-sample expression over one batch (a mean has one
// segment; a rejection loss over positives and negatives has two). Segments that share an input
// slot are evaluated in the same loop over blocks of samples (block.hpp), so each gradient
// element is written once per evaluation, with the contributions of all terms summed while the
// block is in L1. Before that loop, a term that needs a batch reduction (the coverage mean(g) of
// eq. 18, the weight normalisation) makes its own pass; a mean needs none. No heap allocation
// (block buffers live on the stack, in the evaluators that evaluate() builds from the terms), no
// virtual calls: the whole structure is in the types.
//
// Lifetime: terms hold views of batch data and own their scalars by value, so
// `auto loss = 0.5 * mean(bce(z, positive)) + ...;` never dangles as long as the batches live;
// evaluate() returns a plain scalar and writes the gradients into the buffers the leaves view.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <tuple>
#include <type_traits>
#include <utility>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/evaluator_pack.hpp"
#include "hoil/loss/importance_weights.hpp"
#include "hoil/loss/leaves.hpp"
#include "hoil/loss/weighting.hpp"

namespace hoil::loss {

// The mean of a per-sample term over its batch (the empirical expectations of eqs. 1, 5, 9).
template <elementwise E>
struct mean_term {
  using scalar = typename E::scalar;
  static constexpr std::size_t segment_count = 1;
  static constexpr std::array<std::uint64_t, 1> segment_slots{E::slots};

  E term;
  scalar scale = 1;

  struct evaluator {
    typename E::evaluator term;
    std::size_t n;
    scalar scale;
    scalar upstream;
    detail::accumulator_t sum = 0;

    evaluator(const mean_term& t, evaluation_context<scalar>& context)
        : term(t.term, context), n(t.term.size()), scale(t.scale), upstream(t.scale / static_cast<scalar>(n)) {}
    void reduce() noexcept {}  // a mean needs no pass before the gradient loop
    template <std::size_t S>
    [[nodiscard]] std::size_t segment_size() const noexcept {
      return n;
    }
    template <std::size_t S, typename Sink>
    void step(const block_range& r, Sink& sink) {
      term.load(r);
      sum += term.values().sum();
      term.backprop(block_array<scalar>::Constant(r.size, upstream), sink);
    }
    [[nodiscard]] scalar value() const noexcept {
      return static_cast<scalar>(scale * sum / static_cast<detail::accumulator_t>(n));
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    term.for_each_leaf(f);
  }
};

template <typename... Terms>
class expression;

namespace detail {

template <typename... Terms>
struct layout {
  static constexpr std::size_t count = (Terms::segment_count + ...);

  template <typename Pick>
  static constexpr auto table(Pick pick) {
    std::array<decltype(pick(std::size_t{}, std::size_t{}, std::uint64_t{})), count> out{};
    std::size_t g = 0;
    std::size_t t = 0;
    (
        [&] {
          for (std::size_t s = 0; s < Terms::segment_count; ++s) out[g++] = pick(t, s, Terms::segment_slots[s]);
          ++t;
        }(),
        ...);
    return out;
  }

  static constexpr auto masks = table([](std::size_t, std::size_t, std::uint64_t m) { return m; });
  static constexpr auto term_of = table([](std::size_t t, std::size_t, std::uint64_t) { return t; });
  static constexpr auto segment_of = table([](std::size_t, std::size_t s, std::uint64_t) { return s; });

  // component[g]: the smallest index of the segments connected to g through shared slots.
  static constexpr auto component = [] {
    std::array<std::size_t, count> rep{};
    for (std::size_t g = 0; g < count; ++g) rep[g] = g;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t a = 0; a < count; ++a) {
        for (std::size_t b = 0; b < count; ++b) {
          if ((masks[a] & masks[b]) != 0 && rep[a] != rep[b]) {
            const std::size_t lo = rep[a] < rep[b] ? rep[a] : rep[b];
            const std::size_t hi = rep[a] < rep[b] ? rep[b] : rep[a];
            for (auto& r : rep) {
              if (r == hi) r = lo;
            }
            changed = true;
          }
        }
      }
    }
    return rep;
  }();

  static constexpr std::uint64_t all_slots = [] {
    std::uint64_t m = 0;
    for (auto x : masks) m |= x;
    return m;
  }();
  static constexpr std::size_t slot_count = static_cast<std::size_t>(64 - std::countl_zero(all_slots));
};

template <typename T>
bool overlaps(const T* a, std::size_t na, const T* b, std::size_t nb) {
  const std::less<const T*> before;
  return before(a, b + nb) && before(b, a + na);
}

// Checks that each slot names one batch and one gradient buffer, and that no gradient buffer
// overlaps another or any batch the expression reads; returns the buffers by slot.
template <typename T, std::size_t SlotCount, typename TermTuple>
std::array<T*, SlotCount> bind_slots(const TermTuple& terms) {
  struct binding {
    const T* input = nullptr;
    std::size_t size = 0;
    T* gradient = nullptr;
    const char* name = nullptr;
  };
  std::array<binding, SlotCount> table{};
  const auto each_leaf = [&](auto&& f) { std::apply([&](const auto&... t) { (t.for_each_leaf(f), ...); }, terms); };
  each_leaf([&](const auto& l) {
    if constexpr (std::remove_cvref_t<decltype(l)>::slots != 0) {
      auto& b = table[std::remove_cvref_t<decltype(l)>::slot];
      if (b.name == nullptr) {
        b = {l.input.data(), l.input.size(), l.gradient.data(), l.name};
      } else if (b.input != l.input.data() || b.size != l.input.size() || b.gradient != l.gradient.data()) {
        throw invalid_argument(concat("hoil::loss: slot ", std::remove_cvref_t<decltype(l)>::slot,
                                      " is bound to two different batches or gradient buffers ('", b.name,
                                      "' and '", l.name, "')"));
      }
    }
  });
  std::array<T*, SlotCount> gradients{};
  for (std::size_t a = 0; a < SlotCount; ++a) {
    gradients[a] = table[a].gradient;
    if (table[a].name == nullptr) continue;
    for (std::size_t b = a + 1; b < SlotCount; ++b) {
      if (table[b].name != nullptr && overlaps<T>(table[a].gradient, table[a].size, table[b].gradient, table[b].size)) {
        throw invalid_argument(concat("hoil::loss: gradient buffers of '", table[a].name, "' and '", table[b].name,
                                      "' overlap"));
      }
    }
    each_leaf([&](const auto& l) {
      if (overlaps<T>(table[a].gradient, table[a].size, l.input.data(), l.input.size())) {
        throw invalid_argument(concat("hoil::loss: gradient buffer of '", table[a].name, "' overlaps the batch '",
                                      l.name, "' that the loss reads"));
      }
    });
  }
  return gradients;
}

// Called only when the value is not finite: names the first input holding a NaN or an infinity.
// Finite inputs give a finite value for every term here except a PPO ratio that overflows,
// which is then returned as it is.
template <typename TermTuple>
void diagnose(const TermTuple& terms) {
  std::apply(
      [](const auto&... t) {
        (t.for_each_leaf([](const auto& l) {
          for (std::size_t i = 0; i < l.input.size(); ++i) {
            if (std::isnan(l.input[i])) {
              throw invalid_argument(concat("hoil::loss: ", l.name, " is NaN at index ", i));
            }
            if (std::isinf(l.input[i])) {
              throw invalid_argument(concat("hoil::loss: ", l.name, " is infinite at index ", i,
                                            " and the loss is not finite"));
            }
          }
        }),
         ...);
      },
      terms);
}

template <typename Term>
Term scaled(Term t, typename Term::scalar k) {
  t.scale *= k;
  return t;
}

}  // namespace detail

template <typename... Terms>
class expression {
public:
  using scalar = typename std::tuple_element_t<0, std::tuple<Terms...>>::scalar;
  static_assert((std::is_same_v<scalar, typename Terms::scalar> && ...),
                "hoil::loss: all terms of an expression must share a scalar type");

  explicit expression(std::tuple<Terms...> terms) : terms_(std::move(terms)) {}

  [[nodiscard]] const std::tuple<Terms...>& terms() const noexcept { return terms_; }

  // The loss value; every gradient buffer viewed by a leaf is overwritten with dLoss/dinput.
  // Throws invalid_argument for inconsistent slots or overlapping buffers, and, when the value
  // is not finite, for the first NaN or infinite input (the buffers are then unspecified).
  scalar evaluate() const {
    using L = detail::layout<Terms...>;
    const auto gradients = detail::bind_slots<scalar, L::slot_count>(terms_);
    evaluation_context<scalar> context;
    // Built in place, left to right, so that a weight normalisation that two terms share is
    // computed by the first and found in the context by the second.
    evaluators work = std::apply([&](const auto&... t) { return evaluators(context, t...); }, terms_);
    work.apply([](auto&... t) { (t.reduce(), ...); });
    [&]<std::size_t... C>(std::index_sequence<C...>) {
      (run_component<C>(work, gradients), ...);
    }(std::make_index_sequence<L::count>{});
    const scalar value = work.apply([](const auto&... t) { return (t.value() + ...); });
    if (!std::isfinite(value)) detail::diagnose(terms_);
    return value;
  }

private:
  using evaluators = detail::evaluator_pack<typename Terms::evaluator...>;

  using gradient_buffers = std::array<scalar*, detail::layout<Terms...>::slot_count>;

  template <std::size_t C>
  static void run_component(evaluators& work, const gradient_buffers& gradients) {
    using L = detail::layout<Terms...>;
    if constexpr (L::component[C] == C) {
      const std::size_t n = work.template get<L::term_of[C]>().template segment_size<L::segment_of[C]>();
      detail::for_each_block(n, [&](const block_range& r) { run_block<C>(work, gradients, r); });
    }
  }

  // One block of component C: every segment of C steps through it. Flattened (block.hpp): with
  // the segments' steps left out of line, GAIL's loss at 256 samples took about 1.11 of the
  // hand-written loop's time, flattened about 1.04 (hoil_bench_losses, BM_GailLoss_ExprOverFused).
  template <std::size_t C>
  HOIL_LOSS_FLATTEN static void run_block(evaluators& work, const gradient_buffers& gradients, const block_range& r) {
    using L = detail::layout<Terms...>;
    detail::gradient_sink<scalar, L::slot_count> sink{gradients, r};
    [&]<std::size_t... G>(std::index_sequence<G...>) {
      (
          [&] {
            if constexpr (L::component[G] == C) {
              work.template get<L::term_of[G]>().template step<L::segment_of[G]>(r, sink);
            }
          }(),
          ...);
    }(std::make_index_sequence<L::count>{});
  }

  std::tuple<Terms...> terms_;
};

template <typename... Terms>
auto evaluate(const expression<Terms...>& e) {
  return e.evaluate();
}

// mean(l): (1/n) sum_i l_i.
template <elementwise E>
expression<mean_term<E>> mean(const E& term) {
  return expression<mean_term<E>>(std::tuple<mean_term<E>>{mean_term<E>{term}});
}

template <typename... A, typename... B>
expression<A..., B...> operator+(const expression<A...>& a, const expression<B...>& b) {
  return expression<A..., B...>(std::tuple_cat(a.terms(), b.terms()));
}

template <typename K, typename... Terms>
  requires std::is_arithmetic_v<K>
expression<Terms...> operator*(K k, const expression<Terms...>& e) {
  detail::require_finite_factor(k);
  using T = typename expression<Terms...>::scalar;
  return expression<Terms...>(
      std::apply([&](const auto&... t) { return std::tuple<Terms...>(detail::scaled(t, static_cast<T>(k))...); },
                 e.terms()));
}

template <typename K, typename... Terms>
  requires std::is_arithmetic_v<K>
expression<Terms...> operator*(const expression<Terms...>& e, K k) {
  return k * e;
}

template <typename... Terms>
expression<Terms...> operator-(const expression<Terms...>& e) {
  return -1 * e;
}

template <typename... A, typename... B>
expression<A..., B...> operator-(const expression<A...>& a, const expression<B...>& b) {
  return a + (-b);
}

}  // namespace hoil::loss
