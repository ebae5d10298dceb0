// End to end, in environment steps per second: PPO training on Hopper's full observation
// (rollout collection and updates, the settings hoil-expert uses), and IWRE's training of pi_2
// on Hopper's O_L (PPO, D2 and g2 updates, queries through the channel, H/O/N diagnostics: the
// settings hoil-mujoco uses). This binary also holds the environment benchmarks
// (bench_env.cpp), so both run beside BM_RawMjStep/Hopper, the bare simulator loop, and their
// ratios are measured in one run:
//   hoil_bench_e2e --benchmark_filter='BM_PpoHopper|BM_IwreHopper|BM_RawMjStep/Hopper'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "../examples/ppo_defaults.hpp"
#include "hoil/env/mujoco/hopper.hpp"
#include "hoil/iwre.hpp"
#include "../tests/process/random_hoil_data.hpp"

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

void BM_IwreHopper(benchmark::State& state) {
  using Task = hoil::mujoco::HopperTask;
  using Env = hoil::mujoco::Environment<Task>;
  // Stand-in data: what they hold does not change the work an iteration does (queries are
  // capped by the budget).
  const hoil::process::HoilData data = hoil::test::random_hoil_data<Env>(1);
  hoil::process::LearnerSettings settings;
  settings.ppo = hoil::examples::learner_ppo_defaults(Task::name);
  settings.diagnostics_every = std::size_t(state.range(0));
  hoil::Learner<hoil::algo::IWRE, Env> learner(std::vector<Env>(1), data, settings, 1, 1'000'000);
  for (auto _ : state) {
    const hoil::process::LearnerIteration it = learner.iterate();
    benchmark::DoNotOptimize(it.queries);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(settings.ppo.rollout_steps));
  state.counters["queries"] = double(learner.queries());
}

}  // namespace

BENCHMARK(BM_PpoHopper)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// Argument: H/O/N diagnostics every that many iterations (1: hoil-mujoco's default; 0: never).
BENCHMARK(BM_IwreHopper)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(3.0);
