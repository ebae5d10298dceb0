// Fuzz target: the checkpoint loaders over an archive from bytes (framing repaired, see
// fuzz_support.hpp): rl::Ppo::load_state with its environments (MuJoCo's mjData runs, an arcade
// console's RAM and frame stack), a classifier, the reward bounds and the coexistence channel's
// counts (checkpoint_parts.hpp). A load either succeeds, and the part then trains or steps once,
// or throws a hoil::error naming the file and leaves the part as it was. A state that loads but
// then turns non-finite while training must stop with a numeric_error, never crash.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "checkpoint_parts.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::string_view name = "fuzz-input.checkpoint";

template <typename Agent>
struct AgentSnapshot {
  std::vector<float> policy, value;
  std::uint64_t env_steps;
  double count;
  explicit AgentSnapshot(Agent& a)
      : policy(a.policy().parameters().begin(), a.policy().parameters().end()),
        value(a.value().parameters().begin(), a.value().parameters().end()),
        env_steps(a.env_steps()),
        count(a.normalizer().count()) {}
  bool operator==(const AgentSnapshot&) const = default;
};

template <typename Agent>
void agent(const hoil::ArchiveReader& reader, Agent&& fresh, const char* prefix) {
  Agent a = std::move(fresh);
  const AgentSnapshot<Agent> before(a);
  try {
    a.load_state(reader, prefix);
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
    hoil::fuzz::require(AgentSnapshot<Agent>(a) == before, "a refused load changed the agent");
    return;
  }
  try {
    a.iterate();
  } catch (const hoil::error&) {
    // A loaded state may be refused by what uses it, with a message: finite but huge values
    // that overflow (numeric_error), an environment loaded after its episode's end.
  }
}

void discriminator(const hoil::ArchiveReader& reader) {
  auto d = hoil::fuzz::discriminator();
  const std::vector<float> before(d.network().parameters().begin(), d.network().parameters().end());
  try {
    d.load_state(reader, "d2/");
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
    hoil::fuzz::require(std::ranges::equal(before, d.network().parameters()), "a refused load changed the classifier");
    return;
  }
  std::vector<float> p;
  d.probabilities(hoil::Matrix<float>::Ones(3, 2), p);
}

void small_parts(const hoil::ArchiveReader& reader) {
  hoil::process::RewardNormalizer bounds;
  try {
    bounds.load_state(reader, "reward_bounds");
    std::vector<float> rewards{0.5F, 2.0F};
    bounds.normalize(std::span<float>(rewards));
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
  auto channel = hoil::fuzz::channel();
  try {
    channel.load_state(reader, "channel/");
    hoil::fuzz::require(channel.queries() <= channel.budget().allowed(channel.learner_samples()),
                        "a loaded channel is past its budget");
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
    hoil::fuzz::require(channel.queries() == 0 && channel.learner_samples() == 0, "a refused load changed the channel");
  }
}

void exercise(std::span<const std::byte> bytes) {
  try {
    const hoil::ArchiveReader reader(bytes, std::string(name));
    agent(reader, hoil::fuzz::hopper_agent(), "hopper/");
    agent(reader, hoil::fuzz::bricks_agent(), "bricks/");
    discriminator(reader);
    small_parts(reader);
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hoil::fuzz::exercise_framed(data, size, exercise);
  return 0;
}
