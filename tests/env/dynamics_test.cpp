// Episodes: termination exactly at the health thresholds, the reward equal to its formula
// recomputed from mjData, the time limits, identical trajectories from identical seeds, and random
// actions ending Hopper and Walker2d episodes early while Swimmer runs to 1000 steps.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/env/mujoco.hpp"

namespace {

using namespace hoil;
using namespace hoil::mujoco;

template <typename Env>
typename Env::action_type random_action(Rng& rng, double bound) {
  typename Env::action_type a{};
  for (auto& x : a) x = static_cast<float>(rng.uniform(-bound, bound));
  return a;
}

// The control cost of the action as given, before MuJoCo limits the force it makes (Gymnasium
// v4's tasks charge the action itself, beyond the control range too).
template <typename Action>
double ctrl_cost(const Action& action) {
  double sum = 0.0;
  for (const float a : action) sum += double(a) * double(a);
  return sum;
}

// Health of a state set directly: qpos is the task's reference with one coordinate changed.
template <typename Env>
bool healthy_with(Env& env, int coordinate, double value) {
  std::vector<double> qpos(env.model().qpos0, env.model().qpos0 + env.model().nq);
  std::vector<double> qvel(static_cast<std::size_t>(env.model().nv), 0.0);
  if (coordinate < env.model().nq) {
    qpos[static_cast<std::size_t>(coordinate)] = value;
  } else {
    qvel[static_cast<std::size_t>(coordinate - env.model().nq)] = value;
  }
  env.set_state(qpos, qvel);
  return env.healthy();
}

double above(double x) { return std::nextafter(x, INFINITY); }
double below(double x) { return std::nextafter(x, -INFINITY); }

// Every bound is strict: at the threshold the robot is unhealthy, one ulp inside it is healthy.
void termination_at_thresholds() {
  Hopper hopper;
  hopper.reset(1);
  HOIL_CHECK(!healthy_with(hopper, 1, 0.7) && healthy_with(hopper, 1, above(0.7)));
  HOIL_CHECK(!healthy_with(hopper, 2, 0.2) && healthy_with(hopper, 2, below(0.2)));
  HOIL_CHECK(!healthy_with(hopper, 2, -0.2) && healthy_with(hopper, 2, above(-0.2)));
  HOIL_CHECK(!healthy_with(hopper, 3, -100.0) && healthy_with(hopper, 3, above(-100.0)));
  HOIL_CHECK(!healthy_with(hopper, 6 + 2, 100.0) && healthy_with(hopper, 6 + 2, below(100.0)));
  // qvel[0] and qvel[1] are in state[2:] too (state is qpos ++ qvel); qpos[0] is not.
  HOIL_CHECK(!healthy_with(hopper, 6 + 0, 100.0) && healthy_with(hopper, 0, 1000.0));

  Walker2d walker;
  walker.reset(1);
  HOIL_CHECK(!healthy_with(walker, 1, 0.8) && healthy_with(walker, 1, above(0.8)));
  HOIL_CHECK(!healthy_with(walker, 1, 2.0) && healthy_with(walker, 1, below(2.0)));
  HOIL_CHECK(!healthy_with(walker, 2, 1.0) && healthy_with(walker, 2, below(1.0)));
  HOIL_CHECK(!healthy_with(walker, 2, -1.0) && healthy_with(walker, 2, above(-1.0)));
  HOIL_CHECK(healthy_with(walker, 9 + 3, 1e6));  // Walker2d has no velocity bound

  Humanoid humanoid;
  humanoid.reset(1);
  HOIL_CHECK(!healthy_with(humanoid, 2, 1.0) && healthy_with(humanoid, 2, above(1.0)));
  HOIL_CHECK(!healthy_with(humanoid, 2, 2.0) && healthy_with(humanoid, 2, below(2.0)));

  // A step reports termination from the state it reached: tilted far past 0.2 and at rest, the
  // hopper is still tilted 8 ms later.
  hopper.reset(2);
  hopper.set_state(std::array<double, 6>{0.0, 1.25, 1.0, 0.0, 0.0, 0.0}, std::array<double, 6>{});
  const StepResult r = hopper.step({0.0f, 0.0f, 0.0f});
  HOIL_CHECK(r.terminated && !hopper.healthy() && hopper.data().qpos[2] > 0.2);
}

struct EpisodeStats {
  int episodes = 0;
  int terminated = 0;
  int truncated = 0;
  int longest = 0;
};

// Runs random episodes; at every step checks the reward against `expected_reward(the env after
// the step, what before_of read before it, the action)` and termination against the health test.
template <typename Env, typename Before, typename Reward>
EpisodeStats run_episodes(int episodes, std::uint64_t seed, double action_bound, Before before_of,
                          Reward expected_reward) {
  Env env;
  Rng rng(seed);
  EpisodeStats stats;
  const std::string name(Env::task_type::name);
  for (int e = 0; e < episodes; ++e) {
    env.reset(rng.next());
    for (;;) {
      const auto before = before_of(env.data());
      const auto action = random_action<Env>(rng, action_bound);
      const StepResult r = env.step(action);
      HOIL_CHECK_CLOSE(r.reward, expected_reward(env, before, action), 1e-12, 1e-12);
      HOIL_CHECK_MSG(r.terminated == !env.healthy(), name + ": termination differs from the health test");
      HOIL_CHECK_MSG(r.truncated == (env.elapsed_steps() == Env::task_type::time_limit), name + ": truncation");
      if (r.terminated || r.truncated) {
        ++stats.episodes;
        stats.terminated += r.terminated ? 1 : 0;
        stats.truncated += r.truncated ? 1 : 0;
        stats.longest = std::max(stats.longest, env.elapsed_steps());
        HOIL_CHECK(!env.running());
        break;
      }
    }
  }
  return stats;
}

void rewards_and_episode_ends() {
  const auto x_of = [](const mjData& d) { return d.qpos[0]; };
  // Actions beyond the control range (±1.5): MuJoCo clamps the force, the cost sees the action
  // as given (a clamp of the action before the cost would fail this).
  const auto hopper = run_episodes<Hopper>(20, 1, 1.5, x_of, [](const Hopper& env, double x, const auto& action) {
    return (env.data().qpos[0] - x) / 0.008 + 1.0 - 1e-3 * ctrl_cost(action);
  });
  HOIL_CHECK_MSG(hopper.terminated == 20 && hopper.longest < 1000, "Hopper: random episodes must fall");
  const auto walker = run_episodes<Walker2d>(20, 2, 1.0, x_of, [](const Walker2d& env, double x, const auto& action) {
    return (env.data().qpos[0] - x) / 0.008 + 1.0 - 1e-3 * ctrl_cost(action);
  });
  HOIL_CHECK_MSG(walker.terminated == 20 && walker.longest < 1000, "Walker2d: random episodes must fall");
  const auto swimmer = run_episodes<Swimmer>(2, 3, 1.0, x_of, [](const Swimmer& env, double x, const auto& action) {
    return (env.data().qpos[0] - x) / 0.04 - 1e-4 * ctrl_cost(action);
  });
  HOIL_CHECK_MSG(swimmer.terminated == 0 && swimmer.truncated == 2 && swimmer.longest == 1000,
                 "Swimmer: episodes must run to the 1000-step limit");

  const auto distance = [](const mjData& d) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double v = d.xpos[3 * ReacherTask::fingertip_body + k] - d.xpos[3 * ReacherTask::target_body + k];
      sum += v * v;
    }
    return std::sqrt(sum);
  };
  const auto reacher = run_episodes<Reacher>(4, 4, 1.0, distance, [](const Reacher&, double dist, const auto& action) {
    return -dist - ctrl_cost(action);
  });
  HOIL_CHECK_MSG(reacher.truncated == 4 && reacher.terminated == 0 && reacher.longest == 50,
                 "Reacher: episodes must last 50 steps");

  Humanoid probe;
  const mjModel& hm = probe.model();
  const auto mass_centre_x = [&hm](const mjData& d) {
    double moment = 0.0;
    double mass = 0.0;
    for (int b = 0; b < hm.nbody; ++b) {
      moment += hm.body_mass[b] * d.xipos[3 * b];
      mass += hm.body_mass[b];
    }
    return moment / mass;
  };
  const auto humanoid = run_episodes<Humanoid>(3, 5, 0.4, mass_centre_x, [&](const Humanoid& env, double x, const auto& action) {
    return 1.25 * (mass_centre_x(env.data()) - x) / 0.015 + 5.0 - 0.1 * ctrl_cost(action);
  });
  HOIL_CHECK_MSG(humanoid.terminated == 3 && humanoid.longest < 1000, "Humanoid: random episodes must fall");
}

