// Climb: four floors joined by ladders; the climber starts at the bottom left and scores 10 for
// reaching the top floor, 2 for each fruit picked on the way (one on each of the lower floors).
// A barrel rolls back and forth on each lower floor; the climber jumps over it (FIRE: airborne
// for 16 frames, steerable) or waits on a ladder. Touching one costs one of three lives and
// sends the climber back to the start. At the top a new round begins, with new
// fruit and faster barrels. The game ends with the last life or after 4,800 frames.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hoil/env/arcade/lookahead_expert.hpp"
#include "hoil/env/arcade/memory.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

struct Climb {
  static constexpr std::string_view name = "climb";
  static constexpr int revision = 1;
  static constexpr std::size_t action_count = 6;
  static constexpr std::array<std::string_view, action_count> action_names = {"NOOP", "FIRE", "UP",
                                                                              "RIGHT", "LEFT", "DOWN"};
  enum : int { noop, fire, up, right, left, down };

  // RAM addresses. The climber's floor is the one below it while it is on a ladder.
  enum : std::size_t {
    climber_x = 0, feet_y, floor, on_ladder, lives_left, over, round, fruit_taken,
    score_word = 8, random_word = 10, clock_word = 12, jump_timer = 14,
    fruit_x = 16,      // 3 bytes, floors 0 .. 2
    barrel_x = 20,     // 3 bytes
    barrel_step = 24,  // 3 signed bytes, pixels a frame
  };
  static constexpr int floors = 4, barrels = 3;
  static constexpr std::array<int, floors> floor_y = {192, 152, 112, 72};  // the floors' top rows
  static constexpr std::array<int, floors - 1> ladder_x = {136, 16, 128};  // ladder from floor f up
  static constexpr int left_wall = 8, right_wall = 152, climber_width = 8, climber_height = 12;
  static constexpr int walk_speed = 2, climb_speed = 2, barrel_size = 8, ladder_width = 8;
  static constexpr int start_x = 16, start_lives = 3, game_frames = 4800, jump_frames = 16;
  static constexpr int top_points = 10, fruit_points = 2;

  static void start(RamBytes& ram, std::uint64_t seed) {
    seed_random(ram, random_word, seed);
    ram[lives_left] = start_lives;
    new_round(ram);
  }

  static int frame(RamBytes& ram, int action) {
    int reward = move(ram, action);
    const int speed = 1 + std::min<int>(ram[round], 2);
    for (std::size_t b = 0; b < barrels; ++b) {
      int x = ram[barrel_x + b] + speed * static_cast<std::int8_t>(ram[barrel_step + b]);
      if (x < left_wall || x > right_wall - barrel_size) {
        x = std::clamp(x, left_wall, right_wall - barrel_size);
        ram[barrel_step + b] = std::uint8_t(-static_cast<std::int8_t>(ram[barrel_step + b]));
      }
      ram[barrel_x + b] = std::uint8_t(x);
    }
    const int f = ram[floor];
    if (!ram[on_ladder] && ram[jump_timer] == 0 && f < barrels && std::abs(ram[barrel_x + std::size_t(f)] - ram[climber_x]) < barrel_size) {
      if (--ram[lives_left] == 0) ram[over] = 1;
      place_climber(ram);
      ram[barrel_x] = right_wall - barrel_size;  // the bottom barrel rolls in from the far side
    }
    if (f < floors - 1 && !ram[on_ladder] && ram[jump_timer] == 0 && !(ram[fruit_taken] >> f & 1u) &&
        std::abs(ram[fruit_x + std::size_t(f)] - ram[climber_x]) < climber_width) {
      ram[fruit_taken] |= std::uint8_t(1u << f);
      reward += fruit_points;
    }
    if (ram[floor] == floors - 1) {
      reward += top_points;
      ++ram[round];
      new_round(ram);
    }
    const int clock = read_word(ram, clock_word) + 1;
    write_word(ram, clock_word, std::uint16_t(clock));
    if (clock >= game_frames) ram[over] = 1;
    add_to_word(ram, score_word, reward);
    return reward;
  }

  // Between frames the climber is on one of the three lower floors (reaching the top starts a new
  // round on floor 0); move and frame index the floors' tables by that byte.
  static const char* unreachable(const RamBytes& ram) noexcept {
    return ram[floor] >= floors - 1 ? "its floor byte is past the lower floors" : nullptr;
  }

  static void render(const RamBytes& ram, Screen& screen) {
    screen.fill(0);
    for (int f = 0; f < floors; ++f) fill_rect(screen, left_wall, floor_y[std::size_t(f)], right_wall - left_wall, 4, 110);
    for (int f = 0; f + 1 < floors; ++f) {
      const int x = ladder_x[std::size_t(f)], top = floor_y[std::size_t(f) + 1] + 4, bottom = floor_y[std::size_t(f)];
      fill_rect(screen, x, top, 1, bottom - top, 70);
      fill_rect(screen, x + ladder_width - 1, top, 1, bottom - top, 70);
      for (int rung = top + 3; rung < bottom; rung += 6) fill_rect(screen, x, rung, ladder_width, 1, 70);
    }
    for (std::size_t f = 0; f + 1 < floors; ++f) {
      if (!(ram[fruit_taken] >> f & 1u)) fill_rect(screen, ram[fruit_x + f] + 1, floor_y[f] - 7, 6, 6, 240);
      fill_rect(screen, ram[barrel_x + f], floor_y[f] - barrel_size, barrel_size, barrel_size, 160);
    }
    fill_rect(screen, ram[climber_x], ram[feet_y] - jump_height(ram[jump_timer]) - climber_height, climber_width,
              climber_height, 200);
    draw_number(screen, left_wall, 6, read_word(ram, score_word), 4, 170);
    draw_number(screen, 80, 6, ram[round], 2, 110);
    draw_number(screen, right_wall - 6, 6, ram[lives_left], 1, 170);
  }

