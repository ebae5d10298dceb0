// The replay that BM_IwreOverReplayHopper times against IWRE (benchmarks/replayed_mujoco.hpp):
// a logged environment behaves as the task's own, and replaying its log puts the simulation
// in the same state to the bit, episode ends and restarts included; a log it cannot follow (a
// changed action, too few steps) is reported; copies log nothing; and IWRE's own rollouts, the
// benchmark's use, replay iteration by iteration. (Comparing states cannot show that the replay
// does no less work than the environment, a missing mj_forward, say: mj_step recomputes what it
// computes. That the replay makes the environment's calls is for the reader of both to check.)
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../../benchmarks/replayed_mujoco.hpp"
#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/mujoco.hpp"
#include "hoil/iwre.hpp"
#include "process/random_hoil_data.hpp"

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

// The number of steps logged before the first reset after the episode's start.
std::size_t steps_to_first_episode_end(const Log& log) {
  std::size_t steps = 0;
  for (std::size_t i = 1; i < log.events.size() && !log.events[i].reset; ++i) ++steps;
  return steps;
}

void replay_reaches_the_same_state() {
  const auto log = std::make_shared<Log>();
  Logged env(log);
  const std::size_t ended = play(env, 300, 11);
  HOIL_CHECK_MSG(ended >= 3, "random actions should end several Hopper episodes in 300 steps");
  HOIL_CHECK(log->events.size() == 300 + ended + 1);
  // The replay stops after the last step, so the states compare only if no reset followed it.
  HOIL_CHECK_MSG(!log->events.back().reset, "seed 11's 300th step should not end an episode");

  // First up to an episode's end: the next episode's reset stays in the log for the next call.
  const std::size_t first = steps_to_first_episode_end(*log);
  HOIL_CHECK(first > 0 && first < 300);
  bench::SimulationReplay<Task> replay(log);
  HOIL_CHECK(replay.replay(first));
  HOIL_CHECK_MSG(!log->events.empty() && log->events.front().reset, "the reset after the replayed steps must stay logged");
  HOIL_CHECK(replay.replay(300 - first));
  HOIL_CHECK(same_simulation(replay.data(), env.data()));
  HOIL_CHECK(log->events.empty());
  HOIL_CHECK_MSG(!replay.replay(1), "a replay past the logged steps must report it");
}

void a_changed_action_is_caught() {
  const auto log = std::make_shared<Log>();
  Logged env(log);
  play(env, 100, 13);
  const auto unchanged = std::make_shared<Log>(*log);
  HOIL_CHECK(bench::SimulationReplay<Task>(unchanged).replay(100));
  for (auto& event : log->events) {
    if (!event.reset) {
      event.action[0] = -event.action[0] + 0.5f;
      break;
    }
  }
  HOIL_CHECK_MSG(!bench::SimulationReplay<Task>(log).replay(100), "a replay that leaves the logged states must report it");
}

void copies_log_nothing() {
  const auto log = std::make_shared<Log>();
  Logged env(log);
  Logged copy(env);
  Logged assigned;
  assigned = env;
  play(copy, 50, 17);
  play(assigned, 50, 17);
  HOIL_CHECK(log->events.empty());
  Logged moved(std::move(env));
  play(moved, 50, 17);
  HOIL_CHECK(log->events.size() > 50);
}

// As BM_IwreOverReplayHopper uses them: IWRE's rollouts, replayed one iteration at a time.
void iwre_rollouts_replay() {
  process::LearnerSettings s;
  s.ppo = {.rollout_steps = 128, .minibatch_size = 64, .epochs = 1};
  s.discriminator = {.learning_rate = 3e-4, .minibatch_size = 64, .discriminator_every = 1};
  s.query_buffer = 32;
  s.query_epochs = 1;
  s.expert_pretraining = {.epochs = 1, .minibatch_size = 64, .learning_rate = 3e-4};
  s.policy_pretraining = {.epochs = 1, .minibatch_size = 64, .learning_rate = 3e-4};
  const auto log = std::make_shared<Log>();
  std::vector<Logged> environments;
  environments.emplace_back(log);
  Learner<algo::IWRE, Logged> learner(std::move(environments), test::random_hoil_data<Logged>(3, 4, 200), s, 5, 4 * 128);
  bench::SimulationReplay<Task> replay(log);
  for (int i = 0; i < 4; ++i) {
    (void)learner.iterate();
    HOIL_CHECK_MSG(replay.replay(128), "IWRE's rollout " + std::to_string(i) + " did not replay");
  }
  HOIL_CHECK(!replay.replay(1));
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_replayed_test", [] {
    logging_changes_nothing();
    replay_reaches_the_same_state();
    a_changed_action_is_caught();
    copies_log_nothing();
    iwre_rollouts_replay();
  });
}
