// The HOIL process on the Atari setting: discrete actions enter the discriminators' instances as
// their index (never clipped like Gaussian actions), inference in chunks gives the logits a single
// pass gives, and IWRE runs on a built-in game with D1/g1 on the screens and pi_2 on the RAM:
// it queries, its rewards are finite, D1's preferred actions cover the demonstrations, and the
// same seed gives the same policy with one thread and with two (D1 and g1 then run at once);
// TPIL and LBC give the same policy run after run.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "hoil/algorithms.hpp"
#include "hoil/env/arcade.hpp"
#include "hoil/process/atari_networks.hpp"
#include "hoil/process/classifier.hpp"
#include "hoil/process/cloned_policy.hpp"
#include "hoil/process/rollout_instances.hpp"

namespace {

using namespace hoil;
using namespace hoil::process;
using Env = arcade::Environment<arcade::BuiltinConsole<arcade::Dodge>>;
using Networks = AtariNetworks<Env>;

void discrete_actions_are_indices() {
  const rl::PpoSettings settings{};
  HOIL_CHECK((executed_action_clip<rl::GaussianHead<float, 2>>(settings) == settings.action_clip));
  HOIL_CHECK((std::isinf(executed_action_clip<rl::CategoricalHead<float, 5>>(settings))));
  Matrix<float> observations(2, 3), actions(1, 3);
  observations << 1, 2, 3, 4, 5, 6;
  actions << 0, 4, 2;
  std::vector<float> rewards(3);
  const rl::RolloutView<float, float> rollout{observations, actions, rewards};
  Matrix<float> instances;
  rollout_instances(rollout, executed_action_clip<Networks::head>(settings), instances);
  HOIL_CHECK(instances.rows() == 3 && instances(2, 1) == 4.0f && instances(2, 2) == 2.0f);
}

void chunked_inference() {
  // 70,000 inputs (a screen's size): 64 columns a pass, so 600 columns take ten, the last of 24.
  using Net = nn::Mlp<float, nn::Tanh, 70'000, 1>;
  Rng rng(3);
  Matrix<float> reference(70'000, 8), batch(70'000, 600);
  for (Eigen::Index i = 0; i < reference.size(); ++i) reference.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < batch.size(); ++i) batch.data()[i] = float(rng.normal());
  Classifier<Net> classifier(1, 3e-4, reference);
  static_assert(Classifier<Net>::inference_chunk == 64);
  const Matrix<float> chunked = classifier.logits(batch);
  const Matrix<float> whole = classifier.forward(batch);
  HOIL_CHECK(chunked.cols() == 600);
  HOIL_CHECK_MSG(((chunked - whole).array().abs() <= 1e-5f * (1.0f + whole.array().abs())).all(),
                 "chunked logits differ from one pass");
}

// Instances (view; action) of `steps` steps of a seeded random player.
void play(std::size_t steps, std::uint64_t seed, Matrix<float>* expert, Matrix<float>* learner) {
  Env env;
  env.reset(seed);
  Rng rng(seed);
  if (expert) expert->resize(Eigen::Index(arcade::FrameStack::size + 1), Eigen::Index(steps));
  if (learner) learner->resize(Eigen::Index(arcade::ram_size + 1), Eigen::Index(steps));
  for (std::size_t t = 0; t < steps; ++t) {
    const int action = int(rng.below(arcade::Dodge::action_count));
    const auto column = Eigen::Index(t);
    if (expert) {
      const auto& stack = env.expert_view(env.state());
      for (std::size_t p = 0; p < arcade::FrameStack::size; ++p) (*expert)(Eigen::Index(p), column) = stack[p];
      (*expert)(Eigen::Index(arcade::FrameStack::size), column) = float(action);
    }
    if (learner) {
      for (std::size_t p = 0; p < arcade::ram_size; ++p) (*learner)(Eigen::Index(p), column) = env.state().ram[p];
      (*learner)(Eigen::Index(arcade::ram_size), column) = float(action);
    }
    const StepResult r = env.step(action);
    if (r.terminated || r.truncated) env.reset(seed + t);
  }
}

