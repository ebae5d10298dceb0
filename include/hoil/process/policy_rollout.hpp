// pi_2's rollouts for the learners that act themselves instead of through rl::Ppo's iteration
// (LBC: pi_2 learning from pi_1; GAMA: pi_1(psi(o_L))). The copies are CoexistingViews (paper
// section 3.2): each step records its O_E view onto the copy's tape, and after the rollout
// the views go to the coexistence channel's store, through which the learner queries them.
//
// Each step, `policy` picks every copy's action from its O_L observation; the copies then step
// in parallel and, at an episode's end, reset from their own episode streams, so a run is the
// same for any number of threads.
#pragma once

#include <string_view>
#include <string>
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <ranges>
#include <utility>
#include <vector>

#include "hoil/core/checkpoint.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/thread_pool.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/coexisting_view.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/query_budget.hpp"

namespace hoil::process {

// `observation` (one O_L observation) into column `column` of `observations`.
template <typename Observation, typename Scalar>
void copy_observation(const Observation& observation, Matrix<Scalar>& observations, Eigen::Index column) {
  require_size("HOIL learner: observation size", std::ranges::size(observation), std::size_t(observations.rows()));
  std::ranges::copy(observation, observations.col(column).data());
}

// Scalar: the element type of the observation matrices the policy reads.
template <typename Env, typename Scalar>
class PolicyRollout {
  static_assert(check_heterogeneous_environment<Env>());

public:
  using View = CoexistingView<Env>;
  using Observation = typename Env::learner_space::value_type;
  using Action = typename Env::action_space::value_type;
  static constexpr auto learner_rows = Eigen::Index(Env::learner_space::flat_size());

  // The copies step on `threads` threads; copy n's episodes are seeded from stream n of `episode_seed`.
  PolicyRollout(std::vector<Env> environments, QueryBudget budget, std::size_t threads, std::uint64_t episode_seed)
      : rollouts_(environments.size(), budget),
        views_(rollouts_.attach(std::move(environments))),
        pool_(std::make_unique<ThreadPool>(threads)),
        episode_returns_(views_.size(), 0.0),
        observations_now_(views_.size()),
        actions_now_(views_.size()),
        results_(views_.size()),
        step_observations_(learner_rows, Eigen::Index(views_.size())) {
    for (std::size_t n = 0; n < views_.size(); ++n) {
      copy_rngs_.push_back(Rng::derive(episode_seed, n));
      views_[n].reset(copy_rngs_[n].next());
    }
  }

  // One learner iteration: a rollout of `steps` steps on every copy, handed over to the channel,
  // then learn(report.ppo), which fills policy_loss and learning_rate. The rest of the report
  // (the rollout's rewards and episodes, the counts, the wall time, the queries) is filled here.
  //
  // policy(first, observations, each, actions) for each step: `observations` holds every copy's
  // O_L (column n: copy n), `each` the same as the environments gave them, and `first` is the
  // rollout column of copy 0's sample; it sets actions[n] for every copy n.
  template <typename Policy, typename Learn>
  LearnerIteration iterate(std::size_t steps, Policy&& policy, Learn&& learn) {
    const auto start = std::chrono::steady_clock::now();
    LearnerIteration report;
    rollouts_.start_rollout();
    collect(steps, policy, report.ppo);
    rollouts_.hand_over(std::size_t(observations_.cols()));
    const std::uint64_t queries_before = rollouts_.channel().queries();
    learn(report.ppo);
    env_steps_ += std::uint64_t(observations_.cols());
    wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.ppo.iteration = ++iterations_;
    report.ppo.env_steps = env_steps_;
    report.ppo.wall_seconds = wall_seconds_;
    report.queries = rollouts_.channel().queries();
    report.new_queries = report.queries - queries_before;
    return report;
  }

  // The last rollout's O_L: column t * copies + n is copy n's at step t (the channel's sample order).
  [[nodiscard]] const Matrix<Scalar>& observations() const noexcept { return observations_; }
  // The copies' O_E tapes and the channel their views went to.
  [[nodiscard]] CoexistingRollouts<Env>& rollouts() noexcept { return rollouts_; }
  [[nodiscard]] const typename CoexistingRollouts<Env>::Channel& channel() const noexcept {
    return rollouts_.channel();
  }
  [[nodiscard]] std::size_t copies() const noexcept { return views_.size(); }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return env_steps_; }
  // Iterations finished so far.
  [[nodiscard]] std::uint64_t iterations() const noexcept { return iterations_; }

