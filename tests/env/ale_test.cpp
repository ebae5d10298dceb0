// hoil::ale::Console against a local ALE: it models hoil::arcade::Console; a path that is not a
// ROM ALE accepts is a file_error naming the path, thrown before ALE could end the process. With
// HOIL_ALE_ROM naming a ROM whose minimal action set has HOIL_ALE_ACTIONS actions (6 by default,
// as pong.bin has; breakout.bin has 4), a few hundred random frames check the screen, the RAM,
// lives and game_over, and that the same actions from a newly loaded console give the same RAM
// sequence. No ROM ships with hoil; without one that part is skipped (and says so).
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
#include "hoil/env/ale.hpp"

namespace {

using namespace hoil;

static_assert(arcade::Console<hoil::ale::Console<6>>, "hoil::ale::Console must model hoil::arcade::Console");
static_assert(arcade::Console<hoil::ale::Console<18>>);
static_assert(hoil::ale::Console<4>::action_count == 4);
static_assert(std::is_copy_constructible_v<hoil::ale::Console<6>> && std::is_nothrow_move_constructible_v<hoil::ale::Console<6>>);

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
  std::filesystem::remove_all(scratch_dir());
}

template <std::size_t Actions>
std::vector<arcade::RamBytes> play(hoil::ale::Console<Actions>& console, const std::vector<int>& actions) {
  std::vector<arcade::RamBytes> rams;
  console.reset(0);
  rams.push_back(console.ram());
  for (const int a : actions) {
    (void)console.act(a);
    rams.push_back(console.ram());
  }
  return rams;
}

template <std::size_t Actions>
void with_rom(const std::filesystem::path& rom) {
  hoil::ale::Console<Actions> console(rom);
  HOIL_CHECK_THROWS(invalid_argument, (void)console.act(int(Actions)), "outside [0, ");
  HOIL_CHECK_THROWS(invalid_argument, (void)console.act(-1), rom.string());
  HOIL_CHECK_THROWS(invalid_argument, hoil::ale::Console<Actions + 1>{rom}, "has a minimal action set of");

  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, int(Actions) - 1);
  std::vector<int> actions(600);
  for (int& a : actions) a = pick(rng);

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
  else if (count == "6") with_rom<6>(rom);
  else if (count == "9") with_rom<9>(rom);
  else if (count == "18") with_rom<18>(rom);
  else HOIL_CHECK_MSG(false, "HOIL_ALE_ACTIONS must be 3, 4, 6, 9 or 18, not " + count);
}

}  // namespace

int main() {
  ::ale::Logger::setMode(::ale::Logger::Warning);
  return hoil::test::run("test_env_ale", [] {
    missing_rom();
    foreign_files();
    rom_part();
  });
}
