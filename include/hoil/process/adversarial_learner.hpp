// The HOIL learner of the adversarial family (paper section 3.2, appendix algorithms 1-2): IWRE
// and the contenders that differ from it by a policy (GAIL, IW, GAIL-Rand, IW-Rand).
//
// Construction (algorithm 1 and the appendix's pretraining): D1 and g1 learn on O_E, the
// demonstrations (positives) against the initial data (negatives), by eqs. 5 and 17; pi_2 is
// pretrained by behaviour cloning on the initial data's O_L view. D1 is then fixed, so the
// importance weights alpha = exp(z1) of the initial data (eq. 9) are its logits on their O_E view.
//
// Each iteration (algorithm 2): pi_2 collects a rollout on O_L through CoexistingView, whose O_E
// views go to the coexistence channel's store; PPO updates pi_2 on rewards
// r = softplus(z2) = -log(1 - D2), normalised into [0, 1]; the query strategy picks samples from
// D2's and g2's scores, the channel answers within the budget, and D1/g1 label the answers (see
// algorithm_policies.hpp for what each algorithm does with them); every `discriminator_every`
// iterations D2 (and g2) make one pass over the rollout, at a learning rate that decays with
// pi_2's progress (DiscriminatorSettings::decay_learning_rate), against the positives: the initial data,
// weighted or not, plus the queried samples GAIL-Rand/IW-Rand adopt and the latent
// demonstrations IWRE adopts (LearnerSettings::adopt_latent_demonstrations).
//
// Data-parallel (settings.ppo.communicator of several ranks): pi_2 as rl::Ppo trains it; D2 and
// g2 average their gradients over the ranks' rollouts; the reward bounds and the query budget
// are global; IWRE's query buffer is full when the ranks' buffers together hold query_buffer
// samples, and D2 and g2 then learn from their union, the same on every rank. D1, g1 and pi_2's
// pretraining see the same data on every rank and need no exchange.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/process/algorithm_policies.hpp"
#include "hoil/process/classifier.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/coexisting_rollouts.hpp"
#include "hoil/process/coexisting_view.hpp"
#include "hoil/process/diagnostics.hpp"
#include "hoil/process/hoil_data.hpp"
#include "hoil/process/initial_data_cloning.hpp"
#include "hoil/process/labels.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/learner_settings_check.hpp"
#include "hoil/process/minibatches.hpp"
#include "hoil/process/ppo_agent.hpp"
#include "hoil/process/preferred_actions.hpp"
#include "hoil/process/reward_normalizer.hpp"
#include "hoil/process/rollout_instances.hpp"

namespace hoil::process {

template <typename Algorithm, typename Env, typename Networks>
class AdversarialLearner {
  static_assert(check_heterogeneous_environment<Env>());
  using View = CoexistingView<Env>;
  using ExpertSpace = typename Env::expert_space;
  using LearnerClassifier = Classifier<typename Networks::learner_discriminator>;

public:
  using Agent = PpoAgent<View, Networks>;
  using T = typename Agent::T;
  static constexpr std::size_t expert_size = ExpertSpace::flat_size();
  static constexpr std::size_t learner_size = Env::learner_space::flat_size();
  static constexpr std::size_t action_rows = Networks::head::action_rows;
  static constexpr bool weighted = Algorithm::weighting::importance;
  static constexpr bool rejecting = Algorithm::rejection::selective;
  using Query = typename Algorithm::query;
  static_assert(check_query_strategy<Query>());  // a user's strategy: names the select() it needs
  using Labels = typename Algorithm::labels;
  static constexpr bool querying = !std::is_same_v<Labels, NoLabels>;
  static_assert(querying != std::is_same_v<Query, NeverQuery>,
                "hoil::process::AdversarialLearner: an algorithm queries (a strategy other than NeverQuery) "
                "exactly when it uses labels (other than NoLabels)");
  static_assert(!std::is_same_v<Query, RejectionQuery> || rejecting,
                "hoil::process::AdversarialLearner: RejectionQuery needs g2 (SelectiveRejection)");
  static_assert(std::is_same_v<T, float>, "hoil::process::AdversarialLearner: networks in float");

