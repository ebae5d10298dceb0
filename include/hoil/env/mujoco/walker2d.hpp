// Walker2d (Gymnasium Walker2d-v4): a two-legged planar robot that should walk forward.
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

struct Walker2dTask : detail::ForwardLocomotion<Walker2dTask> {
  static constexpr std::string_view name = "Walker2d";
  static constexpr std::size_t observation_size = 17;  // qpos[1:] (8) ++ clip(qvel, ±10) (9)
  static constexpr std::size_t action_size = 6;
  static constexpr int nq = 9;
  static constexpr int nv = 9;
  static constexpr int nbody = 8;
  static constexpr int frame_skip = 4;
  static constexpr int time_limit = 1000;
  static constexpr bool needs_contact_forces = false;
  // Appendix table tab:RL-info.
  static constexpr std::array<std::size_t, 8> expert_indices{5, 7, 8, 10, 11, 14, 15, 16};
  static constexpr std::array<std::size_t, 9> learner_indices{0, 1, 2, 3, 4, 6, 9, 12, 13};

  static constexpr double reset_noise = 5e-3;
  static constexpr double healthy_reward = 1.0;
  static constexpr double ctrl_cost_weight = 1e-3;
  static constexpr double min_z = 0.8;
  static constexpr double max_z = 2.0;
  static constexpr double min_angle = -1.0;
  static constexpr double max_angle = 1.0;
  static constexpr double velocity_clip = 10.0;

  // Gymnasium's walker2d.xml in local coordinates (as for Hopper). The left foot has friction
  // 1.9 and the right 0.9: that asymmetry is in the v4 model.
  static constexpr std::string_view mjcf = R"mjcf(
<mujoco model="walker2d">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="0.01" damping=".1" limited="true"/>
    <geom conaffinity="0" condim="3" contype="1" density="1000" friction=".7 .1 .1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="40 40 40" conaffinity="1" condim="3"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" axis="1 0 0" armature="0" damping="0" limited="false"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" armature="0" damping="0" limited="false"/>
      <joint name="rooty" type="hinge" axis="0 1 0" armature="0" damping="0" limited="false"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05" friction="0.9"/>
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9"/>
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04" friction="0.9"/>
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="0 0 0 0.2 0 0" size="0.06" friction="0.9"/>
          </body>
        </body>
      </body>
      <body name="thigh_left" pos="0 0 -0.2">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_left_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9"/>
        <body name="leg_left" pos="0 0 -0.45">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_left_geom" type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04" friction="0.9"/>
          <body name="foot_left" pos="0 0 -0.5">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_left_geom" type="capsule" fromto="0 0 0 0.2 0 0" size="0.06" friction="1.9"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="leg_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="foot_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="thigh_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="leg_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="foot_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
  </actuator>
</mujoco>
)mjcf";

  // forward velocity + healthy reward - 1e-3 |a|^2, as for Hopper.
  static double reward(const mjModel& model, const mjData& data, const Before& before) {
    return forward_velocity(model, data, before) + healthy_reward - control_cost(model, data);
  }

  // 0.8 < z < 2.0 and -1 < angle < 1, strict.
  static bool healthy(const mjData& data) {
    const double z = data.qpos[1];
    const double angle = data.qpos[2];
    return z > min_z && z < max_z && angle > min_angle && angle < max_angle;
  }

  static void observe(const mjModel&, const mjData& data, std::span<float, observation_size> out) {
    float* next = detail::put(out.data(), data.qpos + 1, nq - 1);
    detail::put_clipped(next, data.qvel, nv, velocity_clip);
  }
};

using Walker2d = Environment<Walker2dTask>;
static_assert(check_heterogeneous_environment<Walker2d>());

}  // namespace hoil::mujoco
