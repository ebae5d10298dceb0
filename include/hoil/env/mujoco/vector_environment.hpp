// hoil::mujoco::VectorEnvironment<Task>: N copies of a task stepped together over a fixed pool
// of threads. Copy i is seeded from (seed, i) alone and touches only its own mjData, so the
// results do not depend on the number of threads.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/mujoco/environment.hpp"
#include "hoil/core/expert_view_store.hpp"
#include "hoil/env/mujoco/task.hpp"
#include "hoil/core/thread_pool.hpp"

namespace hoil::mujoco {

template <MujocoTask Task>
class VectorEnvironment {
public:
  using environment_type = Environment<Task>;
  using state_type = typename environment_type::state_type;
  using expert_space = typename environment_type::expert_space;
  using learner_space = typename environment_type::learner_space;
  static constexpr std::size_t action_size = environment_type::action_size;

  // `copies` environments sharing the task's compiled model, on `threads` threads (the caller's
  // included). Throws invalid_argument if either is 0.
  VectorEnvironment(std::size_t copies, std::size_t threads)
      : envs_(checked_copies(copies)),
        pool_(std::make_unique<ThreadPool>(threads)),
        results_(copies),
        states_(copies),
        final_states_(copies) {}

  // Seeds copy i with a seed drawn from Rng::derive(seed, i) and starts its first episode.
  void reset(std::uint64_t seed) {
    pool_->for_each_index(envs_.size(), [&](std::size_t i) {
      envs_[i].reset(Rng::derive(seed, i).next());
      results_[i] = {};
      states_[i] = envs_[i].state();
      final_states_[i] = states_[i];
    });
    started_ = true;
  }

  // `actions` holds copy i's action at [i * action_size, (i + 1) * action_size): the columns of
  // an action_size x copies column-major matrix. Every action is checked (size, finite entries)
  // before any copy moves; a copy whose episode ends starts the next one from its own stream,
  // so states() holds that episode's first state and final_states() the ended episode's last.
  void step(std::span<const float> actions) {
    require_size(actions.size(), envs_.size() * action_size, Task::name, " x ", envs_.size(), ": actions");
    for (std::size_t k = 0; k < actions.size(); ++k) {
      if (!std::isfinite(actions[k])) {
        throw invalid_argument(hoil::detail::concat(
            Task::name, " x ", envs_.size(), ": action of copy ", k / action_size, ", entry ",
            k % action_size, " is ", actions[k], "; every entry of an action must be finite"));
      }
    }
    if (!started_) {
      throw error(hoil::detail::concat(Task::name, " x ", envs_.size(),
                                       ": step() called before reset(seed)"));
    }
    pool_->for_each_index(envs_.size(), [&](std::size_t i) {
      environment_type& env = envs_[i];
      const StepResult result = env.step(actions.subspan(i * action_size, action_size));
      results_[i] = result;
      final_states_[i] = env.state();
      if (result.terminated || result.truncated) env.reset();
      states_[i] = env.state();
    });
  }

  // Puts the O_E view of each copy's current state into `store` and writes its handle to
  // handles[i]: the learner's side keeps the handles, the coexistence channel reads the views.
  // Throws invalid_argument unless handles has size() entries.
  void store_expert_views(ExpertViewStore<expert_space>& store,
                          std::span<ExpertViewHandle> handles) const {
    require_size(handles.size(), envs_.size(), Task::name, " x ", envs_.size(), ": expert view handles");
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      handles[i] = store.put(envs_[i].expert_view(states_[i]));
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return envs_.size(); }
  [[nodiscard]] std::size_t threads() const noexcept { return pool_->size(); }
  [[nodiscard]] std::span<const StepResult> results() const noexcept { return results_; }
  [[nodiscard]] std::span<const state_type> states() const noexcept { return states_; }
  [[nodiscard]] std::span<const state_type> final_states() const noexcept { return final_states_; }
  [[nodiscard]] const environment_type& copy(std::size_t i) const { return envs_.at(i); }

private:
  static std::size_t checked_copies(std::size_t copies) {
    if (copies == 0) {
      throw invalid_argument(hoil::detail::concat(Task::name, ": a vectorised environment needs at least one copy"));
    }
    return copies;
  }

  std::vector<environment_type> envs_;
  // Held by pointer so that the environment can move: the workers keep the pool's address.
  std::unique_ptr<ThreadPool> pool_;
  std::vector<StepResult> results_;
  std::vector<state_type> states_;
  std::vector<state_type> final_states_;
  bool started_ = false;
};

}  // namespace hoil::mujoco
