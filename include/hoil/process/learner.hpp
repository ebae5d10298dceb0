// hoil::Learner<Algorithm, Env>: the learner of a HOIL algorithm on an environment, selected by
// the algorithm's type alone (hoil/algo/*.hpp). Every learner is constructed as
//   Learner<A, Env> learner(std::vector<Env> copies, process::HoilData data,
//                           process::LearnerSettings settings, seed, total_env_steps);
// and offers iterate() -> process::LearnerIteration, finished(), env_steps(), queries(),
// evaluate(Env, episodes, seed) -> returns on O_L, act(O_L observation) -> the deterministic
// action, save_policy(path).
#pragma once

#include "hoil/process/networks.hpp"

namespace hoil {

template <typename Algorithm, typename Env, typename Networks = process::DefaultNetworks<Env>>
using Learner = typename Algorithm::template learner<Algorithm, Env, Networks>;

}  // namespace hoil
