// Swimmer (Gymnasium Swimmer-v4): a three-link snake in a viscous fluid that should swim forward.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include <mujoco/mujoco.h>

#include "hoil/core/random.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/env/mujoco/environment.hpp"
#include "hoil/env/mujoco/task.hpp"

namespace hoil::mujoco {

struct SwimmerTask : detail::ForwardLocomotion<SwimmerTask> {
  static constexpr std::string_view name = "Swimmer";
  static constexpr std::size_t observation_size = 8;  // qpos[2:] (3) ++ qvel (5)
  static constexpr std::size_t action_size = 2;
  static constexpr int nq = 5;
  static constexpr int nv = 5;
  static constexpr int nbody = 4;
  static constexpr int frame_skip = 4;
  static constexpr int time_limit = 1000;
  static constexpr bool needs_contact_forces = false;
  // Appendix table tab:RL-info.
  static constexpr std::array<std::size_t, 4> expert_indices{0, 3, 6, 7};
  static constexpr std::array<std::size_t, 4> learner_indices{1, 2, 4, 5};

  static constexpr double reset_noise = 0.1;
  static constexpr double ctrl_cost_weight = 1e-4;

  // The medium (density 4000, viscosity 0.1) drives the swimmer; collisions are limited to
  // predefined pairs, of which there are none, so the floor is only a visual reference.
  static constexpr std::string_view mjcf = R"mjcf(
<mujoco model="swimmer">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option collision="predefined" density="4000" integrator="RK4" timestep="0.01" viscosity="0.1"/>
  <default>
    <geom conaffinity="0" condim="3" contype="1"/>
    <joint armature="0.1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" conaffinity="1" condim="3"/>
    <body name="torso" pos="0 0 0">
      <geom type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" density="1000"/>
      <joint name="slider1" type="slide" axis="1 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1"/>
      <body name="mid" pos="0.5 0 0">
        <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
        <joint name="motor1_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
          <joint name="motor2_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="motor1_rot" ctrllimited="true" ctrlrange="-1 1" gear="150"/>
    <motor joint="motor2_rot" ctrllimited="true" ctrlrange="-1 1" gear="150"/>
  </actuator>
</mujoco>
)mjcf";

  // x velocity - 1e-4 |a|^2; there is no healthy reward.
  static double reward(const mjModel& model, const mjData& data, const Before& before) {
    return forward_velocity(model, data, before) - control_cost(model, data);
  }

  // The swimmer cannot fail: only the time limit ends an episode.
  static bool healthy(const mjData&) { return true; }

  static void observe(const mjModel&, const mjData& data, std::span<float, observation_size> out) {
    float* next = detail::put(out.data(), data.qpos + 2, nq - 2);
    detail::put(next, data.qvel, nv);
  }
};

using Swimmer = Environment<SwimmerTask>;
static_assert(check_heterogeneous_environment<Swimmer>());

}  // namespace hoil::mujoco
