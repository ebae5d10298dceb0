// Frame stacks drawn when they are read (drawn_frames.hpp) against frame stacks drawn as the game
// runs: a built-in game's environment, whose state keeps the RAMs, must show the same bytes at
// every step as the same game through a console that hides its RAM renderer (so the environment
// draws each step's screens, as it does for ALE), across resets, continued games, life losses,
// games that end inside a skip and frame skips 1 to 4; read in order, out of order, from copies
// and from the coexistence channel's records, which draw a frame that several stacks share once.
// Checkpoints keep the RAMs and reload them.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/expert_view_source.hpp"
#include "hoil/core/random.hpp"
#include "hoil/env/arcade.hpp"

namespace {

using namespace hoil;
using namespace hoil::arcade;

// The same game, with its screen read only through screen(): not a RamRenderedConsole.
template <ArcadeGame Game>
class ScreenOnlyConsole {
public:
  static constexpr std::size_t action_count = Game::action_count;
  void reset(std::uint64_t seed) noexcept { console_.reset(seed); }
  int act(int action) { return console_.act(action); }
  [[nodiscard]] int lives() const noexcept { return console_.lives(); }
  [[nodiscard]] bool game_over() const noexcept { return console_.game_over(); }
  void screen(Screen& out) const noexcept { console_.screen(out); }
  [[nodiscard]] const RamBytes& ram() const noexcept { return console_.ram(); }

private:
  BuiltinConsole<Game> console_;
};

// The same game, counting the screens drawn from RAM.
class CountingRenderer : public BuiltinConsole<Climb> {
public:
  static inline std::size_t drawn = 0;
  static void render(const RamBytes& ram, Screen& out) noexcept {
    ++drawn;
    Climb::render(ram, out);
  }
};

static_assert(RamRenderedConsole<BuiltinConsole<Climb>>);
static_assert(!RamRenderedConsole<ScreenOnlyConsole<Climb>>);
using Drawn = Environment<BuiltinConsole<Climb>>;
using Eager = Environment<ScreenOnlyConsole<Climb>>;
static_assert(std::same_as<expert_view_source_t<Drawn>, DrawnFrameStack<BuiltinConsole<Climb>>>);
static_assert(std::same_as<expert_view_source_t<Eager>, StoredView<FrameStack>>);
static_assert(sizeof(Drawn::state_type) < sizeof(Eager::state_type) / 20, "the drawn state keeps 1 KB of RAMs");
static_assert(ExpertViewSource<DrawnFrameStack<BuiltinConsole<Climb>>, FrameStack>);
// A source that names a cache must draw through it: the store would call view(record, cache).
struct CacheUnused {
  using record_type = FrameStackSource;
  using cache_type = DrawnFrames;
  static FrameStack::value_type view(const record_type&);
};
static_assert(!ExpertViewSource<CacheUnused, FrameStack>);

// Both environments under the same random actions: the same stacks at every step, in order from
// the environment, and from the records.
template <ArcadeGame Game>
void same_stacks(AtariSettings settings, std::size_t steps, std::uint64_t seed) {
  Environment<BuiltinConsole<Game>> drawn(BuiltinConsole<Game>{}, settings);
  Environment<ScreenOnlyConsole<Game>> eager(ScreenOnlyConsole<Game>{}, settings);
  Rng rng(seed);
  std::uint64_t episodes = 0;
  drawn.reset(episodes);
  eager.reset(episodes);
  DrawnFrames store_frames;
  std::size_t differing = 0, from_records = 0, ends = 0;
  for (std::size_t t = 0; t < steps; ++t) {
    const auto expected = eager.expert_view(eager.state());
    differing += drawn.expert_view(drawn.state()) != expected;
    from_records +=
        DrawnFrameStack<BuiltinConsole<Game>>::view(drawn.expert_view_record(drawn.state()), store_frames) != expected;
    if (t % 500 == 499) store_frames.clear();  // as the store does after each rollout
    HOIL_CHECK(drawn.state().ram == eager.state().ram);
    const int action = int(rng.below(Game::action_count));
    const StepResult a = drawn.step(action), b = eager.step(action);
    HOIL_CHECK(a.reward == b.reward && a.terminated == b.terminated && a.truncated == b.truncated);
    if (a.terminated || a.truncated) {
      ++ends;
      drawn.reset(++episodes);
      eager.reset(episodes);
    }
  }
  HOIL_CHECK_MSG(differing == 0 && from_records == 0,
                 std::string(Game::name) + ", frame skip " + std::to_string(settings.frame_skip) + ": " +
                     std::to_string(differing) + " stacks drawn by the environment and " +
                     std::to_string(from_records) + " drawn from records differ from the screens drawn as it ran");
  HOIL_CHECK_MSG(ends >= 3, std::string(Game::name) + ": only " + std::to_string(ends) + " episodes ended");
}

// Stacks read out of order, from old states and from copies, are still the right ones (the
// cache of the last frames is keyed by their RAMs, not by when they were drawn).
void out_of_order() {
  Drawn drawn;
  Eager eager;
  drawn.reset(5);
  eager.reset(5);
  std::vector<Drawn::state_type> states;
  std::vector<FrameStack::value_type> expected;
  Rng rng(9);
  for (int t = 0; t < 40; ++t) {
    states.push_back(drawn.state());
    expected.push_back(eager.expert_view(eager.state()));
    const int action = int(rng.below(Climb::action_count));
    const bool ended = drawn.step(action).terminated;
    (void)eager.step(action);
    if (ended) break;
  }
  HOIL_CHECK(states.size() >= 10);
  std::size_t wrong = 0;
  for (std::size_t i = states.size(); i-- > 0;) wrong += drawn.expert_view(states[i]) != expected[i];
  for (std::size_t i = 0; i < states.size(); i += 3) wrong += Drawn(drawn).expert_view(states[i]) != expected[i];
  wrong += drawn.expert_view(states[0]) != expected[0];
  wrong += drawn.expert_view(states.back()) != expected.back();
  HOIL_CHECK_MSG(wrong == 0, std::to_string(wrong) + " stacks read out of order are wrong");
}

// A reader of every step's stack draws one frame (two screens) a step, as drawing them as the
// game runs would; a step that nothing reads draws none.
void one_frame_a_step() {
  Environment<CountingRenderer> env(CountingRenderer{}, {.terminal_on_life_loss = false});
  env.reset(2);
  (void)env.expert_view(env.state());
  const std::size_t before = CountingRenderer::drawn;
  int steps = 0;
  for (; steps < 200; ++steps) {
    const StepResult r = env.step(steps % 3);
    if (r.terminated || r.truncated) break;
    (void)env.expert_view(env.state());
  }
  HOIL_CHECK(steps >= 50);
  const std::size_t per_step = CountingRenderer::drawn - before;
  HOIL_CHECK_MSG(per_step <= 2 * std::size_t(steps), std::to_string(per_step) + " screens drawn for " +
                                                         std::to_string(steps) + " steps read in order");
  const std::size_t read = CountingRenderer::drawn;
  env.reset(3);
  for (int t = 0; t < 20 && !env.step(0).terminated; ++t) {
  }
  HOIL_CHECK(CountingRenderer::drawn == read);
}

// The store's frames: stacks of neighbouring steps read from their records draw each frame once,
// in any order; past its capacity the cache starts again, with the same stacks.
void store_draws_each_frame_once() {
  Environment<CountingRenderer> env(CountingRenderer{}, {.terminal_on_life_loss = false});
  env.reset(4);
  std::vector<FrameStackSource> records;
  std::vector<FrameStack::value_type> expected;
  for (int t = 0; t < 300; ++t) {
    records.push_back(env.expert_view_record(env.state()));
    expected.push_back(env.expert_view(env.state()));
    const StepResult r = env.step(t % 4);
    if (r.terminated || r.truncated) break;
  }
  HOIL_CHECK(records.size() >= 50);
  DrawnFrames frames;
  const std::size_t before = CountingRenderer::drawn;
  std::size_t wrong = 0;
  using Source = DrawnFrameStack<CountingRenderer>;
  for (std::size_t i = 0; i < records.size(); i += 2) wrong += Source::view(records[i], frames) != expected[i];
  for (std::size_t i = records.size(); i-- > 0;) wrong += Source::view(records[i], frames) != expected[i];
  const std::size_t drawn = CountingRenderer::drawn - before;
  HOIL_CHECK_MSG(wrong == 0, std::to_string(wrong) + " stacks drawn from records are wrong");
  HOIL_CHECK_MSG(drawn <= 2 * (records.size() + stack_depth),
                 std::to_string(drawn) + " screens drawn for the stacks of " + std::to_string(records.size()) +
                     " steps, each read once or twice");
  HOIL_CHECK(frames.size() <= records.size() + stack_depth);
  frames.clear();
  HOIL_CHECK(frames.size() == 0);

  // Stacks of distinct RAMs fill it past its capacity: it starts again, and draws the right stacks.
  FrameStackSource distinct = records.back();
  for (std::size_t n = 0; n < DrawnFrames::capacity / stack_depth + 8; ++n) {
    for (std::size_t k = 0; k < stack_depth; ++k) {
      distinct[k].last[ram_size - 1 - k] = std::uint8_t(n);
      distinct[k].last[ram_size - 5 - k] = std::uint8_t(n >> 8);
    }
    (void)Source::view(distinct, frames);
    HOIL_CHECK(frames.size() <= DrawnFrames::capacity);
  }
  HOIL_CHECK(frames.size() < DrawnFrames::capacity);
  HOIL_CHECK(Source::view(records.front(), frames) == expected.front());
}

// A checkpoint keeps the RAMs ("frame_rams"); the reloaded environment goes on with the same stacks.
void checkpoint() {
  Drawn drawn;
  drawn.reset(3);
  for (int t = 0; t < 7; ++t) (void)drawn.step(t % 2);
  ArchiveWriter writer;
  drawn.save_state(writer, "env/");
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hoil_arcade_drawn_frames.checkpoint";
  writer.write(path);
  const ArchiveReader reader(path);
  std::filesystem::remove(path);
  HOIL_CHECK(reader.contains("env/frame_rams") && !reader.contains("env/frames"));
  Drawn loaded;
  loaded.load_state(reader, "env/");
  HOIL_CHECK(loaded.expert_view(loaded.state()) == drawn.expert_view(drawn.state()));
  (void)drawn.step(1), (void)loaded.step(1);
  HOIL_CHECK(loaded.expert_view(loaded.state()) == drawn.expert_view(drawn.state()));
}

}  // namespace

int main() {
  return hoil::test::run("arcade drawn frames", [] {
    for (const int skip : {4, 3, 2, 1}) {
      const AtariSettings settings{.frame_skip = skip, .noop_max = 30, .max_episode_steps = 400};
      same_stacks<Climb>(settings, 1500, 1);
      same_stacks<Dodge>(settings, 1500, 2);
      same_stacks<Bricks>(settings, 1500, 3);
    }
    // Whole games (the game ends inside a skip, not at a life).
    same_stacks<Dodge>({.terminal_on_life_loss = false, .max_episode_steps = 2000}, 3000, 4);
    out_of_order();
    one_frame_a_step();
    store_draws_each_frame_once();
    checkpoint();
  });
}
