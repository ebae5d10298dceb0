// Dodge: rocks and gems fall from the sky onto a runner at the bottom of the screen, faster as
// the clock runs. A rock that reaches the ground scores 1, a caught gem 5; a rock that hits the
// runner costs one of three lives (the runner then blinks for a second, untouchable). The game
// ends with the last life or when the clock reaches 3,600 frames (one minute). The objects'
// slots are kept lowest first (see order_slots).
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

struct Dodge {
  static constexpr std::string_view name = "dodge";
  // 1: the objects' slots in spawn order (up to commit 10eb163); 2: ordered (order_slots).
  static constexpr int revision = 2;
  static constexpr std::size_t action_count = 3;
  static constexpr std::array<std::string_view, action_count> action_names = {"NOOP", "RIGHT", "LEFT"};

  // RAM addresses; each falling object is 4 bytes (x, y, kind, speed) from `objects` on, the
  // lowest on the screen first and the empty slots last, all four bytes zero.
  enum : std::size_t {
    runner_x = 0, lives_left, over, untouchable, spawn_timer,
    score_word = 8, random_word = 10, clock_word = 12, objects = 16,
  };
  enum : std::uint8_t { empty = 0, rock = 1, gem = 2 };
  static constexpr std::size_t slots = 8;
  static constexpr int left_wall = 8, right_wall = 152, sky = 28, ground = 200;
  static constexpr int runner_y = 186, runner_width = 10, runner_height = 14, runner_speed = 3;
  static constexpr int object_size = 8, start_lives = 3, untouchable_frames = 60, game_frames = 3600;
  static constexpr int rock_points = 1, gem_points = 5;

  static void start(RamBytes& ram, std::uint64_t seed) {
    seed_random(ram, random_word, seed);
    ram[runner_x] = (left_wall + right_wall - runner_width) / 2;
    ram[lives_left] = start_lives;
    ram[spawn_timer] = 1;
  }

  static int frame(RamBytes& ram, int action) {
    int x = ram[runner_x];
    if (action == 1) x = std::min(x + runner_speed, right_wall - runner_width);
    if (action == 2) x = std::max(x - runner_speed, left_wall);
    ram[runner_x] = std::uint8_t(x);
    if (ram[untouchable] > 0) --ram[untouchable];
    const int clock = read_word(ram, clock_word);
    if (--ram[spawn_timer] == 0) spawn(ram, clock);
    int reward = 0;
    for (std::size_t slot = 0; slot < slots; ++slot) {
      std::uint8_t* object = ram.data() + objects + 4 * slot;
      if (object[2] == empty) continue;
      const int y = object[1] + object[3];
      object[1] = std::uint8_t(y);
      const bool touches = y + object_size > runner_y && y < runner_y + runner_height &&
                           object[0] + object_size > x && object[0] < x + runner_width;
      if (touches && object[2] == gem) {
        reward += gem_points, object[2] = empty;
      } else if (touches && ram[untouchable] == 0) {
        object[2] = empty;
        ram[untouchable] = untouchable_frames;
        if (--ram[lives_left] == 0) ram[over] = 1;
      } else if (y >= ground) {
        if (object[2] == rock) reward += rock_points;
        object[2] = empty;
      }
    }
    order_slots(ram);
    write_word(ram, clock_word, std::uint16_t(clock + 1));
    if (clock + 1 >= game_frames) ram[over] = 1;
    add_to_word(ram, score_word, reward);
    return reward;
  }

  static void render(const RamBytes& ram, Screen& screen) {
    screen.fill(0);
    fill_rect(screen, 0, 24, left_wall, screen_height - 24, 60);
    fill_rect(screen, right_wall, 24, screen_width - right_wall, screen_height - 24, 60);
    fill_rect(screen, left_wall, ground, right_wall - left_wall, screen_height - ground, 90);
    for (std::size_t slot = 0; slot < slots; ++slot) {
      const std::uint8_t* object = ram.data() + objects + 4 * slot;
      if (object[2] == rock) fill_rect(screen, object[0], object[1], object_size, object_size, 150);
      if (object[2] == gem) {
        fill_rect(screen, object[0] + 2, object[1], object_size - 4, object_size, 250);
        fill_rect(screen, object[0], object[1] + 2, object_size, object_size - 4, 250);
      }
    }
    // Blinking while untouchable: drawn on every other group of four frames.
    if (ram[untouchable] == 0 || (ram[untouchable] / 4) % 2 == 0) {
      fill_rect(screen, ram[runner_x], runner_y, runner_width, runner_height, 200);
    }
    draw_number(screen, left_wall, 6, read_word(ram, score_word), 4, 170);
    draw_number(screen, 80, 6, unsigned(game_frames - std::min<int>(read_word(ram, clock_word), game_frames)) / 60, 2, 110);
    draw_number(screen, right_wall - 6, 6, ram[lives_left], 1, 170);
  }

