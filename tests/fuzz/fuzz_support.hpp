// What the fuzz targets share: the one rule every input is held to, and the repair that lets
// mutated bytes past a checksum.
//
// The rule: a loader given any bytes either loads them or throws a hoil::error whose message
// names the file. Any other exception escapes the target (libFuzzer reports it), a crash or a
// sanitizer report stops the run, and a message without the file's name is reported here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "hoil/core/archive.hpp"
#include "hoil/core/crc32.hpp"
#include "hoil/core/error.hpp"

namespace hoil::fuzz {

// Stops the run (libFuzzer saves the input) when a refusal does not name the file.
inline void require_names(const hoil::error& refusal, std::string_view name) {
  if (std::string_view(refusal.what()).find(name) == std::string_view::npos) {
    std::fprintf(stderr, "refusal without the file's name '%.*s': %s\n", static_cast<int>(name.size()), name.data(),
                 refusal.what());
    std::abort();
  }
}

// Stops the run when a refused load changed what it was loading into.
inline void require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "broken invariant: %s\n", what);
    std::abort();
  }
}

// The input as an archive whose framing is right: magic, version, byte order, the body length
// of the bytes present and the CRC-32 over them. Random mutations almost never keep a CRC, so
// without this the fuzzer would only ever see "checksum mismatch"; with it, the entries (name
// lengths, type codes, element counts) are what the mutations reach. Empty if the input is
// too short to hold a header and a checksum.
inline std::vector<std::byte> framed_archive(std::span<const std::byte> input) {
  using namespace hoil::detail;
  constexpr std::size_t framing = archive_header_bytes + archive_trailer_bytes;
  if (input.size() < framing) return {};
  std::vector<std::byte> bytes(input.begin(), input.end());
  const auto put = [&](std::size_t at, const auto& value) { std::memcpy(bytes.data() + at, &value, sizeof value); };
  std::memcpy(bytes.data(), archive_magic.data(), archive_magic.size());
  put(8, archive_version);
  put(12, archive_byte_order);
  put(16, static_cast<std::uint64_t>(bytes.size() - framing));
  const std::size_t crc_at = bytes.size() - archive_trailer_bytes;
  put(crc_at, crc32(std::span(bytes.data(), crc_at)));
  return bytes;
}

// The file a target writes each input to, for loaders that read only files (HDF5): one per
// process, on a RAM disk (/dev/shm, else the temporary folder), removed at normal exit.
class ScratchFile {
public:
  explicit ScratchFile(std::string_view stem) {
    std::error_code ignored;
    const std::filesystem::path folder = std::filesystem::is_directory("/dev/shm", ignored)
                                             ? std::filesystem::path("/dev/shm")
                                             : std::filesystem::temp_directory_path();
    path_ = folder / (std::string(stem) + "-" + std::to_string(::getpid()) + ".hdf5");
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  void write(std::span<const std::byte> bytes) const {
    std::FILE* out = std::fopen(path_.c_str(), "wb");
    require(out != nullptr, "cannot create the scratch file");
    const bool written = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
    require(std::fclose(out) == 0 && written, "cannot write the scratch file");
  }
  [[nodiscard]] std::vector<std::byte> read() const {
    std::FILE* in = std::fopen(path_.c_str(), "rb");
    require(in != nullptr, "cannot open the scratch file");
    std::vector<std::byte> bytes;
    std::byte buffer[1 << 16];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, in)) > 0;) bytes.insert(bytes.end(), buffer, buffer + n);
    std::fclose(in);
    return bytes;
  }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

private:
  std::filesystem::path path_;
};

inline std::span<const std::byte> as_bytes(const std::uint8_t* data, std::size_t size) {
  return std::as_bytes(std::span(data, size));
}

// What the archive-reading targets do with an input: `exercise` the archive with its framing
// repaired, or the bytes as they are when they are too short to frame.
template <typename Exercise>
void exercise_framed(const std::uint8_t* data, std::size_t size, Exercise&& exercise) {
  const std::span<const std::byte> input = as_bytes(data, size);
  if (const std::vector<std::byte> framed = framed_archive(input); !framed.empty()) {
    exercise(std::span<const std::byte>(framed));
  } else {
    exercise(input);
  }
}

}  // namespace hoil::fuzz
