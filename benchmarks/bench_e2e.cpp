// End to end, in environment steps per second: PPO training on Hopper's full observation
// (rollout collection and updates, the settings hoil-expert uses), and IWRE's training of pi_2
// on Hopper's O_L (PPO, D2 and g2 updates, queries through the channel, the H/O/N figures of
// each metrics row's rollout: the settings hoil-mujoco uses). This binary also holds the
// environment benchmarks (bench_env.cpp), so both run beside BM_RawMjStep/Hopper, the bare
// simulator loop, and their ratios are measured in one run:
//   hoil_bench_e2e --benchmark_filter='BM_PpoHopper|BM_IwreHopper|BM_RawMjStep/Hopper'
// BM_IwreOverRawHopper times IWRE and the raw loop in turn and reports their ratio directly;
// BM_IwreOverReplayHopper does the same against MuJoCo replaying IWRE's own states.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "../examples/mujoco/options.hpp"
#include "../examples/ppo_defaults.hpp"
#include "hoil/env/mujoco/hopper.hpp"
#include "hoil/iwre.hpp"
#include "../tests/process/random_hoil_data.hpp"
#include "alternating_timer.hpp"
#include "raw_mujoco.hpp"
#include "replayed_mujoco.hpp"

namespace {

void BM_PpoHopper(benchmark::State& state) {
  using Task = hoil::mujoco::HopperTask;
  using Env = hoil::FullView<hoil::mujoco::Environment<Task>>;
  hoil::examples::ExpertAgent<Task> agent(std::vector<Env>(1), hoil::examples::ppo_defaults(Task::name), 1, 1'000'000);
  for (auto _ : state) {
    const hoil::rl::PpoIteration it = agent.iterate();
    benchmark::DoNotOptimize(it.policy_loss);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(agent.settings().rollout_steps));
}

using IwreOnHopper = hoil::Learner<hoil::algo::IWRE, hoil::mujoco::Environment<hoil::mujoco::HopperTask>>;

// hoil-mujoco's settings for pi_2 on Hopper, with H/O/N diagnostics every that many iterations.
hoil::process::LearnerSettings iwre_settings(std::size_t diagnostics_every) {
  hoil::process::LearnerSettings settings;
  settings.ppo = hoil::examples::learner_ppo_defaults(hoil::mujoco::HopperTask::name);
  settings.diagnostics_every = diagnostics_every;
  return settings;
}

// Stand-in data: what they hold does not change the work an iteration does (queries are capped
// by the budget). The learner's seed does change the states pi_2 visits, and with them what
// MuJoCo's steps cost (contacts), so the ratios below are measured over several seeds.
IwreOnHopper iwre_on_hopper(const hoil::process::LearnerSettings& settings, std::uint64_t seed = 1) {
  using Env = hoil::mujoco::Environment<hoil::mujoco::HopperTask>;
  return IwreOnHopper(std::vector<Env>(1), hoil::test::random_hoil_data<Env>(1), settings, seed, 1'000'000);
}

void BM_IwreHopper(benchmark::State& state) {
  const hoil::process::LearnerSettings settings = iwre_settings(std::size_t(state.range(0)));
  IwreOnHopper learner = iwre_on_hopper(settings);
  for (auto _ : state) {
    const hoil::process::LearnerIteration it = learner.iterate();
    benchmark::DoNotOptimize(it.queries);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(settings.ppo.rollout_steps));
  state.counters["queries"] = double(learner.queries());
}

// IWRE's training as hoil-mujoco runs it (the H/O/N figures of the rollout before each metrics
// row, one every --eval-every steps; the evaluations themselves are not timed) and `reference`,
// which simulates as many env steps, timed in turn within each benchmark iteration: one IWRE
// iteration (rollout_steps env steps), then the reference, the order swapped each time, so that
// a neighbour's load on a shared machine slows both alike. `ratio` is IWRE's env steps per second
// over the reference's. A reference that returns false stops the benchmark with `failure`.
template <typename Learner, typename Reference>
void time_iwre_against(benchmark::State& state, Learner& learner, std::size_t steps, Reference&& reference,
                       const char* failure = "the reference loop failed") {
  const std::uint64_t eval_every = hoil::examples::MujocoOptions{}.eval_every;
  std::uint64_t next_row = learner.env_steps() + eval_every;  // as TrainingLoop schedules its evaluations
  const auto iwre = [&] {
    benchmark::DoNotOptimize(learner.iterate().queries);
    if (learner.env_steps() >= next_row) {
      benchmark::DoNotOptimize(learner.last_rollout_regions());
      next_row = learner.env_steps() + eval_every;
    }
  };
  hoil::bench::AlternatingTimer timer;
  bool ok = true;
  for (auto _ : state) {
    timer.round(iwre, [&] { ok = reference(); });
    if (!ok) {
      state.SkipWithError(failure);
      return;
    }
  }
  const double total_steps = double(state.iterations()) * double(steps);
  state.counters["ratio"] = timer.second_seconds() / timer.first_seconds();
  state.counters["iwre_steps_per_second"] = total_steps / timer.first_seconds();
  state.counters["reference_steps_per_second"] = total_steps / timer.second_seconds();
}

// Against the bare simulator loop of BM_RawMjStep/Hopper (random actions). Argument: the
// learner's seed.
void BM_IwreOverRawHopper(benchmark::State& state) {
  const hoil::process::LearnerSettings settings = iwre_settings(0);
  IwreOnHopper learner = iwre_on_hopper(settings, std::uint64_t(state.range(0)));
  hoil::bench::RawMujocoLoop<hoil::mujoco::HopperTask> raw;
  const std::size_t steps = settings.ppo.rollout_steps;
  time_iwre_against(state, learner, steps, [&] {
    for (std::size_t k = 0; k < steps; ++k) raw.step();
    benchmark::DoNotOptimize(raw.data().qpos[0]);
    return true;
  });
}

// Against MuJoCo simulating IWRE's own states again (replayed_mujoco.hpp): the reference replays
// the iteration before the one just timed, checked step by step against the logged x positions.
// Its ratio is the share of IWRE's time that is simulation. Argument: the learner's seed.
void BM_IwreOverReplayHopper(benchmark::State& state) {
  using Task = hoil::mujoco::HopperTask;
  using Env = hoil::bench::LoggedEnvironment<Task>;
  const hoil::process::LearnerSettings settings = iwre_settings(0);
  const auto log = std::make_shared<hoil::bench::SimulationLog<Task>>();
  std::vector<Env> environments;
  environments.emplace_back(log);  // in place: a copy would log nothing
  hoil::Learner<hoil::algo::IWRE, Env> learner(std::move(environments), hoil::test::random_hoil_data<Env>(1), settings,
                                                std::uint64_t(state.range(0)), 1'000'000);
  hoil::bench::SimulationReplay<Task> replay(log);
  const std::size_t steps = settings.ppo.rollout_steps;
  learner.iterate();  // the replay's first iteration
  time_iwre_against(state, learner, steps, [&] { return replay.replay(steps); },
                    "the replay left IWRE's states (or ran out of logged steps)");
}

}  // namespace

BENCHMARK(BM_PpoHopper)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// Argument: H/O/N figures every that many iterations (0: never; hoil-mujoco computes them only
// for its metrics rows, about one iteration in 25, as BM_IwreOverRawHopper does).
BENCHMARK(BM_IwreHopper)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// Argument: the learner's seed. Seeds 1-5 of one build gave ratios from 0.830 to 0.851 against
// the bare loop: the spread is the states', not the timer's, so read the median over the seeds.
BENCHMARK(BM_IwreOverRawHopper)->DenseRange(1, 5)->Unit(benchmark::kMillisecond)->MinTime(6.0);
BENCHMARK(BM_IwreOverReplayHopper)->DenseRange(1, 5)->Unit(benchmark::kMillisecond)->MinTime(6.0);
