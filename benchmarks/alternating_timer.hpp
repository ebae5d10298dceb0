// Two pieces of work timed in turn, the order swapped at each round, so that a neighbour's load
// on a shared machine slows both alike; their ratio is then meaningful where absolute times are not.
#pragma once

#include <chrono>

namespace hoil::bench {

class AlternatingTimer {
public:
  // One round: `first` and `second` once each, in this round's order; adds each one's seconds.
  template <typename First, typename Second>
  void round(First&& first, Second&& second) {
    if (first_goes_first_) {
      first_seconds_ += seconds_of(first);
      second_seconds_ += seconds_of(second);
    } else {
      second_seconds_ += seconds_of(second);
      first_seconds_ += seconds_of(first);
    }
    first_goes_first_ = !first_goes_first_;
  }

  [[nodiscard]] double first_seconds() const noexcept { return first_seconds_; }
  [[nodiscard]] double second_seconds() const noexcept { return second_seconds_; }

private:
  template <typename Work>
  static double seconds_of(Work& work) {
    const auto start = std::chrono::steady_clock::now();
    work();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  double first_seconds_ = 0, second_seconds_ = 0;
  bool first_goes_first_ = true;
};

}  // namespace hoil::bench
