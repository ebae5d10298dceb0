// The coexistence channel (paper section 3.2, "observation coexistence"): the only door through
// which the learner's side reads the expert's view O_E of its own samples while pi_2 trains.
//
// Rollout code on the environment's side puts each pi_2 sample's O_E view into the channel's
// store and keeps only the opaque handle beside the sample's O_L view. query() turns a handle
// into the O_E observation, counting it against the budget and refusing past it. The store can
// be read only with an ExpertViewKey, and CoexistenceAccess — defined here, its key() private to
// this channel and to the evaluation-only diagnostics — is the one maker of keys, so a type on
// pi_2's side that includes no process header cannot name a way to O_E (tests/compile_fail).
//
// Under data-parallel training (share_budget), the budget is global: the counts are of every
// rank's samples and queries, and grant() shares what is left among the ranks asking at once.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/expert_view_store.hpp"
#include "hoil/core/observation_space.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/process/query_budget.hpp"

namespace hoil {

namespace process {
template <ObservationSpace ExpertSpace, typename Source = StoredView<ExpertSpace>>
class CoexistenceChannel;
template <ObservationSpace ExpertSpace, typename Source = StoredView<ExpertSpace>>
class EvaluationAccess;
}  // namespace process

struct CoexistenceAccess {
private:
  [[nodiscard]] static constexpr ExpertViewKey key() noexcept { return {}; }
  template <ObservationSpace, typename>
  friend class process::CoexistenceChannel;
  template <ObservationSpace, typename>
  friend class process::EvaluationAccess;
};

namespace process {

// Thrown by query() past the budget; the count is unchanged.
class budget_exhausted : public error {
public:
  using error::error;
};

// Source: how the store keeps the views until they are read (expert_view_source.hpp).
template <ObservationSpace ExpertSpace, typename Source>
class CoexistenceChannel {
public:
  using value_type = typename ExpertSpace::value_type;
  using store_type = ExpertViewStore<ExpertSpace, Source>;

  explicit CoexistenceChannel(QueryBudget budget) : budget_(budget) {}

  // Where the environment's side leaves O_E views; it hands the learner only handles.
  [[nodiscard]] store_type& store() noexcept { return store_; }
  [[nodiscard]] const store_type& store() const noexcept { return store_; }

  // The budget counts the samples and queries of every rank of `communicator`.
  void share_budget(const parallel::Communicator& communicator) noexcept { communicator_ = communicator; }

  // pi_2 collected `count` more samples on each rank (a ratio budget grows with them).
  void add_learner_samples(std::uint64_t count) noexcept {
    learner_samples_ += count * std::uint64_t(communicator_.size());
  }

  // How many of `wanted` queries this rank may make now. Alone: as many as remain. Shared: every
  // rank asks at once (collective) and what remains is shared out evenly among the ranks still
  // asking (so that labelling the answers costs each rank alike), the rest in rank order; the
  // other ranks' grants are counted at once, as they will query exactly those.
  [[nodiscard]] std::size_t grant(std::size_t wanted) {
    std::uint64_t left = remaining();
    if (communicator_.alone()) return std::size_t(std::min<std::uint64_t>(wanted, left));
    const std::uint64_t mine = wanted;
    const std::vector<std::uint64_t> asked = communicator_.gather(std::span<const std::uint64_t>(&mine, 1));
    std::vector<std::uint64_t> granted(asked.size(), 0);
    for (auto asking = std::size_t(std::ranges::count_if(asked, [](std::uint64_t a) { return a > 0; }));
         left > 0 && asking > 0;) {
      const std::uint64_t share = std::max<std::uint64_t>(1, left / asking);
      asking = 0;
      for (std::size_t r = 0; r < asked.size() && left > 0; ++r) {
        const std::uint64_t more = std::min({share, asked[r] - granted[r], left});
        granted[r] += more;
        left -= more;
        if (granted[r] < asked[r]) ++asking;
      }
    }
    const auto own = std::size_t(communicator_.rank());
    for (std::size_t r = 0; r < granted.size(); ++r) {
      if (r != own) queries_ += granted[r];
    }
    return std::size_t(granted[own]);
  }

  // Of every rank; queries_made_here() of this process alone (not in checkpoints).
  [[nodiscard]] std::uint64_t queries() const noexcept { return queries_; }
  [[nodiscard]] std::uint64_t queries_made_here() const noexcept { return queries_made_here_; }
  [[nodiscard]] std::uint64_t learner_samples() const noexcept { return learner_samples_; }
  [[nodiscard]] std::uint64_t remaining() const noexcept {
    const std::uint64_t allowed = budget_.allowed(learner_samples_);
    return allowed > queries_ ? allowed - queries_ : 0;
  }
  [[nodiscard]] const QueryBudget& budget() const noexcept { return budget_; }

  // The O_E view of one sample. Throws budget_exhausted past the budget.
  [[nodiscard]] value_type query(const ExpertViewHandle& handle) {
    if (remaining() == 0) {
      throw budget_exhausted(hoil::detail::concat("coexistence channel: the budget (", budget_.describe(),
                                                  ") is spent after ", queries_, " queries and ", learner_samples_,
                                                  " samples of pi_2"));
    }
    const value_type view = store_.get(handle, CoexistenceAccess::key());
    ++queries_;
    ++queries_made_here_;
    return view;
  }

  // Queries handles in order while the budget lasts; returns how many were answered (their
  // views are appended to `views`).
  std::size_t query(std::span<const ExpertViewHandle> handles, std::vector<value_type>& views) {
    std::size_t answered = 0;
    for (const ExpertViewHandle& handle : handles) {
      if (remaining() == 0) break;
      views.push_back(query(handle));
      ++answered;
    }
    return answered;
  }

  // Forgets the stored views of finished rollouts (their handles stop working).
  void clear_store() noexcept { store_.clear(); }

  // For checkpoints, between rollouts: the counts (the store is refilled by the next rollout).
  // A saved count of queries past the budget is refused.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    writer.add<std::uint64_t>(std::string(prefix) + "counts", std::vector<std::uint64_t>{queries_, learner_samples_});
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string name = std::string(prefix) + "counts";
    const auto counts = reader.values<std::uint64_t>(name, 2);
    if (counts[0] > budget_.allowed(counts[1])) {
      reader.fail_field(name, hoil::detail::concat("holds ", counts[0], " queries after ", counts[1],
                                                   " samples, past the budget (", budget_.describe(), ")"));
    }
    queries_ = counts[0];
    learner_samples_ = counts[1];
  }

private:
  QueryBudget budget_;
  store_type store_;
  std::uint64_t queries_ = 0;
  std::uint64_t learner_samples_ = 0;
  std::uint64_t queries_made_here_ = 0;
  parallel::Communicator communicator_;
};

// Reads stored O_E views without counting them, for the H/O/N diagnostics only: what it returns
// must never reach pi_2, D2 or g2. The diagnostics are its one user; keep it that way.
template <ObservationSpace ExpertSpace, typename Source>
class EvaluationAccess {
public:
  [[nodiscard]] static decltype(auto) view(const CoexistenceChannel<ExpertSpace, Source>& channel,
                                           const ExpertViewHandle& handle) {
    return channel.store().get(handle, CoexistenceAccess::key());
  }
};

}  // namespace process
}  // namespace hoil