  // `environments`: pi_2's copies (their number and `settings.ppo.threads` set the parallelism);
  // `total_env_steps` sizes the learning-rate schedule and finished().
  AdversarialLearner(std::vector<Env> environments, HoilData data, const LearnerSettings& settings, std::uint64_t seed,
                     std::uint64_t total_env_steps)
      : settings_((check_expert_pretraining(settings, true), checked_learner_settings(settings))),
        data_(validated(std::move(data), expert_size, learner_size, action_rows)),
        rollouts_(environments.size(), querying ? settings_.budget : QueryBudget::none()),
        agent_(rollouts_.attach(std::move(environments)), settings_.ppo, seed, total_env_steps),
        query_(make_query(settings_)),
        d1_(Rng::derive(seed, 20).next(), settings_.expert_pretraining.learning_rate, expert_reference(data_)),
        g1_(Rng::derive(seed, 21).next(), settings_.expert_pretraining.learning_rate, d1_.input_statistics()),
        d2_(Rng::derive(seed, 22).next(), settings_.discriminator.learning_rate, data_.initial_learner),
        g2_(Rng::derive(seed, 23).next(), settings_.discriminator.learning_rate, d2_.input_statistics()),
        rng_(Rng::derive(rank_seed(seed, std::uint64_t(settings_.ppo.communicator.rank())), 24)),
        seed_(seed),
        total_env_steps_(total_env_steps),
        positives_(data_.initial_learner) {
    d2_.share_updates(settings_.ppo.communicator);
    g2_.share_updates(settings_.ppo.communicator);
    rollouts_.channel().share_budget(settings_.ppo.communicator);
    pretrain_expert_side(Rng::derive(seed, 25));
    const Matrix<T>& z1 = d1_.logits(data_.initial_expert);
    positive_d1_logits_.assign(z1.data(), z1.data() + z1.size());
    pretrain_learner_side(Rng::derive(seed, 27));
    pretrain_policy(agent_, data_.initial_learner, settings_.policy_pretraining, seed);
  }

  LearnerIteration iterate() {
    const auto learn = [this](LearnerIteration& report) {
      decay_learner_side();
      if constexpr (querying) query_and_label();
      if (settings_.diagnostics_every != 0 && (iterations_ % settings_.diagnostics_every) == 0) {
        report.regions = diagnose();
      }
      if (++iterations_ % settings_.discriminator.discriminator_every == 0) {
        update_discriminator(instances_, rng_, LearnerClassifier::Batch::own);
      }
    };
    return ppo_iteration(rollouts_, agent_, [this](auto& rollout) { reward(rollout); }, learn);
  }

  [[nodiscard]] bool finished() const noexcept { return agent_.env_steps() >= total_env_steps_; }
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return agent_.env_steps(); }
  [[nodiscard]] std::uint64_t queries() const noexcept { return rollouts_.channel().queries(); }
  [[nodiscard]] const typename CoexistingRollouts<Env>::Channel& channel() const noexcept {
    return rollouts_.channel();
  }
  [[nodiscard]] Agent& agent() noexcept { return agent_; }

  // pi_2's deterministic policy on O_L: each episode's environment return.
  std::vector<double> evaluate(Env environment, std::size_t episodes, std::uint64_t seed) {
    return agent_.evaluate(View(std::move(environment)), episodes, seed);
  }
  // pi_2's deterministic action on one O_L observation (for recording its occupancy).
  auto act(const typename Env::learner_space::value_type& observation) { return deterministic_action(agent_, observation); }
  void save_policy(const std::filesystem::path& path) const { agent_.save_policy(path); }

  // The H/O/N figures of the last rollout, computed now: the same as iterate() reports for it
  // with diagnostics_every 1, since D1 and g1 are fixed and D2's and g2's probabilities are
  // those the queries used. Empty before the first iteration, and after load_state until the
  // next (the last rollout is not part of the state). A run that shows the figures only now and
  // then (a metrics row per evaluation) asks here instead of paying for them every iteration.
  [[nodiscard]] std::optional<RegionFigures> last_rollout_regions() {
    if (instances_.cols() == 0) return std::nullopt;
    return diagnose();
  }

