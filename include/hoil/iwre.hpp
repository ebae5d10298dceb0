// What an IWRE user needs: hoil::Learner<hoil::algo::IWRE, Env>, its data and settings, and the
// MuJoCo-independent parts of the process (coexistence channel, budgets, diagnostics).
#pragma once

#include "hoil/algo/iwre.hpp"
#include "hoil/process/learner.hpp"
