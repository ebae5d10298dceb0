// A versioned, checksummed file of named arrays: the one format for parameters, optimizer state
// and (later) checkpoints.
//
// Layout (little-endian):
//   "HOILARCH" | u32 format version | u32 byte-order tag 0x01020304 | u64 body bytes |
//   u32 entry count | body | u32 CRC-32 of everything before it
// Body, per entry: u16 name length | name | u8 dtype | u64 element count | elements.
//
// The reader checks the whole file (magic, version, length, checksum, every entry's bounds)
// before anything is handed out, so a caller that validates all the fields it needs before it
// copies them changes nothing on a bad file. The writer writes a temporary file, syncs it and
// renames it over the target, so an interrupted save leaves the previous file as it was.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hoil/core/crc32.hpp"
#include "hoil/core/error.hpp"

namespace hoil {

enum class DType : std::uint8_t { float32 = 1, float64 = 2, uint8 = 3, uint64 = 4, int64 = 5, text = 6 };

namespace detail {

template <typename T>
consteval DType dtype_of() {
  if constexpr (std::is_same_v<T, float>) return DType::float32;
  else if constexpr (std::is_same_v<T, double>) return DType::float64;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return DType::uint8;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return DType::uint64;
  else if constexpr (std::is_same_v<T, std::int64_t>) return DType::int64;
  else static_assert(sizeof(T) == 0, "hoil archive: unsupported element type");
}

constexpr std::size_t dtype_size(DType type) {
  switch (type) {
    case DType::float32: return 4;
    case DType::float64: return 8;
    case DType::uint8: return 1;
    case DType::uint64: return 8;
    case DType::int64: return 8;
    case DType::text: return 1;
  }
  return 0;
}

constexpr const char* dtype_name(DType type) noexcept {
  switch (type) {
    case DType::float32: return "float32";
    case DType::float64: return "float64";
    case DType::uint8: return "uint8";
    case DType::uint64: return "uint64";
    case DType::int64: return "int64";
    case DType::text: return "text";
  }
  return "unknown";
}

inline constexpr std::array<char, 8> archive_magic = {'H', 'O', 'I', 'L', 'A', 'R', 'C', 'H'};
inline constexpr std::uint32_t archive_version = 1;
inline constexpr std::uint32_t archive_byte_order = 0x01020304U;
inline constexpr std::size_t archive_header_bytes = 8 + 4 + 4 + 8 + 4;
inline constexpr std::size_t archive_trailer_bytes = 4;

template <typename T>
void append_pod(std::vector<std::byte>& out, const T& value) {
  const auto* p = reinterpret_cast<const std::byte*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

}  // namespace detail

class ArchiveWriter {
public:
  template <typename T>
  void add(std::string_view name, std::span<const T> values) {
    append_entry(name, detail::dtype_of<T>(), values.size(),
                 std::as_bytes(values));
  }
  template <typename T>
  void add_scalar(std::string_view name, const T& value) {
    add(name, std::span<const T>(&value, 1));
  }
  void add_text(std::string_view name, std::string_view text) {
    append_entry(name, DType::text, text.size(), std::as_bytes(std::span(text.data(), text.size())));
  }

  // Atomic: writes `path`.tmp, syncs it, renames it over `path`.
  void write(const std::filesystem::path& path) const {
    std::vector<std::byte> file;
    file.reserve(detail::archive_header_bytes + body_.size() + detail::archive_trailer_bytes);
    file.insert(file.end(), reinterpret_cast<const std::byte*>(detail::archive_magic.data()),
                reinterpret_cast<const std::byte*>(detail::archive_magic.data()) + 8);
    detail::append_pod(file, detail::archive_version);
    detail::append_pod(file, detail::archive_byte_order);
    detail::append_pod(file, static_cast<std::uint64_t>(body_.size()));
    detail::append_pod(file, static_cast<std::uint32_t>(names_.size()));
    file.insert(file.end(), body_.begin(), body_.end());
    detail::append_pod(file, crc32(file));

    std::filesystem::path temporary = path;
    temporary += ".tmp";
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(path, "cannot create temporary file " + temporary.string(), errno);
    std::size_t written = 0;
    while (written < file.size()) {
      const ssize_t n = ::write(fd, file.data() + written, file.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int cause = errno;
        ::close(fd);
        std::filesystem::remove(temporary);
        fail(path, "write failed", cause);
      }
      written += static_cast<std::size_t>(n);
    }
    const bool synced = ::fsync(fd) == 0;
    const int sync_cause = errno;
    if (::close(fd) != 0 || !synced) {
      const int cause = synced ? errno : sync_cause;
      std::filesystem::remove(temporary);
      fail(path, "sync failed", cause);
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
      const int cause = errno;
      std::filesystem::remove(temporary);
      fail(path, "rename of the temporary file failed", cause);
    }
    // Make the rename itself durable.
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }

private:
  [[noreturn]] static void fail(const std::filesystem::path& path, const std::string& what, int cause) {
    throw file_error(detail::concat("cannot write '", path.string(), "': ", what, " (",
                                    std::strerror(cause), ")"));
  }

