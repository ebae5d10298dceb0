// The bare simulation loop that the MuJoCo benchmarks measure against: random controls drawn
// before timing, mj_step x the task's frame skip, and a restart (mj_resetData, the task's reset
// noise, mj_forward) where the task would end the episode, so that it simulates the same kind of
// states as hoil's environment does. No observation, reward or checks.
#pragma once

#include <cstddef>
#include <vector>

#include "hoil/core/random.hpp"
#include "hoil/env/mujoco.hpp"

namespace hoil::bench {

inline constexpr std::size_t action_pool = 4096;  // actions drawn before timing, used in turn

// Random actions in [-1, 1], drawn once, so that no benchmark pays for the generator.
template <typename Task>
std::vector<float> random_actions(std::size_t count) {
  Rng rng(17);
  std::vector<float> actions(count * Task::action_size);
  for (auto& a : actions) a = static_cast<float>(rng.uniform(-1.0, 1.0));
  return actions;
}

// The simulation's part of an environment's restart and step, nothing else (no observation,
// reward or checks): mj_resetData, the task's noise and mj_forward; the action's controls and
// mj_step x the task's frame skip.
template <typename Task>
void restart_simulation(const mjModel& model, mjData& data, Rng& rng) {
  mj_resetData(&model, &data);
  Task::reset(model, data, rng);
  mj_forward(&model, &data);
}
template <typename Task>
void step_simulation(const mjModel& model, mjData& data, const float* action) {
  for (std::size_t i = 0; i < Task::action_size; ++i) data.ctrl[i] = action[i];
  for (int f = 0; f < Task::frame_skip; ++f) mj_step(&model, &data);
}

template <typename Task>
class RawMujocoLoop {
public:
  RawMujocoLoop() : model_(mujoco::Environment<Task>::shared_model()), owned_(*model_), actions_(random_actions<Task>(action_pool)) {
    restart();
  }

  // One environment step: the pool's next action, then frame_skip simulator steps.
  void step() {
    step_simulation<Task>(*model_, *owned_.get(), &actions_[next_ * Task::action_size]);
    if (++elapsed_ == Task::time_limit || !Task::healthy(*owned_.get())) restart();
    next_ = (next_ + 1) % action_pool;
  }

  [[nodiscard]] const mjData& data() const noexcept { return *owned_.get(); }

private:
  void restart() {
    restart_simulation<Task>(*model_, *owned_.get(), rng_);
    elapsed_ = 0;
  }

  mujoco::SharedModel model_;
  mujoco::Data owned_;
  std::vector<float> actions_;
  Rng rng_{1};
  std::size_t next_ = 0;
  int elapsed_ = 0;
};

}  // namespace hoil::bench
