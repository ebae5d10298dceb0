// hoil-mujoco on Reacher (one unit per task keeps each compile small enough to run two at once).
#include "run.hpp"

namespace hoil::examples {
int run_reacher(const MujocoOptions& o) { return run_task<mujoco::ReacherTask>(o); }
}  // namespace hoil::examples
