// Everything of hoil's MuJoCo environments: the five tasks with the paper's O_E / O_L splits, the
// vectorised environment and the store for the expert's views of learner samples.
#pragma once

#include "hoil/env/mujoco/environment.hpp"
#include "hoil/env/mujoco/hopper.hpp"
#include "hoil/env/mujoco/humanoid.hpp"
#include "hoil/env/mujoco/model.hpp"
#include "hoil/env/mujoco/reacher.hpp"
#include "hoil/env/mujoco/swimmer.hpp"
#include "hoil/env/mujoco/task.hpp"
#include "hoil/env/mujoco/tasks.hpp"
#include "hoil/env/mujoco/vector_environment.hpp"
#include "hoil/env/mujoco/walker2d.hpp"
