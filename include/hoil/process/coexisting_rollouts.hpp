// pi_2's environment copies on the learner's side of the coexistence channel (paper section 3.2):
// each copy is a CoexistingView recording the O_E view of every state it acts in onto its own
// tape; after a rollout, hand_over() moves the tapes' views into the channel's store in the
// rollout's sample order (step t of copy n is sample t * copies + n) and keeps only the handles,
// through which the learner queries the channel within its budget.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/expert_view_store.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/coexisting_view.hpp"
#include "hoil/process/query_budget.hpp"

namespace hoil::process {

template <typename Env>
class CoexistingRollouts {
  static_assert(check_heterogeneous_environment<Env>());

public:
  using View = CoexistingView<Env>;
  using ExpertSpace = typename Env::expert_space;
  using Channel = CoexistenceChannel<ExpertSpace, expert_view_source_t<Env>>;

  CoexistingRollouts(std::size_t copies, QueryBudget budget) : tapes_(copies), channel_(budget) {}

  // The copies as pi_2 steps them: copy n records onto tape n.
  [[nodiscard]] std::vector<View> attach(std::vector<Env> environments) {
    require_size("HOIL learner: environment copies", environments.size(), tapes_.size());
    std::vector<View> views;
    views.reserve(environments.size());
    for (std::size_t n = 0; n < environments.size(); ++n) views.emplace_back(std::move(environments[n]), tapes_[n]);
    return views;
  }

  void start_rollout() noexcept {
    for (auto& tape : tapes_) tape.clear();
  }

  // After a rollout of `samples` samples: the tapes' views replace the store's, the handles
  // follow the sample order, and a ratio budget grows with the samples.
  void hand_over(std::size_t samples) {
    channel_.clear_store();
    const std::size_t copies = tapes_.size(), steps = samples / copies;
    handles_.resize(samples);
    for (std::size_t n = 0; n < copies; ++n) {
      require_size("HOIL learner: O_E views recorded by an environment copy", tapes_[n].size(), steps);
    }
    for (std::size_t t = 0; t < steps; ++t) {
      for (std::size_t n = 0; n < copies; ++n) handles_[t * copies + n] = tapes_[n].put_into(channel_.store(), t);
    }
    channel_.add_learner_samples(samples);
  }

  [[nodiscard]] Channel& channel() noexcept { return channel_; }
  [[nodiscard]] const Channel& channel() const noexcept { return channel_; }
  // The last rollout's O_E views in the channel, by sample.
  [[nodiscard]] const std::vector<ExpertViewHandle>& handles() const noexcept { return handles_; }

private:
  std::vector<typename View::tape_type> tapes_;  // one per copy; sized once, so the views' pointers stay valid
  Channel channel_;
  std::vector<ExpertViewHandle> handles_;
};

}  // namespace hoil::process
