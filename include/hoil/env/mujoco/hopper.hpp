// Hopper (Gymnasium Hopper-v4): a one-legged planar robot that should hop forward.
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

struct HopperTask : detail::ForwardLocomotion<HopperTask> {
  static constexpr std::string_view name = "Hopper";
  static constexpr std::size_t observation_size = 11;  // qpos[1:] (5) ++ clip(qvel, ±10) (6)
  static constexpr std::size_t action_size = 3;
  static constexpr int nq = 6;
  static constexpr int nv = 6;
  static constexpr int nbody = 5;
  static constexpr int frame_skip = 4;
  static constexpr int time_limit = 1000;
  static constexpr bool needs_contact_forces = false;
  // Appendix table tab:RL-info.
  static constexpr std::array<std::size_t, 6> expert_indices{1, 3, 6, 7, 9, 10};
  static constexpr std::array<std::size_t, 5> learner_indices{0, 2, 4, 5, 8};

  static constexpr double reset_noise = 5e-3;
  static constexpr double healthy_reward = 1.0;
  static constexpr double ctrl_cost_weight = 1e-3;
  static constexpr double min_z = 0.7;
  static constexpr double max_abs_angle = 0.2;
  static constexpr double max_abs_state = 100.0;
  static constexpr double velocity_clip = 10.0;

  // Gymnasium's hopper.xml is written in global coordinates; this is the same model in local
  // coordinates (each body's frame at its joint), which leaves the dynamics unchanged. The rootz
  // reference of 1.25 makes qpos[1] the torso's height.
  static constexpr std::string_view mjcf = R"mjcf(
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001" solimp=".8 .8 .01" solref=".02 1"/>
    <motor ctrllimited="true" ctrlrange="-.4 .4"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 .125" conaffinity="1" condim="3"/>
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
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0 0.26 0 0" size="0.06" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" ctrlrange="-1 1" gear="200"/>
    <motor joint="leg_joint" ctrlrange="-1 1" gear="200"/>
    <motor joint="foot_joint" ctrlrange="-1 1" gear="200"/>
  </actuator>
</mujoco>
)mjcf";

  // forward velocity + healthy reward - 1e-3 |a|^2. The healthy reward is paid on every step,
  // the last one included: Gymnasium pays it whenever it terminates on falling.
  static double reward(const mjModel& model, const mjData& data, const Before& before) {
    return forward_velocity(model, data, before) + healthy_reward - control_cost(model, data);
  }

  // z > 0.7, |angle| < 0.2 and every entry of (qpos, qvel)[2:] within ±100, all strict.
  static bool healthy(const mjData& data) {
    const double z = data.qpos[1];
    const double angle = data.qpos[2];
    if (!(z > min_z && angle > -max_abs_angle && angle < max_abs_angle)) return false;
    for (int i = 2; i < nq; ++i) {
      if (!(data.qpos[i] > -max_abs_state && data.qpos[i] < max_abs_state)) return false;
    }
    for (int i = 0; i < nv; ++i) {
      if (!(data.qvel[i] > -max_abs_state && data.qvel[i] < max_abs_state)) return false;
    }
    return true;
  }

  static void observe(const mjModel&, const mjData& data, std::span<float, observation_size> out) {
    float* next = detail::put(out.data(), data.qpos + 1, nq - 1);
    detail::put_clipped(next, data.qvel, nv, velocity_clip);
  }
};

using Hopper = Environment<HopperTask>;
static_assert(check_heterogeneous_environment<Hopper>());

}  // namespace hoil::mujoco
