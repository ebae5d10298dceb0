// The five MuJoCo tasks of the paper, and a run-time choice among them by name (a command-line
// flag): with_task("Hopper", f) calls f(std::type_identity<HopperTask>{}), so f can instantiate
// Environment<Task> for the chosen task.
#pragma once

#include <array>
#include <string_view>
#include <type_traits>

#include "hoil/core/error.hpp"
#include "hoil/env/mujoco/hopper.hpp"
#include "hoil/env/mujoco/humanoid.hpp"
#include "hoil/env/mujoco/reacher.hpp"
#include "hoil/env/mujoco/swimmer.hpp"
#include "hoil/env/mujoco/walker2d.hpp"

namespace hoil::mujoco {

inline constexpr std::array<std::string_view, 5> task_names{
    HopperTask::name, Walker2dTask::name, SwimmerTask::name, ReacherTask::name, HumanoidTask::name};

// Every call of f must return the same type. Throws invalid_argument for an unknown name.
template <typename F>
std::invoke_result_t<F, std::type_identity<HopperTask>> with_task(std::string_view name, F&& f) {
  if (name == HopperTask::name) return f(std::type_identity<HopperTask>{});
  if (name == Walker2dTask::name) return f(std::type_identity<Walker2dTask>{});
  if (name == SwimmerTask::name) return f(std::type_identity<SwimmerTask>{});
  if (name == ReacherTask::name) return f(std::type_identity<ReacherTask>{});
  if (name == HumanoidTask::name) return f(std::type_identity<HumanoidTask>{});
  throw invalid_argument(hoil::detail::concat("unknown MuJoCo task '", name,
                                              "'; the tasks are Hopper, Walker2d, Swimmer, Reacher "
                                              "and Humanoid"));
}

}  // namespace hoil::mujoco
