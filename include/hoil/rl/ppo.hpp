// Proximal policy optimisation (Schulman et al. 2017) on any single-view Environment and any
// networks that model hoil::Network, with a Gaussian or categorical action head.
//
// One iteration collects `rollout_steps` steps from each of the N environment copies, lets an
// optional reward model replace the environment's rewards (adversarial imitation plugs in here),
// computes GAE(lambda) advantages, and makes `epochs` passes of minibatch updates of the loss
//   clipped surrogate + c_v * value error - c_H * entropy        (hoil::loss::ppo_objective)
// with advantages normalised per minibatch, the global gradient norm clipped, and Adam's learning
// rate decayed linearly to zero over the run. Observations in floating point are standardised
// by a running normaliser (updated while collecting); byte observations go to the network as
// they are (ByteInput scales them), or, to networks of real-valued input, as floating point,
// standardised like the others (a console's RAM: its bytes are positions and counters, whose
// useful differences are a few units out of 255).
//
// Data-parallel training (PpoSettings::communicator, a group of N processes): each rank steps
// its own copies with its own random streams (the networks start from the same seed on every
// rank); after each rollout the observation and return statistics are merged over the ranks;
// each minibatch's gradient is averaged over the ranks before clipping and Adam's step. So N
// ranks train one model on N times the samples per update, and keep it bitwise the same on every
// rank. env_steps count all ranks' steps. Alone (the default), none of this runs.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/thread_pool.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/learning_rate.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/rl/evaluate.hpp"
#include "hoil/rl/gae.hpp"
#include "hoil/rl/gradient_clipping.hpp"
#include "hoil/rl/policy_environment.hpp"
#include "hoil/rl/policy_head.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace hoil::rl {

struct PpoSettings {
  std::size_t rollout_steps = 2048;  // per environment copy (SB3's n_steps)
  std::size_t minibatch_size = 64;
  std::size_t epochs = 10;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;
  double value_coefficient = 0.5;
  double entropy_coefficient = 0.0;
  double learning_rate = 3e-4;
  bool decay_learning_rate = true;  // linearly to zero over the run
  double max_gradient_norm = 0.5;
  bool normalize_advantages = true;
  bool normalize_observations = true;  // observations fed to networks of real-valued input
  // Rewards divided by the running standard deviation of the discounted return and clipped to
  // +-10 (SB3's VecNormalize with norm_reward); applied after any reward model.
  bool normalize_rewards = false;
  double action_clip = 1.0;            // Gaussian actions are clipped to [-clip, clip] when stepping
  double initial_log_std = 0.0;
  // Environment copies are stepped in parallel (the HOIL learners also run D1 and g1 at once on
  // these threads); results do not depend on it.
  std::size_t threads = 1;
  // The processes that train this model together (hoil/parallel/mpi.hpp); every rank must use
  // the same settings and seed. Default: this process alone.
  parallel::Communicator communicator{};
};

// What one iteration did, for progress output and metrics files.
struct PpoIteration {
  std::uint64_t iteration = 0;
  std::uint64_t env_steps = 0;  // of every rank
  double wall_seconds = 0;
  std::size_t episodes_finished = 0;  // in this iteration, on every rank
  double episode_return_mean = std::nan("");  // environment reward, over the episodes finished
  double mean_reward = 0;  // of the rewards PPO trained on (after any reward model), this rank's
  double policy_loss = 0;  // the whole PPO loss, averaged over minibatches
  double gradient_norm = 0;  // before clipping, averaged
  // Over every sample of every minibatch of this rank, measured before its minibatch's step
  // (SB3's diagnostics): the share whose ratio r = pi_new / pi_old left [1 - clip, 1 + clip], and
  // the mean of (r - 1) - log r, an estimate of KL(pi_old || pi_new). In the first epoch's first
  // minibatch r is 1, up to rounding. NaN in the reports of learners that run no PPO update
  // (BC, LBC, GAMA).
  double clip_fraction = std::nan("");
  double approx_kl = std::nan("");
  double learning_rate = 0;
};

// The rollout as a reward model sees it: observations (raw, one column per step, time-major
// t * N + n), actions, and the environment's rewards, which it may overwrite.
template <typename Obs, typename T>
struct RolloutView {
  const Matrix<Obs>& observations;
  const Matrix<T>& actions;
  std::span<T> rewards;
};

// The default reward model: the environment's own reward.
struct EnvironmentReward {
  template <typename View>
  void operator()(const View&) const noexcept {}
};

