// What a program's recorded data may take in memory (hoil-atari's demonstrations and initial
// data, hoil-dagger's aggregate of labelled pairs), so that a run too large for the machine stops
// with a message instead of being killed by the kernel.
#pragma once

#include <fstream>
#include <limits>
#include <string>

#include <hoil/core/error.hpp>

namespace hoil::examples {

// What recorded data may take in memory, in bytes: `gigabytes` when positive (hoil-atari's
// --data-memory), else what the machine has available now (Linux's MemAvailable; unlimited where
// that cannot be read). hoil-atari's frame stacks are 28 KB as bytes and 113 KB as floats, so a
// few hundred long lives fill the machine.
inline double data_memory_limit(double gigabytes) {
  if (gigabytes > 0) return gigabytes * 1e9;
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kilobytes = 0;
  while (meminfo >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024;
  }
  return std::numeric_limits<double>::infinity();
}

// Refuses a run whose recorded data would take `bytes`, more than the machine has available:
// "<what> (<bytes> GB); the machine has <limit> GB available".
inline void require_memory(double bytes, const std::string& what) {
  if (const double limit = data_memory_limit(0); !(bytes <= limit)) {
    throw invalid_argument(hoil::detail::concat(what, " (", bytes / 1e9, " GB); the machine has ", limit / 1e9, " GB available"));
  }
}

}  // namespace hoil::examples
