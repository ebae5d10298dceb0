// Writes the fuzz targets' seed corpora with hoil's own writers: hoil_fuzz_seeds FOLDER makes
// FOLDER/archive, FOLDER/parameters, FOLDER/dataset and FOLDER/checkpoint, a few small valid
// files each. Small on
// purpose: a mutation of a small file reaches every part of it, and runs faster.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "checkpoint_parts.hpp"
#include "fixtures.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/data/writer.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/diagonal_gaussian.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace {

namespace fs = std::filesystem;
using Net = hoil::nn::Mlp<float, hoil::nn::Tanh, 3, 4, 2>;

// One checkpoint of every part hoil_fuzz_checkpoint loads, fresh and after an iteration.
void checkpoints(const fs::path& folder) {
  for (int iterations = 0; iterations < 2; ++iterations) {
    auto hopper = hoil::fuzz::hopper_agent();
    auto bricks = hoil::fuzz::bricks_agent();
    for (int i = 0; i < iterations; ++i) hopper.iterate(), bricks.iterate();
    hoil::ArchiveWriter writer;
    hopper.save_state(writer, "hopper/");
    bricks.save_state(writer, "bricks/");
    hoil::fuzz::discriminator().save_state(writer, "d2/");
    hoil::process::RewardNormalizer bounds;
    if (iterations > 0) {
      std::vector<float> rewards{-1.0F, 3.0F};
      bounds.normalize(std::span<float>(rewards));
    }
    bounds.save_state(writer, "reward_bounds");
    auto channel = hoil::fuzz::channel();
    channel.add_learner_samples(std::uint64_t(10 * iterations));
    channel.save_state(writer, "channel/");
    writer.write(folder / ("parts-" + std::to_string(iterations) + ".checkpoint"));
  }
}

void archives(const fs::path& folder) {
  hoil::ArchiveWriter all;
  all.add<float>("f", std::vector<float>{1.5F, -2.0F});
  all.add<double>("d", std::vector<double>{3.25});
  all.add<std::uint8_t>("bytes", std::vector<std::uint8_t>{0, 255, 7});
  all.add_scalar<std::uint64_t>("u", std::uint64_t{1} << 60);
  all.add_scalar<std::int64_t>("i", -5);
  all.add_text("note", "seed 7");
  all.add<float>("empty", std::vector<float>{});
  all.write(folder / "all-types.hoil");
  hoil::ArchiveWriter{}.write(folder / "no-entries.hoil");
  hoil::ArchiveWriter text;
  text.add_text("note", "seed 7");
  text.write(folder / "text.hoil");
}

void parameters(const fs::path& folder) {
  Net net(1);
  hoil::nn::Adam<float, hoil::nn::LinearDecay> adam(Net::parameter_count, {}, {.total_steps = 100});
  net.zero_gradients();
  (void)net.forward(hoil::Matrix<float>::Constant(3, 2, 0.25F));
  net.backward(hoil::Matrix<float>::Ones(2, 2));
  adam.step(net.parameters(), net.gradients());
  hoil::nn::save(folder / "network-adam.hoil", net, adam);
  hoil::nn::save(folder / "network.hoil", net);

  // The layout of rl::Ppo::save_policy: the environment's identity, the policy network, its
  // Gaussian head, the normaliser.
  hoil::rl::RunningNormalizer<float> normalizer(3);
  hoil::Matrix<float> observations(3, 5);
  for (Eigen::Index j = 0; j < 5; ++j) {
    for (Eigen::Index i = 0; i < 3; ++i) observations(i, j) = static_cast<float>(i) - 0.5F * static_cast<float>(j);
  }
  normalizer.update(observations);
  hoil::ArchiveWriter policy;
  policy.add_text("environment", "fuzz environment, O_L");
  hoil::nn::write_parameters(policy, "policy/", net);
  hoil::nn::write_parameters(policy, "head/", hoil::nn::DiagonalGaussian<float, 2>(-0.5));
  normalizer.save_state(policy, "normalizer/");
  policy.write(folder / "policy.hoil");
}

void datasets(const fs::path& folder) {
  hoil::data::write_dataset(folder / "continuous.hdf5", hoil::fuzz::small_dataset(hoil::data::ActionKind::continuous));
  hoil::data::write_dataset(folder / "discrete.hdf5", hoil::fuzz::small_dataset(hoil::data::ActionKind::discrete));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hoil_fuzz_seeds FOLDER\n");
    return 2;
  }
  try {
    const fs::path root = argv[1];
    for (const char* target : {"archive", "parameters", "dataset", "checkpoint"}) fs::create_directories(root / target);
    archives(root / "archive");
    parameters(root / "parameters");
    datasets(root / "dataset");
    checkpoints(root / "checkpoint");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hoil_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
