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

#include <string_view>
#include <string>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <ranges>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/checkpoint.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/process/behaviour_cloning.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/initial_data_cloning.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/policy_rollout.hpp"
#include "hoil/process/ppo_agent.hpp"
#include "hoil/process/query_budget.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class LbcLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using View = LearnerView<Env>;
  using Action = typename Env::action_space::value_type;
  using Teacher = decltype(HoilData::auxiliary_policy);

public:
  using Agent = PpoAgent<View, Networks>;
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
        agent_(learner_views(environments), settings_.ppo, seed, total_env_steps),
        rollout_(std::move(environments), QueryBudget::absolute(std::numeric_limits<std::uint64_t>::max()),
                 settings_.ppo.threads, Rng::derive(seed, 32).next()),
        rng_(Rng::derive(seed, 30)),
        teaching_(settings_.lbc, Rng::derive(seed, 31).next()),
        total_env_steps_(total_env_steps),
        buffer_observations_(Eigen::Index(learner_size), Eigen::Index(settings_.query_buffer)),
        buffer_actions_(Eigen::Index(action_rows), Eigen::Index(settings_.query_buffer)) {
    pretrain_policy(agent_, data.initial_learner, settings_.policy_pretraining, seed);
  }

  // pi_2's stochastic policy collects the rollout; pi_1 labels it, and pi_2 learns when the buffer fills.
  LearnerIteration iterate() {
    return rollout_.iterate(
        settings_.ppo.rollout_steps,
        [this](Eigen::Index, const Matrix<Input>& observations, const auto& each, std::vector<Action>& actions) {
          agent_.observe(observations);  // the normaliser follows pi_2's states, as in PPO's collection
          for (std::size_t n = 0; n < actions.size(); ++n) actions[n] = agent_.act(each[n], false, rng_);
        },
        [this](rl::PpoIteration& report) {
          teacher_labels();
          report.policy_loss = learn();
          report.learning_rate = settings_.lbc.learning_rate;
        });
  }

  [[nodiscard]] bool finished() const noexcept { return rollout_.env_steps() >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return rollout_.env_steps(); }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollout_.channel().queries(); }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  // pi_2's deterministic action on one O_L observation (for recording its occupancy).
  auto act(const typename Env::learner_space::value_type& observation) { return deterministic_action(agent_, observation); }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

  // For checkpoints, between iterations: pi_2 (its networks and normaliser), the rollout
  // (copies, streams, counts), the sampling generator, the teaching's optimizer and generator,
  // and the buffer's filled samples (pi_1 is the data's).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    agent_.save_state(writer, p + "pi2/");
    rollout_.save_state(writer, p + "rollout/");
    save_rng(writer, p + "rng", rng_);
    teaching_.save_state(writer, p + "teaching/");
    writer.add_scalar<std::uint64_t>(p + "buffer_filled", filled_);
    writer.add<Input>(p + "buffer_observations",
                      std::span<const Input>(buffer_observations_.data(), filled_ * std::size_t(buffer_observations_.rows())));
    writer.add<T>(p + "buffer_actions", std::span<const T>(buffer_actions_.data(), filled_ * std::size_t(buffer_actions_.rows())));
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    const Rng rng = read_rng(reader, p + "rng");
    auto teaching = teaching_;
    teaching.load_state(reader, p + "teaching/");
    const auto filled = read_count(reader, p + "buffer_filled", settings_.query_buffer - 1);
    const auto observations = reader.finite_values<Input>(p + "buffer_observations", filled * std::size_t(buffer_observations_.rows()));
    const auto actions = reader.finite_values<T>(p + "buffer_actions", filled * std::size_t(buffer_actions_.rows()));
    // Both check every field before changing any; a failure of the second leaves the first
    // loaded, so the rollout's fields are checked on their own first.
    rollout_.check_state(reader, p + "rollout/");
    agent_.load_state(reader, p + "pi2/");
    rollout_.load_state(reader, p + "rollout/");
    rng_ = rng;
    teaching_ = std::move(teaching);
    filled_ = std::size_t(filled);
    std::ranges::copy(observations, buffer_observations_.data());
    std::ranges::copy(actions, buffer_actions_.data());
  }

private:
  static LearnerSettings checked(const LearnerSettings& s) {
    if (s.query_buffer == 0 || s.lbc.epochs == 0) {
      throw invalid_argument("LBC learner: query_buffer and lbc.epochs must be positive (else pi_2 never learns from pi_1)");
    }
    require_single_process(s.ppo, "LBC learner");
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

  // Every sample's O_E view through the channel, and pi_1's action on it.
  void teacher_labels() {
    auto& rollouts = rollout_.rollouts();
    const std::vector<ExpertViewHandle>& handles = rollouts.handles();
    answers_.clear();
    const std::size_t answered = rollouts.channel().query(std::span<const ExpertViewHandle>(handles), answers_);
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
    const Matrix<Input>& observations = rollout_.observations();
    const auto samples = std::size_t(observations.cols()), capacity = settings_.query_buffer;
    double loss = std::nan("");
    for (std::size_t i = 0; i < samples;) {
      const std::size_t take = std::min(samples - i, capacity - filled_);
      buffer_observations_.middleCols(Eigen::Index(filled_), Eigen::Index(take)) =
          observations.middleCols(Eigen::Index(i), Eigen::Index(take));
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
  Agent agent_;      // holds pi_2: policy, head, observation normaliser
  PolicyRollout<Env, Input> rollout_;  // pi_2's copies, their O_E tapes and the (unlimited) channel
  Rng rng_;  // pi_2's action samples
  BehaviourCloning<Agent> teaching_;
  std::uint64_t total_env_steps_;
  Matrix<Input> buffer_observations_;  // O_L of the buffer's samples
  Matrix<T> buffer_actions_;           // pi_1's actions on their O_E views
  std::size_t filled_ = 0;
  std::vector<typename Env::expert_space::value_type> answers_;
  Matrix<float> expert_observations_, teacher_actions_;
};

}  // namespace hoil::process
