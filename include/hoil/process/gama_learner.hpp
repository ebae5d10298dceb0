// GAMA (generative adversarial MDP alignment, Kim et al. 2020) as a HOIL contender (paper section
// 5.1 and appendix; DESIGN.md "Baselines"), on the networks of gama_model.hpp: pi_2 acts as
// pi_1(psi(o_L)), with pi_1 the auxiliary policy on O_E (HoilData::auxiliary_policy) and psi a
// map O_L -> O_E learnt by an adversarial term (D tells real O_E views from psi's) and a
// supervised term on paired views.
//
// The paper lets GAMA interact with the environment and query like TPIL. Construction: psi learns
// the initial data's pairs, supervised, for settings.policy_pretraining's epochs and minibatch
// (appendix: "the encoder (for TPIL/GAMA) ... pretrained ... using evolving data"). Each
// iterate(): pi_1(psi(.)) acts deterministically for settings.ppo.rollout_steps steps on every
// copy (O_L only, through CoexistingView, whose O_E views go to the channel's store); the samples
// on which D's output exceeds settings.query_threshold are queried within the budget; each answer
// joins the pairs (with the initial data's) and D's real views; then psi makes one pass over the
// rollout in minibatches of m of its samples (adversarial) with m pairs drawn at random
// (supervised), and every `discriminator_every` iterations D learns before each of psi's steps
// (m mapped rollout samples against m real views).
//
// Not built: the dynamics-consistency term of Kim et al. It needs (o, a, o') transitions, and
// HoilData holds samples without episode boundaries.
//
// pi_2 is never trained by RL: the reports' ppo fields hold the rollout's counts and returns,
// mean_reward the environment's mean reward (unused for learning), policy_loss psi's mean loss
// (adversarial + supervised) over the iteration and learning_rate psi's; regions stay empty (no
// D1 or g1). total_env_steps sizes finished() only. Continuous actions only: the paper omits
// GAMA on Atari.
#pragma once

#include <string_view>
#include <string>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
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
#include "hoil/process/gama_model.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/minibatches.hpp"
#include "hoil/process/policy_rollout.hpp"
#include "hoil/process/query_strategies.hpp"
#include "hoil/process/rollout_instances.hpp"
#include "hoil/rl/evaluate.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class GamaLearner {
  static_assert(check_heterogeneous_environment<Env>());
  static_assert(std::is_floating_point_v<typename Env::action_space::element_type>,
                "hoil::process::GamaLearner: continuous actions only (the paper omits GAMA on Atari)");
  using Model = GamaModel<Networks>;
  using Rollout = PolicyRollout<Env, typename Model::T>;
  using View = typename Rollout::View;
  using Action = typename Env::action_space::value_type;
  static constexpr auto learner_rows = Eigen::Index(Env::learner_space::flat_size());
  static constexpr auto expert_rows = Eigen::Index(Env::expert_space::flat_size());

