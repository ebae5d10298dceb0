// hoil::error — the one exception family of the library. Every message names what was wrong
// (the file, the field, the expected and the actual value) so that a user can act on it.
#pragma once

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace hoil {

class error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Wrong sizes or values given at run time (a batch of the wrong length, NaN, c outside (0, 1]).
class invalid_argument : public error {
public:
  using error::error;
};

// A file that cannot be read, or that is truncated, corrupted, foreign or of another shape.
class file_error : public error {
public:
  using error::error;
};

// A value that turned non-finite during training (an observation, a reward, a loss, a
// gradient): the message names where. Nothing is written after it, so the last checkpoint holds.
class numeric_error : public error {
public:
  using error::error;
};

namespace detail {

template <typename... Parts>
std::string concat(Parts&&... parts) {
  std::ostringstream out;
  (out << ... << std::forward<Parts>(parts));
  return out.str();
}

}  // namespace detail

// Throws invalid_argument naming what was measured (the parts of `what`, joined) when
// `actual != expected`. The message is built only then: hot paths (a step, a batch) call this.
template <typename... What>
void require_size(std::size_t actual, std::size_t expected, const What&... what) {
  if (actual != expected) [[unlikely]] {
    throw invalid_argument(detail::concat(what..., ": expected ", expected, ", got ", actual));
  }
}

inline void require_size(std::string_view what, std::size_t actual, std::size_t expected) {
  require_size(actual, expected, what);
}

}  // namespace hoil
