// The baselines BC, LBC and PPO_TrueReward on the two-view toy task (two_view_reach.hpp), each
// through hoil::Learner<Algorithm, Env> as the adversarial learners are:
//   BC imitates pi_1's half-good initial data on O_L (a mixture, so no claim on its return): its
//     loss falls, it never steps the environment or queries, its return is finite;
//   LBC, taught by the expert-like half of pi_1 on O_E, ends clearly above pi_1's return, and
//     queries every one of its samples' O_E views through the channel;
//   PPO_TrueReward beats its own untrained policy on the environment's reward;
// each gives the same evaluation for the same seed, and LBC without pi_1 is refused.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/algo/bc.hpp"
#include "hoil/algo/lbc.hpp"
#include "hoil/algo/ppo_true_reward.hpp"
#include "process/toy_learner.hpp"
#include "process/two_view_reach.hpp"

namespace {

using namespace hoil;
using Env = test::TwoViewReach;

using test::ToyLearner;
constexpr std::size_t copies = test::toy_copies;
constexpr std::uint64_t per_iteration = test::toy_iteration_steps;

// The toy settings with LBC's buffer and updates (the baselines read neither the discriminators'
// settings nor the budget).
process::LearnerSettings baseline_settings() {
  process::LearnerSettings s = test::toy_settings();
  s.query_buffer = 1000;  // two iterations' samples
  s.lbc = {.epochs = 20, .minibatch_size = 64, .learning_rate = 1e-3};
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void behaviour_cloning(const test::TwoViewReachData& toy) {
  const auto start = std::chrono::steady_clock::now();
  const process::LearnerSettings s = baseline_settings();
  ToyLearner<algo::BC> learner(std::vector<Env>(copies), toy.data, s, 1, 0);
  std::vector<double> losses;
  while (!learner.finished()) {
    const process::LearnerIteration it = learner.iterate();
    losses.push_back(it.ppo.policy_loss);
    HOIL_CHECK_MSG(std::isfinite(it.ppo.policy_loss), "BC: non-finite loss in epoch " + std::to_string(losses.size()));
    HOIL_CHECK_MSG(!it.regions.has_value(), "BC reported H/O/N regions");
  }
  const double bc = test::mean(learner.evaluate(Env{}, 30, 99));
  std::printf("BC: %zu epochs, loss %.4f -> %.4f, return %.2f (pi_1 %.2f), %.2f s\n", losses.size(), losses.front(),
              losses.back(), bc, toy.pi1_return, seconds_since(start));
  HOIL_CHECK_MSG(losses.size() == s.policy_pretraining.epochs,
                 "BC finished after " + std::to_string(losses.size()) + " epochs, not " +
                     std::to_string(s.policy_pretraining.epochs));
  // Regression: an epoch past the last made a checkpoint its own load refused.
  HOIL_CHECK_THROWS(invalid_argument, learner.iterate(), "BC learner: iterate() after its");
  // By at least a tenth: the loss of imitating pi_1's two behaviours at once has a floor.
  HOIL_CHECK_MSG(losses.back() < 0.9 * losses.front(), "BC's loss did not fall: " + std::to_string(losses.front()) +
                                                           " -> " + std::to_string(losses.back()));
  HOIL_CHECK_MSG(learner.env_steps() == 0 && learner.queries() == 0, "BC stepped the environment or queried O_E");
  HOIL_CHECK_MSG(std::isfinite(bc), "BC's return is not finite");
}

void learning_by_cheating(const test::TwoViewReachData& toy) {
  const auto start = std::chrono::steady_clock::now();
  constexpr std::uint64_t steps = 16 * per_iteration;
  ToyLearner<algo::LBC> learner(std::vector<Env>(copies), toy.data, baseline_settings(), 1, steps);
  const double pretrained = test::mean(learner.evaluate(Env{}, 30, 99));
  std::size_t updates = 0;
  while (!learner.finished()) {
    const process::LearnerIteration it = learner.iterate();
    HOIL_CHECK_MSG(it.new_queries == per_iteration,
                   "LBC queried " + std::to_string(it.new_queries) + " of an iteration's " + std::to_string(per_iteration) +
                       " samples");
    if (std::isfinite(it.ppo.policy_loss)) ++updates;
  }
  const double lbc = test::mean(learner.evaluate(Env{}, 30, 99));
  std::printf("LBC: pretrained %.2f -> %.2f (pi_1 %.2f, expert %.2f), %zu updates, %llu queries / %llu steps, %.2f s\n",
              pretrained, lbc, toy.pi1_return, toy.expert_return, updates,
              static_cast<unsigned long long>(learner.queries()), static_cast<unsigned long long>(learner.env_steps()),
              seconds_since(start));
  HOIL_CHECK_MSG(learner.env_steps() == steps, "LBC took " + std::to_string(learner.env_steps()) + " steps, not " +
                                                   std::to_string(steps));
  HOIL_CHECK_MSG(learner.queries() == learner.env_steps(), "LBC did not query every sample's O_E view");
  HOIL_CHECK_MSG(updates == steps / baseline_settings().query_buffer,
                 "LBC trained " + std::to_string(updates) + " times on a full buffer");
  // Clearly above pi_1: at least half of the way from pi_1's return to the expert's.
  HOIL_CHECK_MSG(lbc > toy.pi1_return + 0.5 * (toy.expert_return - toy.pi1_return),
                 "LBC " + std::to_string(lbc) + " is not clearly above pi_1 " + std::to_string(toy.pi1_return));
}

void true_reward(const test::TwoViewReachData& toy) {
  const auto start = std::chrono::steady_clock::now();
  constexpr std::uint64_t steps = 30 * per_iteration;
  const auto fresh = [&] { return ToyLearner<algo::PPO_TrueReward>(std::vector<Env>(copies), toy.data, baseline_settings(), 1, steps); };
  const double untrained = test::mean(fresh().evaluate(Env{}, 30, 99));
  auto learner = fresh();
  while (!learner.finished()) learner.iterate();
  const double ppo = test::mean(learner.evaluate(Env{}, 30, 99));
  std::printf("PPO_TrueReward: untrained %.2f -> %.2f after %llu steps, %.2f s\n", untrained, ppo,
              static_cast<unsigned long long>(learner.env_steps()), seconds_since(start));
  HOIL_CHECK_MSG(learner.queries() == 0, "PPO_TrueReward queried O_E");
  // At least half of the way from the untrained policy's return to the expert's.
  HOIL_CHECK_MSG(ppo > untrained + 0.5 * (toy.expert_return - untrained),
                 "PPO_TrueReward " + std::to_string(ppo) + " is not clearly above its untrained " + std::to_string(untrained));
}

// Two learners with one seed, `iterations` iterations each: the same evaluation and queries.
template <typename Algorithm>
void same_seed_same_result(const test::TwoViewReachData& toy, int iterations) {
  const auto run = [&] {
    ToyLearner<Algorithm> learner(std::vector<Env>(copies), toy.data, baseline_settings(), 4, 1'000'000);
    for (int i = 0; i < iterations; ++i) learner.iterate();
    return std::pair(learner.evaluate(Env{}, 5, 3), learner.queries());
  };
  HOIL_CHECK_MSG(run() == run(), "two " + std::string(Algorithm::name) + " runs with one seed differ");
}

void refuses_bad_input(const test::TwoViewReachData& toy) {
  process::HoilData untaught = toy.data;
  untaught.auxiliary_policy = nullptr;
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::LBC>(std::vector<Env>(1), untaught, baseline_settings(), 1, 1000)),
                    "auxiliary_policy is empty; LBC needs pi_1 on O_E as its teacher");
  process::HoilData wrong = toy.data;
  wrong.initial_learner.conservativeResize(4, Eigen::NoChange);
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::BC>(std::vector<Env>(1), wrong, baseline_settings(), 1, 1000)),
                    "initial data (O_L) have 4 rows");
  process::HoilData nan = toy.data;
  nan.demonstrations(0, 3) = std::nanf("");
  HOIL_CHECK_THROWS(invalid_argument,
                    (ToyLearner<algo::PPO_TrueReward>(std::vector<Env>(1), nan, baseline_settings(), 1, 1000)),
                    "demonstrations (O_E) hold a non-finite value");
  process::LearnerSettings no_buffer = baseline_settings();
  no_buffer.query_buffer = 0;
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::LBC>(std::vector<Env>(1), toy.data, no_buffer, 1, 1000)),
                    "query_buffer and lbc.epochs must be positive");
}

}  // namespace

int main() {
  return test::run("process_baselines", [] {
    const auto toy = test::two_view_reach_data(5);
    refuses_bad_input(toy);
    behaviour_cloning(toy);
    learning_by_cheating(toy);
    true_reward(toy);
    same_seed_same_result<algo::BC>(toy, 3);
    same_seed_same_result<algo::LBC>(toy, 3);
    same_seed_same_result<algo::PPO_TrueReward>(toy, 3);
  });
}
