// Humanoid (Gymnasium Humanoid-v4): a 3D humanoid with 17 motors that should walk forward.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include <mujoco/mujoco.h>

#include "hoil/core/environment.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/mujoco/environment.hpp"
#include "hoil/env/mujoco/task.hpp"

namespace hoil::mujoco {

struct HumanoidTask {
  static constexpr std::string_view name = "Humanoid";
  // qpos[2:] (22) ++ qvel (23) ++ cinert (14 x 10) ++ cvel (14 x 6) ++ qfrc_actuator (23) ++
  // cfrc_ext (14 x 6). v4 keeps the world body's rows (zeros), which v5 drops.
  static constexpr std::size_t observation_size = 376;
  static constexpr std::size_t action_size = 17;
  static constexpr int nq = 24;
  static constexpr int nv = 23;
  static constexpr int nbody = 14;
  static constexpr int frame_skip = 5;
  static constexpr int time_limit = 1000;
  // Gymnasium's MujocoEnv calls mj_rnePostConstraint after each step, so v4's cfrc_ext holds
  // the contact forces (with MuJoCo >= 2.0 it would otherwise stay zero, the v3 problem).
  static constexpr bool needs_contact_forces = true;
  // Appendix table tab:RL-info.
  static constexpr std::array<std::size_t, 188> expert_indices{
      2, 3, 5, 6, 7, 10, 11, 12, 13, 16, 18, 19, 22, 23, 25, 29, 31, 32, 34, 36, 37, 40, 43,
      44, 45, 47, 48, 49, 51, 54, 56, 57, 61, 63, 65, 66, 67, 68, 77, 78, 82, 86, 87, 89, 90,
      93, 94, 95, 97, 98, 99, 102, 103, 108, 110, 112, 113, 117, 119, 120, 121, 122, 123, 124,
      126, 127, 128, 133, 135, 144, 146, 147, 148, 151, 152, 153, 158, 160, 161, 162, 166,
      167, 170, 171, 173, 174, 176, 177, 178, 180, 181, 184, 185, 187, 188, 191, 194, 198,
      199, 200, 201, 202, 207, 208, 209, 210, 211, 212, 214, 215, 219, 223, 227, 228, 229,
      231, 232, 233, 234, 236, 237, 238, 242, 244, 246, 248, 251, 253, 257, 258, 259, 260,
      262, 264, 265, 267, 268, 271, 272, 273, 275, 278, 279, 280, 281, 285, 287, 289, 290,
      291, 293, 294, 296, 299, 302, 304, 305, 306, 307, 308, 311, 312, 313, 315, 316, 319,
      322, 326, 328, 329, 332, 337, 342, 343, 344, 345, 349, 358, 361, 362, 364, 365, 366,
      368, 370, 372, 373, 375};
  static constexpr std::array<std::size_t, 188> learner_indices{
      0, 1, 4, 8, 9, 14, 15, 17, 20, 21, 24, 26, 27, 28, 30, 33, 35, 38, 39, 41, 42, 46, 50,
      52, 53, 55, 58, 59, 60, 62, 64, 69, 70, 71, 72, 73, 74, 75, 76, 79, 80, 81, 83, 84, 85,
      88, 91, 92, 96, 100, 101, 104, 105, 106, 107, 109, 111, 114, 115, 116, 118, 125, 129,
      130, 131, 132, 134, 136, 137, 138, 139, 140, 141, 142, 143, 145, 149, 150, 154, 155,
      156, 157, 159, 163, 164, 165, 168, 169, 172, 175, 179, 182, 183, 186, 189, 190, 192,
      193, 195, 196, 197, 203, 204, 205, 206, 213, 216, 217, 218, 220, 221, 222, 224, 225,
      226, 230, 235, 239, 240, 241, 243, 245, 247, 249, 250, 252, 254, 255, 256, 261, 263,
      266, 269, 270, 274, 276, 277, 282, 283, 284, 286, 288, 292, 295, 297, 298, 300, 301,
      303, 309, 310, 314, 317, 318, 320, 321, 323, 324, 325, 327, 330, 331, 333, 334, 335,
      336, 338, 339, 340, 341, 346, 347, 348, 350, 351, 352, 353, 354, 355, 356, 357, 359,
      360, 363, 367, 369, 371, 374};