public:
  using T = typename Model::T;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Env::action_space::flat_size();
  static_assert(std::is_same_v<T, float>, "hoil::process::GamaLearner: networks in float");
  static_assert(Model::learner_size == learner_size && Model::expert_size == expert_size,
                "hoil::process::GamaLearner: psi maps the task's O_L observations to its O_E observations");

  // As every HOIL learner (learner.hpp); `total_env_steps` sizes finished().
  GamaLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
              std::uint64_t total_env_steps)
      : settings_(checked(settings, environments.size())),
        data_(validated(std::move(data))),
        rollout_(std::move(environments), settings_.budget, settings_.ppo.threads, Rng::derive(seed, 43).next()),
        model_(Rng::derive(seed, 40).next(), settings_.discriminator.learning_rate,
               data_.initial_learner.topRows(learner_rows), data_.initial_expert.topRows(expert_rows)),
        query_{.threshold = settings_.query_threshold},
        rng_(Rng::derive(seed, 41)),
        total_env_steps_(total_env_steps),
        paired_learner_(data_.initial_learner.topRows(learner_rows)),
        paired_expert_(data_.initial_expert.topRows(expert_rows)) {
    pretrain_map(Rng::derive(seed, 42));
  }

  // pi_1(psi(.)) collects the rollout (actions_ keeps its actions for the queried instances); then
  // the queries, and psi's pass (with D's every discriminator_every iterations).
  LearnerIteration iterate() {
    const std::size_t steps = settings_.ppo.rollout_steps;
    actions_.resize(Eigen::Index(action_rows), Eigen::Index(steps * rollout_.copies()));
    return rollout_.iterate(
        steps,
        [this](Eigen::Index first, const Matrix<T>& observations, const auto&, std::vector<Action>& actions) {
          act(observations, step_actions_);
          actions_.middleCols(first, step_actions_.cols()) = step_actions_;
          for (std::size_t n = 0; n < actions.size(); ++n) actions[n] = to_action(step_actions_, Eigen::Index(n));
        },
        [this](rl::PpoIteration& report) {
          query_pairs();
          const std::uint64_t iteration = rollout_.iterations() + 1;  // this one
          report.policy_loss = update(iteration % settings_.discriminator.discriminator_every == 0);
          report.learning_rate = settings_.discriminator.learning_rate;
        });
  }

  [[nodiscard]] bool finished() const noexcept { return rollout_.env_steps() >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return rollout_.env_steps(); }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollout_.channel().queries(); }
  [[nodiscard]] Model& model() noexcept { return model_; }

  // pi_1(psi(o_L)) on `episodes` episodes of `environment` seeded from `seed`: each episode's return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    View view(std::move(environment));
    return rl::episode_returns(view, episodes, seed, [&](const View& v) { return act(v.observation()); });
  }
  // pi_1(psi(o_L)) for one O_L observation (for recording the occupancy).
  Action act(const typename Env::learner_space::value_type& observation) {
    copy_observation(observation, one_observation_, 0);
    act(one_observation_, one_action_);
    return to_action(one_action_, 0);
  }

  // psi and its standardisations (pi_1, a function given by the caller, is not saved).
  void save_policy(const std::filesystem::path& path) const {
    ArchiveWriter writer;
    model_.save(writer, "gama/");
    writer.write(path);
  }

  // For checkpoints, between iterations: the rollout (copies, streams, counts, channel), psi and
  // D, the generator and the pairs (the initial data's, then the answered queries').
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    rollout_.save_state(writer, p + "rollout/");
    model_.save_state(writer, p + "model/");
    save_rng(writer, p + "rng", rng_);
    writer.add_scalar<std::uint64_t>(p + "pairs", std::uint64_t(paired_learner_.cols()));
    writer.add<T>(p + "paired_learner", std::span<const T>(paired_learner_.data(), std::size_t(paired_learner_.size())));
    writer.add<T>(p + "paired_expert", std::span<const T>(paired_expert_.data(), std::size_t(paired_expert_.size())));
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    Model model = model_;
    model.load_state(reader, p + "model/");
    const Rng rng = read_rng(reader, p + "rng");
    const auto pairs = read_count(reader, p + "pairs", std::uint64_t(1) << 40);
    if (pairs < std::uint64_t(data_.initial_learner.cols())) {
      reader.fail_field(p + "pairs", hoil::detail::concat("is ", pairs, "; the pairs start with the ",
                                                          data_.initial_learner.cols(), " of the initial data"));
    }
    const auto learner = reader.finite_values<T>(p + "paired_learner", pairs * std::size_t(learner_rows));
    const auto expert = reader.finite_values<T>(p + "paired_expert", pairs * std::size_t(expert_rows));
    rollout_.load_state(reader, p + "rollout/");  // checks all its fields before changing any
    model_ = std::move(model);
    rng_ = rng;
    paired_learner_ = Eigen::Map<const Matrix<T>>(learner.data(), learner_rows, Eigen::Index(pairs));
    paired_expert_ = Eigen::Map<const Matrix<T>>(expert.data(), expert_rows, Eigen::Index(pairs));
  }

