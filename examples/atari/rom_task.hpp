// An Atari 2600 ROM through ALE (hoil/env/ale.hpp) as a hoil-atari task (tasks.hpp), for
// `hoil-atari --rom PATH`. Built only where ALE was found.
//
// The ROM plays with ALE's full action set of 18 actions (Gymnasium's full_action_space), so one
// instantiation of the whole pipeline serves every ROM. A ROM has no scripted player, so its
// expert is a RAM policy trained on it by `hoil-atari --rom PATH --algo ppo` (PPO with the game's
// reward; the file DIR/policy, given as --expert), acting deterministically; pi_1 is that expert
// acting at random with probability --pi1-epsilon, as on the built-in games.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <hoil/core/error.hpp>
#include <hoil/core/random.hpp>
#include <hoil/env/ale.hpp>
#include <hoil/env/arcade.hpp>

#include "atari_ppo.hpp"

namespace hoil::examples {

class RomTask {
public:
  using Env = arcade::Environment<hoil::ale::FullActionConsole>;
  static constexpr std::size_t action_count = hoil::ale::full_action_count;
  using Policy = RamPpo<RomTask>;

  class Expert {
  public:
    Expert(std::shared_ptr<Policy> policy, std::uint64_t seed, double epsilon)
        : policy_(std::move(policy)), rng_(seed), epsilon_(epsilon) {}

    int act(const arcade::RamBytes& ram) {
      if (rng_.uniform() < epsilon_) return int(rng_.below(action_count));
      return policy_->act(ram, true, rng_);
    }

  private:
    std::shared_ptr<Policy> policy_;  // shared by every player of one task, used by one at a time
    Rng rng_;
    double epsilon_;
  };

  // Loads the ROM (refused with a file_error naming it unless ALE accepts it) and, when given,
  // the expert's policy file (refused unless it is a RAM policy of 18 actions, and, when the file
  // names its ROM by MD5 as policy files do since they name their environment, of this ROM).
  RomTask(std::filesystem::path rom, const std::filesystem::path& expert_policy)
      : rom_(std::move(rom)), console_(rom_), expert_file_(expert_policy) {
    if (expert_policy.empty()) return;
    policy_ = load_ram_policy(*this, expert_policy);
    std::ifstream in(expert_policy, std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    expert_md5_ = ::ale::stella::MD5(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  }

  [[nodiscard]] std::string name() const { return rom_.stem().string(); }
  [[nodiscard]] Env environment(arcade::AtariSettings settings = {}) const { return Env(console_, settings); }
  [[nodiscard]] Env whole_games() const { return environment({.terminal_on_life_loss = false}); }
  [[nodiscard]] bool has_expert() const { return policy_ != nullptr; }
  [[nodiscard]] Expert expert(std::uint64_t seed) const { return expert(seed, expert_epsilon()); }
  [[nodiscard]] Expert expert(std::uint64_t seed, double epsilon) const {
    if (!policy_) {
      throw invalid_argument(hoil::detail::concat("ROM '", rom_.string(), "' has no expert: give --expert, the policy "
                                                  "file of a --algo ppo run on this ROM"));
    }
    return Expert(policy_, seed, epsilon);
  }
  [[nodiscard]] double expert_epsilon() const { return 0.0; }
  [[nodiscard]] nlohmann::json describe() const {
    nlohmann::json out = {{"game", name()},
                          {"rom", std::filesystem::absolute(rom_).string()},
                          {"rom_md5", console_.rom_md5()},
                          {"action_set", "full (18 actions)"}};
    if (policy_) {  // the MD5 too, so that a resume with a retrained expert is refused
      out["expert_policy"] = std::filesystem::absolute(expert_file_).string();
      out["expert_policy_md5"] = expert_md5_;
    }
    return out;
  }

private:
  std::filesystem::path rom_;
  hoil::ale::FullActionConsole console_;  // loaded once; every environment's console is a copy of it
  std::filesystem::path expert_file_;
  std::string expert_md5_;
  std::shared_ptr<Policy> policy_;
};

}  // namespace hoil::examples
