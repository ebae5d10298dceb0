// Speed of the built-in arcade games. BM_ArcadeFrame is one emulated frame of a game (its RAM
// update under a random action), BM_ArcadeRender one 210 x 160 screen drawn from a mid-game RAM,
// BM_MaxAndResize the preprocessing of a pair of screens, and BM_ArcadeStep a whole environment
// step with its observation read (4 frames, 2 screens, the maximum, the resize to 84 x 84, the
// frame stack), as pi_1 and the demonstrations read it. BM_ArcadeRamStep is the step alone, as
// pi_2's environment copies take it (less the copy of its 1 KB record onto the channel's tape): a
// built-in game's frames are drawn only when read (drawn_frames.hpp). Items per second are frames for the first two and environment steps for
// the rest, which also count emulated frames per second. Games restart where they end, inside
// the timing.
// BM_RomStep, built where ALE was found and run when HOIL_BENCH_ROM names a ROM, is the same step
// on that ROM through ALE (hoil/env/ale.hpp) with its 18 actions, for the ratio in one run.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>

#include "hoil/env/arcade.hpp"
#ifdef HOIL_BENCH_WITH_ALE
#include "hoil/env/ale.hpp"
#endif

namespace {

using namespace hoil;
using namespace hoil::arcade;

constexpr std::size_t action_pool = 4096;

std::vector<int> random_actions(std::size_t action_count) {
  Rng rng(17);
  std::vector<int> actions(action_pool);
  for (int& a : actions) a = int(rng.below(action_count));
  return actions;
}

// A RAM some way into a game played by the expert.
template <typename Game>
RamBytes mid_game_ram() {
  BuiltinConsole<Game> console;
  console.reset(3);
  typename Game::Expert expert(5);
  for (int frame = 0; frame < 600 && !console.game_over(); ++frame) console.act(expert.act(console.ram()));
  return console.ram();
}

template <typename Game>
void BM_ArcadeFrame(benchmark::State& state) {
  BuiltinConsole<Game> console;
  console.reset(1);
  const std::vector<int> actions = random_actions(Game::action_count);
  std::size_t k = 0;
  std::uint64_t games = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(console.act(actions[k]));
    if (console.game_over()) console.reset(++games);
    k = (k + 1) % action_pool;
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename Game>
void BM_ArcadeRender(benchmark::State& state) {
  const RamBytes ram = mid_game_ram<Game>();
  Screen screen;
  for (auto _ : state) {
    Game::render(ram, screen);
    benchmark::DoNotOptimize(screen.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_MaxAndResize(benchmark::State& state) {
  BuiltinConsole<Bricks> console;
  console.reset(1);
  Screen first, second;
  console.screen(first);
  console.act(1);
  console.screen(second);
  Frame frame;
  for (auto _ : state) {
    max_and_resize(first, second, frame);
    benchmark::DoNotOptimize(frame.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename C>
void time_steps(benchmark::State& state, Environment<C> env, bool read_frames = true) {
  std::uint64_t episodes = 0;
  env.reset(episodes);
  const std::vector<int> actions = random_actions(C::action_count);
  std::size_t k = 0;
  for (auto _ : state) {
    const StepResult r = env.step(actions[k]);
    benchmark::DoNotOptimize(r);
    if (read_frames) benchmark::DoNotOptimize(env.expert_view(env.state()).data());
    if (r.terminated || r.truncated) env.reset(++episodes);
    k = (k + 1) % action_pool;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()) * env.settings().frame_skip,
                                                  benchmark::Counter::kIsRate);
}

template <typename Game>
void BM_ArcadeStep(benchmark::State& state) {
  time_steps(state, Environment<BuiltinConsole<Game>>{});
}

template <typename Game>
void BM_ArcadeRamStep(benchmark::State& state) {
  time_steps(state, Environment<BuiltinConsole<Game>>{}, false);
}

#ifdef HOIL_BENCH_WITH_ALE
const bool rom_step_registered = [] {
  const char* rom = std::getenv("HOIL_BENCH_ROM");
  if (rom != nullptr && *rom != '\0') {
    ::ale::Logger::setMode(::ale::Logger::Warning);
    benchmark::RegisterBenchmark("BM_RomStep", [path = std::filesystem::path(rom)](benchmark::State& state) {
      time_steps(state, Environment<hoil::ale::FullActionConsole>(hoil::ale::FullActionConsole(path)));
    });
  }
  return true;
}();
#endif

BENCHMARK(BM_ArcadeFrame<Bricks>);
BENCHMARK(BM_ArcadeFrame<Dodge>);
BENCHMARK(BM_ArcadeFrame<Climb>);
BENCHMARK(BM_ArcadeRender<Bricks>);
BENCHMARK(BM_ArcadeRender<Dodge>);
BENCHMARK(BM_ArcadeRender<Climb>);
BENCHMARK(BM_MaxAndResize);
BENCHMARK(BM_ArcadeStep<Bricks>);
BENCHMARK(BM_ArcadeStep<Dodge>);
BENCHMARK(BM_ArcadeStep<Climb>);
BENCHMARK(BM_ArcadeRamStep<Bricks>);
BENCHMARK(BM_ArcadeRamStep<Dodge>);
BENCHMARK(BM_ArcadeRamStep<Climb>);

}  // namespace
