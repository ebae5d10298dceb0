// The archive format on its own: every element type round-trips, fields are looked up by name,
// type and length, and each kind of damage gives its own message naming the file.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

#include "check.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/crc32.hpp"

namespace {

using namespace hoil;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hoil_archive_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void crc_reference() {
  // The standard check value of CRC-32/IEEE: crc32("123456789") = 0xCBF43926.
  const std::string digits = "123456789";
  HOIL_CHECK(crc32(std::as_bytes(std::span(digits.data(), digits.size()))) == 0xCBF43926U);
}

void round_trip() {
  ArchiveWriter writer;
  writer.add<float>("f", std::vector<float>{1.5f, -2.0f});
  writer.add<double>("d", std::vector<double>{3.25});
  writer.add<std::uint8_t>("bytes", std::vector<std::uint8_t>{0, 255, 7});
  writer.add_scalar<std::uint64_t>("u", 1ULL << 60);
  writer.add_scalar<std::int64_t>("i", -5);
  writer.add_text("note", "seed 7");
  writer.add<float>("empty", std::vector<float>{});
  const fs::path file = scratch("all.hoil");
  writer.write(file);

  const ArchiveReader reader(file);
  HOIL_CHECK(reader.values<float>("f") == (std::vector<float>{1.5f, -2.0f}));
  HOIL_CHECK(reader.scalar<double>("d") == 3.25);
  HOIL_CHECK(reader.values<std::uint8_t>("bytes", 3)[1] == 255);
  HOIL_CHECK(reader.scalar<std::uint64_t>("u") == (1ULL << 60));
  HOIL_CHECK(reader.scalar<std::int64_t>("i") == -5);
  HOIL_CHECK(reader.text("note") == "seed 7");
  HOIL_CHECK(reader.values<float>("empty").empty());
  HOIL_CHECK(reader.contains("f") && !reader.contains("g"));
  HOIL_CHECK(reader.names() == (std::vector<std::string>{"bytes", "d", "empty", "f", "i", "note", "u"}));
  const auto f_bytes = reader.field_bytes("f"), note_bytes = reader.field_bytes("note");
  const float f1 = -2.0f;
  HOIL_CHECK(f_bytes.size() == 8 && std::memcmp(f_bytes.data() + 4, &f1, 4) == 0);
  HOIL_CHECK(note_bytes.size() == 6 && std::memcmp(note_bytes.data(), "seed 7", 6) == 0);
  HOIL_CHECK(reader.field_bytes("empty").empty());
  HOIL_CHECK_THROWS(file_error, (void)reader.field_bytes("g"), "field 'g' is missing");

  HOIL_CHECK_THROWS(file_error, (void)reader.values<float>("g"), "field 'g' is missing");
  HOIL_CHECK_THROWS(file_error, (void)reader.values<double>("f"), "field 'f' holds float32, expected float64");
  HOIL_CHECK_THROWS(file_error, (void)reader.values<float>("f", 3), "field 'f' has 2 values, expected 3");
  HOIL_CHECK_THROWS(file_error, reader.expect_text("note", "seed 8"), "is 'seed 7', expected 'seed 8'");
  HOIL_CHECK_THROWS(file_error, (void)reader.values<float>("g"), file.string());
}

void writer_refuses_bad_names() {
  ArchiveWriter writer;
  writer.add_text("a", "x");
  HOIL_CHECK_THROWS(invalid_argument, writer.add_text("a", "y"), "added twice");
  HOIL_CHECK_THROWS(invalid_argument, writer.add_text("", "y"), "1 to 65535 characters");
}

void write_is_atomic() {
  const fs::path file = scratch("atomic.hoil");
  ArchiveWriter first;
  first.add_text("version", "one");
  first.write(file);
  // A write into a folder that does not exist fails and leaves nothing behind.
  ArchiveWriter second;
  second.add_text("version", "two");
  HOIL_CHECK_THROWS(file_error, second.write(scratch("missing_dir") / "x.hoil"), "cannot write");
  // Overwriting replaces the file whole.
  second.write(file);
  HOIL_CHECK(ArchiveReader(file).text("version") == "two");
  HOIL_CHECK(!fs::exists(file.string() + ".tmp"));
}

void version_and_byte_order() {
  ArchiveWriter writer;
  writer.add_text("x", "y");
  const fs::path file = scratch("version.hoil");
  writer.write(file);
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(8);
  const std::uint32_t future = 99;
  f.write(reinterpret_cast<const char*>(&future), 4);
  f.close();
  HOIL_CHECK_THROWS(file_error, ArchiveReader{file}, "format version 99, this build reads version 1");
}

std::vector<std::byte> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bytes = std::as_bytes(std::span(chars));
  return {bytes.begin(), bytes.end()};
}

// An archive of `body` (entries as the writer lays them out), with a correct header and CRC.
std::vector<std::byte> framed(const std::vector<std::byte>& body, std::uint32_t entries) {
  std::vector<std::byte> bytes;
  const auto append = [&](const auto& value) {
    const auto* p = reinterpret_cast<const std::byte*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof value);
  };
  for (const char c : detail::archive_magic) bytes.push_back(static_cast<std::byte>(c));
  append(detail::archive_version);
  append(detail::archive_byte_order);
  append(static_cast<std::uint64_t>(body.size()));
  append(entries);
  bytes.insert(bytes.end(), body.begin(), body.end());
  append(crc32(bytes));
  return bytes;
}

