// HOIL data from random actions on any HeterogeneousEnvironment: demonstrations from small
// Gaussian actions, initial data from wide ones (both views), so that D1 has something to tell
// apart. For tests and benchmarks whose subject is the learners' machinery, not what they learn.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/process/hoil_data.hpp"

namespace hoil::test {

template <typename Env>
process::HoilData random_hoil_data(std::uint64_t seed, std::size_t episodes = 20, std::size_t max_steps = 1000) {
  constexpr auto e = Eigen::Index(Env::expert_space::flat_size()), l = Eigen::Index(Env::learner_space::flat_size()),
                 a = Eigen::Index(Env::action_space::flat_size());
  const auto roll_out = [&](double scale, std::uint64_t stream, std::vector<float>& expert, std::vector<float>& learner) {
    Rng rng = Rng::derive(seed, stream);
    Env env;
    for (std::size_t episode = 0; episode < episodes; ++episode) {
      env.reset(rng.next());
      for (std::size_t t = 0; t < max_steps; ++t) {
        typename Env::action_space::value_type action{};
        for (auto& x : action) x = float(std::clamp(scale * rng.normal(), -1.0, 1.0));
        const auto ev = env.expert_view(env.state());
        const auto lv = env.learner_view(env.state());
        expert.insert(expert.end(), ev.begin(), ev.end());
        expert.insert(expert.end(), action.begin(), action.end());
        learner.insert(learner.end(), lv.begin(), lv.end());
        learner.insert(learner.end(), action.begin(), action.end());
        const StepResult r = env.step(action);
        if (r.terminated || r.truncated) break;
      }
    }
  };
  const auto matrix = [](std::vector<float>& v, Eigen::Index rows) {
    return Matrix<float>(Eigen::Map<Matrix<float>>(v.data(), rows, Eigen::Index(v.size()) / rows));
  };
  std::vector<float> demos_e, demos_l, initial_e, initial_l;
  roll_out(0.3, 1, demos_e, demos_l);
  roll_out(1.0, 2, initial_e, initial_l);
  process::HoilData data;
  data.demonstrations = matrix(demos_e, e + a);
  data.initial_expert = matrix(initial_e, e + a);
  data.initial_learner = matrix(initial_l, l + a);
  // A fixed teacher on O_E: every action 0.1 (for the learners that need one).
  data.auxiliary_policy = [](const Matrix<float>& observations, Matrix<float>& actions) {
    actions.setConstant(a, observations.cols(), 0.1f);
  };
  return data;
}

}  // namespace hoil::test
