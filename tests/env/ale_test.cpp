// hoil::ale::Console against a local ALE: it models hoil::arcade::Console; a path that is not a
// ROM ALE accepts is a file_error naming the path, thrown before ALE could end the process. With
// HOIL_ALE_ROM naming a ROM whose minimal action set has HOIL_ALE_ACTIONS actions (6 by default,
// as pong.bin has; breakout.bin has 4, tetris.bin 5), a few hundred random frames check the
// screen, the RAM, lives and game_over, and that the same actions from a newly loaded console
// give the same RAM sequence; a console's saved state, restored into a newly loaded one,
// continues the game frame for frame, and a state of another ROM or of bytes ALE cannot restore
// is refused; the full action set has 18 actions. No ROM ships with hoil; without one that part
// is skipped (and says so).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "check.hpp"
#include "hoil/core/checkpoint.hpp"
#include "hoil/env/ale.hpp"

namespace {

using namespace hoil;

static_assert(arcade::Console<hoil::ale::Console<6>>, "hoil::ale::Console must model hoil::arcade::Console");
static_assert(arcade::Console<hoil::ale::Console<18>>);
static_assert(hoil::ale::Console<4>::action_count == 4);
static_assert(std::is_copy_constructible_v<hoil::ale::Console<6>> && std::is_nothrow_move_constructible_v<hoil::ale::Console<6>>);
static_assert(Checkpointable<hoil::ale::Console<6>> && Checkpointable<hoil::ale::FullActionConsole>);
static_assert(arcade::Console<hoil::ale::FullActionConsole> && hoil::ale::FullActionConsole::action_count == 18);

// One directory a run, so that test runs of several build trees do not share files.
const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto path = std::filesystem::temp_directory_path() /
                ("hoil_test_env_ale_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return dir;
}

void missing_rom() {
  const auto path = scratch_dir() / "no_such_rom.bin";
  std::filesystem::remove(path);
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{path}, path.string());
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{path}, "no such file");
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{scratch_dir()}, "not a regular file");
}

void foreign_files() {
  const auto text = scratch_dir() / "not_a_rom.txt";
  {
    std::ofstream out(text);
    out << "This is a text file, not an Atari 2600 cartridge image.\n";
  }
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{text}, text.string());
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{text}, "not a ROM ALE supports");
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{text}, "'not_a_rom'");

  const auto empty = scratch_dir() / "empty.bin";
  std::ofstream{empty};
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{empty}, empty.string());
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{empty}, "the file is empty");

  const auto huge = scratch_dir() / "huge.bin";
  {
    std::ofstream out(huge, std::ios::binary);
    const std::vector<char> block(1024 * 1024, 'x');
    out.write(block.data(), std::streamsize(block.size()));
  }
  HOIL_CHECK_THROWS(file_error, hoil::ale::Console<6>{huge}, "more than the 524288");
}

// The RAM after each of `actions` (and before the first), continuing the game in progress; with
// `screens`, also each frame's screen.
template <typename C>
std::vector<arcade::RamBytes> continue_playing(C& console, const std::vector<int>& actions,
                                               std::vector<arcade::Screen>* screens = nullptr) {
  std::vector<arcade::RamBytes> rams{console.ram()};
  for (const int a : actions) {
    (void)console.act(a);
    rams.push_back(console.ram());
    if (screens != nullptr) console.screen(screens->emplace_back());
  }
  return rams;
}

template <typename C>
std::vector<arcade::RamBytes> play(C& console, const std::vector<int>& actions) {
  console.reset(0);
  return continue_playing(console, actions);
}

std::vector<int> random_actions(std::size_t count, std::size_t actions, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, int(actions) - 1);
  std::vector<int> out(count);
  for (int& a : out) a = pick(rng);
  return out;
}

