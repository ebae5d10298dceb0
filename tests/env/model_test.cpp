// The embedded models compile through MuJoCo's virtual file system with the Gymnasium v4
// options; a broken model or a model of the wrong task is refused with a message saying why; an
// environment copies as a value.
#include <array>
#include <string>
#include <type_traits>

#include "check.hpp"
#include "hoil/env/mujoco.hpp"

namespace {

using namespace hoil;
using namespace hoil::mujoco;

template <typename Task>
void model_matches_task(double timestep, int integrator, double dt) {
  const Environment<Task> env;
  const mjModel& m = env.model();
  const std::string task(Task::name);
  HOIL_CHECK_MSG(m.nq == Task::nq && m.nv == Task::nv && m.nbody == Task::nbody, task + ": sizes");
  HOIL_CHECK_MSG(m.nu == static_cast<int>(Task::action_size), task + ": nu");
  HOIL_CHECK_MSG(m.opt.timestep == timestep, task + ": timestep");
  HOIL_CHECK_MSG(m.opt.integrator == integrator, task + ": integrator");
  HOIL_CHECK_CLOSE(env.dt(), dt, 1e-12, 0.0);
  // Every environment of a task shares the one compiled model.
  const Environment<Task> other;
  HOIL_CHECK_MSG(&other.model() == &m, task + ": the model is shared");
}

void models_compile_with_gymnasium_options() {
  model_matches_task<HopperTask>(0.002, mjINT_RK4, 0.008);
  model_matches_task<Walker2dTask>(0.002, mjINT_RK4, 0.008);
  model_matches_task<SwimmerTask>(0.01, mjINT_RK4, 0.04);
  model_matches_task<ReacherTask>(0.01, mjINT_RK4, 0.02);
  model_matches_task<HumanoidTask>(0.003, mjINT_RK4, 0.015);

  const Swimmer swimmer;
  HOIL_CHECK(swimmer.model().opt.viscosity == 0.1 && swimmer.model().opt.density == 4000.0);
  HOIL_CHECK(swimmer.model().opt.collision == mjCOL_PAIR);
  const Humanoid humanoid;
  HOIL_CHECK(humanoid.model().opt.solver == mjSOL_PGS && humanoid.model().opt.iterations == 50);

  // Reacher's observation reads bodies by fixed id.
  const Reacher reacher;
  HOIL_CHECK(mj_name2id(&reacher.model(), mjOBJ_BODY, "fingertip") == ReacherTask::fingertip_body);
  HOIL_CHECK(mj_name2id(&reacher.model(), mjOBJ_BODY, "target") == ReacherTask::target_body);

  // The slide joints' references make qpos the positions themselves: Hopper's height, Reacher's
  // target.
  Hopper hopper;
  hopper.reset(1);
  HOIL_CHECK_CLOSE(hopper.data().qpos[1], hopper.data().xpos[3 * 1 + 2], 0.0, 1e-12);
  Reacher arm;
  arm.reset(2);
  HOIL_CHECK_CLOSE(arm.data().qpos[2], arm.data().xpos[3 * ReacherTask::target_body], 0.0, 1e-12);
  HOIL_CHECK_CLOSE(arm.data().qpos[3], arm.data().xpos[3 * ReacherTask::target_body + 1], 0.0, 1e-12);
}

void bad_models_are_refused() {
  HOIL_CHECK_THROWS(error, (void)load_model("<mujoco><worldbody><body>", "broken.xml"),
                    "broken.xml' does not compile");
  HOIL_CHECK_THROWS(error, (void)load_model("<mujoco><worldbody><geom type=\"nosuch\"/></worldbody></mujoco>", "odd.xml"),
                    "odd.xml");
  // A model of another task has the wrong sizes.
  HOIL_CHECK_THROWS(invalid_argument, Hopper(Walker2d::shared_model()), "Hopper: the model has nq = 9, the task needs 6");
  HOIL_CHECK_THROWS(invalid_argument, Hopper(SharedModel{}), "Hopper: no model given");
}

void environments_are_values() {
  Walker2d original;
  original.reset(11);
  const std::array<float, 6> action{0.3f, -0.2f, 0.1f, 0.5f, -0.4f, 0.2f};
  (void)original.step(action);

  Walker2d copy = original;
  HOIL_CHECK(copy.state() == original.state() && copy.elapsed_steps() == original.elapsed_steps());
  HOIL_CHECK(&copy.data() != &original.data());
  const auto before = original.state();
  (void)copy.step(action);
  HOIL_CHECK(original.state() == before);  // stepping the copy leaves the original alone
  (void)original.step(action);
  HOIL_CHECK(copy.state() == original.state());  // and both continue identically

  Walker2d assigned;
  assigned = copy;
  (void)assigned.step(action);
  (void)copy.step(action);
  HOIL_CHECK(assigned.state() == copy.state());
  Walker2d moved = std::move(assigned);
  HOIL_CHECK(moved.state() == copy.state());
  static_assert(std::is_nothrow_move_constructible_v<Walker2d>);
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_model_test", [] {
    models_compile_with_gymnasium_options();
    bad_models_are_refused();
    environments_are_values();
  });
}
