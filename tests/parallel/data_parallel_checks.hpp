// The checks of data-parallel training, each run on every rank of a group (threads in one
// process, tests/parallel/threads_test.cpp, or MPI processes, tests/parallel/mpi_test.cpp):
// the communicator's collectives; a classifier's averaged gradient against one process's
// gradient on the union of the ranks' batches; PPO keeping one model on every rank and still
// learning; the HOIL learner's global query budget and its D2 the same on every rank.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/algo/gail.hpp"
#include "hoil/algo/iwre.hpp"
#include "hoil/algo/tpil.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/process/adversarial_imitation.hpp"
#include "hoil/process/classifier.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/rl/ppo.hpp"
#include "process/toy_learner.hpp"
#include "process/two_view_reach.hpp"
#include "rl/toy_environments.hpp"

namespace hoil::test {

inline std::string on_rank(const parallel::Communicator& group, const std::string& what) {
  return "rank " + std::to_string(group.rank()) + " of " + std::to_string(group.size()) + ": " + what;
}

// True when `values` are bitwise the same on every rank. Collective.
template <typename T>
bool same_on_every_rank(const parallel::Communicator& group, std::span<const T> values) {
  const std::vector<T> all = group.gather(values);
  for (std::size_t r = 0; r < std::size_t(group.size()); ++r) {
    if (!std::equal(values.begin(), values.end(), all.begin() + std::ptrdiff_t(r * values.size()))) return false;
  }
  return true;
}

inline void check_collectives(const parallel::Communicator& group) {
  const auto n = std::size_t(group.size());
  const double mine[2] = {double(group.rank()), 10.0 * group.rank() + 1};
  const std::vector<double> all = group.gather(std::span<const double>(mine));
  for (std::size_t r = 0; r < n; ++r) {
    HOIL_CHECK_MSG(all[2 * r] == double(r) && all[2 * r + 1] == 10.0 * double(r) + 1,
                   on_rank(group, "gather does not hold the ranks' values in rank order"));
  }
  double sums[2] = {1.0 + group.rank(), -0.5};
  group.sum(std::span<double>(sums));
  HOIL_CHECK_MSG(sums[0] == double(n * (n + 1) / 2) && sums[1] == -0.5 * double(n), on_rank(group, "sum is wrong"));
  float means[1] = {float(2 * group.rank())};
  group.average(std::span<float>(means));
  HOIL_CHECK_MSG(means[0] == float(n - 1), on_rank(group, "average is " + std::to_string(means[0])));
  double maxima[2] = {double(group.rank()), -double(group.rank())};
  group.max(std::span<double>(maxima));
  HOIL_CHECK_MSG(maxima[0] == double(n - 1) && maxima[1] == 0.0, on_rank(group, "max is wrong"));
  if (n > 1) {
    // Every rank sees the disagreement, so every rank throws: no rank is left waiting.
    HOIL_CHECK_THROWS(invalid_argument, group.require_same(std::uint64_t(group.rank()), "the seed"),
                      "data-parallel ranks must agree on it");
  }
  group.require_same(7, "a shared count");
}

// D = 3 inputs, batches of m per rank; the loss is the mean binary cross-entropy over the batch,
// dL/dz_i = (sigmoid(z_i) - y_i) / batch size.
using TestClassifier = process::Classifier<nn::Mlp<float, nn::Tanh, 3, 16, 1>>;

inline void rank_batch(int rank, std::size_t m, Matrix<float>& x, std::vector<float>& y) {
  Rng rng(100 + std::uint64_t(rank));
  x.resize(3, Eigen::Index(m));
  y.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    for (Eigen::Index d = 0; d < 3; ++d) x(d, Eigen::Index(i)) = float(rng.normal());
    y[i] = float(rng.below(2));
  }
}

inline std::vector<float> bce_gradient(const Matrix<float>& z, const std::vector<float>& y) {
  std::vector<float> g(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) g[i] = (1 / (1 + std::exp(-z(0, Eigen::Index(i)))) - y[i]) / float(y.size());
  return g;
}