  static constexpr double reset_noise = 1e-2;
  static constexpr double forward_reward_weight = 1.25;
  static constexpr double healthy_reward = 5.0;
  static constexpr double ctrl_cost_weight = 0.1;
  static constexpr double min_z = 1.0;
  static constexpr double max_z = 2.0;

  // Two fixed tendons couple hip and knee as in the v4 model; geom `user` data and keyframes,
  // which only rendering and tools read, are left out.
  static constexpr std::string_view mjcf = R"mjcf(
<mujoco model="humanoid">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" iterations="50" solver="PGS" timestep="0.003"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001"/>
    <motor ctrllimited="true" ctrlrange="-.4 .4"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 0.125" condim="3" friction="1 .1 .1"/>
    <body name="torso" pos="0 0 1.4">
      <joint name="root" type="free" pos="0 0 0" armature="0" damping="0" limited="false" stiffness="0"/>
      <geom name="torso1" type="capsule" fromto="0 -.07 0 0 .07 0" size="0.07"/>
      <geom name="head" type="sphere" pos="0 0 .19" size=".09"/>
      <geom name="uwaist" type="capsule" fromto="-.01 -.06 -.12 -.01 .06 -.12" size="0.06"/>
      <body name="lwaist" pos="-.01 0 -0.260" quat="1.000 0 -0.002 0">
        <geom name="lwaist" type="capsule" fromto="0 -.06 0 0 .06 0" size="0.06"/>
        <joint name="abdomen_z" type="hinge" pos="0 0 0.065" axis="0 0 1" range="-45 45" armature="0.02" damping="5" stiffness="20"/>
        <joint name="abdomen_y" type="hinge" pos="0 0 0.065" axis="0 1 0" range="-75 30" armature="0.02" damping="5" stiffness="10"/>
        <body name="pelvis" pos="0 0 -0.165" quat="1.000 0 -0.002 0">
          <joint name="abdomen_x" type="hinge" pos="0 0 0.1" axis="1 0 0" range="-35 35" armature="0.02" damping="5" stiffness="10"/>
          <geom name="butt" type="capsule" fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" type="hinge" pos="0 0 0" axis="1 0 0" range="-25 5" armature="0.01" damping="5" stiffness="10"/>
            <joint name="right_hip_z" type="hinge" pos="0 0 0" axis="0 0 1" range="-60 35" armature="0.01" damping="5" stiffness="10"/>
            <joint name="right_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20" armature="0.008" damping="5" stiffness="20"/>
            <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <joint name="right_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2" armature="0.006"/>
              <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45">
                <geom name="right_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" type="hinge" pos="0 0 0" axis="-1 0 0" range="-25 5" armature="0.01" damping="5" stiffness="10"/>
            <joint name="left_hip_z" type="hinge" pos="0 0 0" axis="0 0 -1" range="-60 35" armature="0.01" damping="5" stiffness="10"/>
            <joint name="left_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20" armature="0.01" damping="5" stiffness="20"/>
            <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <joint name="left_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2" armature="0.006" stiffness="1"/>
              <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45">
                <geom name="left_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <joint name="right_shoulder1" type="hinge" pos="0 0 0" axis="2 1 1" range="-85 60" armature="0.0068" stiffness="1"/>
        <joint name="right_shoulder2" type="hinge" pos="0 0 0" axis="0 -1 1" range="-85 60" armature="0.0051" stiffness="1"/>
        <geom name="right_uarm1" type="capsule" fromto="0 0 0 .16 -.16 -.16" size="0.04 0.16"/>
        <body name="right_lower_arm" pos=".18 -.18 -.18">
          <joint name="right_elbow" type="hinge" pos="0 0 0" axis="0 -1 1" range="-90 50" armature="0.0028" stiffness="0"/>
          <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 .17 .17 .17" size="0.031"/>
          <geom name="right_hand" type="sphere" pos=".18 .18 .18" size="0.04"/>
        </body>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <joint name="left_shoulder1" type="hinge" pos="0 0 0" axis="2 -1 1" range="-60 85" armature="0.0068" stiffness="1"/>
        <joint name="left_shoulder2" type="hinge" pos="0 0 0" axis="0 1 1" range="-60 85" armature="0.0051" stiffness="1"/>
        <geom name="left_uarm1" type="capsule" fromto="0 0 0 .16 .16 -.16" size="0.04 0.16"/>
        <body name="left_lower_arm" pos=".18 .18 -.18">
          <joint name="left_elbow" type="hinge" pos="0 0 0" axis="0 -1 -1" range="-90 50" armature="0.0028" stiffness="0"/>
          <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 .17 -.17 .17" size="0.031"/>
          <geom name="left_hand" type="sphere" pos=".18 -.18 .18" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="left_hipknee">
      <joint joint="left_hip_y" coef="-1"/>
      <joint joint="left_knee" coef="1"/>
    </fixed>
    <fixed name="right_hipknee">
      <joint joint="right_hip_y" coef="-1"/>
      <joint joint="right_knee" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <motor name="abdomen_y" joint="abdomen_y" gear="100"/>
    <motor name="abdomen_z" joint="abdomen_z" gear="100"/>
    <motor name="abdomen_x" joint="abdomen_x" gear="100"/>
    <motor name="right_hip_x" joint="right_hip_x" gear="100"/>
    <motor name="right_hip_z" joint="right_hip_z" gear="100"/>
    <motor name="right_hip_y" joint="right_hip_y" gear="300"/>
    <motor name="right_knee" joint="right_knee" gear="200"/>
    <motor name="left_hip_x" joint="left_hip_x" gear="100"/>
    <motor name="left_hip_z" joint="left_hip_z" gear="100"/>
    <motor name="left_hip_y" joint="left_hip_y" gear="300"/>
    <motor name="left_knee" joint="left_knee" gear="200"/>
    <motor name="right_shoulder1" joint="right_shoulder1" gear="25"/>
    <motor name="right_shoulder2" joint="right_shoulder2" gear="25"/>
    <motor name="right_elbow" joint="right_elbow" gear="25"/>
    <motor name="left_shoulder1" joint="left_shoulder1" gear="25"/>
    <motor name="left_shoulder2" joint="left_shoulder2" gear="25"/>
    <motor name="left_elbow" joint="left_elbow" gear="25"/>
  </actuator>
</mujoco>
)mjcf";

