// The LBC baseline (Learning by Cheating, Chen et al. 2019; paper section 5.1 and appendix): the
// auxiliary policy pi_1, which acts on O_E, is a teacher, and pi_2, which acts on O_L, learns
// from it in the style of DAgger (Ross et al. 2011). The paper lets LBC see O_E throughout
// training, so its queries have no budget; they are still made, and counted, through the
// coexistence channel like every other method's.
//
// Construction: pi_2 is pretrained by behaviour cloning on the initial data's O_L view, as in
// every method (settings.policy_pretraining). Each iteration: pi_2 rolls out its own stochastic
// policy for settings.ppo.rollout_steps steps on each copy (O_L only, through CoexistingView,
// whose O_E views go to the channel's store); every sample's O_E view is queried and pi_1 labels
// it with its action; the (O_L, pi_1's action) pairs fill the buffer of settings.query_buffer
// samples (appendix: 5000), and each time it is full pi_2 trains on it by settings.lbc
// (appendix: 100 epochs, batch 256, mean squared error for MuJoCo; cross-entropy for a
// categorical head), then the buffer starts afresh.
//
// Only the latest buffer is trained on, not DAgger's aggregate of every buffer so far: the
// appendix describes the updates as made on the buffer each time it is full, and an aggregate
// over a run of 1M steps would grow to 200 buffers, making the updates' total cost quadratic in
// the run's length (about 10^10 sample passes, hours) and its memory unbounded. With the latest
// buffer, memory stays at one buffer and one rollout, and each update costs
// epochs x buffer = 5 * 10^5 sample passes. The buffer holds pi_2's recent states, which is
// where DAgger's labels matter.
//
// The reports' regions stay empty (LBC has no discriminators); ppo.policy_loss is the last
// epoch's loss of an update made in the iteration (NaN when the buffer did not fill), and
// ppo.mean_reward the environment's mean reward over the rollout, which LBC does not train on.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <ranges>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/core/thread_pool.hpp"
#include "hoil/process/behaviour_cloning.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/initial_data_cloning.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/query_budget.hpp"
#include "hoil/rl/ppo.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class LbcLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using View = LearnerView<Env>;
  using Observation = typename Env::learner_space::value_type;
  using Action = typename Env::action_space::value_type;
  using Teacher = decltype(HoilData::auxiliary_policy);

public:
  using Agent = rl::Ppo<View, typename Networks::policy, typename Networks::value, typename Networks::head>;
  using T = typename Agent::T;
  using Input = typename Agent::Input;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Networks::head::action_rows;
  static_assert(std::is_same_v<T, float>, "hoil::process::LbcLearner: networks in float");

  // `environments`: pi_2's copies, stepped by this learner (their number and
  // `settings.ppo.threads` set the parallelism); the agent, which only holds pi_2, gets copies
  // of them it never steps. `total_env_steps` sizes finished().
  LbcLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
             std::uint64_t total_env_steps)
      : settings_(checked(settings)),
        teacher_(teacher_of(data)),
        rollouts_(environments.size(), QueryBudget::absolute(std::numeric_limits<std::uint64_t>::max())),
        agent_(std::vector<View>(environments.begin(), environments.end()), settings_.ppo, seed, total_env_steps),
        views_(rollouts_.attach(std::move(environments))),
        pool_(std::make_unique<ThreadPool>(settings_.ppo.threads)),
        rng_(Rng::derive(seed, 30)),
        teaching_(settings_.lbc, Rng::derive(seed, 31).next()),
        total_env_steps_(total_env_steps),
        buffer_observations_(Eigen::Index(learner_size), Eigen::Index(settings_.query_buffer)),
        buffer_actions_(Eigen::Index(action_rows), Eigen::Index(settings_.query_buffer)),
        episode_returns_(views_.size(), 0.0),
        observations_now_(views_.size()),
        actions_now_(views_.size()),
        results_(views_.size()) {
    if (settings_.policy_pretraining.epochs != 0) {
      InitialDataCloning<Agent> cloning(agent_, data.initial_learner, settings_.policy_pretraining,
                                        Rng::derive(seed, 26).next());
      cloning.train(agent_, settings_.policy_pretraining.epochs);
    }
    // Copy n's episodes are seeded from stream n of the learner's episode seed.
    const std::uint64_t episodes = Rng::derive(seed, 32).next();
    for (std::size_t n = 0; n < views_.size(); ++n) {
      copy_rngs_.push_back(Rng::derive(episodes, n));
      views_[n].reset(copy_rngs_[n].next());
    }
  }

  LearnerIteration iterate() {
    const auto start = std::chrono::steady_clock::now();
    LearnerIteration report;
    rollouts_.start_rollout();
    collect(report.ppo);
    rollouts_.hand_over(std::size_t(observations_.cols()));
    const std::uint64_t queries_before = rollouts_.channel().queries();
    teacher_labels();
    report.ppo.policy_loss = learn();
    env_steps_ += std::uint64_t(observations_.cols());
    wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.ppo.iteration = ++iterations_;
    report.ppo.env_steps = env_steps_;
    report.ppo.wall_seconds = wall_seconds_;
    report.ppo.learning_rate = settings_.lbc.learning_rate;
    report.queries = rollouts_.channel().queries();
    report.new_queries = report.queries - queries_before;
    return report;
  }

  [[nodiscard]] bool finished() const noexcept { return env_steps_ >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return env_steps_; }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollouts_.channel().queries(); }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

