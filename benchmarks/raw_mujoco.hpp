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

template <typename Task>
class RawMujocoLoop {
public:
  RawMujocoLoop() : model_(mujoco::Environment<Task>::shared_model()), owned_(*model_), actions_(random_actions<Task>(action_pool)) {
    restart();
  }

  // One environment step: the pool's next action, then frame_skip simulator steps.
  void step() {
    mjData* data = owned_.get();
    for (std::size_t i = 0; i < Task::action_size; ++i) data->ctrl[i] = actions_[next_ * Task::action_size + i];
    for (int f = 0; f < Task::frame_skip; ++f) mj_step(model_.get(), data);
    if (++elapsed_ == Task::time_limit || !Task::healthy(*data)) restart();
    next_ = (next_ + 1) % action_pool;
  }

  [[nodiscard]] const mjData& data() const noexcept { return *owned_.get(); }

private:
  void restart() {
    mjData* data = owned_.get();
    mj_resetData(model_.get(), data);
    Task::reset(*model_, *data, rng_);
    mj_forward(model_.get(), data);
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
