// PPO clearly beats a random policy within seconds: a continuous reaching task (Gaussian head)
// and a discrete corridor (categorical head); the saved policy acts the same after a reload, and
// is refused by an agent of another environment; same seed, same training; settings that cannot
// train are refused.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/rl/ppo.hpp"
#include "toy_environments.hpp"

namespace {

using namespace hoil;
using Net = nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>;

template <typename Env, typename Policy>
double random_policy_return(std::size_t episodes, Policy&& act) {
  Env env;
  Rng rng(99);
  double total = 0;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(rng.next());
    for (;;) {
      const StepResult r = env.step(act(rng));
      total += r.reward;
      if (r.terminated || r.truncated) break;
    }
  }
  return total / double(episodes);
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

const rl::PpoSettings small{.rollout_steps = 128, .minibatch_size = 64, .epochs = 4, .gamma = 0.95,
                            .learning_rate = 3e-3, .max_gradient_norm = 0.5};

template <typename Agent>
void train(Agent& agent, int iterations) {
  for (int i = 0; i < iterations; ++i) agent.iterate();
}

void reach_goal() {
  using Agent = rl::Ppo<test::ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, Net, rl::GaussianHead<float, 1>>;
  const auto start = std::chrono::steady_clock::now();
  Agent agent(std::vector<test::ReachGoal>(4), small, 1, 40 * 512);
  train(agent, 40);
  const double trained = mean(agent.evaluate(test::ReachGoal{}, 20, 7));
  const double random = random_policy_return<test::ReachGoal>(
      200, [](Rng& rng) { return Box<1>::value_type{float(rng.uniform(-1, 1))}; });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("reach goal: random %.2f, PPO %.2f after %llu steps (%.1f s)\n", random, trained,
              static_cast<unsigned long long>(agent.env_steps()), seconds);
  HOIL_CHECK_MSG(trained > random / 3, "PPO on ReachGoal: " + std::to_string(trained) + " vs random " + std::to_string(random));

  // With rewards scaled by the running std of the discounted return, it learns as well; the
  // scaling changes the training (the rewards here are far from unit scale).
  rl::PpoSettings scaled = small;
  scaled.normalize_rewards = true;
  Agent normalized(std::vector<test::ReachGoal>(4), scaled, 1, 40 * 512);
  train(normalized, 40);
  const double trained_normalized = mean(normalized.evaluate(test::ReachGoal{}, 20, 7));
  std::printf("reach goal, rewards normalised: PPO %.2f\n", trained_normalized);
  HOIL_CHECK_MSG(trained_normalized > random / 3, "PPO with normalize_rewards on ReachGoal: " +
                                                      std::to_string(trained_normalized) + " vs random " +
                                                      std::to_string(random));
  HOIL_CHECK(!std::ranges::equal(agent.policy().parameters(), normalized.policy().parameters()));

  // Save, reload into another agent, act identically.
  const auto file = std::filesystem::temp_directory_path() / "hoil_ppo_test_policy.hoil";
  agent.save_policy(file);
  Agent other(std::vector<test::ReachGoal>(1), small, 2, 512);
  other.load_policy(file);
  HOIL_CHECK(other.evaluate(test::ReachGoal{}, 5, 11) == agent.evaluate(test::ReachGoal{}, 5, 11));
  std::filesystem::remove(file);

  // Same seed, same training, whether the copies are stepped on one thread or on two.
  rl::PpoSettings two_threads = small;
  two_threads.threads = 2;
  Agent a(std::vector<test::ReachGoal>(3), small, 5, 1024), b(std::vector<test::ReachGoal>(3), two_threads, 5, 1024),
      c(std::vector<test::ReachGoal>(3), small, 6, 1024);
  for (int i = 0; i < 2; ++i) {
    a.iterate();
    b.iterate();
    c.iterate();
  }
  HOIL_CHECK(std::ranges::equal(a.policy().parameters(), b.policy().parameters()));
  HOIL_CHECK(!std::ranges::equal(a.policy().parameters(), c.policy().parameters()));
}

// Before the first step of an update, the policy is the one that acted, so every ratio
// pi_new / pi_old is 1, although the observation statistics moved during the rollout (most of all
// in the first one, which starts from none): the update must see the inputs the rollout acted on.
// One epoch of one minibatch measures the ratios before its only step; later epochs after steps.
void ratio_starts_at_one() {
  using Agent = rl::Ppo<test::ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, Net, rl::GaussianHead<float, 1>>;
  rl::PpoSettings one_minibatch = small;
  one_minibatch.epochs = 1;
  one_minibatch.minibatch_size = small.rollout_steps * 4;
  Agent agent(std::vector<test::ReachGoal>(4), one_minibatch, 1, 3 * 512);
  for (int i = 0; i < 3; ++i) {
    const rl::PpoIteration report = agent.iterate();
    std::printf("one minibatch, iteration %d: approx KL %.3g, clip fraction %.3g\n", i + 1, report.approx_kl,
                report.clip_fraction);
    HOIL_CHECK_MSG(std::abs(report.approx_kl) < 1e-9 && report.clip_fraction == 0,
                   "iteration " + std::to_string(i + 1) + ": the ratios before the first step are not 1 (approx KL " +
                       std::to_string(report.approx_kl) + ", clip fraction " + std::to_string(report.clip_fraction) + ")");
  }
  Agent several(std::vector<test::ReachGoal>(4), small, 1, 3 * 512);
  const rl::PpoIteration report = several.iterate();
  std::printf("4 epochs of 8 minibatches: approx KL %.3g, clip fraction %.3g\n", report.approx_kl, report.clip_fraction);
  HOIL_CHECK_MSG(report.approx_kl > 1e-7, "after steps, the policy moved: approx KL " + std::to_string(report.approx_kl));
}

// ReachGoal under a name (an IdentifiedEnvironment), for the policy file's record of it.
class NamedReachGoal : public test::ReachGoal {
public:
  explicit NamedReachGoal(std::string name) : name_(std::move(name)) {}
  [[nodiscard]] const std::string& identity() const { return name_; }

private:
  std::string name_;
};
static_assert(IdentifiedEnvironment<NamedReachGoal> && !IdentifiedEnvironment<test::ReachGoal>);

// A policy file names the environment it was saved from. Loaded into an agent of an environment
// of another name, though of the same shape, it is refused and the agent keeps its policy; into
// one of the same name it loads; a file of an unnamed environment loads anywhere.
void policy_file_names_its_environment() {
  using Agent = rl::Ppo<NamedReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, Net, rl::GaussianHead<float, 1>>;
  const auto agent_in = [](const char* name, std::uint64_t seed) {
    return Agent(std::vector<NamedReachGoal>(1, NamedReachGoal(name)), small, seed, 512);
  };
  const auto file = std::filesystem::temp_directory_path() / "hoil_ppo_test_named_policy.hoil";
  Agent saved = agent_in("goal on a line", 1);
  saved.iterate();
  saved.save_policy(file);

  Agent same = agent_in("goal on a line", 2);
  same.load_policy(file);
  HOIL_CHECK(std::ranges::equal(same.policy().parameters(), saved.policy().parameters()));

  Agent other = agent_in("goal on a circle", 3);
  const std::vector<float> before(other.policy().parameters().begin(), other.policy().parameters().end());
  std::string refusal;
  try {
    other.load_policy(file);
  } catch (const file_error& e) {
    refusal = e.what();
  }
  std::printf("another environment's policy: %s\n", refusal.c_str());
  HOIL_CHECK_MSG(refusal.find("field 'environment' is 'goal on a line': a policy for another environment than "
                              "'goal on a circle'") != std::string::npos,
                 "the policy of another environment was not refused as such: '" + refusal + "'");
  HOIL_CHECK(std::ranges::equal(other.policy().parameters(), before));

  using Unnamed = rl::Ppo<test::ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, Net, rl::GaussianHead<float, 1>>;
  Unnamed unnamed(std::vector<test::ReachGoal>(1), small, 4, 512);
  unnamed.save_policy(file);
  other.load_policy(file);
  HOIL_CHECK(std::ranges::equal(other.policy().parameters(), unnamed.policy().parameters()));
  std::filesystem::remove(file);
}

// Settings that would make the first update NaN, or never move, are refused at construction.
void bad_settings_refused() {
  using Agent = rl::Ppo<test::ReachGoal, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, Net, rl::GaussianHead<float, 1>>;
  const auto agent_with = [](rl::PpoSettings settings) { return Agent(std::vector<test::ReachGoal>(1), settings, 1, 512); };
  const double infinity = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const double rate : {0.0, -1e-3, infinity, nan}) {
    rl::PpoSettings s = small;
    s.learning_rate = rate;
    HOIL_CHECK_THROWS(invalid_argument, (void)agent_with(s), "learning_rate, max_gradient_norm and action_clip must be positive and finite");
  }
  rl::PpoSettings clip = small;
  clip.clip = infinity;
  HOIL_CHECK_THROWS(invalid_argument, (void)agent_with(clip), "must be positive and finite");
  for (const double coefficient : {-0.5, nan, infinity}) {
    rl::PpoSettings value = small, entropy = small;
    value.value_coefficient = coefficient;
    entropy.entropy_coefficient = coefficient;
    HOIL_CHECK_THROWS(invalid_argument, (void)agent_with(value), "value_coefficient and entropy_coefficient must be finite and not negative");
    HOIL_CHECK_THROWS(invalid_argument, (void)agent_with(entropy), "value_coefficient and entropy_coefficient must be finite and not negative");
  }
  (void)agent_with(small);  // the defaults of this test are accepted
}