private:
  static LearnerSettings checked(const LearnerSettings& s) {
    if (s.query_buffer == 0 || s.lbc.epochs == 0) {
      throw invalid_argument("LBC learner: query_buffer and lbc.epochs must be positive (else pi_2 never learns from pi_1)");
    }
    return s;
  }

  // pi_1, once the data are known to fit the task.
  static Teacher teacher_of(const HoilData& data) {
    validate(data, expert_size, learner_size, action_rows);
    if (!data.auxiliary_policy) {
      throw invalid_argument("LBC learner: HoilData::auxiliary_policy is empty; LBC needs pi_1 on O_E as its teacher");
    }
    return data.auxiliary_policy;
  }

  // pi_2's stochastic policy for rollout_steps steps on every copy; observations_ column
  // t * copies + n is copy n's O_L at step t (the channel's sample order).
  void collect(rl::PpoIteration& report) {
    const std::size_t copies = views_.size(), steps = settings_.ppo.rollout_steps;
    observations_.resize(Eigen::Index(learner_size), Eigen::Index(steps * copies));
    Matrix<Input> step_observations(static_cast<Eigen::Index>(learner_size), static_cast<Eigen::Index>(copies));
    double reward_sum = 0, finished_return_sum = 0;
    for (std::size_t t = 0; t < steps; ++t) {
      for (std::size_t n = 0; n < copies; ++n) {
        observations_now_[n] = views_[n].observation();
        require_size("LBC learner: observation size", std::ranges::size(observations_now_[n]), learner_size);
        std::ranges::copy(observations_now_[n], step_observations.col(Eigen::Index(n)).data());
      }
      agent_.observe(step_observations);  // the normaliser follows pi_2's states, as in PPO's collection
      observations_.middleCols(Eigen::Index(t * copies), Eigen::Index(copies)) = step_observations;
      for (std::size_t n = 0; n < copies; ++n) actions_now_[n] = agent_.act(observations_now_[n], false, rng_);
      // Each copy steps (recording its O_E view onto its own tape) and, at an episode's end,
      // resets from its own stream: the same results for any number of threads.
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

  // Every sample's O_E view through the channel, and pi_1's action on it.
  void teacher_labels() {
    const std::vector<ExpertViewHandle>& handles = rollouts_.handles();
    answers_.clear();
    const std::size_t answered = rollouts_.channel().query(std::span<const ExpertViewHandle>(handles), answers_);
    require_size("LBC learner: O_E views answered by the channel", answered, handles.size());
    expert_observations_.resize(Eigen::Index(expert_size), Eigen::Index(answered));
    for (std::size_t i = 0; i < answered; ++i) std::ranges::copy(answers_[i], expert_observations_.col(Eigen::Index(i)).data());
    teacher_(expert_observations_, teacher_actions_);
    require_size("LBC learner: rows of pi_1's actions", std::size_t(teacher_actions_.rows()), action_rows);
    require_size("LBC learner: columns of pi_1's actions", std::size_t(teacher_actions_.cols()), answered);
    if (!teacher_actions_.allFinite()) throw error("LBC learner: the auxiliary policy pi_1 gave a non-finite action");
  }

  // The labelled samples into the buffer; each time it is full pi_2 trains on it. The last
  // update's loss, NaN if none.
  double learn() {
    const auto samples = std::size_t(observations_.cols()), capacity = settings_.query_buffer;
    double loss = std::nan("");
    for (std::size_t i = 0; i < samples;) {
      const std::size_t take = std::min(samples - i, capacity - filled_);
      buffer_observations_.middleCols(Eigen::Index(filled_), Eigen::Index(take)) =
          observations_.middleCols(Eigen::Index(i), Eigen::Index(take));
      buffer_actions_.middleCols(Eigen::Index(filled_), Eigen::Index(take)) =
          teacher_actions_.middleCols(Eigen::Index(i), Eigen::Index(take));
      filled_ += take;
      i += take;
      if (filled_ == capacity) {
        loss = teaching_.train(agent_, buffer_observations_, buffer_actions_, settings_.lbc.epochs);
        filled_ = 0;
      }
    }
    return loss;
  }

  LearnerSettings settings_;
  Teacher teacher_;  // pi_1 on O_E
  CoexistingRollouts<Env> rollouts_;  // the copies' O_E tapes and the (unlimited) channel
  Agent agent_;                       // holds pi_2: policy, head, observation normaliser
  std::vector<CoexistingView<Env>> views_;
  std::unique_ptr<ThreadPool> pool_;
  Rng rng_;  // pi_2's action samples
  BehaviourCloning<Agent> teaching_;
  std::vector<Rng> copy_rngs_;
  std::uint64_t total_env_steps_;
  std::uint64_t env_steps_ = 0;
  std::uint64_t iterations_ = 0;
  double wall_seconds_ = 0;
  Matrix<Input> buffer_observations_;  // O_L of the buffer's samples
  Matrix<T> buffer_actions_;           // pi_1's actions on their O_E views
  std::size_t filled_ = 0;
  std::vector<double> episode_returns_;
  std::vector<Observation> observations_now_;
  std::vector<Action> actions_now_;
  std::vector<StepResult> results_;
  Matrix<Input> observations_;  // the last rollout's O_L, column i = sample i
  std::vector<typename Env::expert_space::value_type> answers_;
  Matrix<float> expert_observations_, teacher_actions_;
};

}  // namespace hoil::process
