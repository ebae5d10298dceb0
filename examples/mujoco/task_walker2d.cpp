// hoil-mujoco on Walker2d (one unit per task keeps each compile small enough to run two at once).
#include "run.hpp"

namespace hoil::examples {
int run_walker2d(const MujocoOptions& o) { return run_task<mujoco::Walker2dTask>(o); }
}  // namespace hoil::examples