void corridor() {
  using Agent = rl::Ppo<test::Corridor, nn::Mlp<float, nn::Tanh, 2, 32, 32, 2>, Net, rl::CategoricalHead<float, 2>>;
  Agent agent(std::vector<test::Corridor>(4), {.rollout_steps = 128, .minibatch_size = 64, .epochs = 4, .gamma = 0.95,
                                               .entropy_coefficient = 0.01, .learning_rate = 3e-3},
              3, 30 * 512);
  train(agent, 30);
  const double trained = mean(agent.evaluate(test::Corridor{}, 5, 7));
  const double random = random_policy_return<test::Corridor>(
      500, [](Rng& rng) { return Discrete<2>::value_type(rng.below(2)); });
  std::printf("corridor: random %.3f, PPO %.3f after %llu steps\n", random, trained,
              static_cast<unsigned long long>(agent.env_steps()));
  HOIL_CHECK_MSG(trained == 1.0 && random < 0.5, "PPO on Corridor: " + std::to_string(trained) + " vs random " + std::to_string(random));
}

}  // namespace

int main() {
  return hoil::test::run("ppo_learning_test", [] {
    reach_goal();
    ratio_starts_at_one();
    policy_file_names_its_environment();
    bad_settings_refused();
    corridor();
  });
}
