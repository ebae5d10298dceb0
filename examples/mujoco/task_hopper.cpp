// hoil-mujoco on Hopper (one unit per task keeps each compile small enough to run two at once).
#include "run.hpp"

namespace hoil::examples {
int run_hopper(const MujocoOptions& o) { return run_task<mujoco::HopperTask>(o); }
}  // namespace hoil::examples
