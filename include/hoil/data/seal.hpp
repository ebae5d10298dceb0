// hoil's seal on a dataset file: the file's length and a CRC-32 of all its other bytes, kept in
// the HDF5 user block (the bytes before HDF5's superblock, which HDF5 leaves to applications).
// The writer applies it to the file's image in memory; the reader verifies it before HDF5 opens
// the file.
//
// Why: HDF5 checks little of a file by itself. A file cut short may still open, and a flipped byte
// in array data reads back as a different number without any error. With the seal the reader
// refuses any truncation and any changed byte, anywhere, before HDF5 parses anything.
//
// Seal layout (little-endian), at offset 0:
//   "HOILDATA" | u32 seal version | u64 file length | u32 CRC-32 | zeros up to the user block's end
// The CRC covers every byte of the file except its own four.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hoil/core/crc32.hpp"
#include "hoil/core/error.hpp"
#include "hoil/data/hdf5.hpp"
#include "hoil/data/layout.hpp"
#include "hoil/data/posix_file.hpp"

namespace hoil::data::seal {

inline constexpr std::array<char, 8> magic = {'H', 'O', 'I', 'L', 'D', 'A', 'T', 'A'};
inline constexpr std::uint32_t version = 1;
inline constexpr std::size_t length_offset = 12;
inline constexpr std::size_t crc_offset = 20;
inline constexpr std::size_t header_bytes = 24;
static_assert(header_bytes <= layout::user_block_bytes);

namespace detail {

// CRC-32 of bytes [from, to) of the file, continuing `crc`; false on a read error.
inline bool crc_of_range(int fd, std::uint64_t from, std::uint64_t to, std::uint32_t& crc) {
  if (from >= to) return true;
  // At most 1 MiB at a time, and no more than the range: the seal's own range is 20 bytes.
  std::vector<std::byte> buffer(static_cast<std::size_t>(std::min<std::uint64_t>(std::uint64_t{1} << 20, to - from)));
  while (from < to) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), to - from));
    const long long got = posix::read_at(fd, std::span(buffer.data(), want), from);
    if (got <= 0) return false;
    crc = crc32(std::span(buffer.data(), static_cast<std::size_t>(got)), crc);
    from += static_cast<std::uint64_t>(got);
  }
  return true;
}

// The CRC over the whole file but bytes [crc_offset, crc_offset + 4).
inline bool file_crc(int fd, std::uint64_t length, std::uint32_t& crc) {
  crc = 0;
  return crc_of_range(fd, 0, crc_offset, crc) && crc_of_range(fd, crc_offset + 4, length, crc);
}

template <typename T>
void put_le(std::span<std::byte> out, std::size_t at, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out[at + i] = static_cast<std::byte>((value >> (8 * i)) & 0xFFU);
  }
}

template <typename T>
T get_le(std::span<const std::byte> in, std::size_t at) {
  T value = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) value |= static_cast<T>(static_cast<T>(in[at + i]) << (8 * i));
  return value;
}

[[noreturn]] inline void fail(const std::filesystem::path& path, const std::string& what) {
  throw file_error(hoil::detail::concat("cannot read dataset '", path.string(), "': ", what));
}

}  // namespace detail

// Seals a file image HDF5 has made with a user block of layout::user_block_bytes (the image is
// sealed in memory, before it is written, so that no file on disk is ever unsealed).
inline void apply(std::span<std::byte> image) {
  if (image.size() < layout::user_block_bytes) {
    throw invalid_argument("seal: the image is shorter than its user block");
  }
  // The seal's fields other than the CRC go in first, since the CRC covers them.
  std::memcpy(image.data(), magic.data(), magic.size());
  detail::put_le<std::uint32_t>(image, magic.size(), version);
  detail::put_le<std::uint64_t>(image, length_offset, image.size());
  std::uint32_t crc = crc32(image.first(crc_offset));
  crc = crc32(image.subspan(crc_offset + 4), crc);
  detail::put_le<std::uint32_t>(image, crc_offset, crc);
}

// Throws file_error naming `path` unless it exists, is sealed by hoil, has the length the seal
// records and the same checksum. A file that is not ours says whether it is HDF5 at all.
inline void verify(const std::filesystem::path& path) {
  posix::Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    const int cause = errno;
    detail::fail(path, cause == ENOENT ? std::string("the file does not exist")
                                       : hoil::detail::concat("cannot open the file (", std::strerror(cause), ")"));
  }
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) detail::fail(path, "cannot stat the file");
  if (!S_ISREG(info.st_mode)) detail::fail(path, "not a regular file");
  const auto length = static_cast<std::uint64_t>(info.st_size);
  if (length == 0) detail::fail(path, "truncated: the file is empty");

  std::array<std::byte, header_bytes> header{};
  const long long got = posix::read_at(fd.get(), header, 0);
  if (got < 0) detail::fail(path, hoil::detail::concat("read error (", std::strerror(errno), ")"));
  const auto present = static_cast<std::size_t>(got);
  if (std::memcmp(header.data(), magic.data(), std::min(present, magic.size())) != 0) {
    // HDF5 files begin with their signature at 0, 512, 1024, ...: one without our user block, or
    // with another, was written by another tool.
    const bool is_hdf5 = [&] {
      const hdf5::QuietErrors quiet;
      return H5Fis_hdf5(path.c_str()) > 0;
    }();
    detail::fail(path, is_hdf5 ? "an HDF5 file, but not one written by hoil (no hoil seal in its user block)"
                               : "not a hoil dataset: the file is not HDF5 and has no hoil seal");
  }
  if (present < header_bytes) {
    detail::fail(path, hoil::detail::concat("truncated: ", length, " bytes, shorter than the seal"));
  }
  if (const auto v = detail::get_le<std::uint32_t>(header, magic.size()); v != version) {
    detail::fail(path, hoil::detail::concat("seal version ", v, ", this build reads version ", version));
  }
  const auto recorded = detail::get_le<std::uint64_t>(header, length_offset);
  if (length != recorded) {
    detail::fail(path, hoil::detail::concat(length < recorded ? "truncated" : "trailing bytes", ": the file has ",
                                            length, " bytes, its seal records ", recorded));
  }
  std::uint32_t crc = 0;
  if (!detail::file_crc(fd.get(), length, crc)) {
    detail::fail(path, hoil::detail::concat("read error (", std::strerror(errno), ")"));
  }
  if (crc != detail::get_le<std::uint32_t>(header, crc_offset)) {
    detail::fail(path, "checksum mismatch: the file is corrupted or was changed after hoil wrote it");
  }
}

}  // namespace hoil::data::seal
