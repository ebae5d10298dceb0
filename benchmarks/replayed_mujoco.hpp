// MuJoCo's share of a learner's time, on the learner's own states. LoggedEnvironment<Task> is a
// MuJoCo task that logs what drives its simulation, each reset's seed and each step's action;
// SimulationReplay<Task> simulates that log again with nothing else: the restarts and steps of
// the bare loop of raw_mujoco.hpp (restart_simulation, step_simulation), and the contact forces
// where the task reads them, as the environment computes them. The bare loop
// simulates random actions, whose states cost MuJoCo less than a policy's do (README,
// "Benchmarks"); a replay costs what the learner's own simulation cost, so a learner's rate over
// its replay's is the share of its time that is simulation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "hoil/core/random.hpp"
#include "hoil/env/mujoco.hpp"
#include "raw_mujoco.hpp"

namespace hoil::bench {

template <typename Task>
struct SimulationLog {
  struct Event {
    bool reset = false;
    std::uint64_t seed = 0;                             // of a reset
    typename mujoco::Environment<Task>::action_type action{};  // of a step
    double x_after = 0;                                 // qpos[0] after a step, to check the replay by
  };
  std::vector<Event> events;
};

// A pointer to the log that a copy does not take: copying leaves it empty, moving hands it on.
template <typename Log>
class LogHandle {
public:
  LogHandle() = default;
  explicit LogHandle(std::shared_ptr<Log> log) noexcept : log_(std::move(log)) {}
  LogHandle(const LogHandle&) noexcept {}
  LogHandle& operator=(const LogHandle&) noexcept {
    log_.reset();
    return *this;
  }
  LogHandle(LogHandle&&) noexcept = default;
  LogHandle& operator=(LogHandle&&) noexcept = default;
  ~LogHandle() = default;
  [[nodiscard]] Log* get() const noexcept { return log_.get(); }

private:
  std::shared_ptr<Log> log_;
};

// The task's environment, logging onto `log` (none: logs nothing). Only one instance logs: a copy
// (for evaluation episodes, say) logs nothing, as a CoexistingView's copy records nothing; a
// move hands the log on.
template <typename Task>
class LoggedEnvironment {
  using Base = mujoco::Environment<Task>;

public:
  using state_type = typename Base::state_type;
  using expert_space = typename Base::expert_space;
  using learner_space = typename Base::learner_space;
  using action_space = typename Base::action_space;

  LoggedEnvironment() = default;
  explicit LoggedEnvironment(std::shared_ptr<SimulationLog<Task>> log) : log_(std::move(log)) {}

  void reset(std::uint64_t seed) {
    base_.reset(seed);
    if (auto* log = log_.get()) log->events.push_back({.reset = true, .seed = seed});
  }
  StepResult step(const typename action_space::value_type& action) {
    const StepResult result = base_.step(action);
    if (auto* log = log_.get()) log->events.push_back({.action = action, .x_after = base_.data().qpos[0]});
    return result;
  }
  [[nodiscard]] const state_type& state() const noexcept { return base_.state(); }
  [[nodiscard]] auto expert_view(const state_type& s) const noexcept { return base_.expert_view(s); }
  [[nodiscard]] auto learner_view(const state_type& s) const noexcept { return base_.learner_view(s); }
  [[nodiscard]] const mjData& data() const noexcept { return base_.data(); }

private:
  Base base_;
  LogHandle<SimulationLog<Task>> log_;
};
static_assert(check_heterogeneous_environment<LoggedEnvironment<mujoco::HopperTask>>());

template <typename Task>
class SimulationReplay {
public:
  explicit SimulationReplay(std::shared_ptr<SimulationLog<Task>> log)
      : model_(mujoco::Environment<Task>::shared_model()), data_(*model_), log_(std::move(log)) {}

  // Simulates the log's next `steps` steps and the resets among and before them, then drops them
  // from the log. False if the log has fewer steps, or if a step's x position is not the logged
  // one (the replay left the learner's states).
  [[nodiscard]] bool replay(std::size_t steps) {
    mjData* data = data_.get();
    auto& events = log_->events;
    std::size_t next = 0;
    for (std::size_t done = 0; done < steps; ++next) {
      if (next == events.size()) return false;
      const auto& event = events[next];
      if (event.reset) {
        rng_.reseed(event.seed);
        restart_simulation<Task>(*model_, *data, rng_);
        if constexpr (Task::needs_contact_forces) mj_rnePostConstraint(model_.get(), data);
        continue;
      }
      step_simulation<Task>(*model_, *data, event.action.data());
      if constexpr (Task::needs_contact_forces) mj_rnePostConstraint(model_.get(), data);
      if (data->qpos[0] != event.x_after) return false;
      ++done;
    }
    events.erase(events.begin(), events.begin() + std::ptrdiff_t(next));
    return true;
  }

  [[nodiscard]] const mjData& data() const noexcept { return *data_.get(); }

private:
  mujoco::SharedModel model_;
  mujoco::Data data_;
  std::shared_ptr<SimulationLog<Task>> log_;
  Rng rng_{0};
};

}  // namespace hoil::bench
