// The QueryStrategy concept: given scores of a batch of the learner's samples, choose which of
// them to query for their O_E view through the coexistence channel, at most `budget` of them.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

#include "hoil/core/random.hpp"

namespace hoil {

// Scores of one batch of learner samples, one per sample: `discriminator` is D2's probability that
// a sample is expert-like (or TPIL's domain output); `coverage` is g2's probability of covering
// it. A strategy reads what it needs; spans a strategy does not need may be empty.
struct QueryScores {
  std::span<const float> discriminator;
  std::span<const float> coverage;
};

namespace detail {
template <typename Q>
concept has_select = requires(Q& strategy, const QueryScores& scores, std::size_t budget, Rng& rng,
                              std::vector<std::size_t>& chosen) {
  { strategy.select(scores, budget, rng, chosen) } -> std::same_as<void>;
};
}  // namespace detail

// `select` replaces `chosen` with the indices (into the batch) of the samples to query, at most
// `budget` of them. From the same generator state, a smaller budget selects those the strategy
// prefers among what a larger one selects, and as many of them as the budget allows
// (process::select_granted relies on it when ranks share a budget).
template <typename Q>
concept QueryStrategy = detail::has_select<Q>;

template <typename Q>
consteval bool check_query_strategy() {
  static_assert(detail::has_select<Q>,
                "hoil::QueryStrategy: the type needs `void select(const hoil::QueryScores&, "
                "std::size_t budget, hoil::Rng&, std::vector<std::size_t>& chosen)`");
  return true;
}

}  // namespace hoil
