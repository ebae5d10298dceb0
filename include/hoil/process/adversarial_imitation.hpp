// Adversarial imitation on one view (GAIL, Ho & Ermon 2016; paper eq. 1 and algorithm 2 without
// weights, rejection or queries): PPO on a SingleViewEnvironment whose reward comes from a
// discriminator D trained to tell given positive instances (observation, action) from the
// policy's own. This is GAIL for pi_2 on O_L against the initial data, and the trainer of the
// auxiliary policy pi_1 on O_E against the demonstrations.
//
// Per iteration: PPO collects a rollout; its rewards become r = -log(1 - D) = softplus(z)
// (DESIGN.md), normalised into [0, 1] by running bounds; PPO updates; every
// `discriminator_every` iterations D makes one pass over the rollout in minibatches, each against
// as many positives drawn at random, on the GAIL objective, at a learning rate that decays with
// the run's progress when `decay_learning_rate` (DiscriminatorSettings). D's inputs are
// standardised with the positives' statistics (fixed at the start).
//
// Data-parallel (ppo.communicator of several ranks, every rank with the same positives): PPO as
// rl::Ppo trains it, D averages its gradients over the ranks' rollouts, the reward bounds are
// global.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/process/minibatches.hpp"
#include "hoil/process/learner_settings.hpp"
#include "hoil/process/reward_normalizer.hpp"
#include "hoil/process/rollout_instances.hpp"
#include "hoil/rl/ppo.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace hoil::process {

template <typename Env, typename PolicyNet, typename ValueNet, typename Head, typename Discriminator>
class AdversarialImitation {
  static_assert(check_network<Discriminator>());
  using Agent = rl::Ppo<Env, PolicyNet, ValueNet, Head>;
  using T = typename Agent::T;
  static constexpr std::size_t observation_size = Agent::features;
  static constexpr std::size_t action_rows = Head::action_rows;
  static_assert(Discriminator::input_size == observation_size + action_rows,
                "hoil::process::AdversarialImitation: the discriminator's input is an instance "
                "(observation, action): observation size + action size");
  static_assert(Discriminator::output_size == 1, "hoil::process::AdversarialImitation: D outputs one logit");
  static_assert(std::is_same_v<typename Discriminator::input_scalar, T>,
                "hoil::process::AdversarialImitation: D takes real-valued instances");

public:
  // `positives`: instances (observation stacked over action, one column each) that D learns to
  // call expert-like.
  AdversarialImitation(std::vector<Env> environments, Matrix<T> positives, rl::PpoSettings ppo,
                       DiscriminatorSettings settings, std::uint64_t seed, std::uint64_t total_env_steps)
      : agent_(std::move(environments), ppo, seed, total_env_steps),
        settings_(checked(settings, positives)),
        positives_(std::move(positives)),
        discriminator_(Rng::derive(seed, 10).next()),
        optimizer_(Discriminator::parameter_count, {.learning_rate = settings_.learning_rate}),
        input_normalizer_(observation_size + action_rows),
        rng_(Rng::derive(rank_seed(seed, std::uint64_t(ppo.communicator.rank())), 11)),
        total_env_steps_(total_env_steps) {
    input_normalizer_.update(positives_);
  }

  rl::PpoIteration iterate() {
    const rl::PpoIteration report = agent_.iterate([this](auto& rollout) { reward(rollout); });
    if (++iterations_ % settings_.discriminator_every == 0) {
      if (settings_.decay_learning_rate) optimizer_.schedule().set_fraction(remaining_fraction(agent_.env_steps(), total_env_steps_));
      update_discriminator();
    }
    return report;
  }

  [[nodiscard]] Agent& agent() noexcept { return agent_; }
  [[nodiscard]] Discriminator& discriminator() noexcept { return discriminator_; }

  // For checkpoints, between iterations: the agent's whole state, D with its optimiser, the
  // reward bounds, the generator and the iteration count (the positives are the constructor's).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    agent_.save_state(writer, p + "agent/");
    nn::write_parameters(writer, p + "discriminator/", discriminator_);
    optimizer_.save_state(writer, p + "discriminator_optimizer/");
    reward_normalizer_.save_state(writer, p + "reward_bounds");
    save_rng(writer, p + "rng", rng_);
    writer.add_scalar<std::uint64_t>(p + "iterations", iterations_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    auto parameters = nn::read_parameters(reader, p + "discriminator/", discriminator_);
    auto optimizer = optimizer_;
    optimizer.load_state(reader, p + "discriminator_optimizer/");
    RewardNormalizer reward_normalizer;
    reward_normalizer.load_state(reader, p + "reward_bounds");
    const Rng rng = read_rng(reader, p + "rng");
    const auto iterations = reader.scalar<std::uint64_t>(p + "iterations");
    agent_.load_state(reader, p + "agent/");  // checks all its fields before changing any
    nn::commit_parameters(discriminator_, parameters);
    optimizer_ = std::move(optimizer);
    reward_normalizer_ = reward_normalizer;
    rng_ = rng;
    iterations_ = iterations;
  }

