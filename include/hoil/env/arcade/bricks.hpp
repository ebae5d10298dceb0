// Bricks: ball and paddle. Six rows of sixteen bricks hang below the ceiling; the ball knocks
// them out (3 points a brick in the top two rows, 2 in the middle two, 1 in the bottom two, 192
// in all) and the paddle must return it: the ball leaves the paddle at an angle set by where it
// hit, and faster after each third of the bricks. A missed ball costs one of three lives and is served again from the middle of the field
// after a pause. The game ends with the last life or the last brick.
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

struct Bricks {
  static constexpr std::string_view name = "bricks";
  static constexpr int revision = 1;
  static constexpr std::size_t action_count = 3;
  static constexpr std::array<std::string_view, action_count> action_names = {"NOOP", "RIGHT", "LEFT"};

  // RAM addresses.
  enum : std::size_t {
    paddle_x = 0, ball_x, ball_y, ball_dx, ball_dy, lives_left, serve_timer, over,
    score_word = 8, random_word = 10, bricks_left = 12, brick_rows = 16,  // 6 rows of 2 bytes
  };
  // Geometry (screen pixels).
  static constexpr int left_wall = 8, right_wall = 152, ceiling = 32, ball_size = 3;
  static constexpr int paddle_y = 188, paddle_width = 16, paddle_height = 4, paddle_speed = 3;
  static constexpr int brick_top = 52, brick_height = 6, brick_width = 9, rows = 6, columns = 16;
  static constexpr int lost_below = 200, serve_pause = 40, start_lives = 3;
  static constexpr std::array<int, rows> row_points = {3, 3, 2, 2, 1, 1};

  static void start(RamBytes& ram, std::uint64_t seed) {
    seed_random(ram, random_word, seed);
    ram[paddle_x] = (left_wall + right_wall - paddle_width) / 2;
    ram[lives_left] = start_lives;
    ram[serve_timer] = serve_pause;
    ram[bricks_left] = rows * columns;
    for (int r = 0; r < 2 * rows; ++r) ram[brick_rows + std::size_t(r)] = 0xFF;
  }

  static int frame(RamBytes& ram, int action) {
    int paddle = ram[paddle_x];
    if (action == 1) paddle = std::min(paddle + paddle_speed, right_wall - paddle_width);
    if (action == 2) paddle = std::max(paddle - paddle_speed, left_wall);
    ram[paddle_x] = std::uint8_t(paddle);
    if (ram[serve_timer] > 0) {
      if (--ram[serve_timer] == 0) serve(ram);
      return 0;
    }
    int x = ram[ball_x] + signed_byte(ram[ball_dx]), y = ram[ball_y] + signed_byte(ram[ball_dy]);
    int dx = signed_byte(ram[ball_dx]), dy = signed_byte(ram[ball_dy]);
    if (x < left_wall) x = 2 * left_wall - x, dx = -dx;
    if (x > right_wall - ball_size) x = 2 * (right_wall - ball_size) - x, dx = -dx;
    if (y < ceiling) y = 2 * ceiling - y, dy = -dy;
    int reward = 0;
    const int cx = x + ball_size / 2, cy = y + ball_size / 2;
    if (cy >= brick_top && cy < brick_top + rows * brick_height) {
      const int row = (cy - brick_top) / brick_height, column = (cx - left_wall) / brick_width;
      // The walls keep the column in range in play; a RAM loaded from a crafted file need not.
      if (column >= 0 && column < columns && brick(ram, row, column)) {
        clear_brick(ram, row, column);
        reward = row_points[std::size_t(row)];
        dy = -dy;
        if (--ram[bricks_left] == 0) ram[over] = 1;
      }
    }
    if (dy > 0 && y + ball_size >= paddle_y && y + ball_size <= paddle_y + paddle_height &&
        x + ball_size > paddle && x < paddle + paddle_width) {
      const int offset = std::clamp(cx - paddle, 0, paddle_width - 1);
      constexpr std::array<int, 4> angles = {-2, -1, 1, 2};
      dx = angles[std::size_t(offset * 4 / paddle_width)];
      dy = -rising_speed(ram);
      y = paddle_y - ball_size;
    }
    if (y > lost_below) {
      if (--ram[lives_left] == 0) ram[over] = 1;
      ram[serve_timer] = serve_pause;
    }
    ram[ball_x] = std::uint8_t(x), ram[ball_y] = std::uint8_t(y);
    ram[ball_dx] = std::uint8_t(dx), ram[ball_dy] = std::uint8_t(dy);
    add_to_word(ram, score_word, reward);
    return reward;
  }