  void append_entry(std::string_view name, DType type, std::size_t count,
                    std::span<const std::byte> bytes) {
    if (name.empty() || name.size() > 0xFFFF) {
      throw invalid_argument(detail::concat("archive field name '", name, "' must have 1 to 65535 characters"));
    }
    if (!names_.emplace(name).second) {
      throw invalid_argument(detail::concat("archive field '", name, "' added twice"));
    }
    detail::append_pod(body_, static_cast<std::uint16_t>(name.size()));
    const auto name_bytes = std::as_bytes(std::span(name.data(), name.size()));
    body_.insert(body_.end(), name_bytes.begin(), name_bytes.end());
    detail::append_pod(body_, static_cast<std::uint8_t>(type));
    detail::append_pod(body_, static_cast<std::uint64_t>(count));
    body_.insert(body_.end(), bytes.begin(), bytes.end());
  }

  std::vector<std::byte> body_;
  std::set<std::string, std::less<>> names_;

};

class ArchiveReader {
public:
  // Reads and validates the whole file; throws file_error naming the file and what is wrong.
  explicit ArchiveReader(std::filesystem::path path) : path_(std::move(path)) {
    bytes_ = read_file();
    validate();
  }

  // Validates `bytes`, a whole archive already in memory (received, embedded, or a fuzzer's
  // input), exactly as a file is validated; `name` stands for the file in messages.
  ArchiveReader(std::span<const std::byte> bytes, std::filesystem::path name)
      : path_(std::move(name)), bytes_(bytes.begin(), bytes.end()) {
    validate();
  }

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] bool contains(std::string_view name) const { return entries_.contains(name); }

  // The fields' names, in lexicographic order, and the stored bytes of one whatever its type:
  // for tools that list archives or compare them field by field.
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : entries_) out.push_back(entry.first);
    return out;
  }
  [[nodiscard]] std::span<const std::byte> field_bytes(std::string_view name) const {
    const auto it = entries_.find(name);
    if (it == entries_.end()) fail_field(name, "is missing");
    return {bytes_.data() + it->second.offset, it->second.count * detail::dtype_size(it->second.type)};
  }

  // The values of field `name`; throws if it is missing, of another type, or (when given) not
  // `expected_count` long.
  template <typename T>
  [[nodiscard]] std::vector<T> values(std::string_view name,
                                      std::size_t expected_count = any_count) const {
    const Entry& entry = find(name, detail::dtype_of<T>(), expected_count);
    std::vector<T> out(entry.count);
    if (entry.count != 0) std::memcpy(out.data(), bytes_.data() + entry.offset, entry.count * sizeof(T));
    return out;
  }
  // values(), and throws unless every value is finite: a file with a valid checksum can still
  // carry a NaN or an infinity (crafted, or saved from a run that diverged), and parameters or
  // statistics holding one make every later result NaN without an error.
  template <typename T>
  [[nodiscard]] std::vector<T> finite_values(std::string_view name, std::size_t expected_count = any_count) const {
    static_assert(std::is_floating_point_v<T>, "hoil archive: finite_values is for float32 and float64 fields");
    std::vector<T> out = values<T>(name, expected_count);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!std::isfinite(out[i])) fail_field(name, detail::concat("[", i, "] is ", out[i], "; every value must be finite"));
    }
    return out;
  }
  template <typename T>
  [[nodiscard]] T scalar(std::string_view name) const {
    return values<T>(name, 1).front();
  }
  [[nodiscard]] std::string text(std::string_view name) const {
    const Entry& entry = find(name, DType::text, any_count);
    return {reinterpret_cast<const char*>(bytes_.data() + entry.offset), entry.count};
  }

  // Throws unless text field `name` reads `expected` (a kind tag such as "Adam/float32").
  void expect_text(std::string_view name, std::string_view expected) const {
    if (const std::string found = text(name); found != expected) {
      fail_field(name, detail::concat("is '", found, "', expected '", expected, "'"));
    }
  }

  // Throws file_error naming this file and `field`.
  [[noreturn]] void fail_field(std::string_view field, const std::string& what) const {
    throw file_error(detail::concat("'", path_.string(), "': field '", field, "' ", what));
  }

  static constexpr std::size_t any_count = static_cast<std::size_t>(-1);