inline void check_gradient_average(const parallel::Communicator& group) {
  constexpr std::size_t m = 32;
  Matrix<float> reference, x, union_x(3, Eigen::Index(m) * group.size());
  std::vector<float> y, union_y;
  rank_batch(0, 64, reference, y);  // the input statistics, the same on every rank
  for (int r = 0; r < group.size(); ++r) {
    rank_batch(r, m, x, y);
    union_x.middleCols(Eigen::Index(r) * Eigen::Index(m), Eigen::Index(m)) = x;
    union_y.insert(union_y.end(), y.begin(), y.end());
  }
  TestClassifier shared(5, 1e-3, reference), alone(5, 1e-3, reference);
  shared.share_updates(group);
  rank_batch(group.rank(), m, x, y);
  shared.learn(bce_gradient(shared.forward(x), y));
  alone.learn(bce_gradient(alone.forward(union_x), union_y));
  const auto g = shared.network().gradients(), expected = alone.network().gradients();
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i) worst = std::max(worst, double(std::abs(g[i] - expected[i])) / (1e-6 + std::abs(expected[i])));
  HOIL_CHECK_MSG(worst < 1e-4, on_rank(group, "the averaged gradient differs from the union batch's by a relative " +
                                                  std::to_string(worst)));
  HOIL_CHECK_MSG(same_on_every_rank(group, std::span<const float>(shared.network().parameters())),
                 on_rank(group, "the classifier's parameters differ across ranks after one shared step"));
}

using ReachAgent = rl::Ppo<ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>,
                           rl::GaussianHead<float, 1>>;

inline rl::PpoSettings reach_settings(const parallel::Communicator& group) {
  return {.rollout_steps = 128, .minibatch_size = 64, .epochs = 4, .gamma = 0.95, .learning_rate = 3e-3,
          .normalize_rewards = true, .communicator = group};
}

// Reach a goal (tests/rl/toy_environments.hpp): random about -20, walking straight about -3.
inline void check_ppo(const parallel::Communicator& group) {
  constexpr int iterations = 30;
  constexpr std::size_t copies = 2;
  ReachAgent agent(std::vector<ReachGoal>(copies), reach_settings(group), 1, iterations * 128 * copies * std::uint64_t(group.size()));
  double first_reward = 0;
  for (int i = 0; i < iterations; ++i) {
    const rl::PpoIteration it = agent.iterate();
    if (i == 0) first_reward = it.mean_reward;
    HOIL_CHECK_MSG(it.env_steps == std::uint64_t(i + 1) * 128 * copies * std::uint64_t(group.size()),
                   on_rank(group, "the report's env_steps are not every rank's"));
    // The learning rate decays linearly to zero over the run's steps, whatever the number of ranks.
    const double expected_rate = 3e-3 * (1 - double(i + 1) / iterations);
    HOIL_CHECK_MSG(std::abs(it.learning_rate - expected_rate) < 1e-9,
                   on_rank(group, "after iteration " + std::to_string(i + 1) + " of " + std::to_string(iterations) +
                                      " PPO's learning rate is " + std::to_string(it.learning_rate) + ", not " +
                                      std::to_string(expected_rate)));
  }
  // Both collectives run on every rank whatever the first finds (no short-circuit).
  const bool same_policy = same_on_every_rank(group, std::span<const float>(agent.policy().parameters()));
  const bool same_value = same_on_every_rank(group, std::span<const float>(agent.value().parameters()));
  HOIL_CHECK_MSG(same_policy && same_value, on_rank(group, "PPO's networks differ across ranks"));
  HOIL_CHECK_MSG(agent.normalizer().count() == double(agent.env_steps()),
                 on_rank(group, "the observation statistics count " + std::to_string(agent.normalizer().count()) +
                                    " samples, not every rank's " + std::to_string(agent.env_steps())));
  const double means[2] = {agent.normalizer().mean(0), agent.normalizer().mean(1)};
  HOIL_CHECK_MSG(same_on_every_rank(group, std::span<const double>(means)), on_rank(group, "the statistics differ across ranks"));
  if (group.size() > 1) {
    HOIL_CHECK_MSG(!same_on_every_rank(group, std::span<const double>(&first_reward, 1)),
                   on_rank(group, "every rank collected the same first rollout (the ranks share a random stream)"));
  }
  const std::vector<double> returns = agent.evaluate(ReachGoal{}, 20, 7);
  const double trained = mean(returns);
  if (group.rank() == 0) std::printf("PPO on %d rank(s): ReachGoal return %.2f after %llu steps\n", group.size(), trained,
                                     static_cast<unsigned long long>(agent.env_steps()));
  HOIL_CHECK_MSG(trained > -8, on_rank(group, "data-parallel PPO reached only " + std::to_string(trained) +
                                                  " on ReachGoal (random: about -20)"));
}