  static void render(const RamBytes& ram, Screen& screen) {
    screen.fill(0);
    fill_rect(screen, 0, 24, screen_width, ceiling - 24, 142);
    fill_rect(screen, 0, 24, left_wall, screen_height - 24, 142);
    fill_rect(screen, right_wall, 24, screen_width - right_wall, screen_height - 24, 142);
    for (int row = 0; row < rows; ++row) {
      for (int column = 0; column < columns; ++column) {
        if (brick(ram, row, column)) {
          fill_rect(screen, left_wall + column * brick_width, brick_top + row * brick_height, brick_width - 1,
                    brick_height - 1, std::uint8_t(200 - 20 * row));
        }
      }
    }
    fill_rect(screen, ram[paddle_x], paddle_y, paddle_width, paddle_height, 220);
    if (ram[serve_timer] == 0) fill_rect(screen, ram[ball_x], ram[ball_y], ball_size, ball_size, 255);
    draw_number(screen, left_wall, 6, read_word(ram, score_word), 3, 170);
    draw_number(screen, right_wall - 6, 6, ram[lives_left], 1, 170);
  }

  static int lives(const RamBytes& ram) noexcept { return ram[lives_left]; }
  static bool game_over(const RamBytes& ram) noexcept { return ram[over] != 0; }
  static int score(const RamBytes& ram) noexcept { return read_word(ram, score_word); }

  // For the expert: the paddle's centre under the point where the descending ball will reach
  // the paddle's height, following its reflections off the walls.
  static double potential(const RamBytes& ram) {
    const int dy = signed_byte(ram[ball_dy]);
    const double paddle_centre = ram[paddle_x] + paddle_width / 2.0;
    if (ram[serve_timer] > 0 || dy <= 0) return -0.5 * std::abs(paddle_centre - ram[ball_x]) / 10.0;
    const int frames = std::max(0, (paddle_y - ball_size - ram[ball_y]) / dy);
    const int span = right_wall - ball_size - left_wall;
    int travelled = (ram[ball_x] - left_wall + signed_byte(ram[ball_dx]) * frames) % (2 * span);
    if (travelled < 0) travelled += 2 * span;
    const int landing = left_wall + (travelled > span ? 2 * span - travelled : travelled) + ball_size / 2;
    return -std::abs(paddle_centre - landing) / 10.0;
  }

  using Expert = LookaheadExpert<Bricks>;

private:
  static int signed_byte(std::uint8_t b) noexcept { return static_cast<std::int8_t>(b); }
  // 2 pixels a frame, 3 after a third of the bricks, 4 after two thirds.
  static int rising_speed(const RamBytes& ram) noexcept {
    const int cleared = rows * columns - ram[bricks_left];
    return 2 + cleared * 3 / (rows * columns);
  }
  static bool brick(const RamBytes& ram, int row, int column) noexcept {
    return (read_word(ram, brick_rows + 2 * std::size_t(row)) >> column) & 1u;
  }
  static void clear_brick(RamBytes& ram, int row, int column) noexcept {
    const std::size_t at = brick_rows + 2 * std::size_t(row);
    write_word(ram, at, std::uint16_t(read_word(ram, at) & ~(1u << column)));
  }
  static void serve(RamBytes& ram) {
    constexpr std::array<int, 4> angles = {-2, -1, 1, 2};
    ram[ball_x] = std::uint8_t(40 + random_below(ram, random_word, 80));
    ram[ball_y] = 100;
    ram[ball_dx] = std::uint8_t(angles[std::size_t(random_below(ram, random_word, 4))]);
    ram[ball_dy] = 2;
  }
};

}  // namespace hoil::arcade
