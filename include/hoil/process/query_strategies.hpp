// The query strategies of IWRE and its contenders (paper table tab:contender, section 5.1):
// which of a batch of pi_2's samples to query for their O_E view, at most `budget` of them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/query_strategy.hpp"
#include "hoil/core/random.hpp"

namespace hoil::process {

namespace detail {
inline void require_scores(std::span<const float> scores, std::size_t expected, const char* strategy,
                           const char* which) {
  if (scores.size() != expected) {
    throw invalid_argument(hoil::detail::concat(strategy, ": ", which, " scores: expected ", expected, ", got ",
                                                scores.size()));
  }
}
}  // namespace detail

// GAIL, IW, BC, PPO_TrueReward: never query.
struct NeverQuery {
  void select(const QueryScores&, std::size_t, Rng&, std::vector<std::size_t>& chosen) const { chosen.clear(); }
};

// GAIL_Rand, IW_Rand: each sample independently with `probability`, within the budget. Set the
// probability to the budget ratio to spend the budget at the rate IWRE may.
struct RandomQuery {
  double probability = 0.0;

  void select(const QueryScores& scores, std::size_t budget, Rng& rng, std::vector<std::size_t>& chosen) const {
    chosen.clear();
    for (std::size_t i = 0; i < scores.discriminator.size() && chosen.size() < budget; ++i) {
      if (rng.uniform() < probability) chosen.push_back(i);
    }
  }
};

// TPIL, GAMA: query when the (domain) discriminator's output exceeds the threshold (0.5,
// appendix).
struct ThresholdQuery {
  double threshold = 0.5;

  void select(const QueryScores& scores, std::size_t budget, Rng&, std::vector<std::size_t>& chosen) const {
    chosen.clear();
    for (std::size_t i = 0; i < scores.discriminator.size() && chosen.size() < budget; ++i) {
      if (scores.discriminator[i] > threshold) chosen.push_back(i);
    }
  }
};

// IWRE (algorithm 2, line 6): query when <I(D2), g2> = +1, i.e. D2 > 0.5 (expert-like) and
// g2 > 0.5 (covered): the samples pi_2 takes for latent demonstrations, whose O_E view D1 and g1
// then confirm or correct. Thresholds 0.5 for both (appendix). When the budget cannot take them
// all, the highest D2 * g2 go first (appendix, query efficiency: "preferentially queries those
// data with high <D2, g2> output"); ties keep batch order. With `fill_budget` every sample
// qualifies, so the budget is spent in full on the highest D2 * g2 (not the paper's rule: an
// option to tell whether IWRE lacks the right labels or only enough of them).
struct RejectionQuery {
  double discriminator_threshold = 0.5;
  double coverage_threshold = 0.5;
  bool fill_budget = false;

  void select(const QueryScores& scores, std::size_t budget, Rng&, std::vector<std::size_t>& chosen) const {
    detail::require_scores(scores.coverage, scores.discriminator.size(), "RejectionQuery", "coverage");
    chosen.clear();
    for (std::size_t i = 0; i < scores.discriminator.size(); ++i) {
      if (fill_budget || (scores.discriminator[i] > discriminator_threshold && scores.coverage[i] > coverage_threshold)) {
        chosen.push_back(i);
      }
    }
    if (chosen.size() > budget) {
      const auto score = [&](std::size_t i) { return scores.discriminator[i] * scores.coverage[i]; };
      std::ranges::stable_sort(chosen, [&](std::size_t a, std::size_t b) { return score(a) > score(b); });
      chosen.resize(budget);
    }
  }
};

// This rank's queries of a batch of `samples`: what `strategy` selects within the channel's
// remaining budget, of which the channel grants this rank a share (collective when the budget is
// shared among ranks). When the other ranks leave it less than it selected, it selects again
// within its grant from the same draws, so that the strategy's own preference decides which
// samples go (RejectionQuery: the highest D2 * g2), not their place in the batch. Alone, the
// grant is always what was selected.
template <typename Strategy, typename Channel>
  requires QueryStrategy<std::remove_cvref_t<Strategy>>
void select_granted(Strategy&& strategy, const QueryScores& scores, std::size_t samples, Channel& channel,
                    Rng& rng, std::vector<std::size_t>& chosen) {
  // A user's strategy may choose any index: one past the batch would read past its samples.
  const auto require_in_batch = [&] {
    for (const std::size_t i : chosen) {
      if (i >= samples) {
        throw invalid_argument(hoil::detail::concat("hoil::process::select_granted: the query strategy chose sample ", i,
                                                    " of a batch of ", samples));
      }
    }
  };
  const Rng draws = rng;
  strategy.select(scores, std::size_t(std::min<std::uint64_t>(channel.remaining(), samples)), rng, chosen);
  require_in_batch();
  if (const std::size_t granted = channel.grant(chosen.size()); granted < chosen.size()) {
    rng = draws;
    strategy.select(scores, granted, rng, chosen);
    require_in_batch();
    // The other ranks count this rank's grant as queried. Only a strategy without the concept's
    // property gets here (the built-in ones all have it), and it fails this rank alone: under
    // MPI, a failed rank aborts the others (examples/process_group.hpp).
    if (chosen.size() != granted) {
      throw invalid_argument(hoil::detail::concat("hoil::process::select_granted: the query strategy selected ",
                                                  chosen.size(), " samples within a budget of ", granted,
                                                  " from draws that gave more within a larger one"));
    }
  }
}

static_assert(check_query_strategy<NeverQuery>() && check_query_strategy<RandomQuery>() &&
              check_query_strategy<ThresholdQuery>() && check_query_strategy<RejectionQuery>());

}  // namespace hoil::process
