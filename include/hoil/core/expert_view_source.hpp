// How the coexistence channel keeps the O_E view of one of pi_2's samples until it is read: as a
// record from which the view can be made. By default (StoredView) the record is the view itself.
// An environment whose O_E view is costly to make, but read for few of pi_2's samples (the
// queried ones, and the H/O/N figures), names its own source as `expert_view_source` and gives a
// state's record with `expert_view_record(state)`: hoil::arcade keeps the RAM its screens are
// drawn from (1 KB instead of a 28 KB frame stack) and draws the frames only when a view is read.
#pragma once

#include <concepts>

#include "hoil/core/observation_space.hpp"

namespace hoil {

// `S::view(record)` makes the O_E observation of `Space` that the record stands for, with no
// environment at hand (the channel's store has none). A source whose views share parts (the
// frames of neighbouring stacks) may name a `cache_type` instead: the store keeps one, empties it
// when it is cleared, and makes views with `S::view(record, cache)`, which such a source must have.
template <typename S, typename Space>
concept ExpertViewSource =
    ObservationSpace<Space> && std::copyable<typename S::record_type> &&
    ((!requires { typename S::cache_type; } && requires(const typename S::record_type& record) {
       { S::view(record) } -> std::convertible_to<typename Space::value_type>;
     }) ||
     requires(const typename S::record_type& record, typename S::cache_type& cache) {
       { S::view(record, cache) } -> std::convertible_to<typename Space::value_type>;
       { cache.clear() };
     });

template <ObservationSpace Space>
struct StoredView {
  using record_type = typename Space::value_type;
  [[nodiscard]] static const record_type& view(const record_type& record) noexcept { return record; }
};

namespace detail {
struct NoViewCache {
  void clear() noexcept {}
};
template <typename S>
struct view_cache_of {
  using type = NoViewCache;
};
template <typename S>
  requires requires { typename S::cache_type; }
struct view_cache_of<S> {
  using type = typename S::cache_type;
};

template <typename E>
struct expert_view_source_of {
  using type = StoredView<typename E::expert_space>;
};
template <typename E>
  requires requires { typename E::expert_view_source; }
struct expert_view_source_of<E> {
  using type = typename E::expert_view_source;
};
}  // namespace detail

// The source an environment's O_E views are kept by: its `expert_view_source`, or StoredView.
template <typename E>
using expert_view_source_t = typename detail::expert_view_source_of<E>::type;

// The record of the O_E view of `env`'s current state, for its expert_view_source_t.
template <typename E>
[[nodiscard]] decltype(auto) expert_view_record(const E& env) {
  if constexpr (requires { typename E::expert_view_source; }) {
    return env.expert_view_record(env.state());
  } else {
    return env.expert_view(env.state());
  }
}

}  // namespace hoil
