// The whole of our test "framework": checks that print what failed and a main() that exits
// non-zero when any did. Each test program is a plain executable registered with CTest.
#pragma once

#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <string_view>

namespace hoil::test {

inline int& failure_count() {
  static int count = 0;
  return count;
}

inline void fail(const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, message.c_str());
  ++failure_count();
}

inline bool close(double actual, double expected, double rel, double abs) {
  return std::abs(actual - expected) <= abs + rel * std::abs(expected);
}

// Runs `body`, then reports failures; the return value is main()'s.
inline int run(const char* name, const std::function<void()>& body) {
  try {
    body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: unexpected exception: %s\n", name, e.what());
    ++failure_count();
  }
  if (failure_count() != 0) {
    std::fprintf(stderr, "%s: %d check(s) failed\n", name, failure_count());
    return 1;
  }
  std::printf("%s: all checks passed\n", name);
  return 0;
}

}  // namespace hoil::test

#define HOIL_CHECK(condition)                                                  \
  do {                                                                         \
    if (!(condition)) ::hoil::test::fail(__FILE__, __LINE__, #condition);      \
  } while (0)

#define HOIL_CHECK_MSG(condition, message)                                     \
  do {                                                                         \
    if (!(condition)) ::hoil::test::fail(__FILE__, __LINE__, (message));       \
  } while (0)

// |actual - expected| <= abs + rel * |expected|
#define HOIL_CHECK_CLOSE(actual, expected, rel, abs)                           \
  do {                                                                         \
    const double hoil_a_ = static_cast<double>(actual);                        \
    const double hoil_e_ = static_cast<double>(expected);                      \
    if (!::hoil::test::close(hoil_a_, hoil_e_, (rel), (abs)))                  \
      ::hoil::test::fail(__FILE__, __LINE__,                                   \
                         std::string(#actual " = ") + std::to_string(hoil_a_) + \
                             ", expected " #expected " = " + std::to_string(hoil_e_)); \
  } while (0)

// The statement must throw ExceptionType whose what() contains `fragment`.
#define HOIL_CHECK_THROWS(ExceptionType, statement, fragment)                  \
  do {                                                                         \
    bool hoil_thrown_ = false;                                                 \
    try {                                                                      \
      statement;                                                               \
    } catch (const ExceptionType& hoil_e_) {                                   \
      hoil_thrown_ = true;                                                     \
      if (std::string_view(hoil_e_.what()).find(fragment) == std::string_view::npos) \
        ::hoil::test::fail(__FILE__, __LINE__,                                 \
                           std::string("message of " #statement " lacks \"") + (fragment) + \
                               "\": " + hoil_e_.what());                       \
    }                                                                          \
    if (!hoil_thrown_)                                                         \
      ::hoil::test::fail(__FILE__, __LINE__, "expected " #ExceptionType " from " #statement); \
  } while (0)
