// hoil::ale::Console<Actions>: an Atari 2600 ROM run by the Arcade Learning Environment as a
// hoil::arcade::Console (arcade/console.hpp), so the Atari preprocessing plays real games the way
// it plays the built-in ones. Optional: this header compiles only where ALE's C++ library is
// installed (find_package(ale CONFIG), target ale::ale-lib; ALE's headers include "ale/...", so
// the install prefix's include/ must be on the include path besides the include/ale the target
// exports). ALE is GPL-2.0 and is not part of hoil: hoil neither ships nor builds it, and ships no
// ROM; users bring their own.
//
// Emulation is deterministic in the style of the v4 environments: no sticky actions
// (repeat_action_probability 0), one emulated frame per act (frame_skip 1; the preprocessing
// skips frames itself) and a fixed ALE seed. Episodes differ through the preprocessing's no-op
// starts, not through the emulator. A console saves and restores the emulator's whole state
// (ALE's cloneState with its generator), so runs on a ROM resume from checkpoints.
#pragma once

#if !__has_include(<ale/ale_interface.hpp>)
#error "hoil/env/ale.hpp needs the Arcade Learning Environment: install ALE's C++ library (cmake -DBUILD_CPP_LIB=ON), link ale::ale-lib from find_package(ale CONFIG) and put <ALE prefix>/include on the include path"
#endif

#include <ale/ale_interface.hpp>
#include <ale/emucore/MD5.hxx>
#include <ale/environment/ale_state.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/env/arcade/console.hpp"
#include "hoil/env/arcade/screen.hpp"

