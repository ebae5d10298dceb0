// What the loaders of parameters and training state refuse inside a file whose checksum is
// valid (crafted, or saved from a run that diverged): NaN or infinite parameters, Adam moments
// that are not finite or a negative second moment, an SGD velocity that is not finite, normaliser statistics that are not finite,
// a negative count, a negative sum of squares, or one without a count. Each refusal names the
// file and the field, and leaves what was being loaded as it was.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "check.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/nn/sgd.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace {

using namespace hoil;
namespace fs = std::filesystem;

using Net = nn::Mlp<float, nn::Tanh, 3, 4, 2>;
using Opt = nn::Adam<float>;

constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hoil_state_load_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// A file in the layout nn::save(path, network, adam) writes, with the given arrays.
fs::path network_file(const std::string& name, std::vector<float> parameters, std::vector<float> m,
                      std::vector<float> v) {
  ArchiveWriter writer;
  writer.add_text("network/signature", Net::signature());
  writer.add<float>("network/parameters", parameters);
  writer.add_text("optimizer/kind", "Adam/float32");
  writer.add_scalar<std::uint64_t>("optimizer/steps", 3);
  writer.add<float>("optimizer/m", m);
  writer.add<float>("optimizer/v", v);
  const fs::path file = scratch(name);
  writer.write(file);
  return file;
}

void expect_refused(const fs::path& file, const std::string& fragment) {
  Net net(7);
  Opt adam(Net::parameter_count);
  const std::vector<float> before(net.parameters().begin(), net.parameters().end());
  HOIL_CHECK_THROWS(file_error, nn::load(file, net, adam), fragment);
  HOIL_CHECK_THROWS(file_error, nn::load(file, net, adam), file.string());
  HOIL_CHECK_MSG(std::ranges::equal(before, net.parameters()), "a refused load changed the network (" + fragment + ")");
  HOIL_CHECK(adam.steps() == 0);
}

void network_and_adam() {
  const std::vector<float> good(Net::parameter_count, 0.25F);
  {
    Net net(7);
    Opt adam(Net::parameter_count);
    nn::load(network_file("good.hoil", good, good, good), net, adam);
    HOIL_CHECK(adam.steps() == 3 && net.parameters()[0] == 0.25F);
  }
  std::vector<float> bad = good;
  bad[5] = nan_f;
  expect_refused(network_file("nan-parameter.hoil", bad, good, good),
                 "field 'network/parameters' [5] is nan; every value must be finite");
  bad[5] = std::numeric_limits<float>::infinity();
  expect_refused(network_file("inf-m.hoil", good, bad, good), "field 'optimizer/m' [5] is inf");
  expect_refused(network_file("inf-v.hoil", good, good, bad), "field 'optimizer/v' [5] is inf");
  // A negative second moment made the next step's sqrt(v) NaN.
  bad[5] = -1.0F;
  expect_refused(network_file("negative-v.hoil", good, good, bad), "field 'optimizer/v' [5] is -1; expected >= 0");
}

// Regression: SGD's velocity was read without the finiteness check, and a NaN in it made the
// next step's parameters NaN.
void sgd() {
  const auto sgd_file = [](const std::string& name, std::vector<double> velocity) {
    ArchiveWriter writer;  // the layout Sgd<double>::save_state writes
    writer.add_text("optimizer/kind", "Sgd/float64");
    writer.add_scalar<std::uint64_t>("optimizer/steps", 3);
    writer.add<double>("optimizer/velocity", velocity);
    const fs::path file = scratch(name);
    writer.write(file);
    return file;
  };
  {
    nn::Sgd<double> loaded(2, {.learning_rate = 0.5, .momentum = 0.9});
    loaded.load_state(ArchiveReader(sgd_file("sgd-good.hoil", {1, -1})), "optimizer/");
    std::vector<double> p{0, 0};
    loaded.step(p, std::vector<double>{0, 0});  // u = 0.9 (1, -1)
    HOIL_CHECK_CLOSE(p[0], -0.45, 1e-15, 0);
  }
  for (const double bad : {std::nan(""), inf}) {
    nn::Sgd<double> target(2, {.learning_rate = 0.5, .momentum = 0.9});
    const fs::path file = sgd_file("sgd-bad.hoil", {0, bad});
    HOIL_CHECK_THROWS(file_error, target.load_state(ArchiveReader(file), "optimizer/"), "field 'optimizer/velocity' [1] is");
    std::vector<double> p{0, 0};
    target.step(p, std::vector<double>{1, 1});
    HOIL_CHECK_MSG(p[0] == -0.5 && p[1] == -0.5, "a refused SGD load changed the optimiser's velocity");
  }
}

fs::path normalizer_file(const std::string& name, double count, std::vector<double> mean, std::vector<double> m2) {
  ArchiveWriter writer;
  writer.add_scalar<double>("normalizer/count", count);
  writer.add<double>("normalizer/mean", mean);
  writer.add<double>("normalizer/m2", m2);
  const fs::path file = scratch(name);
  writer.write(file);
  return file;
}

void normalizer_refuses(const fs::path& file, const std::string& fragment) {
  rl::RunningNormalizer<float> normalizer(2);
  HOIL_CHECK_THROWS(file_error, normalizer.load_state(ArchiveReader(file), "normalizer/"), fragment);
  HOIL_CHECK_THROWS(file_error, normalizer.load_state(ArchiveReader(file), "normalizer/"), file.string());
  HOIL_CHECK(normalizer.count() == 0 && normalizer.mean(0) == 0 && normalizer.variance(1) == 1);
}

void normalizer() {
  {
    rl::RunningNormalizer<float> loaded(2);
    loaded.load_state(ArchiveReader(normalizer_file("good.hoil", 4, {1, 2}, {8, 0})), "normalizer/");
    HOIL_CHECK(loaded.count() == 4 && loaded.mean(1) == 2 && loaded.variance(0) == 2);
    rl::RunningNormalizer<float> empty(2);
    empty.load_state(ArchiveReader(normalizer_file("empty.hoil", 0, {0, 0}, {0, 0})), "normalizer/");
    HOIL_CHECK(empty.count() == 0);
  }
  // Regression: a negative count was reported as field 'normalizer/m2'.
  normalizer_refuses(normalizer_file("negative-count.hoil", -1, {0, 0}, {0, 0}), "field 'normalizer/count' is -1; expected >= 0");
  // Regression: a NaN or infinite mean was accepted, and every normalised input became NaN.
  normalizer_refuses(normalizer_file("nan-mean.hoil", 4, {0, std::nan("")}, {1, 1}), "field 'normalizer/mean' [1] is nan");
  normalizer_refuses(normalizer_file("inf-count.hoil", inf, {0, 0}, {1, 1}), "field 'normalizer/count' [0] is inf");
  normalizer_refuses(normalizer_file("inf-m2.hoil", 4, {0, 0}, {inf, 1}), "field 'normalizer/m2' [0] is inf");
  normalizer_refuses(normalizer_file("negative-m2.hoil", 4, {0, 0}, {1, -0.5}), "field 'normalizer/m2' [1] is -0.5");
  // Regression: a sum of squares without a count was accepted, and merged into the next update.
  normalizer_refuses(normalizer_file("m2-without-count.hoil", 0, {0, 0}, {3, 0}),
                     "field 'normalizer/m2' [0] is 3 with count 0; expected >= 0, and 0 when the count is 0");
}

}  // namespace

int main() {
  const int status = hoil::test::run("state_load_test", [] {
    network_and_adam();
    sgd();
    normalizer();
  });
  fs::remove_all(scratch("x").parent_path());
  return status;
}
