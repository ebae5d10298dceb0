// Frame stacks drawn when they are read. The screen of a console whose screen is a function of
// its RAM (every built-in game) need not be drawn as the game runs: a frame of the stack is kept
// as the two RAMs its screens would be drawn from (the previous and the last frame of a skip;
// preprocessing.hpp), 256 bytes instead of 84 x 84, and drawn only when something reads the
// stack. pi_2 acts on the RAM, so during HOIL training only the queried samples' stacks and the
// H/O/N figures' are ever drawn (environment.hpp, expert_view_source.hpp).
#pragma once

#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/preprocessing.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::arcade {

// A Console whose screen can be drawn from a RAM alone: `C::render(ram, screen)` draws what
// `screen()` would with that RAM.
template <typename C>
concept RamRenderedConsole = Console<C> && requires(const RamBytes& ram, Screen& screen) {
  { C::render(ram, screen) } -> std::same_as<void>;
};

// One frame of the stack: the pixel-wise maximum of the screens of these two RAMs, resized.
struct FrameSource {
  RamBytes previous{}, last{};
  friend bool operator==(const FrameSource&, const FrameSource&) = default;
};
// The frames of a stack, the oldest (channel 0) first.
using FrameStackSource = std::array<FrameSource, stack_depth>;

template <RamRenderedConsole C>
void draw_frame(const FrameSource& source, Frame& out) noexcept {
  Screen last;
  C::render(source.last, last);
  if (source.previous == source.last) {
    max_and_resize(last, last, out);
    return;
  }
  Screen previous;
  C::render(source.previous, previous);
  max_and_resize(previous, last, out);
}

// The stack of `sources`, frame k in channel k (push_frame's layout: a pixel's channels are one
// 32-bit word, channel 0 in its lowest byte), each frame from `frames.frame<C>(source)`, a cache
// that draws the frames it lacks (FrameCache, DrawnFrames).
template <RamRenderedConsole C, typename Frames>
[[nodiscard]] FrameStack::value_type stack_of(const FrameStackSource& sources, Frames& frames) {
  static_assert(stack_depth == 4, "stack_of builds a pixel's channels as one 32-bit word");
  const Frame &f0 = frames.template frame<C>(sources[0]), &f1 = frames.template frame<C>(sources[1]),
              &f2 = frames.template frame<C>(sources[2]), &f3 = frames.template frame<C>(sources[3]);
  FrameStack::value_type stack;
  for (std::size_t p = 0; p < frame_size * frame_size; ++p) {
    const std::uint32_t low_to_high[] = {f0[p], f1[p], f2[p], f3[p]};
    std::uint32_t word = 0;
    if constexpr (std::endian::native == std::endian::little) {
      word = low_to_high[0] | (low_to_high[1] << 8) | (low_to_high[2] << 16) | (low_to_high[3] << 24);
    } else {
      word = low_to_high[3] | (low_to_high[2] << 8) | (low_to_high[1] << 16) | (low_to_high[0] << 24);
    }
    std::memcpy(stack.data() + p * stack_depth, &word, sizeof word);
  }
  return stack;
}

// Frames drawn for the coexistence channel's store, by their sources, until the store is cleared
// after each rollout: neighbouring steps of one copy share three of their four frames, so a frame
// that several queried (or H/O/N) stacks hold is drawn once. At most `capacity` frames (7 KB
// each): a stack that would not fit starts it again empty.
class DrawnFrames {
public:
  static constexpr std::size_t capacity = 8192;

  // Room for one more stack's frames, so that the references frame() gives stay valid for it.
  void make_room() noexcept {
    if (frames_.size() + stack_depth > capacity) frames_.clear();
  }
  // Valid until the next make_room() or clear().
  template <RamRenderedConsole C>
  const Frame& frame(const FrameSource& source) {
    const auto [at, drawn] = frames_.try_emplace(source);
    if (drawn) draw_frame<C>(source, at->second);
    return at->second;
  }
  void clear() noexcept { frames_.clear(); }
  [[nodiscard]] std::size_t size() const noexcept { return frames_.size(); }

private:
  struct Hash {
    std::size_t operator()(const FrameSource& source) const noexcept {
      std::uint64_t h = 0xcbf29ce484222325u;  // FNV-1a's constants, a 64-bit word at a time
      for (std::size_t i = 0; i < ram_size; i += 8) {
        std::uint64_t previous, last;
        std::memcpy(&previous, source.previous.data() + i, 8);
        std::memcpy(&last, source.last.data() + i, 8);
        h = (h ^ previous) * 0x100000001b3u;
        h = (h ^ last) * 0x100000001b3u;
      }
      return std::size_t(h ^ (h >> 29));
    }
  };
  std::unordered_map<FrameSource, Frame, Hash> frames_;
};

// The ExpertViewSource of C's frame stacks: the coexistence channel keeps a FrameStackSource and
// draws its four frames when the view is read, through the store's DrawnFrames.
template <typename C>
struct DrawnFrameStack {
  using record_type = FrameStackSource;
  using cache_type = DrawnFrames;
  [[nodiscard]] static FrameStack::value_type view(const record_type& sources, cache_type& drawn) {
    drawn.make_room();
    return stack_of<C>(sources, drawn);
  }
};

// The last frames an environment drew, by their sources: a reader of every step's stack (pi_1,
// the demonstrations) draws one new frame a step, as the eager environment did. Not safe to use
// from two threads at once, like the environment that owns it.
class FrameCache {
public:
  // Four entries hold a whole stack; a miss replaces the entry used longest ago, which is never
  // one of the same stack's frames found before it (so a stack's four references stay valid).
  template <RamRenderedConsole C>
  const Frame& frame(const FrameSource& source) {
    ++clock_;
    Entry* oldest = &entries_[0];
    for (Entry& entry : entries_) {
      if (entry.used != 0 && entry.source == source) {
        entry.used = clock_;
        return entry.frame;
      }
      if (entry.used < oldest->used) oldest = &entry;
    }
    oldest->source = source;
    draw_frame<C>(source, oldest->frame);
    oldest->used = clock_;
    return oldest->frame;
  }

private:
  struct Entry {
    FrameSource source;
    Frame frame;
    std::uint64_t used = 0;  // 0: empty
  };
  std::array<Entry, stack_depth> entries_{};
  std::uint64_t clock_ = 0;
};

}  // namespace hoil::arcade
