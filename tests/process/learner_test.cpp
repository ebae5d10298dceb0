// The HOIL learner on a two-view toy task (two_view_reach.hpp): from demonstrations in O_E and
// pi_1's half-good initial data, IWRE, which weights the initial data by D1 and queries through
// the channel, ends clearly above GAIL, which imitates all of pi_1; same seed, same result; the
// channel's count stays within the budget; bad data are refused before training; the H/O/N
// figures asked after an iteration are those it would have reported.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "check.hpp"
#include "hoil/algo/gail.hpp"
#include "hoil/algo/iw.hpp"
#include "hoil/algo/iwre.hpp"
#include "hoil/algo/tpil.hpp"
#include "process/toy_learner.hpp"
#include "process/two_view_reach.hpp"

namespace {

using namespace hoil;
using Env = test::TwoViewReach;

using test::ToyLearner;
using test::toy_settings;
constexpr std::size_t copies = test::toy_copies, iterations = 200;
constexpr std::uint64_t steps = iterations * test::toy_iteration_steps;

template <typename Algorithm>
std::vector<double> train(const process::HoilData& data, std::uint64_t seed, std::uint64_t* queries = nullptr) {
  ToyLearner<Algorithm> learner(std::vector<Env>(copies), data, toy_settings(), seed, steps);
  while (!learner.finished()) {
    const process::LearnerIteration it = learner.iterate();
    HOIL_CHECK_MSG(std::isfinite(it.ppo.mean_reward), std::string(Algorithm::name) + ": non-finite reward");
    HOIL_CHECK_MSG(it.queries <= std::uint64_t(0.2 * double(learner.env_steps())) + 0,
                   std::string(Algorithm::name) + ": more queries than the budget allows");
  }
  if (queries != nullptr) *queries = learner.queries();
  return learner.evaluate(Env{}, 30, 99);
}

void iwre_beats_gail() {
  const auto toy = test::two_view_reach_data(5);
  std::printf("expert %.2f, pi_1 %.2f\n", toy.expert_return, toy.pi1_return);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t queries = 0;
  const double iwre = test::mean(train<algo::IWRE>(toy.data, 1, &queries));
  const double iwre_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double gail = test::mean(train<algo::GAIL>(toy.data, 1));
  std::printf("IWRE %.2f (%llu queries, %.1f s), GAIL %.2f\n", iwre, static_cast<unsigned long long>(queries), iwre_seconds,
              gail);
  HOIL_CHECK_MSG(queries > 0, "IWRE made no queries");
  HOIL_CHECK_MSG(iwre > gail + 2.0, "IWRE " + std::to_string(iwre) + " is not clearly above GAIL " + std::to_string(gail));
  HOIL_CHECK_MSG(iwre > toy.pi1_return, "IWRE " + std::to_string(iwre) + " is not above pi_1 " + std::to_string(toy.pi1_return));
}

void same_seed_same_result() {
  const auto toy = test::two_view_reach_data(6);
  process::LearnerSettings s = toy_settings();
  const auto run = [&] {
    ToyLearner<algo::IWRE> learner(std::vector<Env>(copies), toy.data, s, 4, 6 * test::toy_iteration_steps);
    for (int i = 0; i < 6; ++i) learner.iterate();
    return std::pair(learner.evaluate(Env{}, 5, 3), learner.queries());
  };
  const auto a = run(), b = run();
  HOIL_CHECK_MSG(a == b, "two IWRE runs with one seed differ");
}

// D2's decayed rate (DiscriminatorSettings::decay_learning_rate) reaches the learner: the same
// seed with the decay on and off gives different policies once D2's updates feed the rewards.
void decay_changes_d2() {
  const auto toy = test::two_view_reach_data(6);
  const auto policy_after = [&](bool decay) {
    process::LearnerSettings s = toy_settings();
    s.discriminator.decay_learning_rate = decay;
    ToyLearner<algo::IWRE> learner(std::vector<Env>(copies), toy.data, s, 4, 3 * test::toy_iteration_steps);
    for (int i = 0; i < 3; ++i) learner.iterate();
    const auto p = learner.agent().policy().parameters();
    return std::vector<float>(p.begin(), p.end());
  };
  HOIL_CHECK_MSG(policy_after(true) != policy_after(false), "IWRE's policy does not depend on D2's learning-rate decay");
}

// query_fill_budget reaches the query rule: every rollout then queries what the ratio budget
// allows (toy_settings' ratio of each rollout's samples), past D2's and g2's thresholds or not. The paper's rule,
// on the same data and seed, leaves most of the budget once D2 has learnt to tell pi_2 apart.
void fill_budget_spends_the_budget() {
  const auto toy = test::two_view_reach_data(8);
  constexpr int fill_iterations = 40;
  const auto queries_after = [&](bool fill) {
    process::LearnerSettings s = toy_settings();
    s.query_fill_budget = fill;
    ToyLearner<algo::IWRE> learner(std::vector<Env>(copies), toy.data, s, 4, fill_iterations * test::toy_iteration_steps);
    for (int i = 0; i < fill_iterations; ++i) learner.iterate();
    HOIL_CHECK(learner.env_steps() == std::uint64_t(fill_iterations) * test::toy_iteration_steps);
    return learner.queries();
  };
  const auto allowed = std::uint64_t(toy_settings().budget.fraction() * double(fill_iterations * test::toy_iteration_steps));
  const std::uint64_t filled = queries_after(true), thresholded = queries_after(false);
  std::printf("queries in %llu samples' budget: %llu filling it, %llu by the thresholds\n",
              static_cast<unsigned long long>(allowed), static_cast<unsigned long long>(filled),
              static_cast<unsigned long long>(thresholded));
  HOIL_CHECK_MSG(filled + 4 >= allowed && filled <= allowed,
                 "IWRE with query_fill_budget queried " + std::to_string(filled) + " of the " + std::to_string(allowed) +
                     " samples its budget allows");
  HOIL_CHECK_MSG(thresholded < allowed / 2, "the thresholded rule queried " + std::to_string(thresholded) + " of " +
                                                std::to_string(allowed) + ": this toy cannot tell the two rules apart");
}

// last_rollout_regions(), asked after an iteration, gives the figures iterate() reported for that
// iteration with diagnostics_every 1 (D2 and g2 have learned since), full query buffers included;
// asking changes nothing in training; a learner with no rollout yet has none (after load_state:
// algorithms_test.cpp, whose environments have checkpoints).
template <typename Algorithm>
void regions_on_demand_match_every_iteration() {
  const std::string name(Algorithm::name);
  const auto toy = test::two_view_reach_data(9);
  constexpr int rounds = 12;
  const auto learner_with = [&](std::size_t diagnostics_every) {
    process::LearnerSettings s = toy_settings();
    s.query_fill_budget = true;  // about 100 queries an iteration: the 500-sample buffer fills twice
    s.diagnostics_every = diagnostics_every;
    return ToyLearner<Algorithm>(std::vector<Env>(copies), toy.data, s, 5, rounds * test::toy_iteration_steps);
  };
  auto every = learner_with(1), on_demand = learner_with(0);
  HOIL_CHECK_MSG(!on_demand.last_rollout_regions(), name + ": H/O/N figures before any rollout");
  for (int i = 0; i < rounds; ++i) {
    const process::LearnerIteration reported = every.iterate();
    HOIL_CHECK_MSG(!on_demand.iterate().regions, name + ": figures reported with diagnostics_every 0");
    const auto asked = on_demand.last_rollout_regions();
    HOIL_CHECK_MSG(reported.regions && asked, name + ": no H/O/N figures at iteration " + std::to_string(i));
    if (!reported.regions || !asked) continue;  // a failed check goes on: nothing to compare
    HOIL_CHECK_MSG(asked->accuracy == reported.regions->accuracy && asked->ratio == reported.regions->ratio,
                   name + ": the figures asked after iteration " + std::to_string(i) + " differ from those it reported");
  }
  if constexpr (std::is_same_v<Algorithm, algo::IWRE>) {
    HOIL_CHECK_MSG(on_demand.queries() >= 1000, "IWRE made " + std::to_string(on_demand.queries()) +
                                                    " queries: its buffer did not fill twice");
  }
  const auto pe = every.agent().policy().parameters(), po = on_demand.agent().policy().parameters();
  HOIL_CHECK_MSG(std::equal(pe.begin(), pe.end(), po.begin(), po.end()), name + ": asking for the figures changed pi_2");
}

// D2's pretraining (LearnerSettings::d2_pretraining_epochs) on a case whose answer is known:
// pi_1's initial data are half expert-like episodes and half walking away, which D1 tells apart
// on O_E. With the initial data weighted by D1 against themselves unweighted, IW's and IWRE's D2
// learns to score the expert-like half's O_L instances above the other half's; GAIL's, with no
// weights, is drawn nearer 1/2 than its random start and does not tell the halves apart;
// without pretraining D2 tells them apart only as its random start happens to.
template <typename Algorithm>
void d2_pretraining_learns_the_weights() {
  const std::string name(Algorithm::name);
  const auto toy = test::two_view_reach_data(5);
  const Matrix<float>& initial = toy.data.initial_learner;
  const auto d2_after = [&](std::size_t epochs, std::vector<float>& d2) {
    process::LearnerSettings s = toy_settings();
    s.d2_pretraining_epochs = epochs;
    ToyLearner<Algorithm> learner(std::vector<Env>(1), toy.data, s, 3, 1000);
    std::vector<float> g2;
    learner.learner_side(initial, d2, g2);
  };
  // two_view_reach_data's initial episodes are 30 steps each, every other one walking away.
  const auto expert_like = [](Eigen::Index column) { return (column / 30) % 2 == 0; };
  const auto gap = [&](const std::vector<float>& d2) {
    double good = 0, bad = 0;
    for (Eigen::Index c = 0; c < initial.cols(); ++c) (expert_like(c) ? good : bad) += d2[std::size_t(c)];
    return 2 * (good - bad) / double(initial.cols());
  };
  std::vector<float> untrained, pretrained;
  d2_after(0, untrained);
  d2_after(20, pretrained);
  const auto from_half = [](const std::vector<float>& d2) {
    double mean = 0;
    for (const float d : d2) mean += std::abs(double(d) - 0.5) / double(d2.size());
    return mean;
  };
  double farthest_from_half = 0;
  for (const float d : pretrained) farthest_from_half = std::max(farthest_from_half, std::abs(double(d) - 0.5));
  std::printf("%s: D2 expert-like minus walking-away half, %.3f untrained, %.3f after 20 epochs (farthest from 1/2: %.3f; "
              "mean distance from 1/2 %.3f untrained, %.3f after)\n",
              name.c_str(), gap(untrained), gap(pretrained), farthest_from_half, from_half(untrained), from_half(pretrained));
  if constexpr (std::is_same_v<Algorithm, algo::GAIL>) {
    HOIL_CHECK_MSG(farthest_from_half < 0.1, name + ": unweighted pretraining took D2 to " +
                                                 std::to_string(0.5 + farthest_from_half) + " on the initial data");
    HOIL_CHECK_MSG(std::abs(gap(pretrained)) < 0.1, name + ": unweighted pretraining scores the expert-like half " +
                                                        std::to_string(gap(pretrained)) + " above the other");
    // That it ran at all: D2 ends nearer 1/2 than its random start.
    HOIL_CHECK_MSG(from_half(pretrained) < 0.75 * from_half(untrained),
                   name + ": after unweighted pretraining D2 is " + std::to_string(from_half(pretrained)) +
                       " from 1/2 on average, against " + std::to_string(from_half(untrained)) + " untrained");
  } else {
    HOIL_CHECK_MSG(gap(pretrained) > 0.3 && gap(pretrained) > gap(untrained) + 0.25,
                   name + ": after pretraining D2 scores the expert-like half " + std::to_string(gap(pretrained)) +
                       " above the other (untrained: " + std::to_string(gap(untrained)) + ")");
  }
}

void refuses_bad_data() {
  auto toy = test::two_view_reach_data(7, 2);
  process::HoilData wrong = toy.data;
  wrong.demonstrations.conservativeResize(4, Eigen::NoChange);
  HOIL_CHECK_THROWS(invalid_argument,
                    (ToyLearner<algo::IWRE>(std::vector<Env>(1), wrong, toy_settings(), 1, 1000)),
                    "demonstrations (O_E) have 4 rows");
  process::HoilData nan = toy.data;
  nan.initial_learner(0, 3) = std::nanf("");
  HOIL_CHECK_THROWS(invalid_argument,
                    (ToyLearner<algo::GAIL>(std::vector<Env>(1), nan, toy_settings(), 1, 1000)),
                    "initial data (O_L) hold a non-finite value");
  process::HoilData misaligned = toy.data;
  misaligned.initial_learner(2, 0) += 1;
  HOIL_CHECK_THROWS(invalid_argument,
                    (ToyLearner<algo::GAIL>(std::vector<Env>(1), misaligned, toy_settings(), 1, 1000)),
                    "not the same samples");
  process::LearnerSettings unbounded = toy_settings();
  unbounded.weight_bound = 0;
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::IWRE>(std::vector<Env>(1), toy.data, unbounded, 1, 1000)),
                    "weight_bound 0 must be positive and finite");
  // Regression: a minibatch of 0 divided by zero in D1's pretraining (SIGFPE), for IWRE and its
  // contenders; only TPIL refused it.
  process::LearnerSettings no_minibatch = toy_settings();
  no_minibatch.expert_pretraining.minibatch_size = 0;
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::IWRE>(std::vector<Env>(1), toy.data, no_minibatch, 1, 1000)),
                    "expert_pretraining minibatch_size and learning_rate must be positive");
  HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::TPIL>(std::vector<Env>(1), toy.data, no_minibatch, 1, 1000)),
                    "expert_pretraining minibatch_size must be positive (TPIL's encoder");
}

