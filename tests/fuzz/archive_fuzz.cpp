// Fuzz target: hoil::ArchiveReader from bytes, as they are (magic, version, lengths, checksum)
// and with their framing repaired (the entries), then every accessor on fields the seeds hold.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

namespace {

constexpr std::string_view name = "fuzz-input.hoil";

// The field names of the seeds (seeds.cpp), so that an accessor finds something to check.
constexpr std::string_view fields[] = {"f", "d", "bytes", "u", "i", "note", "empty", "network/parameters",
                                       "network/signature", "optimizer/kind", "optimizer/steps"};

template <typename T>
void try_values(const hoil::ArchiveReader& reader, std::string_view field) {
  try {
    const std::vector<T> all = reader.values<T>(field);
    (void)reader.values<T>(field, all.size());  // the count it just reported is accepted
    if (all.size() == 1) (void)reader.scalar<T>(field);
    if constexpr (std::is_floating_point_v<T>) (void)reader.finite_values<T>(field);
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
}

void exercise(std::span<const std::byte> bytes) {
  try {
    const hoil::ArchiveReader reader(bytes, std::string(name));
    for (const std::string_view field : fields) {
      (void)reader.contains(field);
      try_values<float>(reader, field);
      try_values<double>(reader, field);
      try_values<std::uint8_t>(reader, field);
      try_values<std::uint64_t>(reader, field);
      try_values<std::int64_t>(reader, field);
      try {
        (void)reader.text(field);
        reader.expect_text(field, "seed 7");
      } catch (const hoil::error& e) {
        hoil::fuzz::require_names(e, name);
      }
    }
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> input = hoil::fuzz::as_bytes(data, size);
  exercise(input);
  if (const std::vector<std::byte> framed = hoil::fuzz::framed_archive(input); !framed.empty()) exercise(framed);
  return 0;
}