// Same seed, same actions: bitwise the same trajectory, also from a fresh environment; another
// seed gives another start.
template <typename Env>
std::vector<typename Env::state_type> trajectory(std::uint64_t seed, int steps) {
  Env env;
  env.reset(seed);
  Rng actions(99);
  std::vector<typename Env::state_type> states{env.state()};
  for (int t = 0; t < steps; ++t) {
    const StepResult r = env.step(random_action<Env>(actions, 1.0));
    if (r.terminated || r.truncated) env.reset();
    states.push_back(env.state());
  }
  return states;
}

template <typename Env>
void deterministic(int steps) {
  const std::string name(Env::task_type::name);
  HOIL_CHECK_MSG(trajectory<Env>(42, steps) == trajectory<Env>(42, steps), name + ": same seed, different trajectory");
  HOIL_CHECK_MSG(trajectory<Env>(42, 0) != trajectory<Env>(43, 0), name + ": different seeds, same start");
}

// A step once the episode has ended, or before any reset, is refused.
void steps_outside_episodes() {
  Swimmer fresh;
  HOIL_CHECK_THROWS(error, (void)fresh.step({0.0f, 0.0f}), "Swimmer: step() called before the first reset");
  Hopper hopper;
  hopper.reset(3);
  hopper.set_state(std::array<double, 6>{0.0, 1.25, 1.0, 0.0, 0.0, 0.0}, std::array<double, 6>{});
  HOIL_CHECK(hopper.step({0.0f, 0.0f, 0.0f}).terminated);
  HOIL_CHECK_THROWS(error, (void)hopper.step({0.0f, 0.0f, 0.0f}), "Hopper: step() called after the episode ended");
  hopper.reset();
  HOIL_CHECK(hopper.running() && hopper.elapsed_steps() == 0);
}

}  // namespace

int main() {
  return hoil::test::run("env_mujoco_dynamics_test", [] {
    termination_at_thresholds();
    rewards_and_episode_ends();
    deterministic<Hopper>(300);
    deterministic<Walker2d>(300);
    deterministic<Swimmer>(300);
    deterministic<Reacher>(300);
    deterministic<Humanoid>(150);
    steps_outside_episodes();
  });
}
