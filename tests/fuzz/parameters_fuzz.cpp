// Fuzz target: the parameter loaders over an archive from bytes (framing repaired, see
// fuzz_support.hpp): a network with its Adam state as nn::load reads them ("network/",
// "optimizer/"), and a PPO policy file as rl::Ppo::load_policy reads it in an environment that
// names itself ("environment", checked by the same rl::require_policy_environment, "policy/",
// "head/", "normalizer/"). A load either succeeds, and the loaded parts are then used once, or throws a
// hoil::error naming the file and leaves every part as it was.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/diagonal_gaussian.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/rl/policy_environment.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace {

constexpr std::string_view name = "fuzz-input.policy";

using Net = hoil::nn::Mlp<float, hoil::nn::Tanh, 3, 4, 2>;
using Head = hoil::nn::DiagonalGaussian<float, 2>;
using Opt = hoil::nn::Adam<float, hoil::nn::LinearDecay>;
using Normalizer = hoil::rl::RunningNormalizer<float>;

template <typename P>
std::vector<float> snapshot(const P& part) {
  return {part.parameters().begin(), part.parameters().end()};
}

const hoil::Matrix<float>& batch() {
  static const hoil::Matrix<float> x = hoil::Matrix<float>::Constant(3, 4, 0.5F);
  return x;
}

// nn::load(path, network, optimizer), from a reader.
void network_and_optimizer(const hoil::ArchiveReader& reader) {
  Net net(1);
  Opt adam(Net::parameter_count, {}, {.total_steps = 100});
  const std::vector<float> before = snapshot(net);
  try {
    auto parameters = hoil::nn::read_parameters(reader, "network/", net);
    Opt staged = adam;
    staged.load_state(reader, "optimizer/");
    hoil::nn::commit_parameters(net, parameters);
    adam = std::move(staged);
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
    hoil::fuzz::require(std::ranges::equal(before, snapshot(net)), "a refused load changed the network");
    hoil::fuzz::require(adam.steps() == 0, "a refused load changed the optimizer");
    return;
  }
  // Loaded: one training step with the loaded state.
  net.zero_gradients();
  (void)net.forward(batch());
  net.backward(hoil::Matrix<float>::Ones(2, 4));
  adam.step(net.parameters(), net.gradients());
}

// rl::Ppo::load_policy, field for field, from a reader.
void policy_file(const hoil::ArchiveReader& reader) {
  Net policy(2);
  Head head(0.0);
  Normalizer normalizer(3);
  const std::vector<float> policy_before = snapshot(policy);
  const std::vector<float> head_before = snapshot(head);
  try {
    hoil::rl::require_policy_environment(reader, "fuzz environment, O_L");
    auto policy_values = hoil::nn::read_parameters(reader, "policy/", policy);
    auto head_values = hoil::nn::read_parameters(reader, "head/", head);
    Normalizer loaded(3);
    loaded.load_state(reader, "normalizer/");
    hoil::nn::commit_parameters(policy, policy_values);
    hoil::nn::commit_parameters(head, head_values);
    normalizer = loaded;
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
    hoil::fuzz::require(std::ranges::equal(policy_before, snapshot(policy)), "a refused load changed the policy");
    hoil::fuzz::require(std::ranges::equal(head_before, snapshot(head)), "a refused load changed the head");
    hoil::fuzz::require(normalizer.count() == 0, "a refused load changed the normaliser");
    return;
  }
  // Loaded: act once, as an evaluation would.
  hoil::Matrix<float> normalized;
  normalizer.normalize(batch(), normalized);
  const hoil::Matrix<float>& mean = policy.forward(normalized);
  hoil::Rng rng(3);
  hoil::Matrix<float> actions;
  head.sample(mean, rng, actions);
  (void)head.entropy();
}

void exercise(std::span<const std::byte> bytes) {
  try {
    const hoil::ArchiveReader reader(bytes, std::string(name));
    network_and_optimizer(reader);
    policy_file(reader);
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hoil::fuzz::exercise_framed(data, size, exercise);
  return 0;
}