namespace hoil::ale {

namespace detail {

// ALE reads at most this much of a cartridge image (MAX_ROM_SIZE in its OSystem.cxx).
inline constexpr std::uintmax_t max_rom_bytes = 512 * 1024;

[[noreturn]] inline void throw_rom_error(const std::filesystem::path& rom, const std::string& what) {
  throw file_error(hoil::detail::concat("cannot load ROM '", rom.string(), "': ", what));
}

// Throws file_error naming `rom` unless ALE's loadROM would accept it. loadROM reports a missing
// file, an unreadable image and a ROM it has no game for by logging and calling std::exit(1),
// which no caller can catch; so its checks are made here first, by its own rule: a ROM is
// accepted when its MD5 or its file name (stem, lower-cased, e.g. "space_invaders.bin") is one of
// ALE's supported games (ale::buildRomRLWrapper). A supported name with a foreign MD5 passes, as
// in ALE, which then only warns. (An image ALE's emulator cannot make a cartridge of still ends
// the process inside loadROM; nothing short of ALE's own cartridge detection can rule that out.)
// Returns the image's MD5.
inline std::string require_supported_rom(const std::filesystem::path& rom) {
  std::error_code code;
  const std::filesystem::file_status status = std::filesystem::status(rom, code);
  if (code && code != std::errc::no_such_file_or_directory) {
    throw_rom_error(rom, hoil::detail::concat("cannot read its status (", code.message(), ")"));
  }
  if (!std::filesystem::exists(status)) throw_rom_error(rom, "no such file");
  if (!std::filesystem::is_regular_file(status)) throw_rom_error(rom, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(rom, code);
  if (code) throw_rom_error(rom, hoil::detail::concat("cannot read its size (", code.message(), ")"));
  if (size == 0) throw_rom_error(rom, "the file is empty");
  if (size > max_rom_bytes) {
    throw_rom_error(rom, hoil::detail::concat("the file has ", size, " bytes, more than the ", max_rom_bytes,
                                              " of an Atari 2600 cartridge image"));
  }
  std::ifstream in(rom, std::ios::binary);
  if (!in) throw_rom_error(rom, "cannot open the file");
  const std::vector<std::uint8_t> image((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (image.size() != size) throw_rom_error(rom, "cannot read the file");
  const std::string md5 = ::ale::stella::MD5(image.data(), static_cast<std::uint32_t>(image.size()));
  const std::unique_ptr<::ale::RomSettings> game(::ale::buildRomRLWrapper(rom, md5));
  if (!game) {
    throw_rom_error(rom, hoil::detail::concat("not a ROM ALE supports: neither its MD5 (", md5,
                                              ") nor its file name '", rom.stem().string(),
                                              "' is one of ALE's games"));
  }
  return md5;
}

}  // namespace detail

// Which of ALE's action sets the indices select: the ROM's minimal set (its own order, as
// getMinimalActionSet and Gymnasium's ALE environments give it), or the 18 actions every ROM
// accepts (getLegalActionSet; Gymnasium's full_action_space), so that one instantiation plays
// every ROM.
enum class ActionSet { minimal, full };

inline constexpr std::size_t full_action_count = 18;

// Action index a in [0, Actions) is the a-th action of the chosen action set.
template <std::size_t Actions, ActionSet Set = ActionSet::minimal>
class Console {
  static_assert(Set == ActionSet::minimal || Actions == full_action_count,
                "hoil::ale::Console: the full action set has 18 actions");

public:
  static constexpr std::size_t action_count = Actions;

  // Throws file_error naming the path when it is not a ROM ALE accepts, invalid_argument when the
  // ROM's minimal action set does not have Actions actions (minimal set only) or its screen is
  // not 160 x 210.
  explicit Console(std::filesystem::path rom) : rom_(std::move(rom)) { load(); }

  // A copy is a new emulator on the same ROM, which starts a new game: the emulator state of
  // `other` (the game in progress, the frame counter) is not copied; save_state and load_state
  // carry it over.
  Console(const Console& other) : rom_(other.rom_) { load(); }
  Console& operator=(const Console& other) {
    if (this != &other) *this = Console(other);
    return *this;
  }
  // A moved-from console may only be destroyed or assigned to.
  Console(Console&&) noexcept = default;
  Console& operator=(Console&&) noexcept = default;
  ~Console() = default;

  // Starts a new game. The seed is unused: the emulation is deterministic (no sticky actions, a
  // fixed ALE seed), so a run of resets and actions repeats exactly on a newly loaded console.
  // Stella's own generator, seeded once at load, advances at every reset, so two games of one
  // console need not start from the same state; the no-op starts are where seeds matter.
  void reset(std::uint64_t /*seed*/) {
    ale_->reset_game();
    copy_ram();
  }

  // One emulated frame under action `action`; its reward. After the game is over the console
  // stands still and pays nothing, as the built-in consoles do, until reset.
  int act(int action) {
    if (action < 0 || std::size_t(action) >= action_count) [[unlikely]] {
      throw invalid_argument(hoil::detail::concat("ROM '", rom_.string(), "': action ", action, " outside [0, ",
                                                  action_count, ")"));
    }
    if (ale_->game_over()) return 0;
    const int reward = ale_->act(actions_[std::size_t(action)]);
    copy_ram();
    return reward;
  }

  [[nodiscard]] int lives() const { return ale_->lives(); }
  [[nodiscard]] bool game_over() const { return ale_->game_over(); }

  // The current frame in grayscale. Not safe to call on one console from two threads at once: it
  // renders through a buffer the console owns.
  void screen(arcade::Screen& out) const {
    ale_->getScreenGrayscale(grayscale_);
    if (grayscale_.size() != out.size()) [[unlikely]] {
      throw invalid_argument(hoil::detail::concat("ROM '", rom_.string(), "': ALE rendered ", grayscale_.size(),
                                                  " pixels, expected ", out.size(), " (", arcade::screen_width,
                                                  " x ", arcade::screen_height, ")"));
    }
    std::copy(grayscale_.begin(), grayscale_.end(), out.begin());
  }

  [[nodiscard]] const arcade::RamBytes& ram() const noexcept { return ram_; }
  [[nodiscard]] const std::filesystem::path& rom() const noexcept { return rom_; }
  [[nodiscard]] const std::string& rom_md5() const noexcept { return md5_; }
  // The ROM by its MD5, so that a file made on one ROM is refused on another.
  [[nodiscard]] std::string identity() const { return hoil::detail::concat("ROM with MD5 ", md5_); }

  // The emulator's whole state (ALE's cloneState with its generator), and the ROM's MD5 so that a
  // state is never restored into another game's emulator.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    std::string state = ale_->cloneState(true).serialize();
    writer.add_text(p + "rom_md5", md5_);
    writer.add<std::uint8_t>(p + "ale_state", std::span(reinterpret_cast<const std::uint8_t*>(state.data()), state.size()));
  }
  // Throws file_error, naming the field, for a state saved from another ROM or one this ALE
  // cannot restore exactly (say, saved by another ALE version); the console is then unchanged.
  // The state is restored into a newly loaded emulator, which must then save the very same bytes.
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    if (const std::string saved = reader.text(p + "rom_md5"); saved != md5_) {
      reader.fail_field(p + "rom_md5", hoil::detail::concat("is ", saved, ", a state of another ROM than '",
                                                             rom_.string(), "' (MD5 ", md5_, ")"));
    }
    const std::vector<std::uint8_t> bytes = reader.values<std::uint8_t>(p + "ale_state");
    const std::string state(bytes.begin(), bytes.end());
    Console restored(*this);
    bool exact = false;
    try {  // ALE throws const char* and std:: exceptions for states it cannot read
      restored.ale_->restoreState(::ale::ALEState(state));
      exact = restored.ale_->cloneState(true).serialize() == state;
    } catch (...) {
    }
    if (!exact) {
      reader.fail_field(p + "ale_state", hoil::detail::concat("is not a state this ALE restores exactly (",
                                                               bytes.size(), " bytes; saved by another ALE version?)"));
    }
    restored.copy_ram();
    *this = std::move(restored);
  }

private:
  void load() {
    md5_ = detail::require_supported_rom(rom_);
    auto ale = std::make_unique<::ale::ALEInterface>();
    // Settings take effect at loadROM.
    ale->setFloat("repeat_action_probability", 0.0f);
    ale->setInt("frame_skip", 1);
    ale->setInt("random_seed", 0);  // ALE's default, -1, seeds from the clock
    ale->loadROM(rom_);

    const ::ale::ActionVect actions = Set == ActionSet::full ? ale->getLegalActionSet() : ale->getMinimalActionSet();
    if (actions.size() != Actions) {
      throw invalid_argument(hoil::detail::concat("ROM ", rom_.string(), " has a ",
                                                  Set == ActionSet::full ? "full" : "minimal", " action set of ",
                                                  actions.size(), " actions; the environment was instantiated for ",
                                                  Actions));
    }
    std::copy(actions.begin(), actions.end(), actions_.begin());
    const ::ale::ALEScreen& screen = ale->getScreen();
    if (screen.width() != std::size_t(arcade::screen_width) || screen.height() != std::size_t(arcade::screen_height)) {
      throw invalid_argument(hoil::detail::concat("ROM ", rom_.string(), " has a ", screen.width(), " x ",
                                                  screen.height(), " screen; hoil::arcade::Screen is ",
                                                  arcade::screen_width, " x ", arcade::screen_height));
    }
    if (ale->getRAM().size() != arcade::ram_size) {
      throw error(hoil::detail::concat("ALE's RAM has ", ale->getRAM().size(), " bytes, expected ", arcade::ram_size));
    }
    ale_ = std::move(ale);
    copy_ram();
  }

  void copy_ram() noexcept { std::copy_n(ale_->getRAM().array(), arcade::ram_size, ram_.begin()); }

  std::filesystem::path rom_;
  std::string md5_;
  std::unique_ptr<::ale::ALEInterface> ale_;  // ALE's lives() is non-const: reached through the pointer
  std::array<::ale::Action, Actions> actions_{};
  arcade::RamBytes ram_{};
  mutable std::vector<unsigned char> grayscale_;
};

// Every ROM with ALE's 18 actions.
using FullActionConsole = Console<full_action_count, ActionSet::full>;

}  // namespace hoil::ale