template <typename Env, typename PolicyNet, typename ValueNet, typename Head>
class Ppo {
  static_assert(check_network<PolicyNet>() && check_network<ValueNet>());
  static_assert(SingleViewEnvironment<Env>,
                "hoil::rl::Ppo: Env must model hoil::SingleViewEnvironment (observation_space, action_space, "
                "reset(seed), step(action) -> StepResult, observation() const)");
  using Space = typename Env::observation_space;
  using Element = typename Space::element_type;

public:
  using T = typename PolicyNet::scalar_type;
  using Input = typename PolicyNet::input_scalar;
  static_assert(std::is_same_v<typename ValueNet::scalar_type, T> && std::is_same_v<typename Head::scalar_type, T>,
                "hoil::rl::Ppo: policy, value network and head must use one scalar type");
  static_assert(std::is_same_v<typename ValueNet::input_scalar, Input> &&
                    (std::is_same_v<Element, Input> || (std::is_integral_v<Element> && std::is_floating_point_v<Input>)),
                "hoil::rl::Ppo: the networks' input scalar must be the observation's element type, or floating "
                "point for integer observations");
  static_assert(PolicyNet::input_size == Space::flat_size() && ValueNet::input_size == Space::flat_size(),
                "hoil::rl::Ppo: the networks' input size must be the observation size");
  static_assert(PolicyNet::output_size == Head::output_size,
                "hoil::rl::Ppo: the policy network's output size must be the head's (actions or logits)");
  static_assert(ValueNet::output_size == 1, "hoil::rl::Ppo: the value network has one output");
  static_assert(std::is_same_v<typename Env::action_space, typename Head::action_space>,
                "hoil::rl::Ppo: the head's action space must be the environment's");
  static constexpr bool normalizable = std::is_floating_point_v<Input>;
  static constexpr std::size_t features = Space::flat_size();

  // `total_env_steps` (of all ranks) sizes the learning-rate schedule. Every copy of
  // `environments` is reset with a seed derived from (seed, rank, copy).
  Ppo(std::vector<Env> environments, PpoSettings settings, std::uint64_t seed, std::uint64_t total_env_steps)
      : settings_(validated(settings, environments.size())),
        environments_(std::move(environments)),
        policy_(Rng::derive(seed, 1).next()),
        value_(Rng::derive(seed, 2).next()),
        head_(make_head(settings_)),
        normalizer_(features),
        rng_(Rng::derive(hoil::rank_seed(seed, std::uint64_t(settings_.communicator.rank())), 3)),
        policy_optimizer_(PolicyNet::parameter_count, {.learning_rate = settings_.learning_rate}, schedule(total_env_steps)),
        head_optimizer_(std::max<std::size_t>(1, head_.parameters().size()), {.learning_rate = settings_.learning_rate},
                        schedule(total_env_steps)),
        value_optimizer_(ValueNet::parameter_count, {.learning_rate = settings_.learning_rate}, schedule(total_env_steps)),
        pool_(std::make_unique<ThreadPool>(settings_.threads)),
        episode_returns_(environments_.size(), 0.0),
        discounted_returns_(environments_.size(), 0.0) {
    settings_.communicator.require_same(seed, "the seed");
    settings_.communicator.require_same(environments_.size() * settings_.rollout_steps, "the rollout size");
    const std::uint64_t own_seed = hoil::rank_seed(seed, std::uint64_t(settings_.communicator.rank()));
    for (std::size_t n = 0; n < environments_.size(); ++n) {
      copy_rngs_.push_back(Rng::derive(own_seed, 100 + n));
      environments_[n].reset(copy_rngs_[n].next());
    }
    step_results_.resize(environments_.size());
    // Zero, not indeterminate: the final-value pass reads every copy's column, and uses the
    // values of the copies an episode was truncated in only.
    final_observations_.setZero(static_cast<Eigen::Index>(features), static_cast<Eigen::Index>(environments_.size()));
    const auto total = Eigen::Index(settings_.rollout_steps * environments_.size());
    raw_observations_.resize(Eigen::Index(features), total);
    if (normalizing()) network_inputs_.resize(Eigen::Index(features), total);
    actions_.resize(Eigen::Index(Head::action_rows), total);
    for (auto* v : {&rewards_, &values_, &log_probs_, &truncation_values_, &advantages_, &returns_}) {
      v->assign(std::size_t(total), T(0));
    }
    terminated_.assign(std::size_t(total), 0);
    truncated_.assign(std::size_t(total), 0);
  }

