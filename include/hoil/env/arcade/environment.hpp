// hoil::arcade::Environment<C>: a Console (a built-in game, or ALE) as a HeterogeneousEnvironment
// for the paper's Atari setting: the expert sees the preprocessed screen, a stack of four 84 x 84
// frames (O_E = Pixels<84, 84, 4>), the learner the console's 128-byte RAM (O_L = Ram<128>).
//
// A step repeats the action for `frame_skip` frames, sums their rewards and observes the maximum
// of the last two screens (preprocessing.hpp). A new game starts with 1 .. noop_max frames of
// action 0, drawn from the seed. With terminal_on_life_loss (the baselines' EpisodicLifeEnv) an
// episode ends when a life is lost, and the next reset continues that game where it stopped;
// only a reset after the game ended (or truncated) starts a new one. Rewards are the game's own.
//
// With a console whose screen is a function of its RAM (RamRenderedConsole: the built-in games),
// a step draws nothing: the state keeps the RAMs its frames would be drawn from, and
// expert_view() draws them (drawn_frames.hpp), to the same bytes as drawing them at each step.
// Other consoles (ALE) are read screen by screen as they run, into the state's frame stack.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/expert_view_source.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/core/spaces/pixels.hpp"
#include "hoil/core/spaces/ram.hpp"
#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/drawn_frames.hpp"
#include "hoil/env/arcade/preprocessing.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

struct AtariSettings {
  int frame_skip = 4;
  int noop_max = 30;
  bool terminal_on_life_loss = true;
  // Truncation, in agent steps of a whole game, over all its lives (ALE's default of 108,000
  // frames at frame skip 4; ALE, like gym's TimeLimit inside baselines' EpisodicLifeEnv, counts
  // per game).
  int max_episode_steps = 27'000;
};

inline void check_settings(const AtariSettings& settings) {
  if (settings.frame_skip < 1 || settings.noop_max < 0 || settings.max_episode_steps < 1) {
    throw invalid_argument(hoil::detail::concat(
        "hoil::arcade::AtariSettings: frame_skip (", settings.frame_skip, ") and max_episode_steps (",
        settings.max_episode_steps, ") must be at least 1 and noop_max (", settings.noop_max, ") at least 0"));
  }
}

template <Console C>
class Environment {
  static constexpr bool draws_when_read = RamRenderedConsole<C>;
  using frames_type = std::conditional_t<draws_when_read, FrameStackSource, FrameStack::value_type>;

public:
  using console_type = C;
  using expert_space = FrameStack;
  using learner_space = Ram<ram_size>;
  using action_space = Discrete<C::action_count>;
  // `frames`: the frame stack, or with a RamRenderedConsole the RAMs it is drawn from.
  struct state_type {
    learner_space::value_type ram;
    frames_type frames;
  };
  // The coexistence channel keeps `frames` (expert_view_record) and draws the stack when read.
  using expert_view_source = std::conditional_t<draws_when_read, DrawnFrameStack<C>, StoredView<FrameStack>>;

  Environment() : Environment(C{}) {}
  explicit Environment(C console, AtariSettings settings = {})
      : console_(std::move(console)), settings_(settings) {
    check_settings(settings_);
  }

  void reset(std::uint64_t seed) {
    running_ = true;
    if (continue_game_) {  // after a life lost: the same game, and its truncation clock, go on
      continue_game_ = false;
      return;
    }
    steps_ = 0;
    Rng rng(seed);
    console_.reset(rng.next());
    const int noops = settings_.noop_max > 0 ? 1 + int(rng.below(std::uint64_t(settings_.noop_max))) : 0;
    for (int i = 0; i < noops && !console_.game_over(); ++i) console_.act(0);
    if (console_.game_over()) [[unlikely]] console_.reset(rng.next());
    capture_last(false);
    observe(true);
  }

  StepResult step(int action) {
    if (!running_) [[unlikely]] {
      throw invalid_argument("hoil::arcade::Environment: step() before reset(), or after the episode ended");
    }
    if (!action_space::contains(action)) [[unlikely]] {
      throw invalid_argument(hoil::detail::concat("hoil::arcade::Environment: action ", action, " outside [0, ",
                                                  C::action_count, ")"));
    }
    const int lives_before = console_.lives();
    StepResult result;
    // Only the last two frames of the skip are observed; a game that ends early is observed once.
    bool have_previous = false;
    for (int frame = 0; frame < settings_.frame_skip && !console_.game_over(); ++frame) {
      result.reward += double(console_.act(action));
      if (frame == settings_.frame_skip - 2) {
        capture_previous();
        have_previous = true;
      }
    }
    capture_last(have_previous);
    observe(false);
    ++steps_;
    const bool life_lost = console_.lives() < lives_before;
    result.terminated = console_.game_over() || (settings_.terminal_on_life_loss && life_lost);
    result.truncated = !result.terminated && steps_ >= settings_.max_episode_steps;
    // A life lost once the game's steps are up ends the game too, so the count stays within the
    // limit (a checkpoint's is read up to it).
    continue_game_ = result.terminated && !console_.game_over() && steps_ < settings_.max_episode_steps;
    running_ = !(result.terminated || result.truncated);
    return result;
  }

