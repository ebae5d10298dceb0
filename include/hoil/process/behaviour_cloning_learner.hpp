// The BC baseline (Bain & Sammut 1996; paper section 5.1 and table tab:contender): pi_2 learns
// pi_1's actions from the initial data's O_L view by supervised learning (mean squared error of
// a Gaussian policy's mean, cross-entropy of a categorical one's logits), and nothing else: no
// environment interaction, no reward, no queries of O_E. The demonstrations, recorded in O_E
// only, are of no use to it.
//
// One iterate() is one epoch over the initial data (settings.policy_pretraining's minibatch and
// learning rate); the learner is finished after settings.policy_pretraining.epochs of them, so
// BC gets the same training as every other method's pretrained pi_2. total_env_steps is unused.
//
// An rl::Ppo agent on LearnerView<Env> holds pi_2 (policy, head, observation normaliser) so that
// evaluate() and save_policy() are those of every other learner; it never collects a rollout.
#pragma once

#include <string_view>
#include <string>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <utility>
#include <vector>

#include "hoil/core/checkpoint.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/initial_data_cloning.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/ppo_agent.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class BehaviourCloningLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using View = LearnerView<Env>;

public:
  using Agent = PpoAgent<View, Networks>;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Networks::head::action_rows;

  // `environments` only give the agent its (never stepped) copies; `total_env_steps` is unused.
  BehaviourCloningLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings,
                          std::uint64_t seed, std::uint64_t total_env_steps)
      : settings_((require_single_process(settings.ppo, "BC learner"), settings)),
        agent_(learner_views(std::move(environments)), settings_.ppo, seed, total_env_steps),
        cloning_(agent_, validated(std::move(data), expert_size, learner_size, action_rows).initial_learner,
                 settings_.policy_pretraining, cloning_seed(seed)) {}

  // One epoch of behaviour cloning. The report's ppo.policy_loss is the epoch's mean BC loss;
  // env_steps, episodes and mean_reward stay 0 (no environment, no reward) and regions stay
  // empty (no discriminators).
  LearnerIteration iterate() {
    if (finished()) {
      throw invalid_argument(hoil::detail::concat("BC learner: iterate() after its ", settings_.policy_pretraining.epochs,
                                                  " epochs (policy_pretraining.epochs) are done"));
    }
    const auto start = std::chrono::steady_clock::now();
    LearnerIteration report;
    report.ppo.policy_loss = cloning_.train(agent_, 1);
    wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.ppo.iteration = ++epochs_;
    report.ppo.wall_seconds = wall_seconds_;
    report.ppo.learning_rate = settings_.policy_pretraining.learning_rate;
    return report;
  }

  [[nodiscard]] bool finished() const noexcept { return epochs_ >= settings_.policy_pretraining.epochs; }
  // Always 0: BC never steps an environment; its samples are the initial data.
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return 0; }
  [[nodiscard]] std::uint64_t queries() const noexcept { return 0; }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  // pi_2's deterministic action on one O_L observation (for recording its occupancy).
  auto act(const typename Env::learner_space::value_type& observation) { return deterministic_action(agent_, observation); }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

  // For checkpoints, between epochs: pi_2, the cloning's optimizer and generator, the epochs.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    agent_.save_state(writer, p + "pi2/");
    cloning_.save_state(writer, p + "cloning/");
    writer.add_scalar<std::uint64_t>(p + "epochs", epochs_);
    writer.add_scalar<double>(p + "wall_seconds", wall_seconds_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    auto cloning = cloning_;
    cloning.load_state(reader, p + "cloning/");
    const auto epochs = read_count(reader, p + "epochs", settings_.policy_pretraining.epochs);
    const double wall_seconds = reader.finite_values<double>(p + "wall_seconds", 1).front();
    agent_.load_state(reader, p + "pi2/");  // checks all its fields before changing any
    cloning_ = std::move(cloning);
    epochs_ = epochs;
    wall_seconds_ = wall_seconds;
  }

private:
  LearnerSettings settings_;
  Agent agent_;
  InitialDataCloning<Agent> cloning_;
  std::uint64_t epochs_ = 0;
  double wall_seconds_ = 0;
};

}  // namespace hoil::process
