// hoil-mujoco on Humanoid (one unit per task keeps each compile small enough to run two at once).
#include "run.hpp"

namespace hoil::examples {
int run_humanoid(const MujocoOptions& o) { return run_task<mujoco::HumanoidTask>(o); }
}  // namespace hoil::examples
