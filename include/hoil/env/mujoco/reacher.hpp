// Reacher (Gymnasium Reacher-v4): a two-link planar arm that should bring its fingertip to a
// random target.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>

#include <mujoco/mujoco.h>

#include "hoil/core/random.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/env/mujoco/environment.hpp"
#include "hoil/env/mujoco/task.hpp"

namespace hoil::mujoco {

struct ReacherTask {
  static constexpr std::string_view name = "Reacher";
  // cos(qpos[0:2]) (2), sin(qpos[0:2]) (2), target qpos[2:4] (2), qvel[0:2] (2),
  // fingertip - target (3)
  static constexpr std::size_t observation_size = 11;
  static constexpr std::size_t action_size = 2;
  static constexpr int nq = 4;
  static constexpr int nv = 4;
  static constexpr int nbody = 5;
  static constexpr int frame_skip = 2;
  static constexpr int time_limit = 50;
  static constexpr bool needs_contact_forces = false;
  // Appendix table tab:RL-info.
  static constexpr std::array<std::size_t, 5> expert_indices{0, 1, 7, 8, 10};
  static constexpr std::array<std::size_t, 6> learner_indices{2, 3, 4, 5, 6, 9};

  // Body ids in the model below (bodies are numbered in document order after the world).
  static constexpr int fingertip_body = 3;
  static constexpr int target_body = 4;
  static constexpr double arm_noise = 0.1;
  static constexpr double velocity_noise = 5e-3;
  static constexpr double goal_radius = 0.2;

  // No geom can collide (every contype or conaffinity is 0); gravity acts along the hinge axes.
  static constexpr std::string_view mjcf = R"mjcf(
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option gravity="0 0 -9.81" integrator="RK4" timestep="0.01"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="0" friction="1 0.1 0.1"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" pos="0 0 0" size="1 1 10" conaffinity="0" contype="0"/>
    <geom name="sideS" type="capsule" fromto="-.3 -.3 .01 .3 -.3 .01" size=".02" conaffinity="0"/>
    <geom name="sideE" type="capsule" fromto=".3 -.3 .01 .3 .3 .01" size=".02" conaffinity="0"/>
    <geom name="sideN" type="capsule" fromto="-.3 .3 .01 .3 .3 .01" size=".02" conaffinity="0"/>
    <geom name="sideW" type="capsule" fromto="-.3 -.3 .01 -.3 .3 .01" size=".02" conaffinity="0"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size=".011" conaffinity="0" contype="0"/>
    <body name="body0" pos="0 0 .01">
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size=".01"/>
      <joint name="joint0" type="hinge" axis="0 0 1" limited="false"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" limited="true" range="-3.0 3.0"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size=".01"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" pos="0 0 0" size=".01" contype="0"/>
        </body>
      </body>
    </body>
    <body name="target" pos=".1 -.1 .01">
      <joint name="target_x" type="slide" axis="1 0 0" armature="0" damping="0" limited="true" range="-.27 .27" ref=".1" stiffness="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" armature="0" damping="0" limited="true" range="-.27 .27" ref="-.1" stiffness="0"/>
      <geom name="target" type="sphere" pos="0 0 0" size=".009" conaffinity="0" contype="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint0" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
    <motor joint="joint1" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </actuator>
</mujoco>
)mjcf";

  struct Before {
    double distance;
  };

  // Arm angles qpos0 + U(-0.1, 0.1); the goal uniform in the disc of radius 0.2 (rejection from
  // the square, as Gymnasium does); arm velocities U(-0.005, 0.005), the target at rest. With
  // the slide joints' references the target's qpos is its position.
  static void reset(const mjModel& model, mjData& data, Rng& rng) {
    for (int i = 0; i < nq; ++i) data.qpos[i] = model.qpos0[i] + rng.uniform(-arm_noise, arm_noise);
    double gx = 0.0;
    double gy = 0.0;
    do {
      gx = rng.uniform(-goal_radius, goal_radius);
      gy = rng.uniform(-goal_radius, goal_radius);
    } while (!(gx * gx + gy * gy < goal_radius * goal_radius));
    data.qpos[2] = gx;
    data.qpos[3] = gy;
    for (int i = 0; i < nv; ++i) data.qvel[i] = rng.uniform(-velocity_noise, velocity_noise);
    data.qvel[2] = 0.0;
    data.qvel[3] = 0.0;
  }

  // Gymnasium v4 measures the distance before simulating the step, from xpos as mjData holds it.
  static Before before_step(const mjModel&, const mjData& data) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = data.xpos[3 * fingertip_body + k] - data.xpos[3 * target_body + k];
      sum += d * d;
    }
    return {std::sqrt(sum)};
  }

  // -distance - |a|^2
  static double reward(const mjModel& model, const mjData& data, const Before& before) {
    return -before.distance - detail::squared_norm(data.ctrl, model.nu);
  }

  // Reacher never terminates; episodes end at the 50-step limit.
  static bool healthy(const mjData&) { return true; }

  static void observe(const mjModel&, const mjData& data, std::span<float, observation_size> out) {
    out[0] = static_cast<float>(std::cos(data.qpos[0]));
    out[1] = static_cast<float>(std::cos(data.qpos[1]));
    out[2] = static_cast<float>(std::sin(data.qpos[0]));
    out[3] = static_cast<float>(std::sin(data.qpos[1]));
    out[4] = static_cast<float>(data.qpos[2]);
    out[5] = static_cast<float>(data.qpos[3]);
    out[6] = static_cast<float>(data.qvel[0]);
    out[7] = static_cast<float>(data.qvel[1]);
    for (int k = 0; k < 3; ++k) {
      out[8 + static_cast<std::size_t>(k)] =
          static_cast<float>(data.xpos[3 * fingertip_body + k] - data.xpos[3 * target_body + k]);
    }
  }
};

using Reacher = Environment<ReacherTask>;
static_assert(check_heterogeneous_environment<Reacher>());

}  // namespace hoil::mujoco
