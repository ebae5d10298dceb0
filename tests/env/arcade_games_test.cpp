// The built-in games: the screen is a function of the RAM alone and a frame a function of the
// RAM and the action; the same seed gives the same game and other seeds other games; every
// scripted expert beats a random player by a wide margin; the environment's views are the
// game's RAM and its preprocessed screen. Dodge keeps its falling objects' slots lowest first.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "check.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/env/arcade.hpp"

namespace {

using namespace hoil;
using namespace hoil::arcade;

template <typename Game>
void pure_functions_of_ram() {
  BuiltinConsole<Game> console;
  console.reset(5);
  Rng rng(1);
  int distinct_screens = 0;
  Screen previous{};
  for (int frame = 0; frame < 3000 && !console.game_over(); ++frame) {
    const int action = int(rng.below(Game::action_count));
    if (frame % 13 == 0) {
      // Same RAM, same screen, whatever the screen held before.
      const RamBytes ram = console.ram();
      Screen drawn, again;
      drawn.fill(0);
      again.fill(123);
      console.screen(drawn);
      Game::render(ram, again);
      HOIL_CHECK_MSG(drawn == again, std::string(Game::name) + ": render differs for the same RAM at frame " + std::to_string(frame));
      distinct_screens += drawn != previous;
      previous = drawn;
      // Same RAM and action, same next RAM and reward.
      RamBytes copy = ram;
      const int reward = console.act(action);
      const int copy_reward = Game::frame(copy, action);
      HOIL_CHECK_MSG(copy == console.ram() && reward == copy_reward,
                     std::string(Game::name) + ": the frame is not a function of RAM and action at " + std::to_string(frame));
    } else {
      console.act(action);
    }
  }
  HOIL_CHECK_MSG(distinct_screens > 3, std::string(Game::name) + ": the screen hardly changes");
}

// Returns (score, RAM after every step) of one game in the environment with a seeded random player.
template <typename Game>
std::pair<double, std::vector<RamBytes>> play_random(std::uint64_t seed) {
  Environment<BuiltinConsole<Game>> env(BuiltinConsole<Game>{}, {.terminal_on_life_loss = false});
  env.reset(seed);
  Rng rng(seed + 1);
  double score = 0;
  std::vector<RamBytes> trace;
  for (;;) {
    const StepResult result = env.step(int(rng.below(Game::action_count)));
    score += result.reward;
    trace.push_back(env.state().ram);
    if (result.terminated || result.truncated) break;
  }
  HOIL_CHECK(score == env.console().score());
  return {score, trace};
}

template <typename Game>
void determinism() {
  const auto [score, trace] = play_random<Game>(3);
  const auto [again_score, again_trace] = play_random<Game>(3);
  HOIL_CHECK_MSG(trace == again_trace && score == again_score, std::string(Game::name) + ": same seed, other game");
  const auto [other_score, other_trace] = play_random<Game>(4);
  HOIL_CHECK_MSG(other_trace != trace, std::string(Game::name) + ": seeds 3 and 4 gave the same game");
}

template <typename Game>
void expert_beats_random() {
  Environment<BuiltinConsole<Game>> env(BuiltinConsole<Game>{}, {.terminal_on_life_loss = false});
  typename Game::Expert expert(9);
  double expert_total = 0, random_total = 0;
  constexpr int games = 3;
  for (int g = 0; g < games; ++g) {
    env.reset(100 + std::uint64_t(g));
    for (;;) {
      const StepResult result = env.step(expert.act(env.state().ram));
      expert_total += result.reward;
      if (result.terminated || result.truncated) break;
    }
    random_total += play_random<Game>(200 + std::uint64_t(g)).first;
  }
  std::printf("%s: expert %.1f, random %.1f (mean of %d games)\n", std::string(Game::name).c_str(),
              expert_total / games, random_total / games, games);
  HOIL_CHECK_MSG(expert_total > 5 * random_total + 20 * games,
                 std::string(Game::name) + ": the expert does not clearly beat a random player");
}

template <typename Game>
void views() {
  Environment<BuiltinConsole<Game>> env;
  static_assert(check_heterogeneous_environment<decltype(env)>());
  env.reset(2);
  (void)env.step(0);
  HOIL_CHECK(env.learner_view(env.state()) == env.console().ram());
  // The newest channel is the 84 x 84 frame of the console's current screen (the maximum with
  // the frame before it, which shows the same objects give or take a few pixels).
  Screen screen;
  env.console().screen(screen);
  Frame alone;
  max_and_resize(screen, screen, alone);
  int same = 0;
  for (std::size_t p = 0; p < alone.size(); ++p) same += env.expert_view(env.state())[p * stack_depth + 3] == alone[p];
  HOIL_CHECK_MSG(same > int(alone.size()) * 9 / 10, std::string(Game::name) + ": the pixel view is not the screen");
  HOIL_CHECK_THROWS(invalid_argument, (void)env.step(int(Game::action_count)), "outside [0, ");
}

template <typename Game>
void check_game() {
  pure_functions_of_ram<Game>();
  determinism<Game>();
  expert_beats_random<Game>();
  views<Game>();
}

// What is out of order in dodge's slots ("" when nothing): the occupied slots come first, by
// height (largest y first), equal heights by x, and the empty ones after them with all four bytes
// zero. Each object's bytes must also be what the game can hold (x between the walls, y between
// the sky and the ground, a rock or a gem, speed 1 to 3), so that bytes read back into the wrong
// place by the ordering show.
std::string dodge_slot_fault(const RamBytes& ram, std::size_t& in_the_air) {
  in_the_air = 0;
  int previous_y = 256, previous_x = -1;
  for (std::size_t slot = 0; slot < Dodge::slots; ++slot) {
    const std::uint8_t* object = ram.data() + Dodge::objects + 4 * slot;
    const std::string where = "slot " + std::to_string(slot);
    if (object[2] == Dodge::empty) {
      if (object[0] != 0 || object[1] != 0 || object[3] != 0) return where + ": an empty slot is not cleared";
      continue;
    }
    if (in_the_air != slot) return where + ": an object after an empty slot";
    if (object[0] < Dodge::left_wall || object[0] > Dodge::right_wall - Dodge::object_size || object[1] < Dodge::sky ||
        object[1] >= Dodge::ground || (object[2] != Dodge::rock && object[2] != Dodge::gem) || object[3] < 1 || object[3] > 3) {
      return where + ": bytes no object can have (" + std::to_string(object[0]) + ", " + std::to_string(object[1]) + ", " +
             std::to_string(object[2]) + ", " + std::to_string(object[3]) + ")";
    }
    if (object[1] > previous_y) return where + ": an object lower than the one before it";
    if (object[1] == previous_y && object[0] < previous_x) return where + ": at the height of the one before it, but left of it";
    previous_y = object[1];
    previous_x = object[0];
    ++in_the_air;
  }
  return "";
}

// After every frame of a random game, dodge's slots are in order.
void dodge_slots_ordered() {
  BuiltinConsole<Dodge> console;
  console.reset(7);
  Rng rng(2);
  std::size_t most_in_the_air = 0;
  for (int frame = 0; frame < 3000 && !console.game_over(); ++frame) {
    console.act(int(rng.below(Dodge::action_count)));
    std::size_t in_the_air = 0;
    const std::string fault = dodge_slot_fault(console.ram(), in_the_air);
    if (!fault.empty()) {
      HOIL_CHECK_MSG(false, "dodge, frame " + std::to_string(frame) + ", " + fault);
      return;
    }
    most_in_the_air = std::max(most_in_the_air, in_the_air);
  }
  HOIL_CHECK_MSG(most_in_the_air >= 4, "dodge: never more than " + std::to_string(most_in_the_air) + " objects at once, too few to test the order");
}

}  // namespace