  // For checkpoints, between iterations: each copy's environment, episode stream and return so
  // far, the counters and the channel's counts.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    for (std::size_t n = 0; n < views_.size(); ++n) views_[n].save_state(writer, p + "env/" + std::to_string(n) + "/");
    save_rngs(writer, p + "copy_rng/", copy_rngs_);
    writer.add<double>(p + "episode_returns", episode_returns_);
    writer.add<std::uint64_t>(p + "counters", std::vector<std::uint64_t>{env_steps_, iterations_});
    writer.add_scalar<double>(p + "wall_seconds", wall_seconds_);
    rollouts_.channel().save_state(writer, p + "channel/");
  }
  // Checks every field load_state reads, changing nothing (for a learner that loads more parts).
  void check_state(const ArchiveReader& reader, std::string_view prefix) const {
    const std::string p(prefix);
    for (std::size_t n = 0; n < views_.size(); ++n) {
      View staged = views_[n];  // a copy records onto no tape: load_state loads the copies in place
      staged.load_state(reader, p + "env/" + std::to_string(n) + "/");
    }
    (void)read_rngs(reader, p + "copy_rng/", views_.size());
    (void)reader.finite_values<double>(p + "episode_returns", views_.size());
    (void)reader.values<std::uint64_t>(p + "counters", 2);
    (void)reader.finite_values<double>(p + "wall_seconds", 1);
    typename CoexistingRollouts<Env>::Channel channel(rollouts_.channel().budget());
    channel.load_state(reader, p + "channel/");
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    check_state(reader, prefix);
    const std::string p(prefix);
    const std::size_t copies = views_.size();
    auto copy_rngs = read_rngs(reader, p + "copy_rng/", copies);
    auto episode_returns = reader.finite_values<double>(p + "episode_returns", copies);
    const auto counters = reader.values<std::uint64_t>(p + "counters", 2);
    const double wall_seconds = reader.finite_values<double>(p + "wall_seconds", 1).front();
    for (std::size_t n = 0; n < copies; ++n) views_[n].load_state(reader, p + "env/" + std::to_string(n) + "/");
    copy_rngs_ = std::move(copy_rngs);
    episode_returns_ = std::move(episode_returns);
    env_steps_ = counters[0];
    iterations_ = counters[1];
    wall_seconds_ = wall_seconds;
    rollouts_.channel().load_state(reader, p + "channel/");
  }

private:
  template <typename Policy>
  void collect(std::size_t steps, Policy& policy, rl::PpoIteration& report) {
    const std::size_t copies = views_.size();
    observations_.resize(learner_rows, Eigen::Index(steps * copies));
    double reward_sum = 0, finished_return_sum = 0;
    for (std::size_t t = 0; t < steps; ++t) {
      const auto first = Eigen::Index(t * copies);
      for (std::size_t n = 0; n < copies; ++n) {
        observations_now_[n] = views_[n].observation();
        copy_observation(observations_now_[n], step_observations_, Eigen::Index(n));
      }
      observations_.middleCols(first, Eigen::Index(copies)) = step_observations_;
      policy(first, std::as_const(step_observations_), std::as_const(observations_now_), actions_now_);
      // Each copy steps (recording its O_E view onto its own tape) and, at an episode's end,
      // resets from its own stream.
      pool_->for_each_index(copies, [&](std::size_t n) {
        results_[n] = views_[n].step(actions_now_[n]);
        if (results_[n].terminated || results_[n].truncated) views_[n].reset(copy_rngs_[n].next());
      });
      for (std::size_t n = 0; n < copies; ++n) {
        const StepResult& r = results_[n];
        reward_sum += r.reward;
        episode_returns_[n] += r.reward;
        if (r.terminated || r.truncated) {
          finished_return_sum += episode_returns_[n];
          ++report.episodes_finished;
          episode_returns_[n] = 0;
        }
      }
    }
    report.mean_reward = reward_sum / double(steps * copies);
    if (report.episodes_finished > 0) report.episode_return_mean = finished_return_sum / double(report.episodes_finished);
  }

  CoexistingRollouts<Env> rollouts_;
  std::vector<View> views_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Rng> copy_rngs_;
  std::vector<double> episode_returns_;
  std::vector<Observation> observations_now_;
  std::vector<Action> actions_now_;
  std::vector<StepResult> results_;
  Matrix<Scalar> step_observations_, observations_;
  std::uint64_t env_steps_ = 0;
  std::uint64_t iterations_ = 0;
  double wall_seconds_ = 0;
};

}  // namespace hoil::process