  static int lives(const RamBytes& ram) noexcept { return ram[lives_left]; }
  static bool game_over(const RamBytes& ram) noexcept { return ram[over] != 0; }
  static int score(const RamBytes& ram) noexcept { return read_word(ram, score_word); }

  // For the expert: the fruit still to be had on this floor, less the way still to go to the
  // top (in pixels, walking and climbing alike, through every fruit not yet taken), on a scale
  // where the whole way is worth less than one fruit and a round more than both.
  static double potential(const RamBytes& ram) {
    const int f = ram[floor];
    if (f == floors - 1) return 10.0 * ram[round];
    const bool on_floor = !ram[on_ladder];
    int to_go = on_floor ? walk(ram, f, ram[climber_x]) + floor_y[std::size_t(f)] - floor_y[std::size_t(f) + 1]
                         : ram[feet_y] - floor_y[std::size_t(f) + 1];
    for (int g = f + 1; g < floors - 1; ++g) {
      to_go += walk(ram, g, ladder_x[std::size_t(g) - 1]) + floor_y[std::size_t(g)] - floor_y[std::size_t(g) + 1];
    }
    const bool fruit_here = on_floor && !(ram[fruit_taken] >> f & 1u);
    return 10.0 * ram[round] + (fruit_here ? fruit_points : 0) - to_go / 200.0;
  }

  using Expert = LookaheadExpert<Climb>;

private:
  static int move(RamBytes& ram, int action) {
    const int f = ram[floor];
    int x = ram[climber_x], y = ram[feet_y];
    if (ram[jump_timer] > 0) --ram[jump_timer];
    if (ram[on_ladder]) {
      if (action == up) y -= climb_speed;
      if (action == down) y += climb_speed;
      if (y <= floor_y[std::size_t(f) + 1]) y = floor_y[std::size_t(f) + 1], ram[floor] = std::uint8_t(f + 1), ram[on_ladder] = 0;
      if (y >= floor_y[std::size_t(f)]) y = floor_y[std::size_t(f)], ram[on_ladder] = 0;
    } else if (action == right || action == left) {
      x = std::clamp(x + (action == right ? walk_speed : -walk_speed), left_wall, right_wall - climber_width);
    } else if (ram[jump_timer] > 0) {
      // Airborne: only steering.
    } else if (action == fire) {
      ram[jump_timer] = jump_frames;
    } else if (action == up && f + 1 < floors && std::abs(x - ladder_x[std::size_t(f)]) <= 4) {
      x = ladder_x[std::size_t(f)], y -= climb_speed, ram[on_ladder] = 1;
    } else if (action == down && f > 0 && std::abs(x - ladder_x[std::size_t(f) - 1]) <= 4) {
      x = ladder_x[std::size_t(f) - 1], y += climb_speed, ram[on_ladder] = 1, ram[floor] = std::uint8_t(f - 1);
    }
    ram[climber_x] = std::uint8_t(x), ram[feet_y] = std::uint8_t(y);
    return 0;
  }

  // The walk on floor f from column x to its ladder up, by its fruit while the fruit is there.
  static int walk(const RamBytes& ram, int f, int x) noexcept {
    const int ladder = ladder_x[std::size_t(f)], fruit = ram[fruit_x + std::size_t(f)];
    return (ram[fruit_taken] >> f & 1u) ? std::abs(ladder - x) : std::abs(fruit - x) + std::abs(ladder - fruit);
  }

  static void place_climber(RamBytes& ram) {
    ram[climber_x] = start_x, ram[feet_y] = std::uint8_t(floor_y[0]), ram[floor] = 0, ram[on_ladder] = 0;
    ram[jump_timer] = 0;
  }

  // Height above the floor with `left` frames of a jump to go: a parabola, 16 pixels at the top.
  static int jump_height(int left) noexcept { return left * (jump_frames - left) / 4; }

  static void new_round(RamBytes& ram) {
    place_climber(ram);
    ram[fruit_taken] = 0;
    for (std::size_t f = 0; f < barrels; ++f) {
      ram[fruit_x + f] = std::uint8_t(left_wall + 16 + random_below(ram, random_word, right_wall - left_wall - 40));
      ram[barrel_x + f] = std::uint8_t(left_wall + 40 + random_below(ram, random_word, right_wall - left_wall - 56));
      ram[barrel_step + f] = random_below(ram, random_word, 2) ? 1 : std::uint8_t(-1);
    }
  }
};

}  // namespace hoil::arcade
