// The Atari preprocessing against frames computed by hand, and the environment's frame skip,
// no-op starts, life-loss episodes and truncation on a scripted console whose every frame is
// known.
#include <algorithm>
#include <cstdint>
#include <string>

#include "check.hpp"
#include "hoil/env/arcade/environment.hpp"
#include "hoil/env/arcade/preprocessing.hpp"

namespace {

using namespace hoil;
using namespace hoil::arcade;

std::uint8_t at(const Frame& frame, std::size_t row, std::size_t column) { return frame[row * frame_size + column]; }

// 210 / 84 = 2.5 source rows and 160 / 84 = 1.905 source columns per output pixel.
void resize_by_hand() {
  Screen blank{}, screen{};
  Frame out{};

  screen.fill(77);
  max_and_resize(screen, screen, out);
  HOIL_CHECK(std::ranges::all_of(out, [](std::uint8_t v) { return v == 77; }));

  // Rows 0-4 at 100: output rows 0 ([0, 2.5)) and 1 ([2.5, 5)) are 100, row 2 ([5, 7.5)) is 0.
  screen.fill(0);
  fill_rect(screen, 0, 0, screen_width, 5, 100);
  max_and_resize(screen, blank, out);
  HOIL_CHECK(at(out, 0, 40) == 100 && at(out, 1, 40) == 100 && at(out, 2, 40) == 0);

  // One pixel of 255 at row 2, column 0: it lies half in output row 0 and half in row 1 (0.5 of
  // 2.5 rows each) and makes up 1 / 1.905 of output column 0: 255 * 0.2 * 0.525 = 26.8 -> 27.
  screen.fill(0);
  screen[2 * screen_width + 0] = 255;
  max_and_resize(blank, screen, out);
  HOIL_CHECK_MSG(at(out, 0, 0) == 27 && at(out, 1, 0) == 27,
                 "single pixel: " + std::to_string(at(out, 0, 0)) + ", " + std::to_string(at(out, 1, 0)));
  HOIL_CHECK(at(out, 0, 1) == 0 && at(out, 2, 0) == 0);

  // Column 1 at 255 over rows 0-4: output column 0 takes 0.905 of it (weight 0.475: 121.1 -> 121),
  // output column 1 the remaining 0.095 (weight 0.05: 12.75 -> 13).
  screen.fill(0);
  fill_rect(screen, 1, 0, 1, 5, 255);
  max_and_resize(screen, blank, out);
  HOIL_CHECK_MSG(at(out, 0, 0) == 121 && at(out, 0, 1) == 13,
                 "column 1: " + std::to_string(at(out, 0, 0)) + ", " + std::to_string(at(out, 0, 1)));

  // The maximum of the two screens, pixel by pixel: 60 over the left half, 200 over the right,
  // and 90 where the first has 90 and the second 30.
  Screen first{}, second{};
  fill_rect(first, 0, 0, 80, screen_height, 60);
  fill_rect(second, 80, 0, 80, screen_height, 200);
  fill_rect(first, 0, 100, 160, 10, 90);
  fill_rect(second, 0, 100, 160, 10, 30);
  max_and_resize(first, second, out);
  HOIL_CHECK(at(out, 10, 5) == 60 && at(out, 10, 80) == 200 && at(out, 41, 5) == 90 && at(out, 41, 80) == 90);
  max_and_resize(second, first, out);
  HOIL_CHECK(at(out, 10, 5) == 60 && at(out, 41, 80) == 90);
}

void stacking() {
  FrameStack::value_type stack{};
  Frame frame{};
  frame.fill(1);
  push_frame(frame, stack, true);
  HOIL_CHECK(std::ranges::all_of(stack, [](std::uint8_t v) { return v == 1; }));
  for (std::uint8_t k = 2; k <= 5; ++k) {
    frame.fill(k);
    push_frame(frame, stack);
  }
  // Oldest first: channels 0..3 hold frames 2..5 at every pixel.
  for (std::size_t c = 0; c < stack_depth; ++c) {
    HOIL_CHECK(stack[FrameStack::index(0, 0, c)] == 2 + c && stack[FrameStack::index(83, 83, c)] == 2 + c);
  }
}

// Frame n (counted from the last reset) shows the value n everywhere, pays n, and costs a life at
// frames 20 and 40; the game ends after frame 60.
struct CountingConsole {
  static constexpr std::size_t action_count = 4;
  int frames = 0, resets = 0, last_action = -1;
  RamBytes memory{};