  // For checkpoints, between iterations: pi_2 (rl::Ppo's whole state), the four classifiers,
  // D2's positives with their D1 logits, the query buffer, the reward bounds, the generator,
  // and the channel's counts. The data and the settings are the constructor's. Every field is
  // checked before anything changes.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    agent_.save_state(writer, p + "pi2/");
    d1_.save_state(writer, p + "d1/");
    g1_.save_state(writer, p + "g1/");
    d2_.save_state(writer, p + "d2/");
    g2_.save_state(writer, p + "g2/");
    save_rng(writer, p + "rng", rng_);
    writer.add_scalar<std::uint64_t>(p + "iterations", iterations_);
    reward_normalizer_.save_state(writer, p + "reward_bounds");
    writer.add_scalar<std::uint64_t>(p + "positive_count", std::uint64_t(positives_.cols()));
    writer.add<T>(p + "positives", std::span<const T>(positives_.data(), std::size_t(positives_.size())));
    writer.add<T>(p + "positive_d1_logits", positive_d1_logits_);
    std::vector<std::uint8_t> labels(buffer_labels_.size());
    std::ranges::transform(buffer_labels_, labels.begin(), [](Region r) { return std::uint8_t(int(r) + 1); });
    writer.add<std::uint8_t>(p + "buffer_labels", labels);
    writer.add<T>(p + "buffer", std::span<const T>(buffer_.data(), std::size_t(buffer_.size())));
    rollouts_.channel().save_state(writer, p + "channel/");
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    const auto rows = std::size_t(positives_.rows());
    const std::size_t initial = std::size_t(data_.initial_learner.cols());
    // The staged learner side: classifiers, pools and counts are checked before pi_2 loads.
    auto d1 = d1_, g1 = g1_, d2 = d2_, g2 = g2_;
    d1.load_state(reader, p + "d1/");
    g1.load_state(reader, p + "g1/");
    d2.load_state(reader, p + "d2/");
    g2.load_state(reader, p + "g2/");
    const Rng rng = read_rng(reader, p + "rng");
    const auto iterations = reader.scalar<std::uint64_t>(p + "iterations");
    RewardNormalizer reward_normalizer;
    reward_normalizer.load_state(reader, p + "reward_bounds");
    const auto positive_count = read_count(reader, p + "positive_count", std::uint64_t(1) << 40);
    if (positive_count < initial) {
      reader.fail_field(p + "positive_count", hoil::detail::concat("is ", positive_count, "; D2 starts with the ", initial,
                                                                   " initial-data instances"));
    }
    const auto positives = reader.finite_values<T>(p + "positives", positive_count * rows);
    auto positive_d1_logits = reader.finite_values<T>(p + "positive_d1_logits", positive_count);
    const auto labels = reader.values<std::uint8_t>(p + "buffer_labels");
    if (labels.size() >= std::max<std::size_t>(settings_.query_buffer, 1)) {
      reader.fail_field(p + "buffer_labels", hoil::detail::concat("holds ", labels.size(), " labels; the buffer empties at ",
                                                                  settings_.query_buffer));
    }
    const auto buffer = reader.finite_values<T>(p + "buffer", labels.size() * rows);
    std::vector<Region> buffer_labels(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] > 2) reader.fail_field(p + "buffer_labels", hoil::detail::concat("[", i, "] is ", int(labels[i]), "; expected 0, 1 or 2"));
      buffer_labels[i] = Region(int(labels[i]) - 1);
    }
    typename CoexistingRollouts<Env>::Channel channel(rollouts_.channel().budget());
    channel.load_state(reader, p + "channel/");
    agent_.load_state(reader, p + "pi2/");  // checks all its fields before changing any

    d1_ = std::move(d1);
    g1_ = std::move(g1);
    d2_ = std::move(d2);
    g2_ = std::move(g2);
    rng_ = rng;
    iterations_ = iterations;
    reward_normalizer_ = reward_normalizer;
    positives_ = Eigen::Map<const Matrix<T>>(positives.data(), Eigen::Index(rows), Eigen::Index(positive_count));
    positive_d1_logits_ = std::move(positive_d1_logits);
    buffer_ = Eigen::Map<const Matrix<T>>(buffer.data(), Eigen::Index(rows), Eigen::Index(labels.size()));
    buffer_labels_ = std::move(buffer_labels);
    rollouts_.channel().load_state(reader, p + "channel/");
    instances_.resize(instances_.rows(), 0);  // no last rollout (last_rollout_regions)
  }

  // sigmoid(D1), sigmoid(g1) of O_E instances and sigmoid(D2), sigmoid(g2) of O_L instances.
  void expert_side(const Matrix<T>& instances, std::vector<float>& d1, std::vector<float>& g1) {
    on_expert_side([&] { d1_.probabilities(instances, d1); }, [&] { g1_.probabilities(instances, g1); });
  }
  void learner_side(const Matrix<T>& instances, std::vector<float>& d2, std::vector<float>& g2) {
    d2_.probabilities(instances, d2);
    coverage(instances, g2);
  }

  // With discrete actions: D1's preferred action on (at most `sample` of) the demonstrations,
  // against the expert's own (preferred_actions.hpp). D1 is fixed after pretraining.
  [[nodiscard]] PreferredActions expert_discriminator_preferences(std::size_t sample = preferred_actions_sample)
    requires(!Networks::head::continuous)
  {
    return preferred_actions<T>(data_.demonstrations, Networks::head::output_size,
                                [this](const Matrix<T>& batch) -> const Matrix<T>& { return d1_.logits(batch); }, sample);
  }

  // This rank's last rollout as (O_L; action) instances, column i = sample i, in the order
  // last_rollout_preferences looks at them. No columns before the first rollout, or after
  // load_state until the next.
  [[nodiscard]] const Matrix<T>& last_rollout_instances() const noexcept { return instances_; }

  // With discrete actions, on this rank's last rollout (evaluation only, as the H/O/N figures):
  // D2's preferred action on (at most `sample` of) its samples' O_L views, D1's on the same
  // samples' hidden O_E views, and how often the two agree. D2 learns from what D1 labels; this
  // says whether it took D1's preferences between actions too. D2 is taken as it is now, after
  // any update on this rollout. Empty as last_rollout_regions is.
  struct RolloutPreferences {
    PreferredActions d2, d1;
    double d2_agrees_with_d1 = 0;
  };
  [[nodiscard]] std::optional<RolloutPreferences> last_rollout_preferences(std::size_t sample = preferred_actions_sample)
    requires(!Networks::head::continuous)
  {
    if (instances_.cols() == 0) return std::nullopt;
    load_hidden_expert_views();
    constexpr std::size_t actions = Networks::head::output_size;
    RolloutPreferences p{
        .d2 = preferred_actions<T>(instances_, actions, [this](const Matrix<T>& batch) -> const Matrix<T>& { return d2_.logits(batch); }, sample),
        .d1 = preferred_actions<T>(hidden_, actions, [this](const Matrix<T>& batch) -> const Matrix<T>& { return d1_.logits(batch); }, sample)};
    p.d2_agrees_with_d1 = preference_agreement(p.d2, p.d1);
    return p;
  }

