// hoil-mujoco on Swimmer (one unit per task keeps each compile small enough to run two at once).
#include "run.hpp"

namespace hoil::examples {
int run_swimmer(const MujocoOptions& o) { return run_task<mujoco::SwimmerTask>(o); }
}  // namespace hoil::examples
