// The MujocoTask concept: what a task description supplies to hoil::mujoco::Environment (its
// model, sizes, reset distribution, reward, health test and observation), and the helpers the
// Gymnasium v4 definitions share.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <span>
#include <string_view>

#include <mujoco/mujoco.h>

#include "hoil/core/random.hpp"

namespace hoil::mujoco {

namespace detail {

// True when `first` and `second` together name every index in [0, n) exactly once: the two
// views then partition the full observation.
template <std::size_t A, std::size_t B>
consteval bool partitions(const std::array<std::size_t, A>& first,
                          const std::array<std::size_t, B>& second, std::size_t n) {
  if (A + B != n) return false;
  std::array<int, A + B> seen{};
  for (const std::size_t i : first) {
    if (i >= n || seen[i]++ != 0) return false;
  }
  for (const std::size_t i : second) {
    if (i >= n || seen[i]++ != 0) return false;
  }
  return true;
}

template <typename T>
concept has_task_constants = requires {
  { T::name } -> std::convertible_to<std::string_view>;
  { T::mjcf } -> std::convertible_to<std::string_view>;
  { T::observation_size } -> std::convertible_to<std::size_t>;
  { T::action_size } -> std::convertible_to<std::size_t>;
  { T::nq } -> std::convertible_to<int>;
  { T::nv } -> std::convertible_to<int>;
  { T::nbody } -> std::convertible_to<int>;
  { T::frame_skip } -> std::convertible_to<int>;
  { T::time_limit } -> std::convertible_to<int>;
  { T::needs_contact_forces } -> std::convertible_to<bool>;
  T::expert_indices;
  T::learner_indices;
  typename T::Before;
};

}  // namespace detail

// A task is a type of static members. `Before` is what the reward needs from the state before a
// step (a position, a distance); `needs_contact_forces` asks for mj_rnePostConstraint after each
// step, which fills cfrc_ext (MuJoCo >= 2.0 leaves it zero otherwise).
template <typename T>
concept MujocoTask = detail::has_task_constants<T> &&
    requires(const mjModel& model, mjData& data, const mjData& cdata, Rng& rng,
             const typename T::Before& before, std::span<float, T::observation_size> observation) {
      { T::reset(model, data, rng) } -> std::same_as<void>;
      { T::before_step(model, cdata) } -> std::same_as<typename T::Before>;
      { T::reward(model, cdata, before) } -> std::same_as<double>;
      { T::healthy(cdata) } -> std::same_as<bool>;
      { T::observe(model, cdata, observation) } -> std::same_as<void>;
    } && detail::partitions(T::expert_indices, T::learner_indices, T::observation_size);

namespace detail {

// Gymnasium's `init_qpos + uniform(-noise, noise)` and the same for qvel (model.qpos0 is the
// initial position; the initial velocity is zero).
inline void perturb_initial_state(const mjModel& model, mjData& data, Rng& rng, double noise) {
  for (int i = 0; i < model.nq; ++i) data.qpos[i] = model.qpos0[i] + rng.uniform(-noise, noise);
  for (int i = 0; i < model.nv; ++i) data.qvel[i] = rng.uniform(-noise, noise);
}

inline double squared_norm(const mjtNum* values, int n) noexcept {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += values[i] * values[i];
  return sum;
}

// Writes values[0, n) as floats, optionally clipped to [-bound, bound]; returns the next slot.
inline float* put(float* out, const mjtNum* values, int n) noexcept {
  return std::transform(values, values + n, out, [](mjtNum v) { return static_cast<float>(v); });
}
inline float* put_clipped(float* out, const mjtNum* values, int n, mjtNum bound) noexcept {
  return std::transform(values, values + n, out,
                        [bound](mjtNum v) { return static_cast<float>(std::clamp(v, -bound, bound)); });
}

// The simulated time of one environment step.
inline double step_duration(const mjModel& model, int frame_skip) noexcept {
  return model.opt.timestep * frame_skip;
}

// What the planar walkers and the swimmer share (Hopper, Walker2d, Swimmer v4): a reset of
// qpos0 and zero velocity plus uniform noise of Task::reset_noise, and a reward led by the
// root's x velocity over the step. A task derives from ForwardLocomotion<itself>.
template <typename Task>
struct ForwardLocomotion {
  struct Before {
    double x;
  };

  static void reset(const mjModel& model, mjData& data, Rng& rng) {
    perturb_initial_state(model, data, rng, Task::reset_noise);
  }
  static Before before_step(const mjModel&, const mjData& data) { return {data.qpos[0]}; }

  static double forward_velocity(const mjModel& model, const mjData& data, const Before& before) {
    return (data.qpos[0] - before.x) / step_duration(model, Task::frame_skip);
  }
  static double control_cost(const mjModel& model, const mjData& data) {
    return Task::ctrl_cost_weight * squared_norm(data.ctrl, model.nu);
  }
};

}  // namespace detail

}  // namespace hoil::mujoco
