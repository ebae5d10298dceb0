// Whole games of a task (tasks.hpp) played by a function of the game's environment (its state's
// RAM, or its frame stack) to an action: how hoil-atari scores the expert, pi_1, a random player
// and LBC's teacher on the same games as its learners.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <hoil/core/error.hpp>
#include <hoil/core/random.hpp>
#include <hoil/env/arcade.hpp>


namespace hoil::examples {

struct Played {
  std::vector<double> scores;
  std::vector<std::size_t> steps;
};

// What play() calls after each step unless told otherwise: nothing.
struct IgnoreSteps {
  void operator()(std::size_t, const auto&, int, const StepResult&) const noexcept {}
};

// Game e is reset with a seed derived from (seed, e), as rl::episode_returns resets a learner's
// evaluation games. `watch(game, env, action, result)` sees each step after it is taken.
template <typename Task, typename Act, typename Watch = IgnoreSteps>
Played play(const Task& task, Act&& act, std::size_t games, std::uint64_t seed, Watch&& watch = {}) {
  typename Task::Env env = task.whole_games();
  Played played;
  for (std::size_t e = 0; e < games; ++e) {
    env.reset(Rng::derive(seed, e).next());
    double score = 0;
    std::size_t steps = 0;
    for (;;) {
      const int action = act(std::as_const(env));
      const StepResult r = env.step(action);
      watch(e, std::as_const(env), action, r);
      score += r.reward;
      ++steps;
      if (r.terminated || r.truncated) break;
    }
    played.scores.push_back(score);
    played.steps.push_back(steps);
  }
  return played;
}

// The expert (its own epsilon) on the games play() would give it.
template <typename Task>
Played play_expert(const Task& task, std::size_t games, std::uint64_t seed) {
  auto expert = task.expert(Rng::derive(seed, 7'000).next());
  return play(task, [&](const auto& env) { return expert.act(env.state().ram); }, games, seed);
}

// pi_1 (the expert acting at random with probability epsilon), its noise drawn from the data
// seed, on the games play() would give it: its score beside the learners' in summary.json.
template <typename Task>
Played play_pi1(const Task& task, std::uint64_t data_seed, double epsilon, std::size_t games, std::uint64_t seed) {
  auto pi1 = task.expert(Rng::derive(data_seed, 5).next(), epsilon);
  return play(task, [&](const auto& env) { return pi1.act(env.state().ram); }, games, seed);
}

// A screen as a binary PGM (P5) image, 160 x 210, 8-bit grey: what most image viewers, ImageMagick
// and ffmpeg read.
inline void write_pgm(const std::filesystem::path& path, const arcade::Screen& screen) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << arcade::screen_width << ' ' << arcade::screen_height << "\n255\n";
  out.write(reinterpret_cast<const char*>(screen.data()), std::streamsize(screen.size()));
  if (!out) throw file_error(hoil::detail::concat("cannot write '", path.string(), "'"));
}

// score / expert's score for the progress line, "n/a" where the expert scores nothing.
inline std::string score_ratio(double score, double expert) {
  if (!(expert > 0)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", score / expert);
  return text;
}

inline nlohmann::json environment_settings(const arcade::AtariSettings& s) {
  return {{"frame_skip", s.frame_skip},
          {"noop_max", s.noop_max},
          {"terminal_on_life_loss", s.terminal_on_life_loss},
          {"max_episode_steps", s.max_episode_steps}};
}

}  // namespace hoil::examples