private:
  static LearnerSettings checked(const LearnerSettings& settings, std::size_t copies) {
    if (copies == 0) throw invalid_argument("GAMA learner: needs at least one environment copy");
    if (settings.ppo.rollout_steps == 0 || settings.ppo.threads == 0 || !(settings.ppo.action_clip > 0)) {
      throw invalid_argument("GAMA learner: settings.ppo.rollout_steps, threads and action_clip must be positive");
    }
    if (settings.policy_pretraining.minibatch_size == 0) {
      throw invalid_argument("GAMA learner: policy_pretraining.minibatch_size must be positive (psi's pretraining)");
    }
    require_single_process(settings.ppo, "GAMA learner");
    return checked_learner_settings(settings);
  }

  static HoilData validated(HoilData data) {
    validate(data, expert_size, learner_size, action_rows);
    if (!data.auxiliary_policy) {
      throw invalid_argument("GAMA learner: HoilData::auxiliary_policy is empty; GAMA acts as pi_1(psi(o_L)) and needs "
                             "pi_1, the auxiliary policy on O_E, as a function");
    }
    return data;
  }

  // Supervised shuffled passes over the initial data's pairs.
  void pretrain_map(Rng rng) {
    const auto& s = settings_.policy_pretraining;
    const Matrix<T> none(learner_rows, 0);
    paired_epochs(paired_learner_, paired_expert_, s.epochs, s.minibatch_size, rng,
                  [&](const Matrix<T>& learner, const Matrix<T>& expert) { model_.learn_map(none, learner, expert); });
  }

  // pi_1(psi(o_L)) for a batch of O_L observations, clipped to [-action_clip, action_clip].
  void act(const Matrix<T>& learner_observations, Matrix<T>& actions) {
    model_.expert_views(learner_observations, expert_views_);
    data_.auxiliary_policy(expert_views_, actions);
    require_size("GAMA learner: rows of pi_1's actions", std::size_t(actions.rows()), action_rows);
    require_size("GAMA learner: columns of pi_1's actions", std::size_t(actions.cols()), std::size_t(learner_observations.cols()));
    if (!actions.allFinite()) throw error("GAMA learner: the auxiliary policy pi_1 gave a non-finite action");
    const T clip = T(settings_.ppo.action_clip);
    actions = actions.array().max(-clip).min(clip).matrix();
  }

  static Action to_action(const Matrix<T>& actions, Eigen::Index column) {
    Action a{};
    for (std::size_t j = 0; j < action_rows; ++j) a[j] = actions(Eigen::Index(j), column);
    return a;
  }

  // Appendix: query O_E when D's output exceeds the threshold (D sees through psi), as TPIL; the
  // answers join the pairs, and so D's real views.
  void query_pairs() {
    const Matrix<T>& observations = rollout_.observations();
    model_.mapped_probabilities(observations, mapped_probability_);
    const auto budget = std::size_t(std::min<std::uint64_t>(rollout_.channel().remaining(), observations.cols()));
    query_.select(QueryScores{.discriminator = mapped_probability_, .coverage = {}}, budget, rng_, chosen_);
    if (chosen_.empty()) return;
    const std::size_t answered =
        query_instances(rollout_.rollouts(), std::span<const std::size_t>(chosen_), MatrixRef<T>(actions_), queried_);
    const Eigen::Index old = paired_learner_.cols();
    paired_learner_.conservativeResize(Eigen::NoChange, old + Eigen::Index(answered));
    paired_expert_.conservativeResize(Eigen::NoChange, old + Eigen::Index(answered));
    for (std::size_t k = 0; k < answered; ++k) {
      paired_learner_.col(old + Eigen::Index(k)) = observations.col(Eigen::Index(chosen_[k]));
      paired_expert_.col(old + Eigen::Index(k)) = queried_.col(Eigen::Index(k)).head(expert_rows);
    }
  }

  // One pass of psi over the rollout (and of D before each of psi's steps when `discriminator`);
  // returns psi's mean loss.
  double update(bool discriminator) {
    const Matrix<T>& observations = rollout_.observations();
    const auto n = std::size_t(observations.cols());
    const std::size_t m = std::min(settings_.discriminator.minibatch_size, n);
    const auto pairs = std::uint64_t(paired_learner_.cols());
    const std::vector<std::size_t> order = shuffled_order(n, rng_);
    Matrix<T> unpaired(learner_rows, Eigen::Index(m)), learner(learner_rows, Eigen::Index(m)), expert(expert_rows, Eigen::Index(m)),
        real(expert_rows, Eigen::Index(m));
    double loss_sum = 0;
    std::size_t steps = 0;
    for (std::size_t start = 0; start + m <= n; start += m, ++steps) {
      for (std::size_t k = 0; k < m; ++k) {
        const auto j = Eigen::Index(rng_.below(pairs));
        unpaired.col(Eigen::Index(k)) = observations.col(Eigen::Index(order[start + k]));
        learner.col(Eigen::Index(k)) = paired_learner_.col(j);
        expert.col(Eigen::Index(k)) = paired_expert_.col(j);
      }
      if (discriminator) {
        for (std::size_t k = 0; k < m; ++k) real.col(Eigen::Index(k)) = paired_expert_.col(Eigen::Index(rng_.below(pairs)));
        model_.learn_discriminator(unpaired, real);
      }
      const auto losses = model_.learn_map(unpaired, learner, expert);
      loss_sum += double(losses.adversarial) + double(losses.supervised);
    }
    return loss_sum / double(steps);
  }

  LearnerSettings settings_;
  HoilData data_;
  Rollout rollout_;  // pi_2's copies, their O_E tapes and the channel they hand over to
  Model model_;
  ThresholdQuery query_;
  Rng rng_;
  std::uint64_t total_env_steps_;
  Matrix<T> paired_learner_, paired_expert_;  // O_L and O_E observations of the pairs: initial data, then answers
  Matrix<T> actions_;                         // the last rollout's actions, column i = sample i
  Matrix<T> step_actions_, expert_views_, queried_;
  Matrix<T> one_observation_ = Matrix<T>(learner_rows, 1), one_action_;  // act() on one observation
  std::vector<float> mapped_probability_;
  std::vector<std::size_t> chosen_;
};

}  // namespace hoil::process
