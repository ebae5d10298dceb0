// Where the expert's views (O_E) of the learner's samples wait for the coexistence channel.
// Rollout code puts a sample's O_E view here (as its Source's record: expert_view_source.hpp)
// and keeps only the returned handle next to the sample's O_L view; reading a view back needs an
// ExpertViewKey, which only hoil::CoexistenceAccess can make. The coexistence channel (process layer, a later issue)
// defines CoexistenceAccess and is then the one place that turns a handle into an O_E
// observation, counting each query against the budget.
//
// This is a barrier against mistakes, not against malice: C++ cannot stop a program from defining
// CoexistenceAccess itself, but no learner-side type can read O_E by accident, and a search for
// CoexistenceAccess finds every reader.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/expert_view_source.hpp"
#include "hoil/core/observation_space.hpp"

namespace hoil {

// Defined by the coexistence channel and nowhere else.
struct CoexistenceAccess;

template <ObservationSpace Space, typename Source = StoredView<Space>>
class ExpertViewStore;

// Permission to read an ExpertViewStore. Only CoexistenceAccess can construct one.
class ExpertViewKey {
  constexpr ExpertViewKey() noexcept = default;
  friend struct CoexistenceAccess;
};

// Names one stored O_E view; carries nothing a learner could learn from (which store, which
// generation of it, which slot).
class ExpertViewHandle {
public:
  // An empty handle, refused by every store.
  constexpr ExpertViewHandle() noexcept = default;
  friend constexpr bool operator==(const ExpertViewHandle&, const ExpertViewHandle&) noexcept = default;

private:
  constexpr ExpertViewHandle(std::uint64_t store, std::uint64_t generation, std::size_t slot) noexcept
      : store_(store), generation_(generation), slot_(slot) {}
  template <ObservationSpace, typename>
  friend class ExpertViewStore;

  std::uint64_t store_ = 0;
  std::uint64_t generation_ = 0;
  std::size_t slot_ = 0;
};

// Keeps Source's records of the views; get() makes a view from its record.
template <ObservationSpace Space, typename Source>
class ExpertViewStore {
  static_assert(ExpertViewSource<Source, Space>,
                "hoil::ExpertViewStore: Source needs `record_type` and a static `view(record)` making a view of Space");

public:
  using value_type = typename Space::value_type;
  using record_type = typename Source::record_type;

  ExpertViewStore() : id_(next_id()) {}
  // A copy would answer for handles that the original gave out; a store moves instead.
  ExpertViewStore(const ExpertViewStore&) = delete;
  ExpertViewStore& operator=(const ExpertViewStore&) = delete;
  ExpertViewStore(ExpertViewStore&&) noexcept = default;
  ExpertViewStore& operator=(ExpertViewStore&&) noexcept = default;
  ~ExpertViewStore() = default;

  [[nodiscard]] ExpertViewHandle put(const record_type& record) {
    records_.push_back(record);
    return ExpertViewHandle(id_, generation_, records_.size() - 1);
  }

  // The view (a reference to it with StoredView, else made from its record, through the
  // Source's cache where it has one: then, though const, not from two threads at once). Throws
  // invalid_argument for an empty handle, one from another store, or one given out before the
  // last clear().
  [[nodiscard]] decltype(auto) get(const ExpertViewHandle& handle, ExpertViewKey) const {
    if (handle.store_ != id_) {
      throw invalid_argument(handle.store_ == 0
                                 ? "ExpertViewStore: the handle is empty"
                                 : "ExpertViewStore: the handle belongs to another store");
    }
    if (handle.generation_ != generation_ || handle.slot_ >= records_.size()) {
      throw invalid_argument("ExpertViewStore: the handle was given out before the store was cleared");
    }
    if constexpr (has_cache) {
      return Source::view(records_[handle.slot_], cache_);
    } else {
      return Source::view(records_[handle.slot_]);
    }
  }

  // Forgets every view; handles given out so far stop working.
  void clear() noexcept {
    records_.clear();
    cache_.clear();
    ++generation_;
  }
  [[nodiscard]] std::size_t size() const noexcept { return records_.size(); }

private:
  // Ids start at 1, so an empty handle (id 0) matches no store.
  static std::uint64_t next_id() noexcept {
    static std::atomic<std::uint64_t> counter{0};
    return counter.fetch_add(1, std::memory_order_relaxed) + 1;
  }

  static constexpr bool has_cache = requires { typename Source::cache_type; };

  std::uint64_t id_;
  std::uint64_t generation_ = 0;
  std::vector<record_type> records_;
  [[no_unique_address]] mutable typename detail::view_cache_of<Source>::type cache_;
};

// The O_E views of one environment copy's steps during a rollout (Source's records of them), in
// step order, kept until they move into an ExpertViewStore. Nothing reads a view out of a tape:
// put_into() copies one into a store and gives back only its handle. One tape per copy lets
// copies record while they step in parallel; moving them into the one store happens afterwards,
// in sample order.
template <ObservationSpace Space, typename Source = StoredView<Space>>
class ExpertViewTape {
public:
  using record_type = typename ExpertViewStore<Space, Source>::record_type;

  void record(const record_type& record) { records_.push_back(record); }
  [[nodiscard]] std::size_t size() const noexcept { return records_.size(); }

  // Throws invalid_argument past the tape's end.
  [[nodiscard]] ExpertViewHandle put_into(ExpertViewStore<Space, Source>& store, std::size_t step) const {
    if (step >= records_.size()) {
      throw invalid_argument(hoil::detail::concat("ExpertViewTape: step ", step, " is past the ", records_.size(),
                                                  " recorded views"));
    }
    return store.put(records_[step]);
  }
  void clear() noexcept { records_.clear(); }

private:
  std::vector<record_type> records_;
};

}  // namespace hoil