  struct Before {
    double mass_centre_x;
  };

  // x of the centre of mass, from body masses and body centres (xipos), as Gymnasium's
  // mass_center().
  static double mass_centre_x(const mjModel& model, const mjData& data) noexcept {
    double moment = 0.0;
    double mass = 0.0;
    for (int b = 0; b < model.nbody; ++b) {
      moment += model.body_mass[b] * data.xipos[3 * b];
      mass += model.body_mass[b];
    }
    return moment / mass;
  }

  static void reset(const mjModel& model, mjData& data, Rng& rng) {
    detail::perturb_initial_state(model, data, rng, reset_noise);
  }
  static Before before_step(const mjModel& model, const mjData& data) {
    return {mass_centre_x(model, data)};
  }

  // 1.25 x-velocity of the centre of mass + 5 - 0.1 |ctrl|^2. v4 computes a contact cost but
  // does not subtract it.
  static double reward(const mjModel& model, const mjData& data, const Before& before) {
    const double velocity = (mass_centre_x(model, data) - before.mass_centre_x) /
                            detail::step_duration(model, frame_skip);
    return forward_reward_weight * velocity + healthy_reward -
           ctrl_cost_weight * detail::squared_norm(data.ctrl, model.nu);
  }

  // 1 < z < 2 for the torso's height, strict.
  static bool healthy(const mjData& data) { return data.qpos[2] > min_z && data.qpos[2] < max_z; }

  static void observe(const mjModel& model, const mjData& data,
                      std::span<float, observation_size> out) {
    float* next = detail::put(out.data(), data.qpos + 2, nq - 2);
    next = detail::put(next, data.qvel, nv);
    next = detail::put(next, data.cinert, 10 * model.nbody);
    next = detail::put(next, data.cvel, 6 * model.nbody);
    next = detail::put(next, data.qfrc_actuator, nv);
    detail::put(next, data.cfrc_ext, 6 * model.nbody);
  }
};

using Humanoid = Environment<HumanoidTask>;
static_assert(check_heterogeneous_environment<Humanoid>());

}  // namespace hoil::mujoco
