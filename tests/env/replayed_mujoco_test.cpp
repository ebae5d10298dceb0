// The replay that BM_IwreOverReplayHopper times against IWRE (benchmarks/replayed_mujoco.hpp):
// a logged environment behaves as the task's own, and replaying its log puts the simulation
// in the same state to the bit, episode ends and restarts included; a log it cannot follow (a
// changed action, too few steps) is reported.
#include <cstddef>
#include <memory>
#include <vector>

#include "../../benchmarks/replayed_mujoco.hpp"
#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/mujoco.hpp"

namespace {

using namespace hoil;
using Task = mujoco::HopperTask;
using Logged = bench::LoggedEnvironment<Task>;
using Log = bench::SimulationLog<Task>;

bool same_simulation(const mjData& a, const mjData& b) {
  for (int i = 0; i < Task::nq; ++i) {
    if (a.qpos[i] != b.qpos[i]) return false;
  }
  for (int i = 0; i < Task::nv; ++i) {
    if (a.qvel[i] != b.qvel[i]) return false;
  }
  return a.time == b.time;
}

// `steps` random steps of `env` from a reset, restarting (with a fresh seed) where an episode
// ends, as PPO's rollouts do; returns how many episodes ended.
template <typename Env>
std::size_t play(Env& env, std::size_t steps, std::uint64_t seed) {
  Rng rng(seed);
  env.reset(rng.next());
  std::size_t ended = 0;
  for (std::size_t t = 0; t < steps; ++t) {
    typename Env::action_space::value_type action{};
    for (auto& a : action) a = float(rng.uniform(-1.0, 1.0));
    const StepResult r = env.step(action);
    if (r.terminated || r.truncated) {
      env.reset(rng.next());
      ++ended;
    }
  }
  return ended;
}

void logging_changes_nothing() {
  Logged logged(std::make_shared<Log>());
  Logged silent;
  mujoco::Environment<Task> plain;
  play(logged, 200, 7);
  play(silent, 200, 7);
  play(plain, 200, 7);
  HOIL_CHECK(same_simulation(logged.data(), plain.data()));
  HOIL_CHECK(same_simulation(silent.data(), plain.data()));
  HOIL_CHECK(logged.state() == plain.state());
}

void replay_reaches_the_same_state() {
  const auto log = std::make_shared<Log>();
  Logged env(log);
  const std::size_t ended = play(env, 300, 11);
  HOIL_CHECK_MSG(ended >= 3, "random actions should end several Hopper episodes in 300 steps");
  const std::size_t resets = ended + 1;
  HOIL_CHECK(log->events.size() == 300 + resets);

  bench::SimulationReplay<Task> replay(log);
  HOIL_CHECK(replay.replay(120));
  HOIL_CHECK(replay.replay(180));
  HOIL_CHECK(same_simulation(replay.data(), env.data()));
  // What was replayed is dropped; a reset after the last step would stay for the next call.
  HOIL_CHECK(log->events.size() <= 1);
  HOIL_CHECK_MSG(!replay.replay(1), "a replay past the logged steps must report it");
}

void a_changed_action_is_caught() {
  const auto log = std::make_shared<Log>();
  Logged env(log);
  play(env, 100, 13);
  for (auto& event : log->events) {
    if (!event.reset) {
      event.action[0] = -event.action[0] + 0.5f;
      break;
    }
  }
  bench::SimulationReplay<Task> replay(log);
  HOIL_CHECK_MSG(!replay.replay(100), "a replay that leaves the logged states must report it");
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_replayed_test", [] {
    logging_changes_nothing();
    replay_reaches_the_same_state();
    a_changed_action_is_caught();
  });
}
