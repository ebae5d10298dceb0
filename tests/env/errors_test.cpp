// Bad input is refused with an invalid_argument that names what was wrong: actions of the wrong
// size or with entries that are not finite, states of the wrong size, unknown task names, empty
// vectorised environments. A refused action leaves the environment as it was.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/env/mujoco.hpp"

namespace {

using namespace hoil;
using namespace hoil::mujoco;

void bad_actions() {
  Hopper hopper;
  hopper.reset(1);
  const auto start = hopper.state();
  const std::vector<float> short_action{0.1f, 0.2f};
  HOIL_CHECK_THROWS(invalid_argument, (void)hopper.step(short_action), "Hopper: action size: expected 3, got 2");
  const std::vector<float> long_action(4, 0.0f);
  HOIL_CHECK_THROWS(invalid_argument, (void)hopper.step(long_action), "Hopper: action size: expected 3, got 4");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  HOIL_CHECK_THROWS(invalid_argument, (void)hopper.step({0.0f, nan, 0.0f}), "Hopper: action[1] is nan");
  HOIL_CHECK_THROWS(invalid_argument, (void)hopper.step({0.0f, 0.0f, std::numeric_limits<float>::infinity()}),
                    "action[2] is inf");
  HOIL_CHECK(hopper.state() == start && hopper.elapsed_steps() == 0);

  Humanoid humanoid;
  humanoid.reset(1);
  HOIL_CHECK_THROWS(invalid_argument, (void)humanoid.step(std::vector<float>(3, 0.0f)),
                    "Humanoid: action size: expected 17, got 3");
}

void bad_states() {
  Walker2d walker;
  walker.reset(1);
  const std::vector<double> qpos(9, 0.0);
  const std::vector<double> qvel(9, 0.0);
  HOIL_CHECK_THROWS(invalid_argument, walker.set_state(std::vector<double>(8, 0.0), qvel),
                    "Walker2d: qpos size: expected 9, got 8");
  HOIL_CHECK_THROWS(invalid_argument, walker.set_state(qpos, std::vector<double>(10, 0.0)),
                    "Walker2d: qvel size: expected 9, got 10");
  std::vector<double> bad = qvel;
  bad[4] = std::nan("");
  HOIL_CHECK_THROWS(invalid_argument, walker.set_state(qpos, bad), "Walker2d: qvel[4] is nan");
}

void unknown_task_names() {
  const auto observation_size = [](auto task) {
    return Environment<typename decltype(task)::type>::observation_size;
  };
  HOIL_CHECK(with_task("Hopper", observation_size) == 11);
  HOIL_CHECK(with_task("Humanoid", observation_size) == 376);
  for (const auto name : task_names) HOIL_CHECK(with_task(name, observation_size) > 0);
  HOIL_CHECK_THROWS(invalid_argument, (void)with_task("HalfCheetah", observation_size),
                    "unknown MuJoCo task 'HalfCheetah'");
  HOIL_CHECK_THROWS(invalid_argument, (void)with_task("hopper", observation_size), "the tasks are Hopper");
}

void bad_vector_input() {
  HOIL_CHECK_THROWS(invalid_argument, VectorEnvironment<SwimmerTask>(0, 1), "at least one copy");
  HOIL_CHECK_THROWS(invalid_argument, VectorEnvironment<SwimmerTask>(2, 0), "at least 1");
  VectorEnvironment<SwimmerTask> vec(3, 2);
  std::vector<float> actions(6, 0.0f);
  HOIL_CHECK_THROWS(error, vec.step(actions), "step() called before reset(seed)");
  vec.reset(1);
  const std::vector<typename Swimmer::state_type> start(vec.states().begin(), vec.states().end());
  HOIL_CHECK_THROWS(invalid_argument, vec.step(std::vector<float>(5, 0.0f)), "Swimmer x 3: actions: expected 6, got 5");
  actions[5] = std::numeric_limits<float>::quiet_NaN();
  HOIL_CHECK_THROWS(invalid_argument, vec.step(actions), "action of copy 2, entry 1 is nan");
  // Checked before any copy moved.
  HOIL_CHECK(std::equal(start.begin(), start.end(), vec.states().begin()));
  HOIL_CHECK(vec.copy(0).elapsed_steps() == 0 && vec.copy(2).elapsed_steps() == 0);
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_errors_test", [] {
    bad_actions();
    bad_states();
    unknown_task_names();
    bad_vector_input();
  });
}
