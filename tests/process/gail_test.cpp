// GAIL on a small task: from 20 demonstrations of a scripted expert, and never seeing the
// environment's reward, the policy clearly beats a random one within seconds; same seed, same
// result; positives of the wrong size are refused; D's decayed learning rate reaches zero at the
// end of the run.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

#include "check.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/process/adversarial_imitation.hpp"
#include "rl/toy_environments.hpp"

namespace {

using namespace hoil;
using Env = test::ReachGoal;
using Gail = process::AdversarialImitation<Env, nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>,
                                           nn::Mlp<float, nn::Tanh, 2, 32, 32, 1>, rl::GaussianHead<float, 1>,
                                           nn::Mlp<float, nn::Tanh, 3, 32, 32, 1>>;

// The expert walks straight to the goal: a = clamp((goal - position) / 0.2, -1, 1).
Matrix<float> demonstrations(std::size_t episodes, double& mean_return) {
  std::vector<float> columns;
  Env env;
  Rng rng(1);
  mean_return = 0;
  for (std::size_t e = 0; e < episodes; ++e) {
    env.reset(rng.next());
    for (;;) {
      const auto o = env.observation();
      const float a = std::clamp((o[1] - o[0]) / 0.2f, -1.0f, 1.0f);
      columns.insert(columns.end(), {o[0], o[1], a});
      const StepResult r = env.step({a});
      mean_return += r.reward / double(episodes);
      if (r.terminated || r.truncated) break;
    }
  }
  return Eigen::Map<Matrix<float>>(columns.data(), 3, Eigen::Index(columns.size() / 3));
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

const rl::PpoSettings ppo{.rollout_steps = 128, .minibatch_size = 64, .epochs = 4, .gamma = 0.95, .learning_rate = 3e-3};
const process::DiscriminatorSettings disc{.learning_rate = 3e-3, .minibatch_size = 32, .discriminator_every = 1};

void learns_from_demonstrations() {
  double expert_return = 0;
  const Matrix<float> positives = demonstrations(20, expert_return);
  Gail gail(std::vector<Env>(4), positives, ppo, disc, 3, 60 * 512);
  const double before = mean(gail.agent().evaluate(Env{}, 20, 7));
  // A policy of uniformly random actions scores about -23 on this task.
  for (int i = 0; i < 60; ++i) gail.iterate();
  const double after = mean(gail.agent().evaluate(Env{}, 20, 7));
  std::printf("GAIL on ReachGoal: expert %.2f, untrained %.2f, trained %.2f\n", expert_return, before, after);
  HOIL_CHECK_MSG(after > -23.0 / 3 && after > before, "GAIL did not learn: " + std::to_string(before) + " -> " + std::to_string(after));
  // The trained discriminator finds the expert's instances more expert-like than random ones.
  std::vector<float> p_expert, p_random;
  gail.probabilities(positives.leftCols(200), p_expert);
  Matrix<float> random = positives.leftCols(200);
  Rng rng(5);
  for (Eigen::Index b = 0; b < random.cols(); ++b) random(2, b) = float(rng.uniform(-1, 1));
  gail.probabilities(random, p_random);
  const double pe = std::accumulate(p_expert.begin(), p_expert.end(), 0.0) / 200;
  const double pr = std::accumulate(p_random.begin(), p_random.end(), 0.0) / 200;
  std::printf("D: expert instances %.3f, random actions %.3f\n", pe, pr);
  HOIL_CHECK(pe > pr);
}

void deterministic_and_checked() {
  double unused = 0;
  const Matrix<float> positives = demonstrations(2, unused);
  Gail a(std::vector<Env>(2), positives, ppo, disc, 9, 4096), b(std::vector<Env>(2), positives, ppo, disc, 9, 4096);
  for (int i = 0; i < 3; ++i) {
    a.iterate();
    b.iterate();
  }
  HOIL_CHECK(std::ranges::equal(a.agent().policy().parameters(), b.agent().policy().parameters()));
  HOIL_CHECK(std::ranges::equal(a.discriminator().parameters(), b.discriminator().parameters()));
  HOIL_CHECK_THROWS(invalid_argument, Gail(std::vector<Env>(1), Matrix<float>::Zero(2, 5), ppo, disc, 1, 100),
                    "positive instances have 2 rows, expected observation 2 + action 1");
  Matrix<float> bad = positives;
  bad(0, 0) = std::nanf("");
  HOIL_CHECK_THROWS(invalid_argument, Gail(std::vector<Env>(1), bad, ppo, disc, 1, 100), "not finite");
}

// With decay_learning_rate, D's pass after a run's last iteration steps at rate 0 and leaves D
// as it was; without it, the same pass moves D; halfway through, it moves D too.
void decayed_rate_reaches_zero() {
  double unused = 0;
  const Matrix<float> positives = demonstrations(2, unused);
  const std::uint64_t one_iteration = 2 * ppo.rollout_steps;
  const auto d_moves = [&](bool decay, std::uint64_t total_env_steps) {
    process::DiscriminatorSettings s = disc;
    s.decay_learning_rate = decay;
    Gail gail(std::vector<Env>(2), positives, ppo, s, 4, total_env_steps);
    const auto before = gail.discriminator().parameters();
    const std::vector<float> start(before.begin(), before.end());
    gail.iterate();
    return !std::ranges::equal(start, gail.discriminator().parameters());
  };
  HOIL_CHECK_MSG(!d_moves(true, one_iteration), "D learned at the end of a run with a decayed rate");
  HOIL_CHECK_MSG(d_moves(false, one_iteration), "D did not learn at a constant rate");
  HOIL_CHECK_MSG(d_moves(true, 2 * one_iteration), "D did not learn halfway through a run with a decayed rate");
}

}  // namespace

int main() {
  return hoil::test::run("gail_test", [] {
    learns_from_demonstrations();
    deterministic_and_checked();
    decayed_rate_reaches_zero();
  });
}
