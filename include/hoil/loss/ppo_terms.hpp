// Per-sample PPO terms (Schulman et al. 2017), written as losses to minimise. Their gradients are
// with respect to the new log-probabilities, the value predictions and the entropies; the policy
// and value networks chain them further.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/loss/block.hpp"
#include "hoil/loss/leaves.hpp"

namespace hoil::loss {

// Clipped surrogate, l_i = -min(r_i A_i, clip(r_i, 1 - eps, 1 + eps) A_i), r_i = exp(logp_i - old_i).
// dl/dlogp_i = -r_i A_i where the unclipped branch is the minimum, else 0.
template <leaf LogP, leaf Old, leaf Adv>
struct ppo_surrogate_node : elementwise_base {
  using scalar = typename LogP::scalar;
  static constexpr std::uint64_t slots = LogP::slots;
  static_assert(Old::slots == 0 && Adv::slots == 0,
                "hoil::loss: old log-probabilities and advantages are constants of the PPO step");

  LogP new_logp;
  Old old_logp;
  Adv advantages;
  scalar epsilon;

  [[nodiscard]] std::size_t size() const noexcept { return new_logp.size(); }

  struct evaluator {
    typename LogP::evaluator new_logp;
    typename Old::evaluator old_logp;
    typename Adv::evaluator advantages;
    scalar epsilon;
    block_array<scalar> loss;   // the current block's values
    block_array<scalar> slope;  // and dvalue/dlogp

    evaluator(const ppo_surrogate_node& n, evaluation_context<scalar>& context)
        : new_logp(n.new_logp, context), old_logp(n.old_logp, context), advantages(n.advantages, context), epsilon(n.epsilon) {}
    HOIL_LOSS_INLINE void load(const block_range& r) {
      new_logp.load(r);
      old_logp.load(r);
      advantages.load(r);
      const block_array<scalar> ratio = (new_logp.values() - old_logp.values()).exp();
      const auto a = advantages.values();
      loss.resize(r.size);
      slope.resize(r.size);
      const scalar lo = scalar(1) - epsilon;
      const scalar hi = scalar(1) + epsilon;
      // A plain loop rather than Eigen's min/max, whose vectorised forms may drop a NaN ratio: it
      // must stay NaN so that the bad input is reported. The exponentials above are vectorised.
      for (Eigen::Index i = 0; i < r.size; ++i) {
        const scalar q = ratio[i];
        const scalar clipped = (q < lo ? lo : (q > hi ? hi : q)) * a[i];
        const scalar unclipped = q * a[i];
        const bool unclipped_is_min = unclipped <= clipped;
        loss[i] = unclipped_is_min ? -unclipped : -clipped;
        slope[i] = unclipped_is_min ? -unclipped : scalar(0);
      }
    }
    HOIL_LOSS_INLINE [[nodiscard]] const block_array<scalar>& values() const noexcept { return loss; }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      new_logp.backprop(upstream * slope, sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    new_logp.for_each_leaf(f);
    old_logp.for_each_leaf(f);
    advantages.for_each_leaf(f);
  }
};

template <leaf LogP, typename Old, typename Adv>
auto ppo_surrogate(const LogP& new_logp, const Old& old_logp, const Adv& advantages, double epsilon = 0.2) {
  if (!(epsilon > 0 && epsilon < 1)) {
    throw invalid_argument(detail::concat("hoil::loss: PPO clip range must lie in (0, 1), got ", epsilon));
  }
  const auto old = constant(old_logp, "old log-probabilities");
  const auto adv = constant(advantages, "advantages");
  detail::require_same_length(new_logp.size(), new_logp.name, old.size(), old.name);
  detail::require_same_length(new_logp.size(), new_logp.name, adv.size(), adv.name);
  using T = typename LogP::scalar;
  return ppo_surrogate_node<LogP, std::remove_cv_t<decltype(old)>, std::remove_cv_t<decltype(adv)>>{{}, new_logp, old, adv, static_cast<T>(epsilon)};
}

// Value regression, l_i = (v_i - R_i)^2 / 2; dl/dv_i = v_i - R_i.
template <leaf V, leaf R>
struct value_error_node : elementwise_base {
  using scalar = typename V::scalar;
  static constexpr std::uint64_t slots = V::slots;
  static_assert(R::slots == 0, "hoil::loss: returns are regression targets, not inputs");

  V predictions;
  R returns;

  [[nodiscard]] std::size_t size() const noexcept { return predictions.size(); }

  struct evaluator {
    typename V::evaluator predictions;
    typename R::evaluator returns;

    evaluator(const value_error_node& n, evaluation_context<scalar>& context)
        : predictions(n.predictions, context), returns(n.returns, context) {}
    HOIL_LOSS_INLINE void load(const block_range& r) {
      predictions.load(r);
      returns.load(r);
    }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const { return scalar(0.5) * (predictions.values() - returns.values()).square(); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      predictions.backprop(upstream * (predictions.values() - returns.values()), sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    predictions.for_each_leaf(f);
    returns.for_each_leaf(f);
  }
};

template <leaf V, typename R>
auto value_error(const V& values, const R& returns) {
  const auto ret = constant(returns, "returns");
  detail::require_same_length(values.size(), values.name, ret.size(), ret.name);
  return value_error_node<V, std::remove_cv_t<decltype(ret)>>{{}, values, ret};
}

// Entropy bonus as a loss, l_i = -H_i: minimising it raises the policy's entropy; dl/dH_i = -1.
template <leaf H>
struct entropy_loss_node : elementwise_base {
  using scalar = typename H::scalar;
  static constexpr std::uint64_t slots = H::slots;

  H entropies;

  [[nodiscard]] std::size_t size() const noexcept { return entropies.size(); }

  struct evaluator {
    typename H::evaluator entropies;

    evaluator(const entropy_loss_node& n, evaluation_context<scalar>& context) : entropies(n.entropies, context) {}
    HOIL_LOSS_INLINE void load(const block_range& r) { entropies.load(r); }
    HOIL_LOSS_INLINE [[nodiscard]] auto values() const { return -entropies.values(); }
    template <typename Up, typename Sink>
    HOIL_LOSS_INLINE void backprop(const Eigen::ArrayBase<Up>& upstream, Sink& sink) const {
      entropies.backprop(-upstream, sink);
    }
  };

  template <typename F>
  void for_each_leaf(F&& f) const {
    entropies.for_each_leaf(f);
  }
};

template <leaf H>
auto entropy_loss(const H& entropies) {
  return entropy_loss_node<H>{{}, entropies};
}

}  // namespace hoil::loss
