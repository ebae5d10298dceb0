// Whole-run checkpoints: the state a stopped run needs to continue bit for bit as if it had
// never stopped. A part of a run that can be checkpointed writes its fields under a prefix of a
// hoil archive (see archive.hpp: versioned, checksummed, written atomically) and reads them back
// with every field checked before anything changes, so a bad file leaves the part as it was.
#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/random.hpp"

namespace hoil {

template <typename T>
concept Checkpointable = requires(const T& c, T& m, ArchiveWriter& writer, const ArchiveReader& reader,
                                  std::string_view prefix) {
  c.save_state(writer, prefix);
  m.load_state(reader, prefix);
};

// A generator's state as one uint64 field: the four xoshiro words, the spare normal's bits and
// whether it is held.
inline void save_rng(ArchiveWriter& writer, std::string_view name, const Rng& rng) {
  const Rng::State s = rng.state();
  const std::vector<std::uint64_t> words{s.words[0], s.words[1], s.words[2], s.words[3],
                                         std::bit_cast<std::uint64_t>(s.spare_normal),
                                         std::uint64_t(s.has_spare_normal)};
  writer.add<std::uint64_t>(name, words);
}

// Checks and returns a generator saved by save_rng: xoshiro's all-zero state never leaves zero,
// and a held spare normal must be finite.
[[nodiscard]] inline Rng read_rng(const ArchiveReader& reader, std::string_view name) {
  const auto words = reader.values<std::uint64_t>(name, 6);
  if ((words[0] | words[1] | words[2] | words[3]) == 0) reader.fail_field(name, "is the all-zero generator state");
  if (words[5] > 1) reader.fail_field(name, detail::concat("has spare flag ", words[5], "; expected 0 or 1"));
  const double spare = std::bit_cast<double>(words[4]);
  if (!std::isfinite(spare)) reader.fail_field(name, "has a non-finite spare normal");
  Rng rng(0);
  rng.restore({.words = {words[0], words[1], words[2], words[3]}, .spare_normal = spare, .has_spare_normal = words[5] == 1});
  return rng;
}

inline void save_rngs(ArchiveWriter& writer, std::string_view prefix, const std::vector<Rng>& rngs) {
  const std::string p(prefix);
  for (std::size_t i = 0; i < rngs.size(); ++i) save_rng(writer, p + std::to_string(i), rngs[i]);
}

[[nodiscard]] inline std::vector<Rng> read_rngs(const ArchiveReader& reader, std::string_view prefix, std::size_t count) {
  const std::string p(prefix);
  std::vector<Rng> rngs;
  rngs.reserve(count);
  for (std::size_t i = 0; i < count; ++i) rngs.push_back(read_rng(reader, p + std::to_string(i)));
  return rngs;
}

// A count saved as uint64, checked against an inclusive upper bound.
[[nodiscard]] inline std::uint64_t read_count(const ArchiveReader& reader, std::string_view name, std::uint64_t most) {
  const auto value = reader.scalar<std::uint64_t>(name);
  if (value > most) reader.fail_field(name, detail::concat("is ", value, "; expected at most ", most));
  return value;
}

}  // namespace hoil
