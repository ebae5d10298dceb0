// Learning with rejection (paper eqs. 17-19, after Geifman & El-Yaniv's SelectiveNet).
// g_i = sigmoid(s_i) from the rejection model's logit s_i, read as "covered" when > 0.5. Over a
// batch of m samples, possibly in several segments (D2's initial data and pi_2's samples):
//   coverage (eq. 18)        phi = (1/m) sum_i g_i
//   covered risk (eq. 19)    r   = [(1/m) sum_i l_i g_i] / phi = sum_i l_i g_i / sum_i g_i
//   rejection loss (eq. 17)  L   = r + lambda max(0, c - phi)^2,   c = 0.8, lambda = 1 (appendix)
// SelectiveNet's published code instead uses (1/m) sum_i l_i g_i, without the division, and
// lambda = 32; that variant is rejection_form::selectivenet.
//
// Gradients flow through the coverage: with G = sum g, Q = sum l g, h = max(0, c - G/m),
//   paper:        dL/dl_i = g_i / G,  dL/dg_i = (l_i - Q/G) / G - 2 lambda h / m
//   selectivenet: dL/dl_i = g_i / m,  dL/dg_i = l_i / m       - 2 lambda h / m
// and dL/ds_i = dL/dg_i * g_i (1 - g_i). So the term needs G and Q first: one reduction pass over
// its segments, then its contributions join the gradient loop with every other term.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/evaluator_pack.hpp"
#include "hoil/loss/expression.hpp"
#include "hoil/loss/leaves.hpp"

namespace hoil::loss {

enum class rejection_form {
  paper,         // eq. 17 with eq. 19's division by the coverage
  selectivenet,  // mean(l g) + lambda max(0, c - phi)^2, as in SelectiveNet's code
};

template <std::floating_point T>
struct rejection_options {
  T coverage = T(0.8);  // c, the target coverage
  T lambda = T(1);      // weight of the coverage penalty
  rejection_form form = rejection_form::paper;
};

template <std::floating_point T>
constexpr rejection_options<T> selectivenet_options() {
  return {T(0.8), T(32), rejection_form::selectivenet};
}

// One segment: per-sample losses l and the rejection model's logits s on the same samples.
template <elementwise E, leaf S>
struct covered_segment {
  E loss;
  S logits;
};

template <elementwise E, leaf S>
covered_segment<E, S> covered(const E& loss, const S& rejection_logits) {
  static_assert(std::is_same_v<typename E::scalar, typename S::scalar>,
                "hoil::loss: losses and rejection logits must share a scalar type");
  detail::require_same_length(loss.size(), detail::describe(loss), rejection_logits.size(), rejection_logits.name);
  return {loss, rejection_logits};
}

// The loss of a segment that only feeds the coverage penalty.
template <std::floating_point T>
struct zero_loss : elementwise_base {
  using scalar = T;
  static constexpr std::uint64_t slots = 0;
  std::size_t n;
  [[nodiscard]] std::size_t size() const noexcept { return n; }

  struct evaluator {
    Eigen::Index current = 0;

    evaluator(const zero_loss&, evaluation_context<T>&) noexcept {}
    HOIL_LOSS_INLINE void load(const block_range& r) noexcept { current = r.size; }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const noexcept { return block_array<T>::Zero(current); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>&, Sink&) const noexcept {}
  };

  template <typename F>
  void for_each_leaf(F&&) const {}
};

template <typename... Segments>
struct rejection_term {
  using first = std::tuple_element_t<0, std::tuple<Segments...>>;
  using scalar = typename decltype(first::loss)::scalar;
  static constexpr std::size_t segment_count = sizeof...(Segments);
  static constexpr std::array<std::uint64_t, segment_count> segment_slots{
      (decltype(Segments::loss)::slots | decltype(Segments::logits)::slots)...};

  std::tuple<Segments...> segments;
  rejection_options<scalar> options;
  bool risk = true;     // eq. 19's covered risk
  bool penalty = true;  // eq. 17's coverage penalty
  // Adds mean_weight * mean(l) over each segment: the plain expectations of eqs. 1, 5 and 9 over
  // the same per-sample losses, so that each l_i is computed once per pass, not once per term.
  scalar mean_weight = 0;
  scalar scale = 1;

  class evaluator {
  public:
    evaluator(const rejection_term& t, evaluation_context<scalar>& context)
        : term_(t),
          segments_(std::apply([&](const auto&... s) { return segment_evaluators(context, s...); }, t.segments)) {}