// A game played halfway, saved, and continued both by the console itself and by a newly loaded
// console that restored the state: the same RAM and the same screen at every frame. A state
// whose ROM is another, or whose bytes ALE cannot restore, is refused before the console changes.
template <typename C>
void save_and_restore(const std::filesystem::path& rom) {
  C console(rom);
  console.reset(0);
  (void)continue_playing(console, random_actions(300, C::action_count, 11));
  ArchiveWriter writer;
  console.save_state(writer, "console/");
  const auto file = scratch_dir() / "console_state";
  writer.write(file);
  const std::vector<int> rest = random_actions(400, C::action_count, 12);
  std::vector<arcade::Screen> screens, restored_screens;
  const auto continued = continue_playing(console, rest, &screens);

  C restored(rom);
  restored.reset(0);
  restored.load_state(ArchiveReader(file), "console/");
  HOIL_CHECK_MSG(restored.ram() == continued.front(), "the restored console's RAM is not the saved console's");
  HOIL_CHECK_MSG(continue_playing(restored, rest, &restored_screens) == continued,
                 "a restored console did not continue the game as the saved one did");
  HOIL_CHECK_MSG(restored_screens == screens, "a restored console drew other screens than the saved one");

  const arcade::RamBytes before = restored.ram();
  const auto refuse = [&](const std::string& md5, const std::vector<std::uint8_t>& state, const std::string& why) {
    ArchiveWriter bad;
    bad.add_text("console/rom_md5", md5);
    bad.add<std::uint8_t>("console/ale_state", state);
    bad.write(file);
    HOIL_CHECK_THROWS(file_error, restored.load_state(ArchiveReader(file), "console/"), why);
    HOIL_CHECK_MSG(restored.ram() == before, "a refused state changed the console");
  };
  refuse("00000000000000000000000000000000", {1, 2, 3}, "a state of another ROM");
  refuse(restored.rom_md5(), {1, 2, 3}, "is not a state this ALE restores exactly (3 bytes");
  refuse(restored.rom_md5(), std::vector<std::uint8_t>(5000, 7), "is not a state this ALE restores exactly");
}

template <std::size_t Actions>
void with_rom(const std::filesystem::path& rom) {
  hoil::ale::Console<Actions> console(rom);
  HOIL_CHECK_THROWS(invalid_argument, (void)console.act(int(Actions)), "outside [0, ");
  HOIL_CHECK_THROWS(invalid_argument, (void)console.act(-1), rom.string());
  HOIL_CHECK_THROWS(invalid_argument, hoil::ale::Console<Actions + 1>{rom}, "has a minimal action set of");

  const std::vector<int> actions = random_actions(600, Actions, 7);

  const hoil::ale::Console<Actions> fresh(rom);  // copy of a newly loaded console: also newly loaded
  hoil::ale::Console<Actions> copy(fresh);
  const auto first = play(console, actions);
  const auto second = play(copy, actions);
  HOIL_CHECK_MSG(first == second, "the same actions from a newly loaded console gave different RAM");

  console = hoil::ale::Console<Actions>(rom);
  console.reset(1);
  arcade::Screen screen{};
  screen.fill(0);
  console.screen(screen);
  bool drawn = false;
  for (const auto pixel : screen) drawn = drawn || pixel != screen[0];
  HOIL_CHECK_MSG(drawn, "the first screen of a game is a single shade");
  const int start_lives = console.lives();
  HOIL_CHECK(start_lives >= 0);
  bool ram_changed = false;
  int frames = 0;
  for (const int a : actions) {
    const auto before = console.ram();
    (void)console.act(a);
    ram_changed = ram_changed || console.ram() != before;
    HOIL_CHECK(console.lives() <= start_lives);
    ++frames;
    if (console.game_over()) break;
  }
  HOIL_CHECK_MSG(ram_changed, "the RAM did not change in " + std::to_string(frames) + " frames");
  console.screen(screen);
  if (console.game_over()) HOIL_CHECK(console.act(0) == 0);
  console.reset(2);
  HOIL_CHECK(!console.game_over());
  std::printf("test_env_ale: %d random frames of %s, %d lives at the start\n", frames, rom.string().c_str(),
              start_lives);

  save_and_restore<hoil::ale::Console<Actions>>(rom);
  hoil::ale::FullActionConsole full(rom);
  full.reset(0);
  for (int a = 0; a < 18; ++a) (void)full.act(a);
  HOIL_CHECK_THROWS(invalid_argument, (void)full.act(18), "outside [0, 18)");
  save_and_restore<hoil::ale::FullActionConsole>(rom);
}

void rom_part() {
  const char* rom = std::getenv("HOIL_ALE_ROM");
  if (rom == nullptr || *rom == '\0') {
    std::printf("test_env_ale: HOIL_ALE_ROM is not set; the part that plays a ROM is skipped\n");
    return;
  }
  const char* actions = std::getenv("HOIL_ALE_ACTIONS");
  const std::string count = actions != nullptr ? actions : "6";
  if (count == "3") with_rom<3>(rom);
  else if (count == "4") with_rom<4>(rom);
  else if (count == "5") with_rom<5>(rom);
  else if (count == "6") with_rom<6>(rom);
  else if (count == "9") with_rom<9>(rom);
  else if (count == "18") with_rom<18>(rom);
  else HOIL_CHECK_MSG(false, "HOIL_ALE_ACTIONS must be 3, 4, 5, 6, 9 or 18, not " + count);
}

}  // namespace

int main() {
  ::ale::Logger::setMode(::ale::Logger::Warning);
  return hoil::test::run("test_env_ale", [] {
    missing_rom();
    foreign_files();
    rom_part();
    std::filesystem::remove_all(scratch_dir());
  });
}
