// Saving and loading networks with optimizer state: exact round trips that continue training
// identically, and refusal of truncated, bit-flipped, foreign and other-shape files with an
// error naming the file and the field, leaving the network and optimizer untouched.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "check.hpp"
#include "gradient_check.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/nn/sgd.hpp"

namespace {

using namespace hoil;
using namespace hoil::nn;
namespace fs = std::filesystem;

using Net = Mlp<float, Tanh, 3, 4, 2>;
using Opt = Adam<float, LinearDecay>;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hoil_serialize_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void train_a_little(Net& net, Opt& opt, std::uint64_t seed) {
  Rng rng(seed);
  const Matrix<float> x = test::random_matrix(3, 8, rng).cast<float>();
  const Matrix<float> dy = test::random_matrix(2, 8, rng).cast<float>();
  net.zero_gradients();
  net.forward(x);
  net.backward(dy);
  opt.step(net.parameters(), net.gradients());
}

std::vector<std::byte> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

void write_bytes(const fs::path& p, std::span<const std::byte> bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void round_trip_continues_identically() {
  const LinearDecay decay{.total_steps = 10};
  Net a(1);
  Opt adam_a(Net::parameter_count, {.learning_rate = 1e-2}, decay);
  for (int i = 0; i < 3; ++i) train_a_little(a, adam_a, 100 + i);
  const fs::path file = scratch("roundtrip.hoil");
  save(file, a, adam_a);
  HOIL_CHECK(!fs::exists(file.string() + ".tmp"));

  Net b(2);
  Opt adam_b(Net::parameter_count, {.learning_rate = 1e-2}, decay);
  load(file, b, adam_b);
  HOIL_CHECK(std::ranges::equal(a.parameters(), b.parameters()));
  HOIL_CHECK(adam_b.steps() == 3);
  train_a_little(a, adam_a, 200);
  train_a_little(b, adam_b, 200);
  HOIL_CHECK_MSG(std::ranges::equal(a.parameters(), b.parameters()),
                 "training after a reload differs from uninterrupted training");

  // Parameters only.
  const fs::path only = scratch("parameters.hoil");
  save(only, a);
  Net c(3);
  load(only, c);
  HOIL_CHECK(std::ranges::equal(a.parameters(), c.parameters()));
}

// Loading `file` must throw file_error containing `fragment` and change nothing.
void expect_refused(const fs::path& file, const std::string& fragment) {
  Net net(7);
  Opt adam(Net::parameter_count);
  const std::vector<float> before(net.parameters().begin(), net.parameters().end());
  HOIL_CHECK_THROWS(file_error, load(file, net, adam), fragment);
  HOIL_CHECK_THROWS(file_error, load(file, net, adam), file.string());
  HOIL_CHECK_MSG(std::ranges::equal(before, net.parameters()), "a refused load changed the network (" + fragment + ")");
  HOIL_CHECK(adam.steps() == 0);
}

void damaged_files_are_refused() {
  Net net(1);
  Opt adam(Net::parameter_count);
  train_a_little(net, adam, 5);
  const fs::path good = scratch("good.hoil");
  save(good, net, adam);
  const std::vector<std::byte> bytes = read_bytes(good);
  const fs::path bad = scratch("bad.hoil");

  // Every truncation.
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    write_bytes(bad, std::span(bytes).first(length));
    Net probe(7);
    Opt probe_adam(Net::parameter_count);
    const std::vector<float> before(probe.parameters().begin(), probe.parameters().end());
    bool refused = false;
    try {
      load(bad, probe, probe_adam);
    } catch (const file_error&) {
      refused = true;
    }
    HOIL_CHECK_MSG(refused, "a file truncated to " + std::to_string(length) + " bytes was accepted");
    HOIL_CHECK(std::ranges::equal(before, probe.parameters()));
  }
  write_bytes(bad, std::span(bytes).first(bytes.size() - 10));
  expect_refused(bad, "truncated");

  // A flip of one bit anywhere.
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::byte> flipped = bytes;
    flipped[i] ^= std::byte{static_cast<unsigned char>(1U << (i % 8))};
    write_bytes(bad, flipped);
    Net probe(7);
    Opt probe_adam(Net::parameter_count);
    try {
      load(bad, probe, probe_adam);
      ++accepted;
    } catch (const file_error&) {
    }
  }
  HOIL_CHECK_MSG(accepted == 0, std::to_string(accepted) + " single-bit flips were accepted");
  std::vector<std::byte> flipped = bytes;
  flipped[bytes.size() / 2] ^= std::byte{0x10};
  write_bytes(bad, flipped);
  expect_refused(bad, "checksum mismatch");

  // Extra bytes after a valid file.
  std::vector<std::byte> longer = bytes;
  longer.push_back(std::byte{0});
  write_bytes(bad, longer);
  expect_refused(bad, "trailing bytes");
}

void foreign_and_mismatched_files_are_refused() {
  const fs::path text = scratch("foreign.txt");
  std::ofstream(text) << "step,return\n1,2\n";
  expect_refused(text, "not a hoil archive");
  expect_refused(scratch("does_not_exist.hoil"), "cannot open");

  // Saved from another shape.
  Mlp<float, Tanh, 3, 5, 2> wider(1);
  const fs::path other = scratch("other_shape.hoil");
  save(other, wider, Opt(decltype(wider)::parameter_count));
  expect_refused(other, "another architecture");
  expect_refused(other, "network/signature");

  // Saved with another optimizer, or without one.
  Net net(1);
  const fs::path sgd_file = scratch("sgd.hoil");
  save(sgd_file, net, Sgd<float>(Net::parameter_count));
  expect_refused(sgd_file, "field 'optimizer/kind' is 'Sgd/float32', expected 'Adam/float32'");
  const fs::path no_optimizer = scratch("no_optimizer.hoil");
  save(no_optimizer, net);
  expect_refused(no_optimizer, "field 'optimizer/kind' is missing");
  // A float64 network's file into a float32 network.
  Mlp<double, Tanh, 3, 4, 2> doubles(1);
  const fs::path double_file = scratch("double.hoil");
  save(double_file, doubles, Adam<double>(Net::parameter_count));
  expect_refused(double_file, "holds float64, expected float32");
}

}  // namespace

int main() {
  const int status = hoil::test::run("serialize_test", [] {
    round_trip_continues_identically();
    damaged_files_are_refused();
    foreign_and_mismatched_files_are_refused();
  });
  std::filesystem::remove_all(scratch("x").parent_path());
  return status;
}