  // One iteration: collect a rollout, then update. `reward_model(RolloutView&)` may replace rewards.
  template <typename RewardModel = EnvironmentReward>
  PpoIteration iterate(RewardModel&& reward_model = {}) {
    const auto start = std::chrono::steady_clock::now();
    PpoIteration report;
    collect(report);
    RolloutView<Input, T> view{raw_observations_, actions_, rewards_};
    reward_model(view);
    for (const T r : rewards_) {
      if (!std::isfinite(static_cast<double>(r))) {
        throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: the reward model produced a non-finite reward (", r,
                                                 ") in the rollout after ", env_steps_, " env steps"));
      }
    }
    report.mean_reward = std::accumulate(rewards_.begin(), rewards_.end(), 0.0) / double(rewards_.size());
    if (settings_.normalize_rewards) scale_rewards();
    advantages_and_returns();
    update(report);
    env_steps_ += rewards_.size();
    report.env_steps = env_steps();
    wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.iteration = ++iterations_;
    report.wall_seconds = wall_seconds_;
    report.learning_rate = policy_optimizer_.current_learning_rate();
    return report;
  }

  // The environment's action for one observation: the deterministic policy (the Gaussian's
  // mean, the most probable action), or a sample from it drawn with `rng`.
  typename Env::action_space::value_type act(const typename Space::value_type& observation, bool deterministic,
                                             Rng& rng) {
    act_observation_.resize(static_cast<Eigen::Index>(features), 1);
    std::ranges::copy(observation, act_observation_.data());
    if constexpr (std::is_floating_point_v<Element>) {
      if (!act_observation_.allFinite()) [[unlikely]] {
        const Eigen::Index bad = first_non_finite(act_observation_.col(0));
        throw numeric_error(hoil::detail::concat("hoil::rl::Ppo::act: a non-finite observation (entry ", bad, " is ",
                                                 act_observation_(bad, 0), ")"));
      }
    }
    const Matrix<T>& out = policy_.forward(network_input(act_observation_));
    if (deterministic) head_.mode(out, act_action_);
    else head_.sample(out, rng, act_action_);
    return head_.to_action(act_action_, 0, settings_.action_clip);
  }

  // The deterministic policy on `episodes` episodes of `env`, seeded from `seed`: each
  // episode's environment return.
  std::vector<double> evaluate(Env env, std::size_t episodes, std::uint64_t seed,
                               std::size_t max_steps = max_evaluation_steps) {
    Rng unused(0);
    return episode_returns(env, episodes, seed, [&](const Env& e) { return act(e.observation(), true, unused); }, max_steps);
  }

  // The policy network, head and observation normaliser: what acting needs; and where Env names
  // itself (IdentifiedEnvironment), its identity, so that loading the file into an agent of
  // another environment is refused. A file without one (older, or of an unnamed Env) loads.
  void save_policy(const std::filesystem::path& path) const {
    ArchiveWriter writer;
    if constexpr (IdentifiedEnvironment<Env>) writer.add_text(policy_environment_field, environments_.front().identity());
    nn::write_parameters(writer, "policy/", policy_);
    nn::write_parameters(writer, "head/", head_);
    normalizer_.save_state(writer, "normalizer/");
    writer.write(path);
  }
  void load_policy(const std::filesystem::path& path) {
    const ArchiveReader reader(path);
    if constexpr (IdentifiedEnvironment<Env>) require_policy_environment(reader, environments_.front().identity());
    auto policy = nn::read_parameters(reader, "policy/", policy_);
    auto head = nn::read_parameters(reader, "head/", head_);
    RunningNormalizer<T> normalizer(features);
    normalizer.load_state(reader, "normalizer/");
    nn::commit_parameters(policy_, policy);
    nn::commit_parameters(head_, head);
    normalizer_ = normalizer;
  }

  // Everything the next iteration depends on, at an iteration boundary: networks, head,
  // optimizers, normalisers, every generator, each environment copy's state and episode
  // bookkeeping, and the counters. A run restored from it continues bit for bit (the rollout
  // buffers are rewritten by each iteration before they are read). The settings and the step
  // budget are the caller's to restore, as at construction.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const
    requires Checkpointable<Env>
  {
    const std::string p(prefix);
    nn::write_parameters(writer, p + "policy/", policy_);
    nn::write_parameters(writer, p + "value/", value_);
    nn::write_parameters(writer, p + "head/", head_);
    policy_optimizer_.save_state(writer, p + "policy_optimizer/");
    head_optimizer_.save_state(writer, p + "head_optimizer/");
    value_optimizer_.save_state(writer, p + "value_optimizer/");
    normalizer_.save_state(writer, p + "normalizer/");
    return_statistics_.save_state(writer, p + "return_statistics/");
    save_rng(writer, p + "rng", rng_);
    save_rngs(writer, p + "copy_rng/", copy_rngs_);
    writer.add<double>(p + "episode_returns", episode_returns_);
    writer.add<double>(p + "discounted_returns", discounted_returns_);
    writer.add_scalar<std::uint64_t>(p + "env_steps", env_steps_);
    writer.add_scalar<std::uint64_t>(p + "iterations", iterations_);
    writer.add_scalar<double>(p + "wall_seconds", wall_seconds_);
    for (std::size_t n = 0; n < environments_.size(); ++n) {
      environments_[n].save_state(writer, p + "env/" + std::to_string(n) + "/");
    }
  }

  // Checks every field (an agent of another architecture, copy count or scalar type is
  // refused, naming the field) before changing anything.
  void load_state(const ArchiveReader& reader, std::string_view prefix)
    requires Checkpointable<Env>
  {
    const std::string p(prefix);
    const std::size_t copies = environments_.size();
    auto policy = nn::read_parameters(reader, p + "policy/", policy_);
    auto value = nn::read_parameters(reader, p + "value/", value_);
    auto head = nn::read_parameters(reader, p + "head/", head_);
    auto policy_optimizer = policy_optimizer_, head_optimizer = head_optimizer_, value_optimizer = value_optimizer_;
    policy_optimizer.load_state(reader, p + "policy_optimizer/");
    head_optimizer.load_state(reader, p + "head_optimizer/");
    value_optimizer.load_state(reader, p + "value_optimizer/");
    auto normalizer = normalizer_, return_statistics = return_statistics_;
    normalizer.load_state(reader, p + "normalizer/");
    return_statistics.load_state(reader, p + "return_statistics/");
    Rng rng = read_rng(reader, p + "rng");
    auto copy_rngs = read_rngs(reader, p + "copy_rng/", copies);
    auto episode_returns = reader.finite_values<double>(p + "episode_returns", copies);
    auto discounted_returns = reader.finite_values<double>(p + "discounted_returns", copies);
    const auto env_steps = reader.scalar<std::uint64_t>(p + "env_steps");
    const auto iterations = reader.scalar<std::uint64_t>(p + "iterations");
    if (env_steps != iterations * settings_.rollout_steps * copies) {
      reader.fail_field(p + "env_steps", hoil::detail::concat("is ", env_steps, " after ", iterations, " iterations of ",
                                                              settings_.rollout_steps, " x ", copies, " steps"));
    }
    const double wall_seconds = reader.finite_values<double>(p + "wall_seconds", 1).front();
    // Each copy's fields are checked on a copy of it first; the copies themselves are then loaded
    // in place, since a copy of an environment need not be the environment (a CoexistingView's
    // copy records onto no tape).
    for (std::size_t n = 0; n < copies; ++n) {
      Env staged = environments_[n];
      staged.load_state(reader, p + "env/" + std::to_string(n) + "/");
    }

    nn::commit_parameters(policy_, policy);
    nn::commit_parameters(value_, value);
    nn::commit_parameters(head_, head);
    policy_optimizer_ = std::move(policy_optimizer);
    head_optimizer_ = std::move(head_optimizer);
    value_optimizer_ = std::move(value_optimizer);
    normalizer_ = std::move(normalizer);
    return_statistics_ = std::move(return_statistics);
    rng_ = rng;
    copy_rngs_ = std::move(copy_rngs);
    episode_returns_ = std::move(episode_returns);
    discounted_returns_ = std::move(discounted_returns);
    env_steps_ = env_steps;
    iterations_ = iterations;
    wall_seconds_ = wall_seconds;
    for (std::size_t n = 0; n < copies; ++n) environments_[n].load_state(reader, p + "env/" + std::to_string(n) + "/");
  }

  // The threads that step the copies (settings.threads), idle between iterate() calls: a caller
  // may run its own work on them, where the results do not depend on how many there are.
  [[nodiscard]] ThreadPool& thread_pool() noexcept { return *pool_; }

  // Adds raw observations (columns) to the running normaliser's statistics, as collecting does:
  // for training the policy on data before any rollout (behaviour cloning).
  void observe(const Matrix<Input>& raw) {
    if constexpr (normalizable) {
      if (settings_.normalize_observations) normalizer_.update(raw);
    }
  }
  // What the policy and value networks are fed for raw observations (standardised when enabled).
  const Matrix<Input>& policy_input(const Matrix<Input>& raw) { return network_input(raw); }

  [[nodiscard]] PolicyNet& policy() noexcept { return policy_; }
  [[nodiscard]] ValueNet& value() noexcept { return value_; }
  [[nodiscard]] Head& head() noexcept { return head_; }
  [[nodiscard]] const RunningNormalizer<T>& normalizer() const noexcept { return normalizer_; }
  // Of every rank (each takes as many as the others).
  [[nodiscard]] std::uint64_t env_steps() const noexcept { return env_steps_ * std::uint64_t(settings_.communicator.size()); }
  [[nodiscard]] const PpoSettings& settings() const noexcept { return settings_; }