    // Flattened (block.hpp): left out of line, the segment evaluators' calls spill each block's
    // Eigen expressions to the stack, about 10% of a 256-sample evaluation. A hand-written loop
    // over the same maths is not helped by the attribute, so it only removes the abstraction's cost.
    HOIL_LOSS_FLATTEN void reduce() {
      using acc_t = detail::accumulator_t;
      const rejection_options<scalar>& settings = term_.options;
      acc_t g_sum = 0;
      acc_t lg_sum = 0;
      std::size_t m = 0;
      segments_.apply(
          [&](auto&... s) {
            (
                [&] {
                  m += s.node.logits.size();
                  detail::for_each_block(s.node.logits.size(), [&](const block_range& r) {
                    const auto logits = s.node.logits.block(r);
                    const block_array<scalar> e = (-logits.abs()).exp();
                    const block_array<scalar> g = detail::logistic(logits, e);
                    g_sum += g.sum();
                    if (term_.risk) {
                      s.loss.load(r);
                      lg_sum += (s.loss.values() * g).sum();
                    }
                  });
                }(),
                ...);
          });
      const acc_t mm = static_cast<acc_t>(m);
      const acc_t short_by = static_cast<acc_t>(settings.coverage) - g_sum / mm;
      // Not std::max: a NaN coverage must stay NaN so that the bad input is reported.
      const acc_t h = short_by > 0 || std::isnan(short_by) ? short_by : 0;
      const acc_t lambda = static_cast<acc_t>(settings.lambda);
      const acc_t term_scale = term_.scale;
      acc_t value = term_.penalty ? lambda * h * h : 0;
      rescaled_ = term_.risk && settings.form == rejection_form::paper &&
                  g_sum < mm * std::sqrt(static_cast<acc_t>(std::numeric_limits<scalar>::min()));
      if (rescaled_) {
        rescaled_sums(g_sum, lg_sum);
        a_ = static_cast<scalar>(term_scale / g_sum);
        offset_ = static_cast<scalar>(lg_sum / g_sum);
        value += lg_sum / g_sum;
      } else if (term_.risk) {
        const acc_t denominator = settings.form == rejection_form::paper ? g_sum : mm;
        a_ = static_cast<scalar>(term_scale / denominator);
        offset_ = settings.form == rejection_form::paper ? static_cast<scalar>(lg_sum / g_sum) : scalar(0);
        value += lg_sum / denominator;
      } else {
        a_ = 0;
        offset_ = 0;
      }
      b_ = term_.penalty ? static_cast<scalar>(term_scale * 2 * lambda * h / mm) : scalar(0);
      result_ = static_cast<scalar>(term_scale * value);
      std::size_t k = 0;
      segments_.apply(
          [&](const auto&... s) {
            ((mean_upstream_[k++] = term_.scale * term_.mean_weight / static_cast<scalar>(s.node.logits.size())), ...);
          });
      mean_sums_.fill(0);
    }

    template <std::size_t S>
    [[nodiscard]] std::size_t segment_size() const noexcept {
      return segments_.template get<S>().node.logits.size();
    }

    template <std::size_t S, typename Sink>
    void step(const block_range& r, Sink& sink) {  // inlined into the expression's flattened block
      auto& s = segments_.template get<S>();
      s.loss.load(r);
      s.logits.load(r);
      const auto logits = s.logits.values();
      const detail::logistic_block<scalar> g(logits);
      const block_array<scalar> l = s.loss.values();
      if (!rescaled_) {
        s.loss.backprop(g.g * a_ + mean_upstream_[S], sink);
        s.logits.backprop(((l - offset_) * a_ - b_) * g.slope(), sink);
      } else {
        const block_array<scalar> share = (logits - shift_).exp() * a_;  // g_i / G
        s.loss.backprop(share + mean_upstream_[S], sink);
        s.logits.backprop((l - offset_) * share * (scalar(1) - g.g) - b_ * g.slope(), sink);
      }
      mean_sums_[S] += l.sum();
    }

    [[nodiscard]] scalar value() const noexcept {
      if (term_.mean_weight == 0) return result_;
      detail::accumulator_t means = 0;
      std::size_t k = 0;
      segments_.apply(
          [&](const auto&... s) {
            ((means += mean_sums_[k++] / static_cast<detail::accumulator_t>(s.node.logits.size())), ...);
          });
      return static_cast<scalar>(result_ + term_.scale * term_.mean_weight * means);
    }

  private:
    template <typename Segment>
    struct segment_evaluator {
      const Segment& node;
      typename decltype(Segment::loss)::evaluator loss;
      typename decltype(Segment::logits)::evaluator logits;

      segment_evaluator(const Segment& s, evaluation_context<scalar>& context)
          : node(s), loss(s.loss, context), logits(s.logits, context) {}
    };

