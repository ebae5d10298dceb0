// TPIL (third-person imitation learning, Stadie et al. 2017) as a HOIL contender (paper section
// 5.1 and appendix; DESIGN.md "Baselines"), on the networks of tpil_model.hpp.
//
// Which data are which. The class head's positives are the demonstrations (O_E), the one source
// of the expert's behaviour; its negatives are pi_1's initial data in both views and pi_2's
// samples (O_L). The initial data are negatives because pi_1 is the deliberately sub-optimal
// policy (D1's negatives, DESIGN.md), and they play the part of Stadie et al.'s non-expert data
// in the expert's domain: with them the class split differs from the domain split, so the class
// head cannot do its job by recognising the view (which the reversal works against). They
// cannot be positives in O_L (as D2's are in the GAIL family) while negatives in O_E, since the
// encoder maps both views of a sample onto the same features; positives in both views would make
// TPIL imitate pi_1, as GAIL does, rather than the demonstrations. The domain head tells O_E features
// (demonstrations, initial data's O_E) from O_L features (initial data's O_L, pi_2's samples).
//
// Construction: the model learns on the demonstrations and initial data for
// settings.expert_pretraining's epochs and minibatch (as D1 and g1 do), each step followed by an
// alignment step on the same initial samples' paired views (appendix: "the encoder ... pretrained
// ... using evolving data"); pi_2 is pretrained by behaviour cloning on the initial data's O_L
// view, as in every method.
//
// Each iteration: pi_2 collects a rollout on O_L through CoexistingView (its O_E views go to the
// channel's store); PPO updates it on rewards r = softplus(zc) of the class head on its O_L
// instances, normalised into [0, 1]. The samples whose domain output exceeds
// settings.query_threshold are queried within the budget (appendix); their (O_L, O_E) pairs fill
// a buffer of settings.query_buffer samples, and each time it is full the encoder aligns them for
// settings.query_epochs epochs, then the buffer starts afresh. Every `discriminator_every`
// iterations the model makes one pass over the rollout: minibatches of m of pi_2's samples with m
// demonstrations and m initial samples in both views.
//
// The reports' regions stay empty: TPIL has no D1 or g1 to label regions with.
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
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/initial_data_cloning.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/minibatches.hpp"
#include "hoil/process/ppo_agent.hpp"
#include "hoil/process/query_strategies.hpp"
#include "hoil/process/reward_normalizer.hpp"
#include "hoil/process/rollout_instances.hpp"
#include "hoil/process/tpil_model.hpp"

namespace hoil::process {

template <typename Env, typename Networks>
class TpilLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using Rollouts = CoexistingRollouts<Env>;
  using View = typename Rollouts::View;
  using Model = TpilModel<Networks>;

public:
  using Agent = PpoAgent<View, Networks>;
  using T = typename Agent::T;
  static constexpr std::size_t expert_size = Env::expert_space::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Networks::head::action_rows;
  static_assert(std::is_same_v<T, float> && std::is_same_v<typename Model::T, float>,
                "hoil::process::TpilLearner: networks in float");
  static_assert(Model::expert_instance_size == expert_size + action_rows &&
                    Model::learner_instance_size == learner_size + action_rows,
                "hoil::process::TpilLearner: the encoder's input layers take (view; action) instances");