// A group of one rank behaves exactly as no group.
inline void check_alone_is_default(const parallel::Communicator& one) {
  ReachAgent a(std::vector<ReachGoal>(2), reach_settings(one), 3, 4 * 256), b(std::vector<ReachGoal>(2), reach_settings({}), 3, 4 * 256);
  for (int i = 0; i < 4; ++i) a.iterate(), b.iterate();
  const auto pa = a.policy().parameters(), pb = b.policy().parameters();
  HOIL_CHECK_MSG(std::equal(pa.begin(), pa.end(), pb.begin()), "a group of one rank trains differently from no group");
}

// The channel shares a global budget out evenly among the ranks asking: a rank gets more than
// another by two or more only when the other got all it asked for. Rank 1 asks for 3, the others 8.
inline void check_fair_grants(const parallel::Communicator& group) {
  process::CoexistenceChannel<Box<2>> channel(process::QueryBudget::absolute(10));
  channel.share_budget(group);
  const std::uint64_t asked = group.rank() == 1 ? 3 : 8;
  const std::uint64_t own = channel.grant(asked);
  const std::vector<std::uint64_t> grants = group.gather(std::span<const std::uint64_t>(&own, 1));
  const std::vector<std::uint64_t> asks = group.gather(std::span<const std::uint64_t>(&asked, 1));
  std::uint64_t total = 0, wanted = 0;
  for (std::size_t r = 0; r < grants.size(); ++r) {
    total += grants[r], wanted += asks[r];
    HOIL_CHECK_MSG(grants[r] <= asks[r], on_rank(group, "a rank was granted more than it asked for"));
    for (std::size_t q = 0; q < grants.size(); ++q) {
      HOIL_CHECK_MSG(grants[r] <= grants[q] + 1 || grants[q] == asks[q],
                     on_rank(group, "rank " + std::to_string(r) + " got " + std::to_string(grants[r]) + " queries, rank " +
                                        std::to_string(q) + " only " + std::to_string(grants[q]) + " of its " +
                                        std::to_string(asks[q])));
    }
  }
  HOIL_CHECK_MSG(total == std::min<std::uint64_t>(10, wanted), on_rank(group, "the grants add up to " + std::to_string(total)));
  HOIL_CHECK_MSG(channel.queries() + own == total, on_rank(group, "the channel does not count the other ranks' grants"));
}

