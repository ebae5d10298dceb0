// A stop asked for by SIGINT or SIGTERM, for long runs that checkpoint before they exit. The
// first signal only sets a flag, which the run checks between iterations; the handler is then
// reset, so a second signal ends the process at once.
#pragma once

#include <csignal>
#include <unistd.h>

namespace hoil {

class StopRequest {
public:
  // Installs the handler for SIGINT and SIGTERM (idempotent).
  static void install() noexcept {
    struct sigaction action {};
    action.sa_handler = &handle;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  }

  [[nodiscard]] static bool requested() noexcept { return signal_number() != 0; }
  // The signal that asked, 0 if none.
  [[nodiscard]] static int signal_number() noexcept { return received(); }

private:
  static volatile std::sig_atomic_t& received() noexcept {
    static volatile std::sig_atomic_t value = 0;
    return value;
  }

  static void handle(int signal) noexcept {
    received() = signal;
    static constexpr char message[] = "\nhoil: stopping after this iteration to write a checkpoint (signal again to quit now)\n";
    [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof message - 1);
  }
};

}  // namespace hoil