private:
  struct Entry {
    DType type;
    std::size_t count;
    std::size_t offset;
  };

  [[noreturn]] void fail(const std::string& what) const {
    throw file_error(detail::concat("cannot load '", path_.string(), "': ", what));
  }

  // The whole file. POSIX calls, not an ifstream: an ifstream opens a directory too, its size
  // reads as -1, and the buffer for it threw std::bad_alloc instead of a file_error.
  [[nodiscard]] std::vector<std::byte> read_file() const {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(detail::concat("cannot open the file (", std::strerror(errno), ")"));
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } const closer{fd};
    struct stat info {};
    if (::fstat(fd, &info) != 0) fail(detail::concat("cannot stat the file (", std::strerror(errno), ")"));
    if (!S_ISREG(info.st_mode)) fail("not a regular file");
    std::vector<std::byte> bytes(static_cast<std::size_t>(info.st_size));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(detail::concat("read error (", std::strerror(errno), ")"));
      if (n == 0) break;  // the file shrank while it was read: validate() calls it truncated
      done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
    return bytes;
  }

  template <typename T>
  T read_pod(std::size_t offset) const {
    T value;
    std::memcpy(&value, bytes_.data() + offset, sizeof(T));
    return value;
  }

  void validate() {
    using namespace detail;
    if (bytes_.empty()) fail("truncated: the file is empty");
    const bool magic_prefix_matches =
        std::memcmp(bytes_.data(), archive_magic.data(), std::min<std::size_t>(8, bytes_.size())) == 0;
    if (!magic_prefix_matches) fail("not a hoil archive (the file does not start with HOILARCH)");
    if (bytes_.size() < archive_header_bytes + archive_trailer_bytes) {
      fail(concat("truncated: ", bytes_.size(), " bytes, shorter than the ",
                  archive_header_bytes + archive_trailer_bytes, "-byte header and checksum"));
    }
    if (const auto version = read_pod<std::uint32_t>(8); version != archive_version) {
      fail(concat("format version ", version, ", this build reads version ", archive_version));
    }
    if (read_pod<std::uint32_t>(12) != archive_byte_order) {
      fail("written with another byte order");
    }
    // Compared as body lengths: header + trailer + a declared body near 2^64 would wrap around.
    const auto body_bytes = read_pod<std::uint64_t>(16);
    const std::size_t framing_bytes = archive_header_bytes + archive_trailer_bytes;
    const std::size_t present_body = bytes_.size() - framing_bytes;
    if (body_bytes != present_body) {
      const bool truncated = body_bytes > present_body;
      fail(body_bytes > std::numeric_limits<std::size_t>::max() - framing_bytes
               ? concat("truncated: the header declares a body of ", body_bytes, " bytes, the file has ",
                        bytes_.size(), " bytes in all")
               : concat(truncated ? "truncated" : "trailing bytes", ": the header declares ",
                        framing_bytes + body_bytes, " bytes, the file has ", bytes_.size()));
    }
    const std::size_t crc_offset = bytes_.size() - archive_trailer_bytes;
    const auto stored_crc = read_pod<std::uint32_t>(crc_offset);
    if (crc32(std::span(bytes_.data(), crc_offset)) != stored_crc) {
      fail("checksum mismatch: the file is corrupted");
    }
    const auto entry_count = read_pod<std::uint32_t>(24);
    std::size_t at = archive_header_bytes;
    for (std::uint32_t i = 0; i < entry_count; ++i) {
      const auto need = [&](std::size_t n, const char* what) {
        if (n > crc_offset - at) fail(concat("entry ", i, " overruns the file while reading its ", what));
      };
      need(2, "name length");
      const auto name_length = read_pod<std::uint16_t>(at);
      at += 2;
      need(name_length, "name");
      if (name_length == 0) fail(concat("entry ", i, " has an empty name"));
      std::string name(reinterpret_cast<const char*>(bytes_.data() + at), name_length);
      at += name_length;
      need(1 + 8, "type and count");
      const auto type = static_cast<DType>(read_pod<std::uint8_t>(at));
      const std::size_t element_size = dtype_size(type);
      if (element_size == 0) fail(concat("field '", name, "' has an unknown type code"));
      const auto count = read_pod<std::uint64_t>(at + 1);
      at += 9;
      if (count > (crc_offset - at) / element_size) fail(concat("field '", name, "' overruns the file"));
      if (!entries_.emplace(name, Entry{type, static_cast<std::size_t>(count), at}).second) {
        fail(concat("field '", name, "' appears twice"));
      }
      at += static_cast<std::size_t>(count) * element_size;
    }
    if (at != crc_offset) fail("bytes left over after the last entry");
  }

  const Entry& find(std::string_view name, DType type, std::size_t expected_count) const {
    const auto it = entries_.find(name);
    if (it == entries_.end()) fail_field(name, "is missing");
    const Entry& entry = it->second;
    if (entry.type != type) {
      fail_field(name, detail::concat("holds ", detail::dtype_name(entry.type), ", expected ",
                                      detail::dtype_name(type)));
    }
    if (expected_count != any_count && entry.count != expected_count) {
      fail_field(name, detail::concat("has ", entry.count, " values, expected ", expected_count));
    }
    return entry;
  }

  std::filesystem::path path_;
  std::vector<std::byte> bytes_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace hoil