  // As every HOIL learner (learner.hpp); `total_env_steps` sizes PPO's schedule and finished().
  TpilLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
              std::uint64_t total_env_steps)
      : settings_(checked(settings)),
        data_(validated(std::move(data), expert_size, learner_size, action_rows)),
        rollouts_(environments.size(), settings_.budget),
        agent_(rollouts_.attach(std::move(environments)), settings_.ppo, seed, total_env_steps),
        model_(Rng::derive(seed, 40).next(), settings_.discriminator.learning_rate, expert_reference(data_),
               data_.initial_learner),
        query_{.threshold = settings_.query_threshold},
        rng_(Rng::derive(seed, 41)),
        total_env_steps_(total_env_steps),
        buffer_learner_(data_.initial_learner.rows(), Eigen::Index(settings_.query_buffer)),
        buffer_expert_(data_.initial_expert.rows(), Eigen::Index(settings_.query_buffer)) {
    pretrain_model(Rng::derive(seed, 42));
    pretrain_policy(agent_, data_.initial_learner, settings_.policy_pretraining, seed);
  }

  LearnerIteration iterate() {
    const auto learn = [this](LearnerIteration&) {
      query_pairs();
      if (++iterations_ % settings_.discriminator.discriminator_every == 0) update_model();
    };
    return ppo_iteration(rollouts_, agent_, [this](auto& rollout) { reward(rollout); }, learn);
  }

  [[nodiscard]] bool finished() const noexcept { return agent_.env_steps() >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return agent_.env_steps(); }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollouts_.channel().queries(); }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  // pi_2's deterministic action on one O_L observation (for recording its occupancy).
  auto act(const typename Env::learner_space::value_type& observation) { return deterministic_action(agent_, observation); }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

  // For checkpoints, between iterations: pi_2, the encoder and its heads, the generator, the
  // reward bounds, the query buffer's filled pairs and the channel's counts.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    agent_.save_state(writer, p + "pi2/");
    model_.save_state(writer, p + "model/");
    save_rng(writer, p + "rng", rng_);
    writer.add_scalar<std::uint64_t>(p + "iterations", iterations_);
    reward_normalizer_.save_state(writer, p + "reward_bounds");
    writer.add_scalar<std::uint64_t>(p + "buffer_filled", filled_);
    writer.add<T>(p + "buffer_learner", std::span<const T>(buffer_learner_.data(), filled_ * std::size_t(buffer_learner_.rows())));
    writer.add<T>(p + "buffer_expert", std::span<const T>(buffer_expert_.data(), filled_ * std::size_t(buffer_expert_.rows())));
    rollouts_.channel().save_state(writer, p + "channel/");
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    Model model = model_;
    model.load_state(reader, p + "model/");
    const Rng rng = read_rng(reader, p + "rng");
    const auto iterations = reader.scalar<std::uint64_t>(p + "iterations");
    RewardNormalizer reward_normalizer;
    reward_normalizer.load_state(reader, p + "reward_bounds");
    const auto filled = read_count(reader, p + "buffer_filled", settings_.query_buffer - 1);
    const auto learner = reader.finite_values<T>(p + "buffer_learner", filled * std::size_t(buffer_learner_.rows()));
    const auto expert = reader.finite_values<T>(p + "buffer_expert", filled * std::size_t(buffer_expert_.rows()));
    typename Rollouts::Channel channel(rollouts_.channel().budget());
    channel.load_state(reader, p + "channel/");
    agent_.load_state(reader, p + "pi2/");  // checks all its fields before changing any
    model_ = std::move(model);
    rng_ = rng;
    iterations_ = iterations;
    reward_normalizer_ = reward_normalizer;
    filled_ = std::size_t(filled);
    std::ranges::copy(learner, buffer_learner_.data());
    std::ranges::copy(expert, buffer_expert_.data());
    rollouts_.channel().load_state(reader, p + "channel/");
  }

