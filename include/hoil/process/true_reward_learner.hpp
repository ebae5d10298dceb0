// The PPO_TrueReward baseline (PPO-RAM in the paper, section 5.1 and table tab:contender): PPO
// (Schulman et al. 2017) on O_L with the environment's own reward, which no imitation learner
// sees. No demonstrations, no initial data, no pretraining and no queries: the data are only
// validated, so that every learner refuses the same bad input. One iterate() is one PPO
// iteration; the reports' regions stay empty (there are no discriminators).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/ppo_agent.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class TrueRewardLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using View = LearnerView<Env>;

public:
  using Agent = PpoAgent<View, Networks>;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Networks::head::action_rows;

  // `environments`: pi_2's copies (their number and `settings.ppo.threads` set the parallelism);
  // `total_env_steps` sizes the learning-rate schedule and finished().
  TrueRewardLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
                    std::uint64_t total_env_steps)
      : agent_(learner_views(std::move(environments)), settings.ppo, seed, total_env_steps),
        total_env_steps_(total_env_steps) {
    validate(data, expert_size, learner_size, action_rows);
  }

  LearnerIteration iterate() {
    LearnerIteration report;
    report.ppo = agent_.iterate();  // rl::EnvironmentReward: the environment's own
    return report;
  }

  [[nodiscard]] bool finished() const noexcept { return agent_.env_steps() >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return agent_.env_steps(); }
  [[nodiscard]] std::uint64_t queries() const noexcept { return 0; }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  // pi_2's deterministic action on one O_L observation (for recording its occupancy).
  auto act(const typename Env::learner_space::value_type& observation) { return deterministic_action(agent_, observation); }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

  // For checkpoints: pi_2's whole state (rl::Ppo).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const { agent_.save_state(writer, std::string(prefix) + "pi2/"); }
  void load_state(const ArchiveReader& reader, std::string_view prefix) { agent_.load_state(reader, std::string(prefix) + "pi2/"); }

private:
  Agent agent_;
  std::uint64_t total_env_steps_;
};

}  // namespace hoil::process
