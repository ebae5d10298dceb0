// pi_2 as the learners hold it (paper section 3.2: pi_2 acts on O_L only): an rl::Ppo agent
// with the networks' policy, value network and action head, on LearnerView copies (BC, LBC,
// PPO_TrueReward) or, when PPO trains it through the coexistence channel (TPIL, the adversarial
// family), on CoexistingView copies. One such training iteration is ppo_iteration().
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

#include "hoil/core/random.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/rl/ppo.hpp"

namespace hoil::process {

template <typename View, typename Networks>
using PpoAgent = rl::Ppo<View, typename Networks::policy, typename Networks::value, typename Networks::head>;

// The copies' O_L views, for an agent that never records O_E.
template <typename Env>
[[nodiscard]] std::vector<LearnerView<Env>> learner_views(std::vector<Env> environments) {
  return std::vector<LearnerView<Env>>(std::make_move_iterator(environments.begin()),
                                       std::make_move_iterator(environments.end()));
}

// pi_2's deterministic action for one O_L observation: the learners' act().
template <typename Agent, typename Observation>
auto deterministic_action(Agent& agent, const Observation& observation) {
  Rng unused(0);  // the deterministic policy draws nothing
  return agent.act(observation, true, unused);
}

// One iteration of pi_2 on the copies attached to `rollouts`: PPO collects a rollout and updates
// on the rewards reward(rollout) writes (rl::Ppo::iterate); the rollout's O_E views go to the
// channel; then learn(report) makes the learner's queries and updates. The report's query
// counts include learn()'s.
template <typename Env, typename Agent, typename Reward, typename Learn>
LearnerIteration ppo_iteration(CoexistingRollouts<Env>& rollouts, Agent& agent, Reward&& reward, Learn&& learn) {
  rollouts.start_rollout();
  LearnerIteration report;
  std::size_t samples = 0;
  report.ppo = agent.iterate([&](auto& rollout) {
    samples = std::size_t(rollout.observations.cols());
    reward(rollout);
  });
  rollouts.hand_over(samples);
  const std::uint64_t queries_before = rollouts.channel().queries();
  learn(report);
  report.queries = rollouts.channel().queries();
  report.new_queries = report.queries - queries_before;
  return report;
}

}  // namespace hoil::process