// When the ranks ask for more than the shared budget holds, each queries its best share: rank r
// has 8 samples that pass IWRE's rule, the highest D2 * g2 the last four, and a budget of 10
// shared by every rank. Regression: each rank queried the first of its 8 in batch order.
inline void check_granted_queries_keep_preference(const parallel::Communicator& group) {
  process::CoexistenceChannel<Box<2>> channel(process::QueryBudget::absolute(10));
  channel.share_budget(group);
  const std::vector<float> d2{0.51F, 0.52F, 0.53F, 0.54F, 0.97F, 0.98F, 0.99F, 0.995F}, g2(8, 0.9F);
  Rng rng(1);
  std::vector<std::size_t> chosen;
  process::select_granted(process::RejectionQuery{}, {.discriminator = d2, .coverage = g2}, d2.size(), channel, rng, chosen);
  const std::size_t share = 10 / std::size_t(group.size()) + (std::size_t(group.rank()) < 10 % std::size_t(group.size()) ? 1 : 0);
  HOIL_CHECK_MSG(chosen.size() == std::min<std::size_t>(8, share),
                 on_rank(group, "queries " + std::to_string(chosen.size()) + " of a share of " + std::to_string(share)));
  // A rank granted all it selected (one rank alone) queries them in batch order, as ever.
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const std::size_t expected = share >= 8 ? k : 7 - k;
    HOIL_CHECK_MSG(chosen[k] == expected, on_rank(group, "query " + std::to_string(k) + " is sample " +
                                                             std::to_string(chosen[k]) + ", not " + std::to_string(expected)));
  }
  // Random queries within a grant are the first of the same draws.
  process::CoexistenceChannel<Box<2>> random_channel(process::QueryBudget::absolute(4));
  random_channel.share_budget(group);
  const std::vector<float> any(16, 0.5F);
  Rng draws(3 + std::uint64_t(group.rank())), same(3 + std::uint64_t(group.rank()));
  std::vector<std::size_t> random_chosen, expected;
  process::select_granted(process::RandomQuery{.probability = 0.5}, {.discriminator = any, .coverage = {}}, any.size(),
                          random_channel, draws, random_chosen);
  process::RandomQuery{.probability = 0.5}.select({.discriminator = any, .coverage = {}}, random_chosen.size(), same, expected);
  HOIL_CHECK_MSG(!random_chosen.empty() && random_chosen == expected,
                 on_rank(group, "random queries within a grant are not the first of its draws"));
}

// GAIL on one view (the trainer of pi_1, and hoil-gail) over several ranks: from a walking-to-goal
// expert's instances, D and the policy stay the same on every rank, and the policy learns.
using ReachGail = process::AdversarialImitation<ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>,
                                                nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, rl::GaussianHead<float, 1>,
                                                nn::Mlp<float, nn::Tanh, 3, 32, 32, 1>>;

inline void check_gail(const parallel::Communicator& group) {
  std::vector<float> columns;
  ReachGoal env;
  Rng rng(1);
  for (int e = 0; e < 20; ++e) {
    env.reset(rng.next());
    for (;;) {
      const auto o = env.observation();
      const float a = std::clamp((o[1] - o[0]) / 0.2f, -1.0f, 1.0f);
      columns.insert(columns.end(), {o[0], o[1], a});
      if (env.step({a}).truncated) break;
    }
  }
  const Matrix<float> positives = Eigen::Map<Matrix<float>>(columns.data(), 3, Eigen::Index(columns.size() / 3));
  rl::PpoSettings ppo = reach_settings(group);
  ppo.normalize_rewards = false;
  constexpr int iterations = 60;  // as tests/process/gail_test.cpp, on each rank
  ReachGail gail(std::vector<ReachGoal>(4), positives, ppo, {.learning_rate = 3e-3, .minibatch_size = 32, .discriminator_every = 1},
                 3, iterations * 512 * std::uint64_t(group.size()));
  for (int i = 0; i < iterations; ++i) gail.iterate();
  const bool same_d = same_on_every_rank(group, std::span<const float>(gail.discriminator().parameters()));
  const bool same_policy = same_on_every_rank(group, std::span<const float>(gail.agent().policy().parameters()));
  HOIL_CHECK_MSG(same_d && same_policy, on_rank(group, "GAIL's discriminator or policy differs across ranks"));
  const double trained = mean(gail.agent().evaluate(ReachGoal{}, 20, 7));
  if (group.rank() == 0) std::printf("GAIL on %d rank(s): ReachGoal return %.2f\n", group.size(), trained);
  HOIL_CHECK_MSG(trained > -23.0 / 3, on_rank(group, "data-parallel GAIL reached only " + std::to_string(trained) +
                                                         " on ReachGoal (random: about -23)"));
}