HoilData small_data() {
  HoilData data;
  play(96, 1, &data.demonstrations, nullptr);
  play(64, 2, &data.initial_expert, &data.initial_learner);
  return data;
}

LearnerSettings small_settings() {
  LearnerSettings s;
  s.ppo = {.rollout_steps = 32, .minibatch_size = 32, .epochs = 1};
  s.budget = QueryBudget::ratio(0.5);
  s.expert_pretraining = {.epochs = 1, .minibatch_size = 32, .learning_rate = 3e-4};
  s.policy_pretraining = {.epochs = 2, .minibatch_size = 32, .learning_rate = 3e-4};
  s.query_buffer = 16;
  s.discriminator.discriminator_every = 1;
  return s;
}

void iwre_on_a_game() {
  using Learner = hoil::Learner<algo::IWRE, Env, Networks>;
  const auto train = [](std::size_t threads) {
    LearnerSettings settings = small_settings();
    settings.ppo.threads = threads;  // two: D1 and g1 learn and infer at once
    HoilData data = small_data();
    const Matrix<float> demonstrations = data.demonstrations;
    Learner learner(std::vector<Env>(2), std::move(data), settings, 5, 256);
    // D1's preferred actions on the demonstrations: every one looked at, the expert's shares
    // those of the demonstrations' actions, and the preferred shares adding up to 1.
    const PreferredActions preferences = learner.expert_discriminator_preferences();
    HOIL_CHECK(preferences.instances() == std::size_t(demonstrations.cols()));
    HOIL_CHECK(preferences.preferred.size() == arcade::Dodge::action_count);
    for (std::size_t a = 0; a < arcade::Dodge::action_count; ++a) {
      const double share = double((demonstrations.bottomRows(1).array() == float(a)).count()) / double(demonstrations.cols());
      HOIL_CHECK_CLOSE(preferences.taken[a], share, 1e-12, 0);
    }
    HOIL_CHECK_CLOSE(std::accumulate(preferences.preferred.begin(), preferences.preferred.end(), 0.0), 1.0, 1e-12, 0);
    HOIL_CHECK(preferences.agreement >= 0 && preferences.agreement <= 1);
    HOIL_CHECK_MSG(!learner.last_rollout_preferences(), "preferences on a rollout before the first");
    std::uint64_t queries = 0;
    for (int i = 0; i < 3; ++i) {
      const LearnerIteration report = learner.iterate();
      HOIL_CHECK(std::isfinite(report.ppo.mean_reward) && report.ppo.mean_reward >= 0 && report.ppo.mean_reward <= 1);
      queries = report.queries;
      // Asked after every iteration with two threads only: the policies compared below then show
      // that asking changes nothing the training reads.
      if (threads == 2) (void)learner.last_rollout_preferences();
    }
    HOIL_CHECK_MSG(queries > 0, "IWRE made no query on Dodge");
    // D2 and D1 on the last rollout: all 2 x 32 samples, the same samples on both sides (the
    // actions taken alike), and a sample of 24 the evenly spaced columns of the whole on both.
    const auto rollout = learner.last_rollout_preferences();
    const auto sampled = learner.last_rollout_preferences(24);
    HOIL_CHECK_MSG(rollout && sampled, "no preferences on the last rollout");
    if (rollout && sampled) {
      HOIL_CHECK(rollout->d2.instances() == 64 && rollout->d1.instances() == 64 && rollout->d2.choices.size() == 64);
      HOIL_CHECK(rollout->d2.taken == rollout->d1.taken && sampled->d2.taken == sampled->d1.taken);
      HOIL_CHECK_CLOSE(std::accumulate(rollout->d2.taken.begin(), rollout->d2.taken.end(), 0.0), 1.0, 1e-12, 0);
      HOIL_CHECK(sampled->d2.instances() == 24 && sampled->d1.choices.size() == 24);
      for (std::size_t j = 0; j < 24; ++j) {
        HOIL_CHECK(sampled->d2.choices[j] == rollout->d2.choices[j * 64 / 24]);
        HOIL_CHECK(sampled->d1.choices[j] == rollout->d1.choices[j * 64 / 24]);
      }
      std::size_t alike = 0;
      for (std::size_t i = 0; i < 64; ++i) alike += rollout->d2.choices[i] == rollout->d1.choices[i];
      HOIL_CHECK_CLOSE(rollout->d2_agrees_with_d1, double(alike) / 64, 1e-12, 0);
    }
    HOIL_CHECK(learner.queries() <= learner.env_steps() / 2);
    const std::vector<double> scores = learner.evaluate(Env(arcade::BuiltinConsole<arcade::Dodge>{}, {.max_episode_steps = 50}), 1, 9);
    HOIL_CHECK(scores.size() == 1 && std::isfinite(scores[0]));
    return std::vector<float>(learner.agent().policy().parameters().begin(), learner.agent().policy().parameters().end());
  };
  HOIL_CHECK_MSG(train(1) == train(2), "IWRE on Dodge: two threads gave another policy than one");
}

