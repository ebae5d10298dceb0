// PPO on a console's RAM: byte observations fed to networks of real-valued input are converted
// to floating point and standardised by PPO's running normaliser. On the built-in Bricks game the
// trained policy clearly beats a random player within seconds; the normaliser has seen the RAM
// (its statistics moved off their initial values), and the same seed trains the same policy.
#include <chrono>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/env/arcade.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/rl/ppo.hpp"

namespace {

using namespace hoil;
using namespace hoil::arcade;

using Game = Bricks;
using Base = Environment<BuiltinConsole<Game>>;
using View = LearnerView<Base>;
using Agent = rl::Ppo<View, nn::Mlp<float, nn::Tanh, ram_size, 64, 64, Game::action_count>,
                      nn::Mlp<float, nn::Tanh, ram_size, 64, 64, 1>, rl::CategoricalHead<float, Game::action_count>>;
static_assert(std::is_same_v<View::observation_space::element_type, std::uint8_t>);

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

View whole_games() { return View(Base(BuiltinConsole<Game>{}, {.terminal_on_life_loss = false})); }

const rl::PpoSettings settings{.rollout_steps = 128, .minibatch_size = 256, .epochs = 4, .gamma = 0.99,
                               .gae_lambda = 0.95, .clip = 0.1, .value_coefficient = 0.5,
                               .entropy_coefficient = 0.01, .learning_rate = 2.5e-4, .decay_learning_rate = true,
                               .max_gradient_norm = 0.5, .normalize_advantages = true,
                               .normalize_observations = true, .normalize_rewards = true};

// The learning rate decays over a run of 2M steps (hoil-atari's), of which the first `steps` run.
Agent trained(std::uint64_t steps) {
  Agent agent(std::vector<View>(8), settings, 1, 2'000'000);
  while (agent.env_steps() < steps) agent.iterate();
  return agent;
}

}  // namespace

int main() {
  return hoil::test::run("PPO on RAM", [] {
    const auto start = std::chrono::steady_clock::now();
    constexpr std::uint64_t steps = 250'000;
    Agent agent = trained(steps);
    const double score = mean(agent.evaluate(whole_games(), 5, 77));
    double random = 0;
    Rng rng(5);
    for (int g = 0; g < 5; ++g) {
      View env = whole_games();
      env.reset(100 + std::uint64_t(g));
      for (;;) {
        const StepResult r = env.step(int(rng.below(Game::action_count)));
        random += r.reward / 5;
        if (r.terminated || r.truncated) break;
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("bricks from RAM: random %.1f, PPO %.1f after %llu steps (%.1f s)\n", random, score,
                static_cast<unsigned long long>(steps), seconds);
    HOIL_CHECK_MSG(score > 5 * random + 5, "PPO on Bricks' RAM: " + std::to_string(score) + " vs random " + std::to_string(random));
    // The statistics are the RAM's: the paddle's position byte has a spread of many pixels.
    HOIL_CHECK(agent.normalizer().count() > 1000);
    HOIL_CHECK(std::sqrt(agent.normalizer().variance(Bricks::paddle_x)) > 5.0);
    Agent again = trained(8 * 128 * 4);
    Agent same = trained(8 * 128 * 4);
    HOIL_CHECK(std::ranges::equal(again.policy().parameters(), same.policy().parameters()));
  });
}