private:
  static Query make_query(const LearnerSettings& s) {
    if constexpr (std::is_same_v<Query, RandomQuery>) {
      // Spend the budget at the rate its ratio allows (an absolute budget: as fast as it lasts).
      return RandomQuery{.probability = s.budget.is_ratio() ? s.budget.fraction() : 1.0};
    } else if constexpr (std::is_same_v<Query, RejectionQuery>) {
      return RejectionQuery{.discriminator_threshold = s.query_threshold,
                            .coverage_threshold = s.query_threshold,
                            .fill_budget = s.query_fill_budget};
    } else if constexpr (std::is_same_v<Query, ThresholdQuery>) {
      return ThresholdQuery{.threshold = s.query_threshold};
    } else {
      return Query{};
    }
  }

  // D2's and g2's learning rate for this iteration's updates (DiscriminatorSettings::decay_learning_rate).
  void decay_learner_side() {
    if (!settings_.discriminator.decay_learning_rate) return;
    const double fraction = remaining_fraction(agent_.env_steps(), total_env_steps_);
    d2_.set_learning_rate_fraction(fraction);
    g2_.set_learning_rate_fraction(fraction);
  }

  // D1 and g1 are separate networks that share no state: first() and second() run at once on
  // pi_2's pool when it has two threads or more (settings.ppo.threads), else one after the
  // other. Each network computes what it would alone, so the results do not depend on it.
  template <typename First, typename Second>
  void on_expert_side(First&& first, Second&& second) {
    agent_.thread_pool().for_each_index(2, [&](std::size_t task) { task == 0 ? first() : second(); });
  }

  // Algorithm 1: D1 by eq. 5 and g1 by eq. 17, demonstrations (positives) against initial data.
  void pretrain_expert_side(Rng rng) {
    namespace hl = hoil::loss;
    const auto& s = settings_.expert_pretraining;
    const auto demos = std::uint64_t(data_.demonstrations.cols()), initial = std::uint64_t(data_.initial_expert.cols());
    const auto [m, steps] = expert_side_draws(s.epochs, s.minibatch_size, demos, initial);
    Matrix<T> batch(Eigen::Index(expert_size + action_rows), Eigen::Index(2 * m));
    std::vector<T> d_gradient(2 * m), g_gradient(2 * m);
    for (std::size_t step = 0; step < steps; ++step) {
      for (std::size_t k = 0; k < m; ++k) {
        batch.col(Eigen::Index(k)) = data_.demonstrations.col(Eigen::Index(rng.below(demos)));
        batch.col(Eigen::Index(m + k)) = data_.initial_expert.col(Eigen::Index(rng.below(initial)));
      }
      const Matrix<T>* z = nullptr;
      const Matrix<T>* s1 = nullptr;
      on_expert_side([&] { z = &d1_.forward(batch); }, [&] { s1 = &g1_.forward(batch); });
      hl::iwre_d1_g1_objective(hl::logits<0>(std::span(z->data(), m), std::span(d_gradient).first(m), "D1 on demonstrations"),
                               hl::logits<1>(std::span(z->data() + m, m), std::span(d_gradient).last(m), "D1 on initial data"),
                               hl::logits<2>(std::span(s1->data(), m), std::span(g_gradient).first(m), "g1 on demonstrations"),
                               hl::logits<3>(std::span(s1->data() + m, m), std::span(g_gradient).last(m), "g1 on initial data"),
                               settings_.rejection)
          .evaluate();
      on_expert_side([&] { d1_.learn(d_gradient); }, [&] { g1_.learn(g_gradient); });
    }
  }

  // sigmoid(g2) of O_L instances, or 1 for each without a rejection model (all count as covered).
  void coverage(const Matrix<T>& instances, std::vector<float>& g2) {
    if constexpr (rejecting) g2_.probabilities(instances, g2);
    else g2.assign(std::size_t(instances.cols()), 1.0f);
  }

  // The rollout's instances (O_L; executed action) become D2's negatives, and their rewards
  // softplus(z2). d2_probability_ = sigmoid(z2) and g2_probability_ are kept for the queries and
  // the H/O/N figures; a full query buffer that trains D2 and g2 refreshes them.
  template <typename Rollout>
  void reward(Rollout& rollout) {
    rollout_instances(rollout, executed_action_clip<typename Networks::head>(agent_.settings()), instances_);
    const Matrix<T>& z2 = d2_.forward(instances_);
    softplus_rewards(z2, rollout.rewards, reward_normalizer_, settings_.ppo.communicator);
    sigmoid_probabilities(z2, d2_probability_);
    coverage(instances_, g2_probability_);
  }

  void query_and_label() {
    const QueryScores scores{.discriminator = d2_probability_,
                             .coverage = rejecting ? std::span<const float>(g2_probability_) : std::span<const float>()};
    auto& channel = rollouts_.channel();
    select_granted(query_, scores, std::size_t(instances_.cols()), channel, rng_, chosen_);
    if (!chosen_.empty()) {
      const std::size_t answered = query_instances(rollouts_, std::span<const std::size_t>(chosen_),
                                                   MatrixRef<T>(instances_.bottomRows(Eigen::Index(action_rows))), queried_);
      if constexpr (std::is_same_v<Labels, ExpertLikePositives>) adopt_expert_like(answered);
      else label_regions(answered);
    }
    if constexpr (!std::is_same_v<Labels, ExpertLikePositives>) learn_when_buffer_full();
  }

  // GAIL-Rand, IW-Rand (appendix, query efficiency): D1 > 0.5 on the O_E view makes the sample a
  // positive of D2 (its importance weight from the same D1 logit).
  void adopt_expert_like(std::size_t answered) {
    const Matrix<T>& z1 = d1_.logits(queried_);
    adopted_.clear();
    for (std::size_t k = 0; k < answered; ++k) {
      if (z1(0, Eigen::Index(k)) > 0) adopted_.push_back(k);  // sigmoid(z1) > 0.5
    }
    adopt(z1);
  }

  // The queried samples adopted_ (indices into chosen_ and into `d1_logits`' columns) join D2's
  // positives, growing the pool once per call rather than once per sample.
  void adopt(const Matrix<T>& d1_logits) {
    const Eigen::Index first = positives_.cols();
    positives_.conservativeResize(Eigen::NoChange, first + Eigen::Index(adopted_.size()));
    for (std::size_t j = 0; j < adopted_.size(); ++j) {
      positives_.col(first + Eigen::Index(j)) = instances_.col(Eigen::Index(chosen_[adopted_[j]]));
      positive_d1_logits_.push_back(d1_logits(0, Eigen::Index(adopted_[j])));
    }
  }

  // IWRE (algorithm 2, lines 6-7): the label <I(D1), g1> of the O_E view goes to the query
  // buffer with the O_L instance; a full buffer trains D2 and g2 (learn_from_labels). With
  // settings.adopt_latent_demonstrations, a latent demonstration (H) also joins D2's positives,
  // weighted by its D1 logit, so that the next updates, which see it among pi_2's samples
  // (negatives), do not undo what its label taught D2.
  void label_regions(std::size_t answered) {
    const Matrix<T>* d1_logits = nullptr;
    on_expert_side([&] { d1_logits = &d1_.logits(queried_); }, [&] { g1_.probabilities(queried_, g1_probability_); });
    const Matrix<T>& z1 = *d1_logits;
    const Eigen::Index first = buffer_.cols();
    buffer_.conservativeResize(instances_.rows(), first + Eigen::Index(answered));
    adopted_.clear();
    for (std::size_t k = 0; k < answered; ++k) {
      const double d1 = 1 / (1 + std::exp(-double(z1(0, Eigen::Index(k)))));
      const Region label = region_of(d1, g1_probability_[k]);
      buffer_.col(first + Eigen::Index(k)) = instances_.col(Eigen::Index(chosen_[k]));
      buffer_labels_.push_back(label);
      if (label == Region::latent && settings_.adopt_latent_demonstrations) adopted_.push_back(k);
    }
    adopt(z1);
  }

  // A full query buffer (of all ranks together) trains D2 and g2, then empties; the rollout's
  // learner-side probabilities are then recomputed with the new D2 and g2.
  void learn_when_buffer_full() {
    const parallel::Communicator& group = settings_.ppo.communicator;
    if (group.alone()) {
      if (buffer_labels_.size() < settings_.query_buffer) return;
      learn_from_labels(buffer_, buffer_labels_, rng_, LearnerClassifier::Batch::own);
    } else {
      const std::uint64_t held = buffer_labels_.size();
      const std::vector<std::uint64_t> all_held = group.gather(std::span<const std::uint64_t>(&held, 1));
      if (std::accumulate(all_held.begin(), all_held.end(), std::uint64_t(0)) < settings_.query_buffer) return;
      Matrix<T> buffer;
      std::vector<Region> labels;
      gather_buffers(all_held, buffer, labels);
      // The same stream on every rank, so that every rank takes the same steps.
      Rng shared = Rng::derive(seed_, 5000 + iterations_);
      learn_from_labels(buffer, labels, shared, LearnerClassifier::Batch::same_on_every_rank);
    }
    buffer_.resize(instances_.rows(), 0);
    buffer_labels_.clear();
    learner_side(instances_, d2_probability_, g2_probability_);
  }

  // The ranks' query buffers end to end, in rank order (each sent padded to the largest).
  void gather_buffers(const std::vector<std::uint64_t>& held, Matrix<T>& buffer, std::vector<Region>& labels) const {
    const parallel::Communicator& group = settings_.ppo.communicator;
    const std::size_t rows = std::size_t(instances_.rows()), widest = std::size_t(*std::ranges::max_element(held));
    std::vector<T> mine(widest * (rows + 1), T(0));
    std::copy(buffer_.data(), buffer_.data() + buffer_.size(), mine.begin());
    for (std::size_t k = 0; k < buffer_labels_.size(); ++k) mine[widest * rows + k] = T(int(buffer_labels_[k]));
    const std::vector<T> all = group.gather(std::span<const T>(mine));
    buffer.resize(Eigen::Index(rows), Eigen::Index(std::accumulate(held.begin(), held.end(), std::uint64_t(0))));
    labels.clear();
    Eigen::Index column = 0;
    for (std::size_t r = 0; r < held.size(); ++r) {
      const T* part = all.data() + r * mine.size();
      for (std::size_t k = 0; k < held[r]; ++k, ++column) {
        buffer.col(column) = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>(part + k * rows, Eigen::Index(rows));
        labels.push_back(Region(int(part[widest * rows + k])));
      }
    }
  }

  // D2 and g2 towards the buffer's labels (Algorithm 2, line 7: "update D2 and g2 by eq. 17
  // using the instance and the label"): H and N samples enter eq. 17 with per-sample targets for
  // D2 (1 for H, 0 for N) and g2 as their rejection model; O samples teach g2 to abstain (target
  // 0), not D2. DESIGN.md reads H and N as "covered" too; here they teach g2 so only through
  // eq. 17 (its covered risk and its coverage penalty), with no target of their own. A build
  // that added one (g2 towards 1 on H and N) gave IWRE on Hopper 651.3 +- 460.8 (2M steps,
  // seeds 1-5, mean final return) against 751.9 +- 501.5, spending 0.060 of a 0.1 budget
  // instead of 0.044.
  void learn_from_labels(const Matrix<T>& buffer, const std::vector<Region>& buffer_labels, Rng& rng,
                         typename LearnerClassifier::Batch batch_kind) {
    namespace hl = hoil::loss;
    const std::size_t n = buffer_labels.size();
    const std::size_t m = std::min(settings_.discriminator.minibatch_size, n);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    Matrix<T> batch(buffer.rows(), Eigen::Index(m));
    std::vector<T> targets, d_gradient(m), g_gradient(m);
    for (std::size_t epoch = 0; epoch < settings_.query_epochs; ++epoch) {
      shuffle(order, rng);
      for (std::size_t start = 0; start + m <= n; start += m) {
        // Covered samples (H, N) first, then the observed ones (O).
        std::size_t covered = 0;
        targets.clear();
        for (std::size_t k = 0; k < m; ++k) {
          if (buffer_labels[order[start + k]] == Region::observed) continue;
          batch.col(Eigen::Index(covered++)) = buffer.col(Eigen::Index(order[start + k]));
          targets.push_back(buffer_labels[order[start + k]] == Region::latent ? T(1) : T(0));
        }
        for (std::size_t k = 0, o = covered; k < m; ++k) {
          if (buffer_labels[order[start + k]] == Region::observed) batch.col(Eigen::Index(o++)) = buffer.col(Eigen::Index(order[start + k]));
        }
        const Matrix<T>& z2 = d2_.forward(batch);
        const Matrix<T>& s2 = g2_.forward(batch);
        const std::span<const T> z(z2.data(), m), s(s2.data(), m);
        const std::span<T> dz(d_gradient), ds(g_gradient);
        std::fill(dz.begin(), dz.end(), T(0));
        if (covered > 0 && covered < m) {
          (hl::means_plus_rejection_loss(settings_.rejection,
                                         hl::covered(hl::bce(hl::logits<0>(z.first(covered), dz.first(covered), "D2 on labelled H/N"),
                                                             hl::constant(std::span<const T>(targets), "H/N targets")),
                                                     hl::logits<1>(s.first(covered), ds.first(covered), "g2 on labelled H/N"))) +
           hl::mean(hl::bce(hl::logits<2>(s.subspan(covered), ds.subspan(covered), "g2 on labelled O"),
                            hl::class_label::negative)))
              .evaluate();
        } else if (covered == m) {
          hl::means_plus_rejection_loss(settings_.rejection,
                                        hl::covered(hl::bce(hl::logits<0>(z, dz, "D2 on labelled H/N"),
                                                            hl::constant(std::span<const T>(targets), "H/N targets")),
                                                    hl::logits<1>(s, ds, "g2 on labelled H/N")))
              .evaluate();
        } else {
          hl::mean(hl::bce(hl::logits<0>(s, ds, "g2 on labelled O"), hl::class_label::negative)).evaluate();
        }
        d2_.learn(d_gradient, batch_kind);
        g2_.learn(g_gradient, batch_kind);
      }
    }
  }

  // D2 (and g2) before pi_2's training. Appendix: "D_w2, pi_2, and the encoder (for TPIL/GAMA)
  // were pretrained for 100 epochs for all methods using evolving data". Each epoch is one pass
  // of the training's update (eq. 9, and eq. 17 for IWRE) with the initial data's O_L instances
  // in the place of pi_2's samples, which pi_2, cloned on those instances, starts out as. Against
  // the weighted positives (IWRE, IW) D2 then learns w / (1 + w) on O_L, w the clipped weight
  // min(alpha, bound) over its batch mean: D1's view of which of pi_1's samples are expert-like.
  // Unweighted (GAIL), positives and negatives are the same data and D2 is only drawn towards
  // 1/2. The same draws on every rank, so no rank waits for another's gradients.
  void pretrain_learner_side(Rng rng) {
    for (std::size_t epoch = 0; epoch < settings_.d2_pretraining_epochs; ++epoch) {
      update_discriminator(data_.initial_learner, rng, LearnerClassifier::Batch::same_on_every_rank);
    }
  }

  // One pass over `negatives` (pi_2's samples: the last rollout): minibatches of m of them
  // against m positives drawn at random, in one forward pass of D2 (and g2) over the 2m columns.
  void update_discriminator(const Matrix<T>& negatives, Rng& rng, typename LearnerClassifier::Batch batch_kind) {
    namespace hl = hoil::loss;
    const auto n = std::size_t(negatives.cols());
    const std::size_t m = std::min(settings_.discriminator.minibatch_size, n);
    const std::vector<std::size_t> order = shuffled_order(n, rng);
    Matrix<T> batch(negatives.rows(), Eigen::Index(2 * m));
    std::vector<T> d_gradient(2 * m), g_gradient(2 * m), z1(m);
    const auto pool = std::uint64_t(positives_.cols());
    for (std::size_t start = 0; start + m <= n; start += m) {
      for (std::size_t k = 0; k < m; ++k) {
        const auto j = rng.below(pool);
        batch.col(Eigen::Index(k)) = positives_.col(Eigen::Index(j));
        z1[k] = positive_d1_logits_[j];
        batch.col(Eigen::Index(m + k)) = negatives.col(Eigen::Index(order[start + k]));
      }
      const std::span<T> dz(d_gradient);
      if constexpr (rejecting) {
        const Matrix<T>& s2 = g2_.forward(batch);
        const Matrix<T>& z2 = d2_.forward(batch);
        const std::span<T> ds(g_gradient);
        hl::iwre_d2_g2_objective(hl::logits<0>(std::span(z2.data(), m), dz.first(m), "D2 on positives"),
                                 hl::logits<1>(std::span(z2.data() + m, m), dz.last(m), "D2 on pi_2's samples"),
                                 hl::logits<2>(std::span(s2.data(), m), ds.first(m), "g2 on positives"),
                                 hl::logits<3>(std::span(s2.data() + m, m), ds.last(m), "g2 on pi_2's samples"),
                                 std::span<const T>(z1),
                                 loss::iwre_d2_options<T>{.weight_bound = settings_.weight_bound, .rejection = settings_.rejection})
            .evaluate();
        g2_.learn(g_gradient, batch_kind);
      } else {
        const Matrix<T>& z2 = d2_.forward(batch);
        const auto on_positives = hl::logits<0>(std::span(z2.data(), m), dz.first(m), "D2 on positives");
        const auto on_negatives = hl::logits<1>(std::span(z2.data() + m, m), dz.last(m), "D2 on pi_2's samples");
        if constexpr (weighted) {
          hl::iw_discriminator_objective(on_positives, on_negatives, std::span<const T>(z1), settings_.weight_bound).evaluate();
        } else {
          hl::gail_discriminator_objective(on_positives, on_negatives).evaluate();
        }
      }
      d2_.learn(d_gradient, batch_kind);
    }
  }

  // The H/O/N figures of this rollout: the learner's side I[D2] g2 on O_L against the expert's
  // side I[D1] g1 on the hidden O_E view (evaluation only; nothing here reaches pi_2, D2 or g2).
  // The learner's side is that of D2 and g2 as they are now (reward(), learn_when_buffer_full()).
  RegionFigures diagnose() {
    const std::vector<ExpertViewHandle>& handles = rollouts_.handles();
    load_hidden_expert_views();
    expert_side(hidden_, d1_probability_, g1_probability_);
    expert_regions_.resize(handles.size());
    learner_regions_.resize(handles.size());
    for (std::size_t i = 0; i < handles.size(); ++i) {
      expert_regions_[i] = region_of(d1_probability_[i], g1_probability_[i]);
      learner_regions_[i] = region_of(d2_probability_[i], g2_probability_[i]);
    }
    return region_figures(expert_regions_, learner_regions_);
  }

  // hidden_ = the last rollout's (O_E; action) instances, past the channel's budget (evaluation only).
  void load_hidden_expert_views() {
    hidden_expert_instances(rollouts_.channel(), std::span<const ExpertViewHandle>(rollouts_.handles()),
                            MatrixRef<T>(instances_.bottomRows(Eigen::Index(action_rows))), hidden_);
  }

  LearnerSettings settings_;
  HoilData data_;
  CoexistingRollouts<Env> rollouts_;  // the copies' O_E tapes and the channel they hand over to
  Agent agent_;
  Query query_;
  Classifier<typename Networks::expert_discriminator> d1_, g1_;
  LearnerClassifier d2_, g2_;
  Rng rng_;                  // this rank's: query selection, D2's minibatches
  std::uint64_t seed_;       // the run's, the same on every rank
  std::uint64_t total_env_steps_;
  std::uint64_t iterations_ = 0;
  RewardNormalizer reward_normalizer_;
  Matrix<T> positives_;                  // D2's positives: the initial data's O_L instances, then adopted queries
  std::vector<T> positive_d1_logits_;    // D1's logit on each positive's O_E view (alpha = exp(z1))
  Matrix<T> instances_;                  // the last rollout's (O_L; action), column i = sample i
  Matrix<T> buffer_;                     // IWRE's query buffer: labelled O_L instances
  std::vector<Region> buffer_labels_;
  std::vector<float> d1_probability_, g1_probability_, d2_probability_, g2_probability_;
  std::vector<std::size_t> chosen_;
  std::vector<std::size_t> adopted_;  // of chosen_, the samples joining D2's positives this iteration
  Matrix<T> queried_, hidden_;
  std::vector<Region> expert_regions_, learner_regions_;
};

}  // namespace hoil::process
