// Per-sample PPO terms (Schulman et al. 2017), written as losses to minimise. Their gradients are
// with respect to the new log-probabilities, the value predictions and the entropies; the policy
// and value networks chain them further.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hoil/core/error.hpp"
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
  [[nodiscard]] scalar value(std::size_t i) const noexcept {
    scalar unused = 0;
    return parts(i, unused);
  }
  template <typename Acc>
  scalar value_backprop(std::size_t i, scalar upstream, Acc& acc) const noexcept {
    scalar slope = 0;
    const scalar l = parts(i, slope);
    new_logp.backprop(i, upstream * slope, acc);
    return l;
  }
  void prepare(evaluation_context<scalar>&) noexcept {}
  template <typename F>
  void for_each_leaf(F&& f) const {
    new_logp.for_each_leaf(f);
    old_logp.for_each_leaf(f);
    advantages.for_each_leaf(f);
  }

private:
  scalar parts(std::size_t i, scalar& slope) const noexcept {
    const scalar r = std::exp(new_logp.value(i) - old_logp.value(i));
    const scalar a = advantages.value(i);
    const scalar lo = scalar(1) - epsilon;
    const scalar hi = scalar(1) + epsilon;
    // Written without std::clamp so that a NaN ratio stays NaN (and is then reported).
    const scalar clipped = (r < lo ? lo : (r > hi ? hi : r)) * a;
    const scalar unclipped = r * a;
    if (unclipped <= clipped) {
      slope = -unclipped;
      return -unclipped;
    }
    slope = 0;
    return -clipped;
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
  return ppo_surrogate_node<LogP, decltype(old), decltype(adv)>{{}, new_logp, old, adv, static_cast<T>(epsilon)};
}

// Value regression, l_i = (v_i - R_i)^2 / 2; dl/dv_i = v_i - R_i.
template <leaf V, leaf R>
struct value_error_node : elementwise_base {
  using scalar = typename V::scalar;
  static constexpr std::uint64_t slots = V::slots;
  static_assert(R::slots == 0, "hoil::loss: returns are regression targets, not inputs");

  V values;
  R returns;

  [[nodiscard]] std::size_t size() const noexcept { return values.size(); }
  [[nodiscard]] scalar value(std::size_t i) const noexcept {
    const scalar d = values.value(i) - returns.value(i);
    return scalar(0.5) * d * d;
  }
  template <typename Acc>
  scalar value_backprop(std::size_t i, scalar upstream, Acc& acc) const noexcept {
    const scalar d = values.value(i) - returns.value(i);
    values.backprop(i, upstream * d, acc);
    return scalar(0.5) * d * d;
  }
  void prepare(evaluation_context<scalar>&) noexcept {}
  template <typename F>
  void for_each_leaf(F&& f) const {
    values.for_each_leaf(f);
    returns.for_each_leaf(f);
  }
};

template <leaf V, typename R>
auto value_error(const V& values, const R& returns) {
  const auto ret = constant(returns, "returns");
  detail::require_same_length(values.size(), values.name, ret.size(), ret.name);
  return value_error_node<V, decltype(ret)>{{}, values, ret};
}

// Entropy bonus as a loss, l_i = -H_i: minimising it raises the policy's entropy; dl/dH_i = -1.
template <leaf H>
struct entropy_loss_node : elementwise_base {
  using scalar = typename H::scalar;
  static constexpr std::uint64_t slots = H::slots;

  H entropies;

  [[nodiscard]] std::size_t size() const noexcept { return entropies.size(); }
  [[nodiscard]] scalar value(std::size_t i) const noexcept { return -entropies.value(i); }
  template <typename Acc>
  scalar value_backprop(std::size_t i, scalar upstream, Acc& acc) const noexcept {
    entropies.backprop(i, -upstream, acc);
    return -entropies.value(i);
  }
  void prepare(evaluation_context<scalar>&) noexcept {}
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
