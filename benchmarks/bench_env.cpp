// Cost of the MuJoCo environments. BM_RawMjStep is the floor: the bare simulation loop (random
// controls, mj_step x frame skip) on the same model. BM_EnvStep is hoil's step on top of it
// (checks, observation, reward, health, time limit). Both restart an episode where the task
// would end it, so that both simulate the same kind of states (a fallen hopper lying on the floor
// has more contacts than a hopping one); the restart is in both timings. BM_VecEnvStep steps 8
// copies (BM_VecEnvStep32: 32) on 1 or 2 threads; items per second are environment steps per
// second throughout.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "hoil/env/mujoco.hpp"
#include "raw_mujoco.hpp"

namespace {

using namespace hoil;
using namespace hoil::mujoco;

using bench::action_pool;
using bench::random_actions;

template <typename Task>
void env_step(benchmark::State& state) {
  Environment<Task> env;
  env.reset(1);
  const std::vector<float> actions = random_actions<Task>(action_pool);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::span<const float> action(actions.data() + k * Task::action_size, Task::action_size);
    const StepResult r = env.step(action);
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) env.reset();
    k = (k + 1) % action_pool;
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename Task>
void raw_mj_step(benchmark::State& state) {
  bench::RawMujocoLoop<Task> loop;
  for (auto _ : state) {
    loop.step();
    benchmark::DoNotOptimize(loop.data().qpos[0]);
  }
  state.SetItemsProcessed(state.iterations());
}

// Copies per batch: with 8, one copy's step (tens of microseconds, varying with contacts) is a
// large share of each thread's work, so load imbalance caps the 2-thread speed-up; 32 shows the
// pool with finer grain.
template <typename Task, std::size_t copies>
void vec_env_step(benchmark::State& state) {
  VectorEnvironment<Task> vec(copies, static_cast<std::size_t>(state.range(0)));
  vec.reset(1);
  const std::vector<float> actions = random_actions<Task>(action_pool);
  const std::size_t batches = action_pool / copies;
  std::size_t k = 0;
  for (auto _ : state) {
    vec.step(std::span<const float>(actions).subspan(k * copies * Task::action_size, copies * Task::action_size));
    benchmark::DoNotOptimize(vec.results().data());
    k = (k + 1) % batches;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(copies));
}

template <typename Task>
void register_task() {
  const std::string name(Task::name);
  benchmark::RegisterBenchmark(("BM_EnvStep/" + name).c_str(), env_step<Task>);
  benchmark::RegisterBenchmark(("BM_RawMjStep/" + name).c_str(), raw_mj_step<Task>);
  benchmark::RegisterBenchmark(("BM_VecEnvStep/" + name).c_str(), vec_env_step<Task, 8>)
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_VecEnvStep32/" + name).c_str(), vec_env_step<Task, 32>)
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime();
}

const bool registered = [] {
  register_task<HopperTask>();
  register_task<Walker2dTask>();
  register_task<SwimmerTask>();
  register_task<ReacherTask>();
  register_task<HumanoidTask>();
  return true;
}();

}  // namespace
