// pi_2's environment during HOIL training: the learner's view O_L of a HeterogeneousEnvironment
// as a SingleViewEnvironment (what PPO steps), which also records the O_E view of every state it
// acts in (its record, expert_view_source.hpp) onto an ExpertViewTape that the learning process
// owns. The tape's views reach the
// coexistence channel's store after each rollout; pi_2 sees only O_L and the views stay
// unreadable without the channel's key.
//
// A copy of a CoexistingView (for evaluation, say) records nothing: only the instance the
// process attached to a tape does, so evaluation episodes never enter the channel.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/expert_view_source.hpp"
#include "hoil/core/expert_view_store.hpp"
#include "hoil/core/single_view.hpp"

namespace hoil::process {

template <typename E>
class CoexistingView {
  static_assert(check_heterogeneous_environment<E>());

public:
  using observation_space = typename E::learner_space;
  using action_space = typename E::action_space;
  using expert_space = typename E::expert_space;
  using tape_type = ExpertViewTape<expert_space, expert_view_source_t<E>>;

  CoexistingView() = default;
  // Records nothing (for evaluation episodes).
  explicit CoexistingView(E environment) : environment_(std::move(environment)) {}
  // Records onto `tape`, which must outlive this view (or its moved-to successor).
  CoexistingView(E environment, tape_type& tape) : environment_(std::move(environment)), tape_(&tape) {}

  CoexistingView(const CoexistingView& other) : environment_(other.environment_) {}
  CoexistingView& operator=(const CoexistingView& other) {
    environment_ = other.environment_;
    tape_ = nullptr;
    return *this;
  }
  CoexistingView(CoexistingView&& other) noexcept(std::is_nothrow_move_constructible_v<E>)
      : environment_(std::move(other.environment_)), tape_(std::exchange(other.tape_, nullptr)) {}
  CoexistingView& operator=(CoexistingView&& other) noexcept(std::is_nothrow_move_assignable_v<E>) {
    environment_ = std::move(other.environment_);
    tape_ = std::exchange(other.tape_, nullptr);
    return *this;
  }
  ~CoexistingView() = default;

  void reset(std::uint64_t seed) { environment_.reset(seed); }

  // The sample is (O_L of the state before the step, action): its O_E view is the same state's.
  StepResult step(const typename action_space::value_type& action) {
    if (tape_ != nullptr) tape_->record(expert_view_record(environment_));
    return environment_.step(action);
  }

  [[nodiscard]] typename observation_space::value_type observation() const {
    return environment_.learner_view(environment_.state());
  }

  // That of the environment's O_L, where it has one: pi_2 trained here acts in a LearnerView.
  [[nodiscard]] std::string identity() const
    requires IdentifiedEnvironment<E>
  {
    return view_identity<LearnerSide>(environment_);
  }

  // The environment's checkpoint, where it has one (the tape is empty between rollouts).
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
  tape_type* tape_ = nullptr;
};

}  // namespace hoil::process