  // D's probabilities that the instances (columns) are expert-like.
  void probabilities(const Matrix<T>& instances, std::vector<T>& out) {
    input_normalizer_.normalize(instances, normalized_);
    const Matrix<T>& z = discriminator_.forward(normalized_);
    out.resize(static_cast<std::size_t>(z.cols()));
    for (Eigen::Index b = 0; b < z.cols(); ++b) out[std::size_t(b)] = T(1) / (T(1) + std::exp(-z(0, b)));
  }

private:
  static DiscriminatorSettings checked(const DiscriminatorSettings& s, const Matrix<T>& positives) {
    if (static_cast<std::size_t>(positives.rows()) != observation_size + action_rows) {
      throw invalid_argument(hoil::detail::concat("AdversarialImitation: positive instances have ", positives.rows(),
                                                  " rows, expected observation ", observation_size, " + action ",
                                                  action_rows));
    }
    if (positives.cols() == 0) throw invalid_argument("AdversarialImitation: no positive instances");
    if (!positives.allFinite()) throw invalid_argument("AdversarialImitation: a positive instance is not finite");
    if (s.minibatch_size == 0 || s.discriminator_every == 0 || !(s.learning_rate > 0)) {
      throw invalid_argument("AdversarialImitation: minibatch_size, discriminator_every and learning_rate must be positive");
    }
    return s;
  }

  template <typename Rollout>
  void reward(Rollout& rollout) {
    // D sees the action the environment executed (Gaussian samples are clipped when stepping).
    rollout_instances(rollout, executed_action_clip<Head>(agent_.settings()), instances_);
    input_normalizer_.normalize(instances_, normalized_);
    softplus_rewards(discriminator_.forward(normalized_), rollout.rewards, reward_normalizer_, agent_.settings().communicator);
  }

  // One pass over the last rollout's instances (still in instances_).
  void update_discriminator() {
    namespace hl = hoil::loss;
    const auto n = static_cast<std::size_t>(instances_.cols());
    const std::size_t m = std::min(settings_.minibatch_size, n);
    const std::vector<std::size_t> order = shuffled_order(n, rng_);
    // Positives in columns [0, m), the policy's samples in [m, 2m): one forward and one backward
    // pass of D serve both halves of the GAIL objective.
    Matrix<T> batch(instances_.rows(), Eigen::Index(2 * m));
    std::vector<T> gradient(2 * m);
    for (std::size_t start = 0; start + m <= n; start += m) {
      for (std::size_t k = 0; k < m; ++k) {
        batch.col(Eigen::Index(k)) = positives_.col(Eigen::Index(rng_.below(std::uint64_t(positives_.cols()))));
        batch.col(Eigen::Index(m + k)) = instances_.col(Eigen::Index(order[start + k]));
      }
      discriminator_.zero_gradients();
      input_normalizer_.normalize(batch, normalized_);
      const Matrix<T>& z = discriminator_.forward(normalized_);
      const std::span<const T> z_positive(z.data(), m), z_negative(z.data() + m, m);
      std::span<T> g_positive(gradient.data(), m), g_negative(gradient.data() + m, m);
      hl::gail_discriminator_objective(hl::logits<0>(z_positive, g_positive, "D on positives"),
                                       hl::logits<1>(z_negative, g_negative, "D on the policy's samples"))
          .evaluate();
      discriminator_.backward(Eigen::Map<const Matrix<T>>(gradient.data(), 1, Eigen::Index(2 * m)));
      agent_.settings().communicator.average(discriminator_.gradients());
      optimizer_.step(discriminator_.parameters(), discriminator_.gradients());
    }
  }

  Agent agent_;
  DiscriminatorSettings settings_;
  Matrix<T> positives_;
  Discriminator discriminator_;
  nn::Adam<T, nn::ProgressDecay> optimizer_;
  rl::RunningNormalizer<T> input_normalizer_;
  RewardNormalizer reward_normalizer_;
  Rng rng_;
  Matrix<T> instances_, normalized_;
  std::uint64_t total_env_steps_;
  std::uint64_t iterations_ = 0;
};

}  // namespace hoil::process