  [[nodiscard]] const state_type& state() const noexcept { return state_; }
  // With a RamRenderedConsole, the stack is drawn here (from the frames this environment drew
  // last, so a reader of every step's stack draws one frame a step): like step(), not from two
  // threads at once.
  [[nodiscard]] const expert_space::value_type& expert_view(const state_type& s) const noexcept
    requires(!draws_when_read)
  {
    return s.frames;
  }
  [[nodiscard]] expert_space::value_type expert_view(const state_type& s) const noexcept
    requires draws_when_read
  {
    return stack_of<C>(s.frames, frame_cache_);
  }
  [[nodiscard]] const frames_type& expert_view_record(const state_type& s) const noexcept { return s.frames; }
  [[nodiscard]] const learner_space::value_type& learner_view(const state_type& s) const noexcept { return s.ram; }

  // For checkpoints, where the console has one: the console, the observed RAM and frame stack
  // (or the RAMs it is drawn from: "frame_rams"), and the episode's bookkeeping (the screens are
  // redrawn before they are read).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const
    requires Checkpointable<C>
  {
    const std::string p(prefix);
    console_.save_state(writer, p + "console/");
    writer.add<std::uint8_t>(p + "ram", state_.ram);
    writer.add<std::uint8_t>(p + frames_field, frame_bytes(state_.frames));
    writer.add_scalar<std::uint64_t>(p + "steps", std::uint64_t(steps_));
    writer.add<std::uint8_t>(p + "flags", std::vector<std::uint8_t>{running_, continue_game_});
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix)
    requires Checkpointable<C>
  {
    const std::string p(prefix);
    C console = console_;
    console.load_state(reader, p + "console/");
    const auto ram = reader.values<std::uint8_t>(p + "ram", state_.ram.size());
    const auto frames = reader.values<std::uint8_t>(p + frames_field, sizeof(frames_type));
    const auto steps = read_count(reader, p + "steps", std::uint64_t(settings_.max_episode_steps));
    const auto flags = reader.values<std::uint8_t>(p + "flags", 2);
    if (flags[0] > 1 || flags[1] > 1) reader.fail_field(p + "flags", "holds a value other than 0 and 1");
    console_ = std::move(console);
    std::ranges::copy(ram, state_.ram.begin());
    std::memcpy(&state_.frames, frames.data(), sizeof(frames_type));
    steps_ = int(steps);
    running_ = flags[0] == 1;
    continue_game_ = flags[1] == 1;
  }

  [[nodiscard]] const C& console() const noexcept { return console_; }
  // The console's game (IdentifiedEnvironment), where the console names it.
  [[nodiscard]] std::string identity() const
    requires requires(const C& c) {
      { c.identity() } -> std::convertible_to<std::string>;
    }
  {
    return console_.identity();
  }
  [[nodiscard]] const AtariSettings& settings() const noexcept { return settings_; }

private:
  static constexpr const char* frames_field = draws_when_read ? "frame_rams" : "frames";
  static_assert(std::is_trivially_copyable_v<frames_type>);
  [[nodiscard]] static std::span<const std::uint8_t> frame_bytes(const frames_type& frames) noexcept {
    return {reinterpret_cast<const std::uint8_t*>(&frames), sizeof(frames_type)};
  }

  // The screens of a skip's last two frames: drawn now, or their RAMs kept to draw them later.
  struct DrawnScreens {
    Screen previous{}, last{};
  };
  using captured_type = std::conditional_t<draws_when_read, FrameSource, DrawnScreens>;

  void capture_previous() {
    if constexpr (draws_when_read) captured_.previous = console_.ram();
    else console_.screen(captured_.previous);
  }
  // A skip cut short by the game's end (or a reset) has only its last frame.
  void capture_last(bool have_previous) {
    if constexpr (draws_when_read) captured_.last = console_.ram();
    else console_.screen(captured_.last);
    if (!have_previous) captured_.previous = captured_.last;
  }

  void observe(bool new_episode) {
    if constexpr (draws_when_read) {
      if (new_episode) state_.frames.fill(captured_);
      else {
        std::shift_left(state_.frames.begin(), state_.frames.end(), 1);
        state_.frames.back() = captured_;
      }
    } else {
      Frame frame;
      max_and_resize(captured_.previous, captured_.last, frame);
      push_frame(frame, state_.frames, new_episode);
    }
    state_.ram = console_.ram();
  }

  C console_;
  AtariSettings settings_;
  state_type state_{};
  captured_type captured_{};
  struct NoCache {};
  [[no_unique_address]] mutable std::conditional_t<draws_when_read, FrameCache, NoCache> frame_cache_;
  int steps_ = 0;
  bool running_ = false;
  bool continue_game_ = false;
};

}  // namespace hoil::arcade