  void reset(std::uint64_t) {
    frames = 0;
    ++resets;
  }
  int act(int action) {
    last_action = action;
    memory[0] = std::uint8_t(++frames);
    return frames;
  }
  [[nodiscard]] int lives() const { return 3 - (frames >= 20) - (frames >= 40); }
  [[nodiscard]] bool game_over() const { return frames >= 60; }
  void screen(Screen& out) const { out.fill(std::uint8_t(frames)); }
  [[nodiscard]] const RamBytes& ram() const { return memory; }
};
static_assert(Console<CountingConsole>);

// The same, but frame n shows 250, 240, 40 or 30 as n % 4 is 1, 2, 3 or 0: in a step of four
// frames from frame 0, the maximum of the last two (40, 30) is the third frame's, so it differs
// from the last frame alone (30) and from any pair with an earlier frame (250 or 240).
struct SkipPatternConsole : CountingConsole {
  void screen(Screen& out) const {
    static constexpr std::uint8_t by_phase[4] = {30, 250, 240, 40};
    out.fill(by_phase[frames % 4]);
  }
};
static_assert(Console<SkipPatternConsole>);

void max_of_the_last_two_frames() {
  Environment<SkipPatternConsole> env(SkipPatternConsole{}, {.frame_skip = 4, .noop_max = 0});
  env.reset(1);
  for (int step = 0; step < 3; ++step) {
    (void)env.step(0);
    const std::uint8_t newest = env.state().frames[FrameStack::index(40, 40, 3)];
    HOIL_CHECK_MSG(newest == 40, "step " + std::to_string(step) + ": the newest frame is " + std::to_string(newest) +
                                     ", not the maximum of the skip's last two frames (40, 30) = 40");
  }
}

// Steps (NOOP) until the episode ends; returns how many, with the last step's result in `last`.
template <typename C>
int steps_to_episode_end(Environment<C>& env, StepResult& last) {
  int steps = 0;
  do {
    last = env.step(0);
    ++steps;
  } while (!last.terminated && !last.truncated);
  return steps;
}

void environment_semantics() {
  Environment<CountingConsole> env(CountingConsole{}, {.frame_skip = 4, .noop_max = 3});
  env.reset(11);
  const int noops = env.console().frames;
  HOIL_CHECK_MSG(noops >= 1 && noops <= 3, "no-op frames " + std::to_string(noops));
  HOIL_CHECK(env.console().last_action == 0);
  // The first observation repeats the first frame in all four channels.
  HOIL_CHECK(env.state().frames[FrameStack::index(5, 5, 0)] == noops && env.state().frames[FrameStack::index(5, 5, 3)] == noops);

  const StepResult first = env.step(2);
  // Four frames, paying noops+1 .. noops+4; the newest channel is the later of the last two.
  HOIL_CHECK(first.reward == 4.0 * noops + 10.0 && !first.terminated && !first.truncated);
  HOIL_CHECK(env.state().frames[FrameStack::index(5, 5, 3)] == noops + 4 && env.state().frames[FrameStack::index(5, 5, 2)] == noops);
  HOIL_CHECK(env.state().ram[0] == noops + 4 && env.console().last_action == 2);

  // A life goes at frame 20: that step terminates, and reset continues the same game.
  StepResult result;
  int steps = 1;
  do {
    result = env.step(1);
    ++steps;
  } while (!result.terminated && steps < 10);
  HOIL_CHECK(result.terminated && env.console().frames >= 20 && env.console().frames < 24);
  HOIL_CHECK_THROWS(invalid_argument, (void)env.step(1), "step() before reset()");
  const int frames_at_loss = env.console().frames;
  env.reset(12);
  HOIL_CHECK(env.console().resets == 1 && env.console().frames == frames_at_loss);

  // Game over: the next reset starts a new game.
  do {
    result = env.step(1);
    if (result.terminated && !env.console().game_over()) env.reset(14);
  } while (!env.console().game_over());
  HOIL_CHECK(result.terminated);
  env.reset(13);
  HOIL_CHECK(env.console().resets == 2 && env.console().frames >= 1 && env.console().frames <= 3);

  // Without terminal_on_life_loss the episode runs to the end of the game; truncation at
  // max_episode_steps.
  Environment<CountingConsole> whole(CountingConsole{}, {.noop_max = 0, .terminal_on_life_loss = false});
  whole.reset(1);
  const int length = steps_to_episode_end(whole, result);
  HOIL_CHECK(length == 15 && result.terminated && whole.console().frames == 60);
  Environment<CountingConsole> short_episodes(CountingConsole{}, {.noop_max = 0, .max_episode_steps = 3});
  short_episodes.reset(1);
  (void)short_episodes.step(0), (void)short_episodes.step(0);
  result = short_episodes.step(0);
  HOIL_CHECK(result.truncated && !result.terminated);
  // Truncation counts a whole game's steps, over its lives (as ALE does): a life lost at frame 20
  // (step 5) ends that episode, and the game, continued, is truncated at its step 8, the third of
  // the second life (not at that life's eighth step).
  Environment<CountingConsole> per_game(CountingConsole{}, {.noop_max = 0, .max_episode_steps = 8});
  per_game.reset(1);
  const int game_steps = steps_to_episode_end(per_game, result);
  HOIL_CHECK_MSG(game_steps == 5 && result.terminated && !result.truncated, "the first life's episode: " + std::to_string(game_steps) + " steps");
  per_game.reset(2);
  (void)per_game.step(0), (void)per_game.step(0);
  result = per_game.step(0);
  HOIL_CHECK_MSG(result.truncated && !result.terminated, "the game was not truncated at its 8th step, over two lives");

  // Frame skip 1: the observation is the frame itself.
  Environment<CountingConsole> single(CountingConsole{}, {.frame_skip = 1, .noop_max = 0});
  single.reset(1);
  HOIL_CHECK(single.step(0).reward == 1.0 && single.state().frames[FrameStack::index(0, 0, 3)] == 1);
}

void bad_input() {
  Environment<CountingConsole> env;
  HOIL_CHECK_THROWS(invalid_argument, (void)env.step(0), "before reset()");
  env.reset(1);
  HOIL_CHECK_THROWS(invalid_argument, (void)env.step(4), "action 4 outside [0, 4)");
  HOIL_CHECK_THROWS(invalid_argument, (void)env.step(-1), "action -1 outside");
  HOIL_CHECK_THROWS(invalid_argument, (Environment<CountingConsole>(CountingConsole{}, {.frame_skip = 0})),
                    "frame_skip (0)");
  HOIL_CHECK_THROWS(invalid_argument, (Environment<CountingConsole>(CountingConsole{}, {.noop_max = -1})),
                    "noop_max (-1)");
}

}  // namespace

int main() {
  return hoil::test::run("arcade preprocessing", [] {
    resize_by_hand();
    stacking();
    environment_semantics();
    max_of_the_last_two_frames();
    bad_input();
  });
}