    // sum exp(s - shift) and sum l exp(s - shift) with a running maximum as the shift, raised
    // per block as in the importance weights' normalisation.
    void rescaled_sums(detail::accumulator_t& g_sum, detail::accumulator_t& lg_sum) {
      using acc_t = detail::accumulator_t;
      shift_ = -std::numeric_limits<scalar>::infinity();
      g_sum = 0;
      lg_sum = 0;
      segments_.apply(
          [&](auto&... s) {
            (detail::for_each_block(s.node.logits.size(),
                                    [&](const block_range& r) {
                                      const auto logits = s.node.logits.block(r);
                                      const scalar grown = std::max(shift_, logits.maxCoeff());
                                      if (grown > shift_) {
                                        const acc_t f = std::exp(static_cast<acc_t>(shift_) - static_cast<acc_t>(grown));
                                        g_sum *= f;
                                        lg_sum *= f;
                                        shift_ = grown;
                                      }
                                      const block_array<scalar> e = (logits - shift_).exp();
                                      s.loss.load(r);
                                      g_sum += e.sum();
                                      lg_sum += (e * s.loss.values()).sum();
                                    }),
             ...);
          });
    }

    const rejection_term& term_;
    using segment_evaluators = detail::evaluator_pack<segment_evaluator<Segments>...>;
    segment_evaluators segments_;
    // dL/dl_i = g_i a, dL/dg_i = (l_i - offset) a - b, all times the term's scale. When nearly
    // everything is rejected (mean g below sqrt of the smallest normal number: every s_i below
    // about -40 in float), 1/G overflows and g_i underflows; then g_i / G is computed as
    // exp(s_i - shift) a with shift = max s (sigmoid(s) = e^s to working precision there).
    scalar a_ = 0;
    scalar offset_ = 0;
    scalar b_ = 0;
    scalar shift_ = 0;
    bool rescaled_ = false;
    scalar result_ = 0;
    std::array<scalar, segment_count> mean_upstream_{};
    std::array<detail::accumulator_t, segment_count> mean_sums_{};
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    std::apply([&](const auto&... s) { ((s.loss.for_each_leaf(f), s.logits.for_each_leaf(f)), ...); }, segments);
  }
};

namespace detail {

template <typename T>
void require_valid(const rejection_options<T>& o) {
  if (!(o.coverage > 0 && o.coverage <= 1)) {
    throw invalid_argument(concat("hoil::loss: target coverage c must lie in (0, 1], got ", o.coverage));
  }
  if (!(o.lambda >= 0) || !std::isfinite(o.lambda)) {
    throw invalid_argument(concat("hoil::loss: coverage penalty lambda must be finite and >= 0, got ", o.lambda));
  }
}

template <typename... Segments, typename T>
auto make_rejection(const rejection_options<T>& options, bool risk, bool penalty, T mean_weight, const Segments&... segments) {
  static_assert(sizeof...(Segments) > 0, "hoil::loss: a rejection term needs at least one segment");
  require_valid(options);
  using term = rejection_term<Segments...>;
  static_assert(std::is_same_v<typename term::scalar, T>, "hoil::loss: options and batches must share a scalar type");
  return expression<term>(std::tuple<term>{term{{segments...}, options, risk, penalty, mean_weight}});
}

}  // namespace detail

// Eq. 17: covered risk (eq. 19, or SelectiveNet's form) plus the coverage penalty, over segments.
template <std::floating_point T, typename... Segments>
auto rejection_loss(const rejection_options<T>& options, const Segments&... segments) {
  return detail::make_rejection(options, true, true, T(0), segments...);
}

// sum_k mean_k(l) + eq. 17 as one term: equal to mean(l_1) + ... + rejection_loss(...), with each
// per-sample loss evaluated once per pass instead of once per term.
template <std::floating_point T, typename... Segments>
auto means_plus_rejection_loss(const rejection_options<T>& options, const Segments&... segments) {
  return detail::make_rejection(options, true, true, T(1), segments...);
}

// Eq. 19 alone: sum l g / sum g over the segments.
template <typename... Segments>
auto covered_risk(const Segments&... segments) {
  using T = typename decltype(std::tuple_element_t<0, std::tuple<Segments...>>::loss)::scalar;
  return detail::make_rejection(rejection_options<T>{}, true, false, T(0), segments...);
}

// Eq. 17's penalty alone, lambda max(0, c - phi)^2 with phi (eq. 18) over the given logits.
template <std::floating_point T, leaf... S>
auto coverage_penalty(const rejection_options<T>& options, const S&... rejection_logits) {
  return detail::make_rejection(options, false, true, T(0), covered_segment<zero_loss<T>, S>{{{}, rejection_logits.size()}, rejection_logits}...);
}

}  // namespace hoil::loss