private:
  static LearnerSettings checked(const LearnerSettings& settings) {
    require_single_process(settings.ppo, "TPIL learner");
    check_expert_pretraining(settings, false);
    return checked_learner_settings(settings);
  }

  // Minibatches of m demonstrations and m initial samples (both views of the same samples) for
  // the class and domain losses, then the alignment of those initial samples' paired views.
  void pretrain_model(Rng rng) {
    const auto& s = settings_.expert_pretraining;
    const auto demos = std::uint64_t(data_.demonstrations.cols()), initial = std::uint64_t(data_.initial_expert.cols());
    const auto [m, steps] = expert_side_draws(s.epochs, s.minibatch_size, demos, initial);
    Matrix<T> expert(data_.initial_expert.rows(), Eigen::Index(2 * m)), learner(data_.initial_learner.rows(), Eigen::Index(m));
    for (std::size_t step = 0; step < steps; ++step) {
      for (std::size_t k = 0; k < m; ++k) {
        const auto j = Eigen::Index(rng.below(initial));
        expert.col(Eigen::Index(k)) = data_.demonstrations.col(Eigen::Index(rng.below(demos)));
        expert.col(Eigen::Index(m + k)) = data_.initial_expert.col(j);
        learner.col(Eigen::Index(k)) = data_.initial_learner.col(j);
      }
      model_.learn(expert, m, learner);
      model_.align(learner, expert.rightCols(Eigen::Index(m)));
    }
  }

  // The rollout's O_L instances, and their rewards softplus(zc) from the class head.
  template <typename Rollout>
  void reward(Rollout& rollout) {
    rollout_instances(rollout, executed_action_clip<typename Networks::head>(agent_.settings()), instances_);
    softplus_rewards(model_.class_logits(instances_), rollout.rewards, reward_normalizer_);
  }

  // Appendix: query O_E when the domain output exceeds the threshold ("the encoder fails to
  // generate proper features to confuse its discriminator"), as DESIGN.md has it. The appendix's
  // budget section says instead that TPIL "preferentially queries those data with low D_phi
  // output" when the budget is short; we keep the > 0.5 rule, and ThresholdQuery takes the
  // flagged samples in rollout order until the budget is spent.
  void query_pairs() {
    model_.domain_probabilities(instances_, domain_probability_);
    const auto budget = std::size_t(std::min<std::uint64_t>(rollouts_.channel().remaining(), instances_.cols()));
    query_.select(QueryScores{.discriminator = domain_probability_, .coverage = {}}, budget, rng_, chosen_);
    if (chosen_.empty()) return;
    const std::size_t answered =
        query_instances(rollouts_, std::span<const std::size_t>(chosen_),
                        MatrixRef<T>(instances_.bottomRows(Eigen::Index(action_rows))), queried_);
    const std::size_t capacity = settings_.query_buffer;
    for (std::size_t k = 0; k < answered; ++k) {
      buffer_learner_.col(Eigen::Index(filled_)) = instances_.col(Eigen::Index(chosen_[k]));
      buffer_expert_.col(Eigen::Index(filled_)) = queried_.col(Eigen::Index(k));
      if (++filled_ == capacity) {
        align_buffer();
        filled_ = 0;
      }
    }
  }

  // settings.query_epochs shuffled passes of alignment steps over the full buffer.
  void align_buffer() {
    paired_epochs(buffer_learner_, buffer_expert_, settings_.query_epochs, settings_.discriminator.minibatch_size, rng_,
                  [this](const Matrix<T>& learner, const Matrix<T>& expert) { model_.align(learner, expert); });
  }

  // One pass over the rollout: each minibatch of m of pi_2's samples with m demonstrations and m
  // initial samples (both views), drawn at random.
  void update_model() {
    const auto n = std::size_t(instances_.cols());
    const std::size_t m = std::min(settings_.discriminator.minibatch_size, n);
    const auto demos = std::uint64_t(data_.demonstrations.cols()), initial = std::uint64_t(data_.initial_expert.cols());
    const std::vector<std::size_t> order = shuffled_order(n, rng_);
    Matrix<T> expert(data_.initial_expert.rows(), Eigen::Index(2 * m)), learner(instances_.rows(), Eigen::Index(2 * m));
    for (std::size_t start = 0; start + m <= n; start += m) {
      for (std::size_t k = 0; k < m; ++k) {
        const auto j = Eigen::Index(rng_.below(initial));
        expert.col(Eigen::Index(k)) = data_.demonstrations.col(Eigen::Index(rng_.below(demos)));
        expert.col(Eigen::Index(m + k)) = data_.initial_expert.col(j);
        learner.col(Eigen::Index(k)) = data_.initial_learner.col(j);
        learner.col(Eigen::Index(m + k)) = instances_.col(Eigen::Index(order[start + k]));
      }
      model_.learn(expert, m, learner);
    }
  }

  LearnerSettings settings_;
  HoilData data_;
  Rollouts rollouts_;  // the copies' O_E tapes and the channel they hand over to
  Agent agent_;
  Model model_;
  ThresholdQuery query_;
  Rng rng_;
  std::uint64_t total_env_steps_;
  std::uint64_t iterations_ = 0;
  RewardNormalizer reward_normalizer_;
  Matrix<T> instances_;  // the last rollout's (O_L; action), column i = sample i
  Matrix<T> queried_;    // (O_E; action) of the answered queries
  Matrix<T> buffer_learner_, buffer_expert_;  // the query buffer's pairs, column for column
  std::size_t filled_ = 0;
  std::vector<float> domain_probability_;
  std::vector<std::size_t> chosen_;
};

}  // namespace hoil::process