// The reach task whose O_E view is NaN in its first coordinate: what the channel answers for a
// queried sample reaches D1 and g1, so a NaN there must stop the run, not become a label.
struct NanExpertViewReach : test::TwoViewReach {
  [[nodiscard]] expert_space::value_type expert_view(const state_type& s) const { return {std::nanf(""), s[1]}; }
};

void refuses_non_finite_views() {
  const auto toy = test::two_view_reach_data(7, 2);
  Learner<algo::GAIL_Rand, NanExpertViewReach, test::ToyNetworks> learner(std::vector<NanExpertViewReach>(copies), toy.data,
                                                                          toy_settings(), 1, 4 * test::toy_iteration_steps);
  HOIL_CHECK_THROWS(numeric_error, (void)learner.iterate(), "non-finite expert view (O_E) for queried sample");
  // Acting on a NaN O_L observation (the deterministic policy, as evaluate acts) is refused too.
  ToyLearner<algo::IWRE> trained(std::vector<Env>(1), toy.data, toy_settings(), 1, 1000);
  HOIL_CHECK_THROWS(numeric_error, (void)trained.act({std::nanf(""), 0.f}), "Ppo::act: a non-finite observation (entry 0 is nan)");
}

// Regression: D1 and g1 learnt at the discriminator's rate, and expert_pretraining.learning_rate
// was read nowhere.
void expert_pretraining_takes_its_learning_rate() {
  const auto toy = test::two_view_reach_data(7, 2);
  const auto d1_and_g1 = [&](double expert_rate, double discriminator_rate) {
    process::LearnerSettings s = toy_settings();
    s.expert_pretraining.learning_rate = expert_rate;
    s.discriminator.learning_rate = discriminator_rate;
    ToyLearner<algo::IWRE> learner(std::vector<Env>(1), toy.data, s, 1, 1000);
    std::vector<float> d1, g1;
    learner.expert_side(toy.data.initial_expert, d1, g1);
    d1.insert(d1.end(), g1.begin(), g1.end());
    return d1;
  };
  const std::vector<float> base = d1_and_g1(3e-3, 3e-3);
  HOIL_CHECK_MSG(d1_and_g1(3e-2, 3e-3) != base, "D1 and g1 do not depend on expert_pretraining.learning_rate");
  HOIL_CHECK_MSG(d1_and_g1(3e-3, 3e-2) == base, "D1 and g1 depend on discriminator.learning_rate");
}

}  // namespace

int main() {
  return test::run("process_learner", [] {
    refuses_bad_data();
    refuses_non_finite_views();
    expert_pretraining_takes_its_learning_rate();
    regions_on_demand_match_every_iteration<algo::IWRE>();
    regions_on_demand_match_every_iteration<algo::GAIL>();
    same_seed_same_result();
    decay_changes_d2();
    fill_budget_spends_the_budget();
    d2_pretraining_learns_the_weights<algo::IWRE>();
    d2_pretraining_learns_the_weights<algo::IW>();
    d2_pretraining_learns_the_weights<algo::GAIL>();
    iwre_beats_gail();
  });
}
