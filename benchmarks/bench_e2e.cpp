// End to end: PPO training on Hopper's full observation (rollout collection and updates, the
// settings hoil-expert uses), in environment steps per second. This binary also holds the
// environment benchmarks (bench_env.cpp), so BM_PpoHopper runs beside BM_RawMjStep/Hopper, the
// bare simulator loop, and their ratio is measured in one run:
//   hoil_bench_e2e --benchmark_filter='BM_PpoHopper|BM_RawMjStep/Hopper'
#include <benchmark/benchmark.h>

#include <vector>

#include "../examples/ppo_defaults.hpp"
#include "hoil/env/mujoco/hopper.hpp"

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

}  // namespace

BENCHMARK(BM_PpoHopper)->Unit(benchmark::kMillisecond)->MinTime(3.0);
