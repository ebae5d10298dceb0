// The standard Atari frame preprocessing (Mnih et al. 2015; the wrappers of the OpenAI baselines
// the paper builds on): the pixel-wise maximum of the last two frames of a skip, resized from
// 210 x 160 to 84 x 84 by area averaging (OpenCV's INTER_AREA), and a stack of the last four.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hoil/core/spaces/pixels.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

inline constexpr std::size_t frame_size = 84;
inline constexpr std::size_t stack_depth = 4;
using Frame = std::array<std::uint8_t, frame_size * frame_size>;
using FrameStack = Pixels<frame_size, frame_size, stack_depth>;

namespace detail {

// Area resampling of `Source` pixels onto `Target`: target pixel i covers the source interval
// [i s, (i + 1) s) with s = Source / Target, and each source pixel k weighs by the length of
// [k, k + 1) inside it, over s. A target pixel meets at most ceil(s) + 1 source pixels.
template <int Source, int Target>
struct AreaWeights {
  static constexpr int most = (Source + Target - 1) / Target + 1;
  std::array<int, Target> first{};
  std::array<std::array<float, most>, Target> weight{};

  constexpr AreaWeights() {
    const double scale = double(Source) / Target;
    for (int i = 0; i < Target; ++i) {
      const double low = i * scale, high = (i + 1) * scale;
      first[i] = int(low);
      for (int j = 0; j < most; ++j) {
        const int k = first[i] + j;
        const double overlap = (k + 1 < high ? k + 1 : high) - (k > low ? k : low);
        weight[i][j] = k < Source && overlap > 0 ? float(overlap / scale) : 0.0f;
      }
    }
  }
};

inline constexpr AreaWeights<screen_height, int(frame_size)> row_weights{};
inline constexpr AreaWeights<screen_width, int(frame_size)> column_weights{};

}  // namespace detail

// The 84 x 84 frame of the pixel-wise maximum of two screens (the maximum removes the flicker
// of objects the 2600 draws on alternate frames), each output rounded to the nearest level.
// Rows first, over contiguous runs of 160 pixels (which vectorise), then columns.
inline void max_and_resize(const Screen& previous, const Screen& last, Frame& out) noexcept {
  using detail::column_weights, detail::row_weights;
  constexpr int taps = detail::column_weights.most;
  Screen brightest;
  for (std::size_t p = 0; p < brightest.size(); ++p) brightest[p] = std::max(previous[p], last[p]);
  for (std::size_t i = 0; i < frame_size; ++i) {
    std::array<float, screen_width + taps> rows{};  // the tail stays 0 for the last column taps
    for (int t = 0; t < row_weights.most; ++t) {
      const int row = row_weights.first[i] + t;
      const float w = row_weights.weight[i][std::size_t(t)];
      if (row >= screen_height || w == 0.0f) continue;
      const std::uint8_t* source = brightest.data() + std::size_t(row) * screen_width;
      for (int c = 0; c < screen_width; ++c) rows[std::size_t(c)] += w * float(source[c]);
    }
    for (std::size_t j = 0; j < frame_size; ++j) {
      const float* source = rows.data() + column_weights.first[j];
      float sum = 0;
      for (int t = 0; t < taps; ++t) sum += column_weights.weight[j][std::size_t(t)] * source[t];
      out[i * frame_size + j] = static_cast<std::uint8_t>(std::min(sum, 255.0f) + 0.5f);  // sum >= 0
    }
  }
}

// Pushes `frame` as the newest of the stack (channel 3; channel 0 is the oldest) by shifting the
// others one channel down. `fill` puts it in every channel (a new episode's first observation).
// A pixel's four channels are one 32-bit word, channel 0 in its lowest byte (memcpy keeps it
// free of aliasing and alignment assumptions; the compiler makes plain loads of it).
inline void push_frame(const Frame& frame, FrameStack::value_type& stack, bool fill = false) noexcept {
  static_assert(stack_depth == 4, "push_frame keeps a pixel's channels in one 32-bit word");
  constexpr bool little_endian = std::endian::native == std::endian::little;
  for (std::size_t p = 0; p < frame.size(); ++p) {
    std::uint32_t word;
    std::memcpy(&word, stack.data() + p * stack_depth, sizeof word);
    const std::uint32_t newest = frame[p];
    if (fill) word = newest * 0x01010101u;
    else if constexpr (little_endian) word = (word >> 8) | (newest << 24);
    else word = (word << 8) | newest;
    std::memcpy(stack.data() + p * stack_depth, &word, sizeof word);
  }
}

}  // namespace hoil::arcade
