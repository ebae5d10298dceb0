// One view of a HeterogeneousEnvironment as a single-view Environment, for reinforcement
// learning on that view (a SingleViewEnvironment): ExpertView<E> (O_E; the auxiliary policy pi_1 and the baselines that
// act on O_E), LearnerView<E> (O_L; pi_2 and PPO on the true reward), FullView<E> (the task's
// full observation, for training experts). A LearnerView gives no access to the environment it
// wraps, so code that holds one cannot reach O_E through it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"

namespace hoil {

struct ExpertSide {
  static constexpr std::string_view name = "O_E";
  template <typename E>
  using space = typename E::expert_space;
  template <typename E>
  static auto observe(const E& env) {
    return env.expert_view(env.state());
  }
};

struct LearnerSide {
  static constexpr std::string_view name = "O_L";
  template <typename E>
  using space = typename E::learner_space;
  template <typename E>
  static auto observe(const E& env) {
    return env.learner_view(env.state());
  }
};

// Needs `observation_space` (the full observation) and `full_view(state)` of the environment.
struct FullSide {
  static constexpr std::string_view name = "full observation";
  template <typename E>
  using space = typename E::observation_space;
  template <typename E>
  static auto observe(const E& env) {
    return env.full_view(env.state());
  }
};

// The identity of `environment` seen from `Side` ("Hopper, O_L"): a SingleView's, and that of
// any other wrapper that shows the same side, so that a policy trained in one loads in the other.
template <typename Side, IdentifiedEnvironment E>
[[nodiscard]] std::string view_identity(const E& environment) {
  return detail::concat(environment.identity(), ", ", Side::name);
}

template <typename E, typename Side>
class SingleView {
  static_assert(check_heterogeneous_environment<E>());

public:
  using observation_space = typename Side::template space<E>;
  using action_space = typename E::action_space;

  SingleView() = default;
  explicit SingleView(E environment) : environment_(std::move(environment)) {}

  void reset(std::uint64_t seed) { environment_.reset(seed); }
  StepResult step(const typename action_space::value_type& action) { return environment_.step(action); }
  [[nodiscard]] typename observation_space::value_type observation() const { return Side::observe(environment_); }

  // The wrapped environment's identity and this view's side, where it has one.
  [[nodiscard]] std::string identity() const
    requires IdentifiedEnvironment<E>
  {
    return view_identity<Side>(environment_);
  }

  // The wrapped environment's checkpoint, where it has one.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const
    requires Checkpointable<E>
  {
    environment_.save_state(writer, prefix);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix)
    requires Checkpointable<E>
  {
    environment_.load_state(reader, prefix);
  }

private:
  E environment_;
};

template <typename E>
using ExpertView = SingleView<E, ExpertSide>;
template <typename E>
using LearnerView = SingleView<E, LearnerSide>;
template <typename E>
using FullView = SingleView<E, FullSide>;

}  // namespace hoil
