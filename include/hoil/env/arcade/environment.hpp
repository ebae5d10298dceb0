// hoil::arcade::Environment<C>: a Console (a built-in game, or ALE) as a HeterogeneousEnvironment
// for the paper's Atari setting: the expert sees the preprocessed screen, a stack of four 84 x 84
// frames (O_E = Pixels<84, 84, 4>), the learner the console's 128-byte RAM (O_L = Ram<128>).
//
// A step repeats the action for `frame_skip` frames, sums their rewards and observes the maximum
// of the last two screens (preprocessing.hpp). A new game starts with 1 .. noop_max frames of
// action 0, drawn from the seed. With terminal_on_life_loss (the baselines' EpisodicLifeEnv) an
// episode ends when a life is lost, and the next reset continues that game where it stopped;
// only a reset after the game ended (or truncated) starts a new one. Rewards are the game's own.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/core/spaces/pixels.hpp"
#include "hoil/core/spaces/ram.hpp"
#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/preprocessing.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

struct AtariSettings {
  int frame_skip = 4;
  int noop_max = 30;
  bool terminal_on_life_loss = true;
  // Truncation, in agent steps (ALE's default of 108,000 frames at frame skip 4).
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
public:
  using console_type = C;
  using expert_space = FrameStack;
  using learner_space = Ram<ram_size>;
  using action_space = Discrete<C::action_count>;
  struct state_type {
    learner_space::value_type ram;
    expert_space::value_type frames;
  };

  Environment() : Environment(C{}) {}
  explicit Environment(C console, AtariSettings settings = {})
      : console_(std::move(console)), settings_(settings) {
    check_settings(settings_);
  }

  void reset(std::uint64_t seed) {
    steps_ = 0;
    running_ = true;
    if (continue_game_) {
      continue_game_ = false;
      return;
    }
    Rng rng(seed);
    console_.reset(rng.next());
    const int noops = settings_.noop_max > 0 ? 1 + int(rng.below(std::uint64_t(settings_.noop_max))) : 0;
    for (int i = 0; i < noops && !console_.game_over(); ++i) console_.act(0);
    if (console_.game_over()) [[unlikely]] console_.reset(rng.next());
    console_.screen(last_);
    previous_ = last_;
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
        console_.screen(previous_);
        have_previous = true;
      }
    }
    console_.screen(last_);
    if (!have_previous) previous_ = last_;
    observe(false);
    ++steps_;
    const bool life_lost = console_.lives() < lives_before;
    result.terminated = console_.game_over() || (settings_.terminal_on_life_loss && life_lost);
    result.truncated = !result.terminated && steps_ >= settings_.max_episode_steps;
    continue_game_ = result.terminated && !console_.game_over();
    running_ = !(result.terminated || result.truncated);
    return result;
  }

  [[nodiscard]] const state_type& state() const noexcept { return state_; }
  [[nodiscard]] const expert_space::value_type& expert_view(const state_type& s) const noexcept { return s.frames; }
  [[nodiscard]] const learner_space::value_type& learner_view(const state_type& s) const noexcept { return s.ram; }

  // For checkpoints, where the console has one: the console, the observed RAM and frame stack,
  // and the episode's bookkeeping (the screens are redrawn before they are read).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const
    requires Checkpointable<C>
  {
    const std::string p(prefix);
    console_.save_state(writer, p + "console/");
    writer.add<std::uint8_t>(p + "ram", state_.ram);
    writer.add<std::uint8_t>(p + "frames", state_.frames);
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
    const auto frames = reader.values<std::uint8_t>(p + "frames", state_.frames.size());
    const auto steps = read_count(reader, p + "steps", std::uint64_t(settings_.max_episode_steps));
    const auto flags = reader.values<std::uint8_t>(p + "flags", 2);
    if (flags[0] > 1 || flags[1] > 1) reader.fail_field(p + "flags", "holds a value other than 0 and 1");
    console_ = std::move(console);
    std::ranges::copy(ram, state_.ram.begin());
    std::ranges::copy(frames, state_.frames.begin());
    steps_ = int(steps);
    running_ = flags[0] == 1;
    continue_game_ = flags[1] == 1;
  }

  [[nodiscard]] const C& console() const noexcept { return console_; }
  [[nodiscard]] const AtariSettings& settings() const noexcept { return settings_; }

private:
  void observe(bool new_episode) {
    max_and_resize(previous_, last_, frame_);
    push_frame(frame_, state_.frames, new_episode);
    state_.ram = console_.ram();
  }

  C console_;
  AtariSettings settings_;
  state_type state_{};
  Screen previous_{}, last_{};
  Frame frame_{};
  int steps_ = 0;
  bool running_ = false;
  bool continue_game_ = false;
};

}  // namespace hoil::arcade
