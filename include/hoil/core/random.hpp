// Seeded random numbers. Every random source in hoil takes one of these, so the same seed gives
// the same run on every platform: the generator (xoshiro256**, seeded through splitmix64) and the
// conversions to floating point are written here rather than taken from <random>, whose
// distributions are not specified bit-for-bit across standard libraries.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace hoil {

class Rng {
public:
  explicit Rng(std::uint64_t seed) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& word : state_) word = splitmix64(x);
    has_spare_normal_ = false;
  }

  // A generator for a sub-stream (an environment copy, a layer), independent of how many
  // numbers this one has produced.
  [[nodiscard]] static Rng derive(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1));
    return Rng(splitmix64(x));
  }

  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  double uniform(double low, double high) noexcept { return low + (high - low) * uniform(); }

  // Uniform integer in [0, n), without modulo bias (Lemire's multiply-and-reject).
  std::uint64_t below(std::uint64_t n) noexcept {
    if (n == 0) return 0;
    for (;;) {
      __extension__ using uint128 = unsigned __int128;
      const uint128 product = static_cast<uint128>(next()) * n;
      const auto low = static_cast<std::uint64_t>(product);
      if (low >= (0 - n) % n) return static_cast<std::uint64_t>(product >> 64);
    }
  }

  // Standard normal by the Box–Muller transform (the spare value is kept for the next call).
  double normal() noexcept {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_normal_ = radius * std::sin(angle);
    has_spare_normal_ = true;
    return radius * std::cos(angle);
  }

  // The full state, for checkpoints.
  struct State {
    std::array<std::uint64_t, 4> words;
    double spare_normal;
    bool has_spare_normal;
  };
  [[nodiscard]] State state() const noexcept { return {state_, spare_normal_, has_spare_normal_}; }
  void restore(const State& s) noexcept {
    state_ = s.words;
    spare_normal_ = s.spare_normal;
    has_spare_normal_ = s.has_spare_normal;
  }

private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::array<std::uint64_t, 4> state_{};
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

// The seed from which rank `rank` of a data-parallel run draws its own streams (its environment
// copies, its minibatches): the run's seed on rank 0, so that one rank is a run without ranks,
// and one derived from it on the others. Streams by index from the rank's seed never meet the
// run's own indices (a rank's stream 24 + 1000 * rank was the query buffer's shared stream
// 5000 + iteration at rank 5's 24th iteration).
[[nodiscard]] inline std::uint64_t rank_seed(std::uint64_t seed, std::uint64_t rank) noexcept {
  return rank == 0 ? seed : Rng::derive(seed, 1'000'000 + rank).next();
}

}  // namespace hoil
