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

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <ranges>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/thread_pool.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/gama_model.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/query_strategies.hpp"
#include "hoil/process/rollout_instances.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class GamaLearner {
  static_assert(check_heterogeneous_environment<Env>());
  static_assert(std::is_floating_point_v<typename Env::action_space::element_type>,
                "hoil::process::GamaLearner: continuous actions only (the paper omits GAMA on Atari)");
  using Rollouts = CoexistingRollouts<Env>;
  using View = typename Rollouts::View;
  using Model = GamaModel<Networks>;
  using Action = typename Env::action_space::value_type;
  static constexpr auto learner_rows = Eigen::Index(Env::learner_space::flat_size());
  static constexpr auto expert_rows = Eigen::Index(Env::expert_space::flat_size());

public:
  using T = typename Model::T;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Env::action_space::flat_size();
  static constexpr std::size_t max_episode_steps = 100000;  // evaluation, as rl::Ppo::evaluate
  static_assert(std::is_same_v<T, float>, "hoil::process::GamaLearner: networks in float");
  static_assert(Model::learner_size == learner_size && Model::expert_size == expert_size,
                "hoil::process::GamaLearner: psi maps the task's O_L observations to its O_E observations");

  // As every HOIL learner (learner.hpp); `total_env_steps` sizes finished().
  GamaLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
              std::uint64_t total_env_steps)
      : settings_(checked(settings, environments.size())),
        data_(validated(std::move(data))),
        rollouts_(environments.size(), settings_.budget),
        views_(rollouts_.attach(std::move(environments))),
        pool_(std::make_unique<ThreadPool>(settings_.ppo.threads)),
        model_(Rng::derive(seed, 40).next(), settings_.discriminator.learning_rate,
               data_.initial_learner.topRows(learner_rows), data_.initial_expert.topRows(expert_rows)),
        query_{.threshold = settings_.query_threshold},
        rng_(Rng::derive(seed, 41)),
        total_env_steps_(total_env_steps),
        paired_learner_(data_.initial_learner.topRows(learner_rows)),
        paired_expert_(data_.initial_expert.topRows(expert_rows)),
        episode_returns_(views_.size(), 0.0),
        actions_now_(views_.size()),
        results_(views_.size()) {
    pretrain_map(Rng::derive(seed, 42));
    // Copy n's episodes are seeded from stream n of the learner's episode seed.
    const std::uint64_t episodes = Rng::derive(seed, 43).next();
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
    query_pairs();
    report.ppo.policy_loss = update(++iterations_ % settings_.discriminator.discriminator_every == 0);
    env_steps_ += std::uint64_t(observations_.cols());
    wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.ppo.iteration = iterations_;
    report.ppo.env_steps = env_steps_;
    report.ppo.wall_seconds = wall_seconds_;
    report.ppo.learning_rate = settings_.discriminator.learning_rate;
    report.queries = rollouts_.channel().queries();
    report.new_queries = report.queries - queries_before;
    return report;
  }

  [[nodiscard]] bool finished() const noexcept { return env_steps_ >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return env_steps_; }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollouts_.channel().queries(); }
  [[nodiscard]] Model& model() noexcept { return model_; }

  // pi_1(psi(o_L)) on `episodes` episodes of `environment` seeded from `seed`: each episode's return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    View view(std::move(environment));
    Matrix<T> observation(learner_rows, 1), action;
    std::vector<double> returns;
    for (std::size_t e = 0; e < episodes; ++e) {
      view.reset(Rng::derive(seed, e).next());
      double total = 0;
      for (std::size_t t = 0; t < max_episode_steps; ++t) {
        write_observation(view, observation, 0);
        act(observation, action);
        const StepResult r = view.step(to_action(action, 0));
        total += r.reward;
        if (r.terminated || r.truncated) break;
      }
      returns.push_back(total);
    }
    return returns;
  }

  // psi and its standardisations (pi_1, a function given by the caller, is not saved).
  void save_policy(const std::filesystem::path& path) const {
    ArchiveWriter writer;
    model_.save(writer, "gama/");
    writer.write(path);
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
    const auto n = std::size_t(paired_learner_.cols());
    const std::size_t m = std::min(s.minibatch_size, n);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    const Matrix<T> none(learner_rows, 0);
    Matrix<T> learner(learner_rows, Eigen::Index(m)), expert(expert_rows, Eigen::Index(m));
    for (std::size_t epoch = 0; epoch < s.epochs; ++epoch) {
      for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
      for (std::size_t start = 0; start + m <= n; start += m) {
        for (std::size_t k = 0; k < m; ++k) {
          learner.col(Eigen::Index(k)) = paired_learner_.col(Eigen::Index(order[start + k]));
          expert.col(Eigen::Index(k)) = paired_expert_.col(Eigen::Index(order[start + k]));
        }
        model_.learn_map(none, learner, expert);
      }
    }
  }

  template <typename V>
  static void write_observation(const V& view, Matrix<T>& observations, Eigen::Index column) {
    const auto observation = view.observation();
    require_size("GAMA learner: observation size", std::ranges::size(observation), learner_size);
    std::ranges::copy(observation, observations.col(column).data());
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

  // pi_1(psi(.)) for rollout_steps steps on every copy; column t * copies + n of observations_
  // and actions_ is copy n at step t (the channel's sample order).
  void collect(rl::PpoIteration& report) {
    const std::size_t copies = views_.size(), steps = settings_.ppo.rollout_steps;
    observations_.resize(learner_rows, Eigen::Index(steps * copies));
    actions_.resize(Eigen::Index(action_rows), Eigen::Index(steps * copies));
    step_observations_.resize(learner_rows, Eigen::Index(copies));
    double reward_sum = 0, finished_return_sum = 0;
    for (std::size_t t = 0; t < steps; ++t) {
      for (std::size_t n = 0; n < copies; ++n) write_observation(views_[n], step_observations_, Eigen::Index(n));
      act(step_observations_, step_actions_);
      observations_.middleCols(Eigen::Index(t * copies), Eigen::Index(copies)) = step_observations_;
      actions_.middleCols(Eigen::Index(t * copies), Eigen::Index(copies)) = step_actions_;
      for (std::size_t n = 0; n < copies; ++n) actions_now_[n] = to_action(step_actions_, Eigen::Index(n));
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

  // Appendix: query O_E when D's output exceeds the threshold (D sees through psi), as TPIL; the
  // answers join the pairs, and so D's real views.
  void query_pairs() {
    model_.mapped_probabilities(observations_, mapped_probability_);
    const auto budget = std::size_t(std::min<std::uint64_t>(rollouts_.channel().remaining(), observations_.cols()));
    query_.select(QueryScores{.discriminator = mapped_probability_, .coverage = {}}, budget, rng_, chosen_);
    if (chosen_.empty()) return;
    const std::size_t answered =
        query_instances(rollouts_, std::span<const std::size_t>(chosen_), MatrixRef<T>(actions_), queried_);
    const Eigen::Index old = paired_learner_.cols();
    paired_learner_.conservativeResize(Eigen::NoChange, old + Eigen::Index(answered));
    paired_expert_.conservativeResize(Eigen::NoChange, old + Eigen::Index(answered));
    for (std::size_t k = 0; k < answered; ++k) {
      paired_learner_.col(old + Eigen::Index(k)) = observations_.col(Eigen::Index(chosen_[k]));
      paired_expert_.col(old + Eigen::Index(k)) = queried_.col(Eigen::Index(k)).head(expert_rows);
    }
  }

  // One pass of psi over the rollout (and of D before each of psi's steps when `discriminator`);
  // returns psi's mean loss.
  double update(bool discriminator) {
    const auto n = std::size_t(observations_.cols());
    const std::size_t m = std::min(settings_.discriminator.minibatch_size, n);
    const auto pairs = std::uint64_t(paired_learner_.cols());
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng_.below(i)]);
    Matrix<T> unpaired(learner_rows, Eigen::Index(m)), learner(learner_rows, Eigen::Index(m)), expert(expert_rows, Eigen::Index(m)),
        real(expert_rows, Eigen::Index(m));
    double loss_sum = 0;
    std::size_t steps = 0;
    for (std::size_t start = 0; start + m <= n; start += m, ++steps) {
      for (std::size_t k = 0; k < m; ++k) {
        const auto j = Eigen::Index(rng_.below(pairs));
        unpaired.col(Eigen::Index(k)) = observations_.col(Eigen::Index(order[start + k]));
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
  Rollouts rollouts_;  // the copies' O_E tapes and the channel they hand over to
  std::vector<View> views_;
  std::unique_ptr<ThreadPool> pool_;
  Model model_;
  ThresholdQuery query_;
  Rng rng_;
  std::uint64_t total_env_steps_;
  std::uint64_t env_steps_ = 0;
  std::uint64_t iterations_ = 0;
  double wall_seconds_ = 0;
  Matrix<T> paired_learner_, paired_expert_;  // O_L and O_E observations of the pairs: initial data, then answers
  std::vector<Rng> copy_rngs_;
  std::vector<double> episode_returns_;
  std::vector<Action> actions_now_;
  std::vector<StepResult> results_;
  Matrix<T> observations_, actions_;  // the last rollout's O_L and actions, column i = sample i
  Matrix<T> step_observations_, step_actions_, expert_views_, queried_;
  std::vector<float> mapped_probability_;
  std::vector<std::size_t> chosen_;
};

}  // namespace hoil::process