// The same archive from memory and from its file: the same fields, the same refusals, and the
// name given in place of the path.
void from_bytes() {
  ArchiveWriter writer;
  writer.add<float>("f", std::vector<float>{1.5f, -2.0f});
  writer.add_text("note", "seed 7");
  const fs::path file = scratch("bytes.hoil");
  writer.write(file);
  const std::vector<std::byte> bytes = file_bytes(file);
  const ArchiveReader reader(bytes, "in-memory.hoil");
  HOIL_CHECK(reader.path() == "in-memory.hoil");
  HOIL_CHECK(reader.values<float>("f") == (std::vector<float>{1.5f, -2.0f}));
  HOIL_CHECK(reader.text("note") == "seed 7");
  HOIL_CHECK_THROWS(file_error, (void)reader.values<float>("g"), "'in-memory.hoil': field 'g' is missing");
  std::vector<std::byte> flipped = bytes;
  flipped[40] ^= std::byte{1};
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{flipped, "in-memory.hoil"}), "cannot load 'in-memory.hoil': checksum");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{std::span(bytes).first(10), "cut.hoil"}), "'cut.hoil': truncated");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{std::span<const std::byte>{}, "none.hoil"}), "the file is empty");
}

// Regression: a directory was opened as a file, its size read as -1, and loading it threw
// std::bad_alloc instead of a file_error.
void directory_is_refused() {
  const fs::path folder = scratch("a-folder.hoil");
  fs::create_directories(folder);
  HOIL_CHECK_THROWS(file_error, ArchiveReader{folder}, "a-folder.hoil': not a regular file");
  HOIL_CHECK_THROWS(file_error, ArchiveReader{scratch("absent.hoil")}, "cannot open the file (No such file");
}

// Regression: header + trailer + a declared body length near 2^64 wrapped around, and the
// message called a truncated file one with trailing bytes "of 16 bytes".
void body_length_near_two_to_the_64() {
  ArchiveWriter writer;
  writer.add_text("x", "y");
  const fs::path file = scratch("length.hoil");
  writer.write(file);
  std::vector<std::byte> bytes = file_bytes(file);
  const std::uint64_t huge = ~std::uint64_t{0} - 15;  // 32 + huge wraps to 16
  std::memcpy(bytes.data() + 16, &huge, sizeof huge);
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{bytes, "length.hoil"}),
                    "truncated: the header declares a body of 18446744073709551600 bytes");
  const std::uint64_t longer = bytes.size();  // declares more than the file has: truncated
  std::memcpy(bytes.data() + 16, &longer, sizeof longer);
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{bytes, "length.hoil"}), "truncated: the header declares");
  const std::uint64_t shorter = 1;
  std::memcpy(bytes.data() + 16, &shorter, sizeof shorter);
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{bytes, "length.hoil"}), "trailing bytes: the header declares 33 bytes");
}

// Entries the writer cannot make are refused even under a valid checksum.
void malformed_entries() {
  const auto entry = [](std::uint16_t name_length, std::string_view name, std::uint8_t type, std::uint64_t count) {
    std::vector<std::byte> body;
    const auto append = [&](const auto& value) {
      const auto* p = reinterpret_cast<const std::byte*>(&value);
      body.insert(body.end(), p, p + sizeof value);
    };
    append(name_length);
    for (const char c : name) body.push_back(static_cast<std::byte>(c));
    append(type);
    append(count);
    return body;
  };
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(entry(0, "", 1, 0), 1), "a.hoil"}), "entry 0 has an empty name");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(entry(1, "x", 9, 0), 1), "a.hoil"}), "field 'x' has an unknown type code");
  // A count of 2^60 float64 values in a file of a few bytes is refused before anything is sized from it.
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(entry(1, "x", 2, std::uint64_t{1} << 60), 1), "a.hoil"}),
                    "field 'x' overruns the file");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(entry(200, "x", 2, 0), 1), "a.hoil"}),
                    "entry 0 overruns the file while reading its name");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(entry(1, "x", 2, 0), 2), "a.hoil"}),
                    "entry 1 overruns the file while reading its name length");
  std::vector<std::byte> twice = entry(1, "x", 6, 0);
  const std::vector<std::byte> again = entry(1, "x", 6, 0);
  twice.insert(twice.end(), again.begin(), again.end());
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(twice, 2), "a.hoil"}), "field 'x' appears twice");
  HOIL_CHECK_THROWS(file_error, (ArchiveReader{framed(twice, 1), "a.hoil"}), "bytes left over after the last entry");
}

void finite_values() {
  ArchiveWriter writer;
  writer.add<double>("ok", std::vector<double>{1.0, -2.0});
  writer.add<float>("nan", std::vector<float>{0.0f, std::numeric_limits<float>::quiet_NaN()});
  writer.add<double>("inf", std::vector<double>{-std::numeric_limits<double>::infinity()});
  const fs::path file = scratch("finite.hoil");
  writer.write(file);
  const ArchiveReader reader(file);
  HOIL_CHECK(reader.finite_values<double>("ok", 2) == (std::vector<double>{1.0, -2.0}));
  HOIL_CHECK_THROWS(file_error, (void)reader.finite_values<float>("nan"), "field 'nan' [1] is nan; every value must be finite");
  HOIL_CHECK_THROWS(file_error, (void)reader.finite_values<double>("inf"), "field 'inf' [0] is -inf");
  HOIL_CHECK_THROWS(file_error, (void)reader.finite_values<double>("ok", 3), "has 2 values, expected 3");
}

}  // namespace

int main() {
  const int status = hoil::test::run("archive_test", [] {
    crc_reference();
    round_trip();
    writer_refuses_bad_names();
    write_is_atomic();
    version_and_byte_order();
    from_bytes();
    directory_is_refused();
    body_length_near_two_to_the_64();
    malformed_entries();
    finite_values();
  });
  fs::remove_all(scratch("x").parent_path());
  return status;
}
