// Every algorithm runs a few iterations on a MuJoCo task (HOIL_TASK, one test per task so that
// each unit compiles in reasonable time) with the default networks, without a non-finite reward,
// evaluation return or H/O/N figure, and within its query budget; act() on O_L plays as evaluate().
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "check.hpp"
#include "hoil/algorithms.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/env/mujoco.hpp"
#include "hoil/rl/evaluate.hpp"
#include "process/random_hoil_data.hpp"

namespace {

using namespace hoil;
using Env = mujoco::Environment<mujoco::HOIL_TASK>;

process::LearnerSettings small_settings() {
  process::LearnerSettings s;
  s.ppo = {.rollout_steps = 64, .minibatch_size = 32, .epochs = 2};
  s.discriminator = {.learning_rate = 3e-4, .minibatch_size = 32, .discriminator_every = 1};
  s.budget = process::QueryBudget::ratio(0.5);
  s.query_buffer = 32;
  s.query_epochs = 1;
  s.expert_pretraining = {.epochs = 1, .minibatch_size = 64, .learning_rate = 3e-4};
  s.policy_pretraining = {.epochs = 2, .minibatch_size = 64, .learning_rate = 3e-4};
  return s;
}

template <typename Algorithm>
void runs(const process::HoilData& data) {
  const std::string what = std::string(Algorithm::name) + " on " + std::string(mujoco::HOIL_TASK::name);
  constexpr std::uint64_t steps = 6 * 64 * 2;
  Learner<Algorithm, Env> learner(std::vector<Env>(2), data, small_settings(), 3, steps);
  for (int i = 0; i < 6 && !learner.finished(); ++i) {
    const process::LearnerIteration it = learner.iterate();
    HOIL_CHECK_MSG(std::isfinite(it.ppo.mean_reward), what + ": non-finite mean reward");
    // PPO's diagnostics are measured where PPO updates pi_2, and left NaN (metrics.csv: empty)
    // where it does not.
    const bool updates_with_ppo = Algorithm::name != "bc" && Algorithm::name != "lbc" && Algorithm::name != "gama";
    const bool diagnosed = std::isfinite(it.ppo.approx_kl) && it.ppo.approx_kl >= -1e-9 &&
                           it.ppo.clip_fraction >= 0 && it.ppo.clip_fraction <= 1;
    const bool left_nan = std::isnan(it.ppo.approx_kl) && std::isnan(it.ppo.clip_fraction);
    HOIL_CHECK_MSG(updates_with_ppo ? diagnosed : left_nan,
                   what + ": approx KL " + std::to_string(it.ppo.approx_kl) + ", clip fraction " +
                       std::to_string(it.ppo.clip_fraction) + (updates_with_ppo ? ", expected finite" : ", expected NaN"));
    HOIL_CHECK_MSG(double(it.queries) <= 0.5 * double(learner.env_steps()) || Algorithm::name == "lbc",
                   what + ": " + std::to_string(it.queries) + " queries exceed the budget");
    if (it.regions) {
      for (const double r : it.regions->ratio) HOIL_CHECK_MSG(std::isfinite(r), what + ": non-finite H/O/N ratio");
    }
  }
  const std::vector<double> returns = learner.evaluate(Env{}, 2, 5);
  for (const double r : returns) HOIL_CHECK_MSG(std::isfinite(r), what + ": non-finite evaluation return");
  // act() on O_L is the policy evaluate() runs: the same episodes give the same returns.
  Env env;
  const std::vector<double> acted =
      rl::episode_returns(env, 2, 5, [&](const Env& e) { return learner.act(e.learner_view(e.state())); });
  HOIL_CHECK_MSG(acted == returns, what + ": act() on O_L returned " + std::to_string(acted.front()) +
                                       " where evaluate() returned " + std::to_string(returns.front()));
  if constexpr (requires { learner.last_rollout_regions(); }) {
    // The last rollout is not part of a checkpoint: once its state is loaded, even into itself,
    // the learner has no figures to give until its next rollout.
    HOIL_CHECK_MSG(learner.last_rollout_regions(), what + ": no H/O/N figures of the last rollout");
    ArchiveWriter writer;
    learner.save_state(writer, "learner/");
    const auto file = std::filesystem::temp_directory_path() / ("hoil_algorithms_test_" + what);
    writer.write(file);
    learner.load_state(ArchiveReader(file), "learner/");
    std::filesystem::remove(file);
    HOIL_CHECK_MSG(!learner.last_rollout_regions(), what + ": H/O/N figures after load_state, before any rollout");
  }
  std::printf("  %-10s %zu queries, return %.1f\n", std::string(Algorithm::name).c_str(), std::size_t(learner.queries()),
              returns.front());
}

}  // namespace

int main() {
  return test::run("process_algorithms", [] {
    const process::HoilData data = test::random_hoil_data<Env>(7, 4, 200);
    for (const std::string_view name : algorithm_names) {
      with_algorithm(name, [&](auto algorithm) { runs<typename decltype(algorithm)::type>(data); });
    }
    HOIL_CHECK_THROWS(invalid_argument, with_algorithm("dagger", [](auto) {}), "unknown algorithm 'dagger'; the algorithms are iwre");
  });
}
