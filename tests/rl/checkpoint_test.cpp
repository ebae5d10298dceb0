// Checkpoints of PPO and of the environments it trains on, and the guards against non-finite
// numbers:
// - an agent saved after some iterations and loaded into a fresh one continues bit for bit as
//   the original (MuJoCo Hopper with a Gaussian head, and an arcade game's RAM with a
//   categorical head and reward scaling);
// - a MuJoCo environment restored from its checkpoint steps exactly as the original, Humanoid
//   included (its reward reads positions mj_step leaves from before integrating);
// - truncated, bit-flipped and foreign checkpoints are refused naming the file or the field,
//   leaving the agent unchanged;
// - a poisoned reward, a non-finite observation and a NaN in the value network stop training
//   with a numeric_error saying where, and the last checkpoint still loads.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/env/arcade.hpp"
#include "hoil/env/mujoco.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/rl/ppo.hpp"

namespace {

using namespace hoil;
namespace fs = std::filesystem;

using HopperEnv = FullView<mujoco::Environment<mujoco::HopperTask>>;
template <std::size_t Hidden>
using HopperPpo = rl::Ppo<HopperEnv, nn::Mlp<float, nn::Tanh, 11, Hidden, 3>, nn::Mlp<float, nn::Tanh, 11, Hidden, 1>,
                          rl::GaussianHead<float, 3>>;
using BricksEnv = LearnerView<arcade::Environment<arcade::BuiltinConsole<arcade::Bricks>>>;
using BricksPpo = rl::Ppo<BricksEnv, nn::Mlp<float, nn::Tanh, 128, 32, 3>, nn::Mlp<float, nn::Tanh, 128, 32, 1>,
                          rl::CategoricalHead<float, 3>>;

const rl::PpoSettings small{.rollout_steps = 256, .minibatch_size = 128, .epochs = 2};

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / "hoil_checkpoint_test";
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename Agent>
void save(const Agent& agent, const fs::path& path) {
  ArchiveWriter writer;
  agent.save_state(writer, "agent/");
  writer.write(path);
}

template <typename Agent>
void load(Agent& agent, const fs::path& path) {
  agent.load_state(ArchiveReader(path), "agent/");
}

// Everything observable of an agent's state: every field of its checkpoint but the clock
// (networks, optimisers, statistics, generators, episode bookkeeping, counters, environments).
template <typename Agent>
std::string fingerprint(const Agent& agent) {
  const fs::path path = scratch() / "fingerprint";
  save(agent, path);
  const ArchiveReader reader(path);
  std::string out;
  for (const std::string& field : reader.names()) {
    if (field == "agent/wall_seconds") continue;
    const std::span<const std::byte> bytes = reader.field_bytes(field);
    out.append(field).append(1, '\0').append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  return out;
}

template <typename Agent, typename Make>
void continues_bit_for_bit(const char* name, Make&& make) {
  Agent original = make(), resumed = make();
  for (int i = 0; i < 3; ++i) original.iterate();
  const fs::path path = scratch() / (std::string(name) + ".checkpoint");
  save(original, path);
  load(resumed, path);
  HOIL_CHECK_MSG(fingerprint(resumed) == fingerprint(original), std::string(name) + ": the loaded agent differs");
  for (int i = 0; i < 3; ++i) {
    const rl::PpoIteration a = original.iterate(), b = resumed.iterate();
    HOIL_CHECK_MSG(a.policy_loss == b.policy_loss && a.mean_reward == b.mean_reward &&
                       a.episodes_finished == b.episodes_finished,
                   std::string(name) + ": iteration " + std::to_string(a.iteration) + " after the checkpoint differs");
  }
  HOIL_CHECK_MSG(fingerprint(resumed) == fingerprint(original), std::string(name) + ": the resumed training differs");
  HOIL_CHECK(resumed.env_steps() == original.env_steps());
}

// An environment restored from a checkpoint taken mid-episode gives the same observations and
// rewards, bit for bit, for the rest of the episode.
template <typename Task>
void environment_round_trip() {
  using Env = mujoco::Environment<Task>;
  // Step i's action is drawn from its own stream, so both copies get the same actions.
  const auto act = [](Env& env, int i) {
    Rng rng = Rng::derive(11, std::uint64_t(i));
    typename Env::action_type a;
    for (auto& x : a) x = float(rng.uniform(-0.2, 0.2));
    return env.step(a);
  };
  Env original;
  original.reset(5);
  int step = 0;
  for (; step < 5 && original.running(); ++step) act(original, step);
  ArchiveWriter writer;
  original.save_state(writer, "env/");
  const fs::path path = scratch() / "env.checkpoint";
  writer.write(path);
  Env restored;
  restored.load_state(ArchiveReader(path), "env/");
  HOIL_CHECK(restored.state() == original.state());
  int differing = 0, compared = 0;
  for (; compared < 30 && original.running(); ++step, ++compared) {
    const StepResult a = act(original, step), b = act(restored, step);
    if (a.reward != b.reward || a.terminated != b.terminated || original.state() != restored.state()) ++differing;
  }
  HOIL_CHECK_MSG(compared > 0 && differing == 0, std::string(Task::name) + ": " + std::to_string(differing) + " of " +
                                                     std::to_string(compared) + " steps after the restore differ");
}

void refuses_bad_checkpoints() {
  const auto make = [] { return HopperPpo<16>(std::vector<HopperEnv>(2), small, 3, 100'000); };
  HopperPpo<16> agent = make();
  agent.iterate();
  const fs::path path = scratch() / "good.checkpoint";
  save(agent, path);
  const std::string good = read(path);
  HopperPpo<16> target = make();
  const std::string untouched = fingerprint(target);

  const fs::path bad = scratch() / "bad.checkpoint";
  std::ofstream(bad, std::ios::binary) << good.substr(0, good.size() - 100);
  HOIL_CHECK_THROWS(file_error, load(target, bad), bad.string());
  std::string flipped = good;
  flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x10);
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << flipped;
  HOIL_CHECK_THROWS(file_error, load(target, bad), "checksum");
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << "not a checkpoint at all";
  HOIL_CHECK_THROWS(file_error, load(target, bad), bad.string());

  // Another architecture, another number of copies, another kind of environment.
  HopperPpo<32> wider(std::vector<HopperEnv>(2), small, 3, 100'000);
  HOIL_CHECK_THROWS(file_error, load(wider, path), "agent/policy/signature");
  HopperPpo<16> more_copies(std::vector<HopperEnv>(3), small, 3, 100'000);
  HOIL_CHECK_THROWS(file_error, load(more_copies, path), "agent/copy_rng/");
  // A file whose first fields fit (networks, optimisers, statistics) and a later one does not:
  // nothing of it is taken.
  more_copies.iterate();
  const fs::path three_copies = scratch() / "three-copies.checkpoint";
  save(more_copies, three_copies);
  HOIL_CHECK_THROWS(file_error, load(target, three_copies), "agent/");
  HOIL_CHECK(fingerprint(target) == untouched);
  // The right file still loads into the agent that refused the others.
  load(target, path);
  HOIL_CHECK(fingerprint(target) == fingerprint(agent));
}

// Hopper whose reward turns NaN (or observation infinite) at a given step.
struct PoisonedHopper : HopperEnv {
  std::uint64_t steps = 0, poison_reward_at = 0, poison_observation_at = 0;
  StepResult step(const action_space::value_type& action) {
    StepResult r = HopperEnv::step(action);
    if (++steps == poison_reward_at) r.reward = std::nan("");
    return r;
  }
  [[nodiscard]] observation_space::value_type observation() const {
    auto o = HopperEnv::observation();
    if (poison_observation_at != 0 && steps >= poison_observation_at) o[4] = std::numeric_limits<float>::infinity();
    return o;
  }
};

template <typename Env>
using PoisonPpo = rl::Ppo<Env, nn::Mlp<float, nn::Tanh, 11, 16, 3>, nn::Mlp<float, nn::Tanh, 11, 16, 1>,
                          rl::GaussianHead<float, 3>>;

void guards() {
  PoisonedHopper poisoned;
  poisoned.poison_reward_at = 300;  // the second iteration's 44th step
  {
    PoisonPpo<PoisonedHopper> agent(std::vector<PoisonedHopper>{poisoned}, small, 4, 100'000);
    agent.iterate();
    HOIL_CHECK_THROWS(numeric_error, agent.iterate(), "environment copy 0 returned a non-finite reward (nan) at env step 300");
  }
  poisoned.poison_reward_at = 0;
  poisoned.poison_observation_at = 10;
  {
    PoisonPpo<PoisonedHopper> agent(std::vector<PoisonedHopper>{poisoned}, small, 4, 100'000);
    HOIL_CHECK_THROWS(numeric_error, agent.iterate(), "environment copy 0 gave a non-finite observation (entry 4 is inf)");
  }
  // A reward model that writes NaN is named as the culprit.
  {
    HopperPpo<16> agent(std::vector<HopperEnv>(1), small, 4, 100'000);
    HOIL_CHECK_THROWS(numeric_error, agent.iterate([](auto& view) { view.rewards[7] = std::nanf(""); }),
                      "the reward model produced a non-finite reward (nan)");
  }
  // A NaN weight in a network stops training at the first step it reaches, naming the network;
  // the checkpoint written before still loads and trains.
  {
    HopperPpo<16> agent(std::vector<HopperEnv>(1), small, 4, 100'000);
    agent.iterate();
    const fs::path path = scratch() / "before_nan.checkpoint";
    save(agent, path);
    const std::string saved = read(path);
    const float weight = agent.value().parameters()[0];
    agent.value().parameters()[0] = std::nanf("");
    HOIL_CHECK_THROWS(numeric_error, agent.iterate(), "the value network output nan (row 0) for environment copy 0 at env step 257");
    agent.value().parameters()[0] = weight;
    agent.policy().parameters()[0] = std::nanf("");
    HOIL_CHECK_THROWS(numeric_error, agent.iterate(), "the policy network output");
    HOIL_CHECK(read(path) == saved);
    HopperPpo<16> again(std::vector<HopperEnv>(1), small, 4, 100'000);
    load(again, path);
    again.iterate();
    HOIL_CHECK(again.env_steps() == 2 * small.rollout_steps);
  }
}

}  // namespace

int main() {
  return test::run("checkpoint", [] {
    continues_bit_for_bit<HopperPpo<16>>("hopper", [] { return HopperPpo<16>(std::vector<HopperEnv>(2), small, 1, 100'000); });
    continues_bit_for_bit<BricksPpo>("bricks", [] {
      rl::PpoSettings s = small;
      s.normalize_rewards = true;
      s.entropy_coefficient = 0.01;
      return BricksPpo(std::vector<BricksEnv>(2), s, 2, 100'000);
    });
    environment_round_trip<mujoco::HopperTask>();
    environment_round_trip<mujoco::HumanoidTask>();
    environment_round_trip<mujoco::ReacherTask>();
    refuses_bad_checkpoints();
    guards();
  });
}