// TPIL (its encoder's O_E input layer on the screens) and LBC (its teacher pi_1 cloned on the
// screens) run on a game: finite rewards, queries within the budget (every sample for LBC), and
// the same seed gives the same policy.
template <typename Algorithm>
std::vector<float> run_on_a_game(bool every_sample_queried) {
  using Learner = hoil::Learner<Algorithm, Env, Networks>;
  HoilData data = small_data();
  using Teacher = ClonedPolicy<Networks::auxiliary_policy, Networks::auxiliary_head>;
  const auto teacher = std::make_shared<Teacher>(3, 1.0f / 255.0f, SupervisedSettings{.minibatch_size = 32});
  teacher->clone(data.initial_expert, 1);
  data.auxiliary_policy = [teacher](const Matrix<float>& screens, Matrix<float>& actions) { teacher->act(screens, actions); };
  LearnerSettings settings = small_settings();
  settings.lbc.epochs = 2;
  Learner learner(std::vector<Env>(2), std::move(data), settings, 5, 192);
  for (int i = 0; i < 3; ++i) {
    const LearnerIteration report = learner.iterate();
    HOIL_CHECK_MSG(std::isfinite(report.ppo.mean_reward), std::string(Algorithm::name) + ": non-finite reward");
  }
  HOIL_CHECK_MSG(learner.queries() > 0, std::string(Algorithm::name) + " made no query on Dodge");
  HOIL_CHECK(every_sample_queried ? learner.queries() == learner.env_steps() : learner.queries() <= learner.env_steps() / 2);
  const std::vector<double> scores = learner.evaluate(Env(arcade::BuiltinConsole<arcade::Dodge>{}, {.max_episode_steps = 50}), 1, 9);
  HOIL_CHECK(scores.size() == 1 && std::isfinite(scores[0]));
  return std::vector<float>(learner.agent().policy().parameters().begin(), learner.agent().policy().parameters().end());
}

template <typename Algorithm>
void runs_on_a_game(bool every_sample_queried) {
  HOIL_CHECK_MSG(run_on_a_game<Algorithm>(every_sample_queried) == run_on_a_game<Algorithm>(every_sample_queried),
                 std::string(Algorithm::name) + ": the same seed gave another policy");
}

}  // namespace

int main() {
  return hoil::test::run("HOIL on the arcade games", [] {
    discrete_actions_are_indices();
    chunked_inference();
    iwre_on_a_game();
    runs_on_a_game<algo::TPIL>(false);
    runs_on_a_game<algo::LBC>(true);
  });
}