private:
  using Schedule = nn::LinearDecay;
  static PpoSettings validated(const PpoSettings& s, std::size_t copies) {
    const auto bad = [](const char* what) {
      throw invalid_argument(hoil::detail::concat("hoil::rl::Ppo: ", what));
    };
    if (copies == 0) bad("needs at least one environment copy");
    if (s.rollout_steps == 0 || s.minibatch_size == 0 || s.epochs == 0) bad("rollout_steps, minibatch_size and epochs must be positive");
    if (s.minibatch_size > s.rollout_steps * copies) bad("minibatch_size is larger than a rollout (rollout_steps x copies)");
    if (!(s.gamma > 0 && s.gamma <= 1) || !(s.gae_lambda >= 0 && s.gae_lambda <= 1)) bad("gamma must be in (0, 1] and gae_lambda in [0, 1]");
    if (s.threads == 0) bad("threads must be at least 1");
    const auto positive = [](double x) { return x > 0 && std::isfinite(x); };
    if (!positive(s.clip) || !positive(s.learning_rate) || !positive(s.max_gradient_norm) || !positive(s.action_clip)) {
      bad("clip, learning_rate, max_gradient_norm and action_clip must be positive and finite");
    }
    const auto non_negative = [](double x) { return x >= 0 && std::isfinite(x); };
    if (!non_negative(s.value_coefficient) || !non_negative(s.entropy_coefficient)) {
      bad("value_coefficient and entropy_coefficient must be finite and not negative");
    }
    return s;
  }

  // The optimisers' steps over the run: every rank's samples count towards the run's steps, but
  // an update steps once per minibatch of this rank's own rollout (the ranks average gradients).
  Schedule schedule(std::uint64_t total_env_steps) const {
    const std::uint64_t own_rollout = settings_.rollout_steps * environments_.size();
    const std::uint64_t rollout = own_rollout * std::uint64_t(settings_.communicator.size());
    const std::uint64_t iterations = std::max<std::uint64_t>(1, (total_env_steps + rollout - 1) / rollout);
    const std::uint64_t minibatches = std::max<std::uint64_t>(1, own_rollout / settings_.minibatch_size);
    return {.total_steps = iterations * settings_.epochs * minibatches,
            .final_fraction = settings_.decay_learning_rate ? 0.0 : 1.0};
  }

  static Head make_head(const PpoSettings& s) {
    if constexpr (std::is_constructible_v<Head, double>) return Head(s.initial_log_std);
    else return Head();
  }

  void write_observation(const Env& env, Matrix<Input>& raw, Eigen::Index column) const {
    const auto observation = env.observation();
    require_size("hoil::rl::Ppo: observation size", std::ranges::size(observation), features);
    std::ranges::copy(observation, raw.col(column).data());
    if constexpr (std::is_floating_point_v<Element>) {
      const auto values = raw.col(column);
      if (!values.allFinite()) [[unlikely]] {
        const Eigen::Index bad = first_non_finite(values);
        throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: environment copy ", column % Eigen::Index(environments_.size()),
                                                 " gave a non-finite observation (entry ", bad, " is ", values(bad),
                                                 ") after ", env_steps_, " env steps"));
      }
    }
  }

  // The network's input for raw observations (standardised when floating point and enabled).
  const Matrix<Input>& network_input(const Matrix<Input>& raw) {
    if constexpr (normalizable) {
      if (settings_.normalize_observations) {
        normalizer_.normalize(raw, normalized_);
        return normalized_;
      }
    }
    return raw;
  }

  void collect(PpoIteration& report) {
    const std::size_t copies = environments_.size();
    Matrix<Input> step_observations(static_cast<Eigen::Index>(features), static_cast<Eigen::Index>(copies));
    Matrix<T> step_actions, logp;
    double finished_return_sum = 0;
    const parallel::Communicator& group = settings_.communicator;
    // Under data-parallel training, the statistics as every rank holds them before this rollout,
    // and this rank's rollout alone, merged over the ranks when the rollout ends.
    std::optional<RunningNormalizer<T>> shared_statistics, rollout_statistics;
    if (normalizing() && !group.alone()) shared_statistics.emplace(normalizer_), rollout_statistics.emplace(features);
    for (std::size_t t = 0; t < settings_.rollout_steps; ++t) {
      for (std::size_t n = 0; n < copies; ++n) write_observation(environments_[n], step_observations, Eigen::Index(n));
      if constexpr (normalizable) {
        if (normalizing()) {
          normalizer_.update(step_observations);
          if (rollout_statistics) rollout_statistics->update(step_observations);
        }
      }
      const Matrix<Input>& input = network_input(step_observations);
      const Matrix<T>& out = policy_.forward(input);
      require_finite_outputs(out, "policy network", t);
      head_.sample(out, rng_, step_actions);
      head_.log_prob(out, step_actions, logp);
      const Matrix<T>& v = value_.forward(input);
      require_finite_outputs(v, "value network", t);
      const auto first = Eigen::Index(t * copies);
      raw_observations_.middleCols(first, Eigen::Index(copies)) = step_observations;
      if (normalizing()) network_inputs_.middleCols(first, Eigen::Index(copies)) = input;
      actions_.middleCols(first, Eigen::Index(copies)) = step_actions;
      // Each copy steps (and, at an episode's end, keeps its final observation and resets from
      // its own stream) on the pool; everything shared is done after, in copy order.
      pool_->for_each_index(copies, [&](std::size_t n) {
        Env& env = environments_[n];
        const StepResult r = env.step(head_.to_action(step_actions, Eigen::Index(n), settings_.action_clip));
        step_results_[n] = r;
        if (r.truncated && !r.terminated) write_observation(env, final_observations_, Eigen::Index(n));
        if (r.terminated || r.truncated) env.reset(copy_rngs_[n].next());
      });
      bool any_truncated = false;
      for (std::size_t n = 0; n < copies; ++n) {
        const std::size_t i = t * copies + n;
        const StepResult& r = step_results_[n];
        if (!std::isfinite(r.reward)) {
          throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: environment copy ", n, " returned a non-finite reward (",
                                                   r.reward, ") at env step ", env_steps_ + i + 1));
        }
        values_[i] = v(0, Eigen::Index(n));
        log_probs_[i] = logp(0, Eigen::Index(n));
        rewards_[i] = T(r.reward);
        terminated_[i] = r.terminated;
        truncated_[i] = r.truncated;
        any_truncated |= r.truncated && !r.terminated;
        episode_returns_[n] += r.reward;
        if (r.terminated || r.truncated) {
          finished_return_sum += episode_returns_[n];
          ++report.episodes_finished;
          episode_returns_[n] = 0;
        }
      }
      if (any_truncated) {
        const Matrix<T>& final_values = value_.forward(network_input(final_observations_));
        for (std::size_t n = 0; n < copies; ++n) {
          const std::size_t i = t * copies + n;
          if (truncated_[i] && !terminated_[i]) truncation_values_[i] = final_values(0, Eigen::Index(n));
        }
      }
    }
    for (std::size_t n = 0; n < copies; ++n) write_observation(environments_[n], step_observations, Eigen::Index(n));
    const Matrix<T>& last = value_.forward(network_input(step_observations));
    last_values_.assign(last.data(), last.data() + last.size());
    if (shared_statistics) {
      shared_statistics->merge_from_ranks(group, *rollout_statistics);
      normalizer_ = std::move(*shared_statistics);
    }
    double episodes[2] = {double(report.episodes_finished), finished_return_sum};
    group.sum(std::span<double>(episodes));
    report.episodes_finished = std::size_t(episodes[0]);
    if (episodes[0] > 0) report.episode_return_mean = episodes[1] / episodes[0];
  }

  [[nodiscard]] bool normalizing() const noexcept {
    if constexpr (normalizable) return settings_.normalize_observations;
    else return false;
  }

  // A network that outputs NaN or infinity (a weight gone non-finite) stops the run here, where
  // it is still clear which network it was.
  void require_finite_outputs(const Matrix<T>& out, const char* network, std::size_t t) const {
    if (out.allFinite()) [[likely]] return;
    const Eigen::Index at = first_non_finite(out.reshaped()), row = at % out.rows(), copy = at / out.rows();
    throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: the ", network, " output ", out(row, copy), " (row ", row,
                                             ") for environment copy ", copy, " at env step ",
                                             env_steps_ + t * environments_.size() + std::size_t(copy) + 1));
  }

  // r / sqrt(var(R) + eps), clipped, with R = gamma R + r the discounted return of each copy,
  // carried across iterations and restarted at episode ends; the statistics take this rollout's
  // returns before the rewards are scaled.
  void scale_rewards() {
    const std::size_t copies = environments_.size();
    const auto total = Eigen::Index(rewards_.size());
    Matrix<T> returns(1, total);
    for (std::size_t i = 0; i < rewards_.size(); ++i) {
      double& R = discounted_returns_[i % copies];
      R = settings_.gamma * R + double(rewards_[i]);
      returns(0, Eigen::Index(i)) = T(R);
      if (terminated_[i] || truncated_[i]) R = 0;
    }
    if (settings_.communicator.alone()) {
      return_statistics_.update(returns);
    } else {
      RunningNormalizer<T> local(1);
      local.update(returns);
      return_statistics_.merge_from_ranks(settings_.communicator, local);
    }
    const double scale = 1.0 / std::sqrt(return_statistics_.variance(0) + 1e-8);
    constexpr double clip = 10.0;
    for (T& r : rewards_) r = T(std::clamp(double(r) * scale, -clip, clip));
  }

  void advantages_and_returns() {
    const GaeInputs<T> in{.steps = settings_.rollout_steps,
                          .copies = environments_.size(),
                          .rewards = rewards_,
                          .values = values_,
                          .terminated = terminated_,
                          .truncated = truncated_,
                          .truncation_values = truncation_values_,
                          .last_values = last_values_};
    compute_gae<T>(in, {.gamma = settings_.gamma, .lambda = settings_.gae_lambda}, advantages_, returns_);
  }

  void update(PpoIteration& report) {
    namespace hl = hoil::loss;
    const std::size_t total = rewards_.size();
    const std::size_t m = settings_.minibatch_size;
    std::vector<std::size_t> order(total);
    std::iota(order.begin(), order.end(), std::size_t(0));
    // The networks' inputs as the rollout fed them: standardised with the statistics of each
    // step, not of the rollout's end, so that the ratio of new to old probabilities is 1 before
    // the first step (as SB3 stores VecNormalize's output).
    const Matrix<Input>& rollout_inputs = normalizing() ? network_inputs_ : raw_observations_;
    Matrix<Input> input(static_cast<Eigen::Index>(features), static_cast<Eigen::Index>(m));
    Matrix<T> actions(static_cast<Eigen::Index>(Head::action_rows), static_cast<Eigen::Index>(m));
    Matrix<T> logp, entropies, dout;
    std::vector<T> old_logp(m), advantages(m), returns(m), dlogp(m), dvalue(m), dentropy(m);
    const hl::ppo_options<T> options{.clip = settings_.clip,
                                     .value_coefficient = settings_.value_coefficient,
                                     .entropy_coefficient = settings_.entropy_coefficient};
    std::size_t minibatches = 0;
    double loss_sum = 0, norm_sum = 0, kl_sum = 0, clipped = 0;
    for (std::size_t epoch = 0; epoch < settings_.epochs; ++epoch) {
      for (std::size_t i = total; i > 1; --i) std::swap(order[i - 1], order[rng_.below(i)]);
      for (std::size_t start = 0; start + m <= total; start += m) {
        for (std::size_t k = 0; k < m; ++k) {
          const std::size_t j = order[start + k];
          input.col(Eigen::Index(k)) = rollout_inputs.col(Eigen::Index(j));
          actions.col(Eigen::Index(k)) = actions_.col(Eigen::Index(j));
          old_logp[k] = log_probs_[j];
          advantages[k] = advantages_[j];
          returns[k] = returns_[j];
        }
        if (settings_.normalize_advantages) standardize(advantages);
        policy_.zero_gradients();
        value_.zero_gradients();
        head_.zero_gradients();
        const Matrix<T>& out = policy_.forward(input);
        head_.log_prob(out, actions, logp);
        for (std::size_t k = 0; k < m; ++k) {
          const double log_ratio = double(logp(0, Eigen::Index(k))) - double(old_logp[k]), ratio = std::exp(log_ratio);
          kl_sum += (ratio - 1) - log_ratio;
          clipped += std::abs(ratio - 1) > settings_.clip;
        }
        head_.entropy(out, entropies);
        const Matrix<T>& v = value_.forward(input);
        const T loss = hl::ppo_objective(hl::logits<0>(logp, dlogp, "new log-probabilities"),
                                         old_logp, advantages, hl::logits<1>(v, dvalue, "values"), returns,
                                         hl::logits<2>(entropies, dentropy, "entropies"), options)
                           .evaluate();
        value_.backward(Eigen::Map<const Matrix<T>>(dvalue.data(), 1, Eigen::Index(m)));
        head_.backward(out, actions, Eigen::Map<const Matrix<T>>(dlogp.data(), 1, Eigen::Index(m)),
                       Eigen::Map<const Matrix<T>>(dentropy.data(), 1, Eigen::Index(m)), dout);
        policy_.backward(dout);
        if (!std::isfinite(double(loss))) [[unlikely]] {
          throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: the PPO loss is ", loss, " in epoch ", epoch,
                                                   " of the update after ", env_steps_ + total, " env steps"));
        }
        average_gradients_over_ranks();
        const double norm = clip_gradient_norm<T>({policy_.gradients(), head_.gradients(), value_.gradients()},
                                                  settings_.max_gradient_norm);
        if (!std::isfinite(norm)) [[unlikely]] {
          throw numeric_error(hoil::detail::concat("hoil::rl::Ppo: the gradient of the policy, head and value networks has norm ",
                                                   norm, " in epoch ", epoch, " of the update after ", env_steps_ + total,
                                                   " env steps"));
        }
        norm_sum += norm;
        policy_optimizer_.step(policy_.parameters(), policy_.gradients());
        if (!head_.parameters().empty()) head_optimizer_.step(head_.parameters(), head_.gradients());
        value_optimizer_.step(value_.parameters(), value_.gradients());
        loss_sum += double(loss);
        ++minibatches;
      }
    }
    report.policy_loss = loss_sum / double(minibatches);
    report.gradient_norm = norm_sum / double(minibatches);
    report.clip_fraction = clipped / double(minibatches * m);
    report.approx_kl = kl_sum / double(minibatches * m);
  }

  // Each rank's minibatch is its own; the mean of their gradients is the gradient of the mean
  // loss over their union (equal sizes). One gather for the three networks.
  void average_gradients_over_ranks() {
    const parallel::Communicator& group = settings_.communicator;
    if (group.alone()) return;
    const std::span<T> parts[] = {policy_.gradients(), head_.gradients(), value_.gradients()};
    gradient_buffer_.clear();
    for (const std::span<T> part : parts) gradient_buffer_.insert(gradient_buffer_.end(), part.begin(), part.end());
    group.average(std::span<T>(gradient_buffer_));
    auto from = gradient_buffer_.begin();
    for (const std::span<T> part : parts) {
      std::copy(from, from + std::ptrdiff_t(part.size()), part.begin());
      from += std::ptrdiff_t(part.size());
    }
  }

  static void standardize(std::vector<T>& x) {
    double mean = 0, squares = 0;
    for (const T v : x) mean += double(v);
    mean /= double(x.size());
    for (const T v : x) squares += (double(v) - mean) * (double(v) - mean);
    const double scale = 1.0 / (std::sqrt(squares / double(x.size())) + 1e-8);
    for (T& v : x) v = T((double(v) - mean) * scale);
  }

  PpoSettings settings_;
  std::vector<Env> environments_;
  PolicyNet policy_;
  ValueNet value_;
  Head head_;
  RunningNormalizer<T> normalizer_;
  RunningNormalizer<T> return_statistics_{1};  // of the discounted returns, for normalize_rewards
  Rng rng_;
  nn::Adam<T, Schedule> policy_optimizer_, head_optimizer_, value_optimizer_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Rng> copy_rngs_;
  std::vector<StepResult> step_results_;
  Matrix<Input> final_observations_;
  std::vector<double> episode_returns_;
  std::vector<double> discounted_returns_;  // per copy, for normalize_rewards

  Matrix<Input> raw_observations_;
  Matrix<Input> network_inputs_;  // the standardised raw_observations_ the rollout acted on
  Matrix<Input> normalized_;
  Matrix<Input> act_observation_;
  Matrix<T> act_action_;
  Matrix<T> actions_;
  std::vector<T> rewards_, values_, log_probs_, truncation_values_, advantages_, returns_, last_values_;
  std::vector<std::uint8_t> terminated_, truncated_;
  std::vector<T> gradient_buffer_;  // the networks' gradients end to end, for averaging over ranks
  std::uint64_t env_steps_ = 0;  // this rank's
  std::uint64_t iterations_ = 0;
  double wall_seconds_ = 0;
};

}  // namespace hoil::rl