// A console's checkpoint holding a RAM that play cannot reach, and that the game's frame would
// index its tables out of range with (climb's floor byte past the lower floors), is refused on
// load; one from play loads as it was.
void unreachable_ram_refused() {
  BuiltinConsole<Climb> console;
  console.reset(5);
  for (int t = 0; t < 50; ++t) (void)console.act(t % int(Climb::action_count));
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hoil_arcade_unreachable.checkpoint";
  const auto write = [&](const RamBytes& ram) {
    ArchiveWriter writer;
    writer.add<std::uint8_t>("console/ram", ram);
    writer.write(path);
  };
  write(console.ram());
  BuiltinConsole<Climb> loaded;
  loaded.load_state(ArchiveReader(path), "console/");
  HOIL_CHECK(loaded.ram() == console.ram());
  RamBytes crafted = console.ram();
  crafted[Climb::floor] = 3;
  write(crafted);
  HOIL_CHECK_THROWS(file_error, loaded.load_state(ArchiveReader(path), "console/"),
                    "console/ram is not a RAM climb can reach (its floor byte is past the lower floors)");
  HOIL_CHECK_MSG(loaded.ram() == console.ram(), "a refused RAM changed the console");
  std::filesystem::remove(path);
}

int main() {
  return hoil::test::run("arcade games", [] {
    unreachable_ram_refused();
    for (const std::string_view name : game_names) with_game(name, [](auto game) { check_game<typename decltype(game)::type>(); });
    dodge_slots_ordered();
    HOIL_CHECK_THROWS(invalid_argument, with_game("pong", [](auto) {}), "unknown built-in game 'pong'; the games are bricks, dodge, climb");
  });
}
