// The HeterogeneousEnvironment concept: one underlying state seen through two observation spaces,
// the expert's (O_E) and the learner's (O_L), with an action space and a seeded reset.
#pragma once

#include <concepts>
#include <cstdint>
#include <string>

#include "hoil/core/observation_space.hpp"

namespace hoil {

// What one step returned. Termination (the task ended: fell, reached a goal) and truncation (a
// time limit) are kept apart because bootstrapping treats them differently.
struct StepResult {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
};

namespace detail {
template <typename E>
concept has_environment_types = requires {
  typename E::state_type;
  typename E::expert_space;
  typename E::learner_space;
  typename E::action_space;
  typename E::action_space::value_type;
};
template <typename E>
concept has_reset_and_step = has_environment_types<E> &&
    requires(E& env, const typename E::action_space::value_type& action, std::uint64_t seed) {
      { env.reset(seed) };
      { env.step(action) } -> std::convertible_to<StepResult>;
    };
template <typename E>
concept has_state = has_environment_types<E> && requires(const E& env) {
  { env.state() } -> std::convertible_to<const typename E::state_type&>;
};
template <typename E>
concept has_views = has_environment_types<E> && requires(const E& env, const typename E::state_type& s) {
  { env.expert_view(s) } -> std::convertible_to<typename E::expert_space::value_type>;
  { env.learner_view(s) } -> std::convertible_to<typename E::learner_space::value_type>;
};
}  // namespace detail

template <typename E>
concept HeterogeneousEnvironment =
    detail::has_environment_types<E> && ObservationSpace<typename E::expert_space> &&
    ObservationSpace<typename E::learner_space> && detail::has_reset_and_step<E> &&
    detail::has_state<E> && detail::has_views<E>;

// A single-view environment, what reinforcement learning needs: PPO trains on one observation
// space. After a step that terminated or truncated, observation() is the episode's final
// observation (truncation bootstraps from it); the caller then resets.
template <typename E>
concept SingleViewEnvironment = requires {
  typename E::observation_space;
  typename E::action_space;
  typename E::action_space::value_type;
} && ObservationSpace<typename E::observation_space> &&
    requires(E& env, const E& cenv, const typename E::action_space::value_type& action, std::uint64_t seed) {
      { env.reset(seed) };
      { env.step(action) } -> std::convertible_to<StepResult>;
      { cenv.observation() } -> std::convertible_to<typename E::observation_space::value_type>;
    };

// An environment that names what it is (the task, or the game and its revision), and for a view the
// side it shows ("Hopper, O_L"). A policy file records it, and loading the file into an
// environment of another identity is refused, though the shapes would fit (bricks and dodge both
// have 3 actions and a 128-byte RAM). Optional: environments without it are not checked.
template <typename E>
concept IdentifiedEnvironment = requires(const E& env) {
  { env.identity() } -> std::convertible_to<std::string>;
};

template <typename E>
consteval bool check_heterogeneous_environment() {
  static_assert(detail::has_environment_types<E>,
                "hoil::HeterogeneousEnvironment: the type must name `state_type`, `expert_space`, "
                "`learner_space` and `action_space` (with `action_space::value_type`)");
  if constexpr (detail::has_environment_types<E>) {
    static_assert(ObservationSpace<typename E::expert_space>,
                  "hoil::HeterogeneousEnvironment: `expert_space` is not a hoil::ObservationSpace");
    static_assert(ObservationSpace<typename E::learner_space>,
                  "hoil::HeterogeneousEnvironment: `learner_space` is not a hoil::ObservationSpace");
  }
  static_assert(detail::has_reset_and_step<E>,
                "hoil::HeterogeneousEnvironment: the type needs `reset(std::uint64_t seed)` and "
                "`step(action) -> hoil::StepResult`");
  static_assert(detail::has_state<E>,
                "hoil::HeterogeneousEnvironment: the type needs `state() const` returning the "
                "current `state_type`");
  static_assert(detail::has_views<E>,
                "hoil::HeterogeneousEnvironment: the type needs `expert_view(state) const` and "
                "`learner_view(state) const` returning one observation of each space");
  return true;
}

}  // namespace hoil
