// The archive format on its own: every element type round-trips, fields are looked up by name,
// type and length, and each kind of damage gives its own message naming the file.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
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

}  // namespace

int main() {
  const int status = hoil::test::run("archive_test", [] {
    crc_reference();
    round_trip();
    writer_refuses_bad_names();
    write_is_atomic();
    version_and_byte_order();
  });
  fs::remove_all(scratch("x").parent_path());
  return status;
}
