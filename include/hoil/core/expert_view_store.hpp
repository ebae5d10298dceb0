// Where the expert's views (O_E) of the learner's samples wait for the coexistence channel.
// Rollout code puts a sample's O_E view here and keeps only the returned handle next to the
// sample's O_L view; reading a view back needs an ExpertViewKey, which only
// hoil::CoexistenceAccess can make. The coexistence channel (process layer, a later issue)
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
#include "hoil/core/observation_space.hpp"

namespace hoil {

// Defined by the coexistence channel and nowhere else.
struct CoexistenceAccess;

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
  template <ObservationSpace>
  friend class ExpertViewStore;

  std::uint64_t store_ = 0;
  std::uint64_t generation_ = 0;
  std::size_t slot_ = 0;
};

template <ObservationSpace Space>
class ExpertViewStore {
public:
  using value_type = typename Space::value_type;

  ExpertViewStore() : id_(next_id()) {}
  // A copy would answer for handles that the original gave out; a store moves instead.
  ExpertViewStore(const ExpertViewStore&) = delete;
  ExpertViewStore& operator=(const ExpertViewStore&) = delete;
  ExpertViewStore(ExpertViewStore&&) noexcept = default;
  ExpertViewStore& operator=(ExpertViewStore&&) noexcept = default;
  ~ExpertViewStore() = default;

  [[nodiscard]] ExpertViewHandle put(const value_type& view) {
    views_.push_back(view);
    return ExpertViewHandle(id_, generation_, views_.size() - 1);
  }

  // Throws invalid_argument for an empty handle, one from another store, or one given out
  // before the last clear().
  [[nodiscard]] const value_type& get(const ExpertViewHandle& handle, ExpertViewKey) const {
    if (handle.store_ != id_) {
      throw invalid_argument(handle.store_ == 0
                                 ? "ExpertViewStore: the handle is empty"
                                 : "ExpertViewStore: the handle belongs to another store");
    }
    if (handle.generation_ != generation_ || handle.slot_ >= views_.size()) {
      throw invalid_argument("ExpertViewStore: the handle was given out before the store was cleared");
    }
    return views_[handle.slot_];
  }

  // Forgets every view; handles given out so far stop working.
  void clear() noexcept {
    views_.clear();
    ++generation_;
  }
  [[nodiscard]] std::size_t size() const noexcept { return views_.size(); }

private:
  // Ids start at 1, so an empty handle (id 0) matches no store.
  static std::uint64_t next_id() noexcept {
    static std::atomic<std::uint64_t> counter{0};
    return counter.fetch_add(1, std::memory_order_relaxed) + 1;
  }

  std::uint64_t id_;
  std::uint64_t generation_ = 0;
  std::vector<value_type> views_;
};

// The O_E views of one environment copy's steps during a rollout, in step order, kept until they
// move into an ExpertViewStore. Nothing reads a view out of a tape: put_into() copies one into a
// store and gives back only its handle. One tape per copy lets copies record while they step in
// parallel; moving them into the one store happens afterwards, in sample order.
template <ObservationSpace Space>
class ExpertViewTape {
public:
  using value_type = typename Space::value_type;

  void record(const value_type& view) { views_.push_back(view); }
  [[nodiscard]] std::size_t size() const noexcept { return views_.size(); }

  // Throws invalid_argument past the tape's end.
  [[nodiscard]] ExpertViewHandle put_into(ExpertViewStore<Space>& store, std::size_t step) const {
    if (step >= views_.size()) {
      throw invalid_argument(hoil::detail::concat("ExpertViewTape: step ", step, " is past the ", views_.size(),
                                                  " recorded views"));
    }
    return store.put(views_[step]);
  }
  void clear() noexcept { views_.clear(); }

private:
  std::vector<value_type> views_;
};

}  // namespace hoil
