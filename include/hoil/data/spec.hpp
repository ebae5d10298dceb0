// What a dataset holds, independent of its numbers: which observation views (expert O_E, learner
// O_L, full) with how many features each, and the kind and size of its actions. The reader takes
// one as its expectation, so a file of another task (other feature counts, other actions) is
// refused before anything of it is used.
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

#include "hoil/core/error.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"

namespace hoil::data {

// The three ways one state can be observed. The order is the order of the names on disk.
enum class View : std::size_t { expert = 0, learner = 1, full = 2 };
inline constexpr std::size_t view_count = 3;
inline constexpr std::array<View, view_count> all_views = {View::expert, View::learner, View::full};

[[nodiscard]] constexpr std::size_t index(View view) noexcept { return static_cast<std::size_t>(view); }

// The view's name on disk (observations/<name>) and in messages.
[[nodiscard]] constexpr std::string_view name(View view) noexcept {
  constexpr std::array<std::string_view, view_count> names = {"expert", "learner", "full"};
  return names[index(view)];
}

// Continuous actions are float vectors; discrete ones are indices 0 .. size-1 (Gymnasium's
// Discrete, stored as integers, as Minari does).
enum class ActionKind { continuous, discrete };

[[nodiscard]] constexpr std::string_view name(ActionKind kind) noexcept {
  return kind == ActionKind::continuous ? "continuous" : "discrete";
}

struct ActionSpec {
  ActionKind kind = ActionKind::continuous;
  // Continuous: entries per action. Discrete: the number of actions.
  std::size_t size = 0;

  friend bool operator==(const ActionSpec&, const ActionSpec&) = default;
};

struct DatasetSpec {
  // Features of each view, indexed by index(View); 0 means the view is not in the dataset.
  std::array<std::size_t, view_count> features{};
  ActionSpec action;

  [[nodiscard]] bool has(View view) const noexcept { return features[index(view)] != 0; }
  [[nodiscard]] std::size_t features_of(View view) const noexcept { return features[index(view)]; }

  // The same spec with only `views` kept (those it does not have stay absent).
  [[nodiscard]] DatasetSpec only(std::initializer_list<View> views) const {
    DatasetSpec kept{.features = {}, .action = action};
    for (const View view : views) kept.features[index(view)] = features[index(view)];
    return kept;
  }

  friend bool operator==(const DatasetSpec&, const DatasetSpec&) = default;
};

// "expert 6, learner 5, full 11; continuous actions of 3", for messages.
[[nodiscard]] inline std::string describe(const DatasetSpec& spec) {
  std::string out;
  for (const View view : all_views) {
    if (!spec.has(view)) continue;
    if (!out.empty()) out += ", ";
    out += hoil::detail::concat(name(view), " ", spec.features_of(view));
  }
  if (out.empty()) out = "no views";
  return hoil::detail::concat(out, "; ", name(spec.action.kind), " actions of ", spec.action.size);
}

// Throws invalid_argument unless the spec can describe a dataset: at least one view, and actions
// of a positive size (at least two for discrete ones, as Discrete<N> requires).
inline void check(const DatasetSpec& spec) {
  bool any_view = false;
  for (const View view : all_views) any_view = any_view || spec.has(view);
  if (!any_view) throw invalid_argument("dataset spec: no observation view is present");
  const std::size_t least = spec.action.kind == ActionKind::discrete ? 2 : 1;
  if (spec.action.size < least) {
    throw invalid_argument(hoil::detail::concat("dataset spec: ", name(spec.action.kind), " actions of size ",
                                          spec.action.size, ", need at least ", least));
  }
}

// The ActionSpec of one of hoil's action spaces, so that a collector and a reader derive the
// expectation from the environment's types instead of repeating its sizes.
template <typename ActionSpace>
struct action_spec_of;
template <std::size_t N>
struct action_spec_of<Box<N>> {
  static constexpr ActionSpec value{ActionKind::continuous, N};
};
template <std::size_t N>
struct action_spec_of<Discrete<N>> {
  static constexpr ActionSpec value{ActionKind::discrete, N};
};

// The spec of a HeterogeneousEnvironment's data in `views`: the expert and learner views are the
// environment's expert_space and learner_space; the full view, when asked for, its
// observation_space (what the environment's state is).
template <typename Env>
[[nodiscard]] DatasetSpec spec_for(std::initializer_list<View> views) {
  DatasetSpec spec{.features = {}, .action = action_spec_of<typename Env::action_space>::value};
  for (const View view : views) {
    switch (view) {
      case View::expert: spec.features[index(view)] = Env::expert_space::flat_size(); break;
      case View::learner: spec.features[index(view)] = Env::learner_space::flat_size(); break;
      case View::full:
        if constexpr (requires { typename Env::observation_space; }) {
          spec.features[index(view)] = Env::observation_space::flat_size();
        } else {
          throw invalid_argument("spec_for: the environment has no observation_space for the full view");
        }
        break;
    }
  }
  return spec;
}

}  // namespace hoil::data