// IWRE's queries over several ranks stay within one global budget; pi_2 and D2 stay the same on
// every rank (D2 through averaged gradients and through the union of the query buffers).
inline void check_global_budget(const parallel::Communicator& group) {
  const auto toy = two_view_reach_data(5);
  process::LearnerSettings s = toy_settings();
  s.ppo.communicator = group;
  s.budget = process::QueryBudget::absolute(700);
  s.query_buffer = 200;  // filled by the ranks together within a few iterations
  constexpr int iterations = 8;
  ToyLearner<algo::IWRE> learner(std::vector<TwoViewReach>(toy_copies), toy.data, s, 2,
                                 iterations * toy_iteration_steps * std::uint64_t(group.size()));
  for (int i = 0; i < iterations; ++i) learner.iterate();
  const auto& channel = learner.channel();
  std::uint64_t here = channel.queries_made_here();
  const std::uint64_t counted = channel.queries();
  group.sum(std::span<std::uint64_t>(&here, 1));
  if (group.rank() == 0) {
    std::printf("IWRE on %d rank(s): %llu queries of a budget of 700, %llu samples\n", group.size(),
                static_cast<unsigned long long>(counted), static_cast<unsigned long long>(channel.learner_samples()));
  }
  HOIL_CHECK_MSG(counted <= 700, on_rank(group, "the ranks made " + std::to_string(counted) + " queries, past the budget of 700"));
  HOIL_CHECK_MSG(here == counted, on_rank(group, "the channel counts " + std::to_string(counted) + " queries, the ranks made " +
                                                     std::to_string(here)));
  HOIL_CHECK_MSG(counted > 200, on_rank(group, "only " + std::to_string(counted) + " queries: the buffer never filled"));
  HOIL_CHECK_MSG(same_on_every_rank(group, std::span<const std::uint64_t>(&counted, 1)),
                 on_rank(group, "the ranks count different numbers of queries"));
  HOIL_CHECK_MSG(channel.learner_samples() == learner.env_steps(), on_rank(group, "the budget does not count every rank's samples"));
  HOIL_CHECK_MSG(same_on_every_rank(group, std::span<const float>(learner.agent().policy().parameters())),
                 on_rank(group, "pi_2 differs across ranks"));
  Matrix<float> probe = toy.data.initial_learner.leftCols(50);
  std::vector<float> d2, g2;
  learner.learner_side(probe, d2, g2);
  const bool same_d2 = same_on_every_rank(group, std::span<const float>(d2));
  const bool same_g2 = same_on_every_rank(group, std::span<const float>(g2));
  HOIL_CHECK_MSG(same_d2 && same_g2, on_rank(group, "D2 or g2 differs across ranks"));

  // A ratio budget grows with every rank's samples.
  s.budget = process::QueryBudget::ratio(0.05);
  ToyLearner<algo::IWRE> ratio(std::vector<TwoViewReach>(toy_copies), toy.data, s, 2, 3 * toy_iteration_steps * std::uint64_t(group.size()));
  for (int i = 0; i < 3; ++i) ratio.iterate();
  HOIL_CHECK_MSG(ratio.queries() <= std::uint64_t(0.05 * double(ratio.env_steps())),
                 on_rank(group, "a ratio budget was passed: " + std::to_string(ratio.queries()) + " queries after " +
                                    std::to_string(ratio.env_steps()) + " samples"));

  if (group.size() > 1) {
    HOIL_CHECK_THROWS(invalid_argument, (ToyLearner<algo::TPIL>(std::vector<TwoViewReach>(1), toy.data, s, 2, 1000)),
                      "is not supported for this algorithm");
  }
}

inline void run_data_parallel_checks(const parallel::Communicator& group) {
  check_collectives(group);
  check_gradient_average(group);
  check_fair_grants(group);
  check_granted_queries_keep_preference(group);
  check_ppo(group);
  check_gail(group);
  check_global_budget(group);
}

}  // namespace hoil::test