  static int lives(const RamBytes& ram) noexcept { return ram[lives_left]; }
  static bool game_over(const RamBytes& ram) noexcept { return ram[over] != 0; }
  static int score(const RamBytes& ram) noexcept { return read_word(ram, score_word); }

  // For the expert: closeness to the lowest gem still in the air.
  static double potential(const RamBytes& ram) {
    int lowest = -1;
    for (std::size_t slot = 0; slot < slots; ++slot) {
      const std::uint8_t* object = ram.data() + objects + 4 * slot;
      if (object[2] == gem && object[1] < runner_y && (lowest < 0 || object[1] > ram[objects + 4 * std::size_t(lowest) + 1])) {
        lowest = int(slot);
      }
    }
    if (lowest < 0) return 0.0;
    const int gem_centre = ram[objects + 4 * std::size_t(lowest)] + object_size / 2;
    return -std::abs(ram[runner_x] + runner_width / 2 - gem_centre) / 20.0;
  }

  using Expert = LookaheadExpert<Dodge>;

private:
  // After every frame the slots are ordered by height, lowest (largest y) first, then by x, kind
  // and speed, and the empty ones are cleared and put last. So RAM byte `objects + 1` is always
  // the lowest object's height, and the same situation on the screen is the same RAM whichever
  // order the objects came in: in spawn order, a RAM policy had to learn each response once for
  // every slot an object could be in, and learnt dodging far more slowly (hoil-dagger on seed 1,
  // 20 iterations: 43.5 points in spawn order, 124.7 ordered).
  static void order_slots(RamBytes& ram) {
    std::array<std::uint64_t, slots> keys;
    for (std::size_t slot = 0; slot < slots; ++slot) keys[slot] = slot_key(ram.data() + objects + 4 * slot);
    std::ranges::sort(keys);
    for (std::size_t slot = 0; slot < slots; ++slot) {
      std::uint8_t* object = ram.data() + objects + 4 * slot;
      object[0] = std::uint8_t(keys[slot] >> 16);
      object[1] = std::uint8_t(255 - ((keys[slot] >> 24) & 255));
      object[2] = std::uint8_t(keys[slot] >> 8);
      object[3] = std::uint8_t(keys[slot]);
    }
  }

  // A slot as a number in the slots' order, bit 32 set for an empty slot, whose bytes are taken
  // as zero; order_slots reads the four bytes back from it.
  static std::uint64_t slot_key(const std::uint8_t* object) {
    const std::uint8_t zero[4] = {0, 0, empty, 0};
    const std::uint64_t is_empty = object[2] == empty;
    if (is_empty) object = zero;
    return is_empty << 32 | std::uint64_t(255 - object[1]) << 24 | std::uint64_t(object[0]) << 16 |
           std::uint64_t(object[2]) << 8 | object[3];
  }

  static void spawn(RamBytes& ram, int clock) {
    const int pace = clock / 900;  // 0 .. 3, one step a quarter of the game
    ram[spawn_timer] = std::uint8_t(18 - 3 * pace);
    for (std::size_t slot = 0; slot < slots; ++slot) {
      std::uint8_t* object = ram.data() + objects + 4 * slot;
      if (object[2] != empty) continue;
      object[0] = std::uint8_t(left_wall + random_below(ram, random_word, right_wall - left_wall - object_size + 1));
      object[1] = sky;
      object[2] = random_below(ram, random_word, 4) == 0 ? gem : rock;
      object[3] = std::uint8_t(1 + random_below(ram, random_word, 2 + std::min(pace, 1)));
      return;
    }
  }
};

}  // namespace hoil::arcade
