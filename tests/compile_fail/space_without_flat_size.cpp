// An observation space that does not say how many elements an observation has cannot be batched.
#include <array>
#include <vector>

#include "hoil/core/observation_space.hpp"

struct Sizeless {
  using element_type = float;
  using value_type = std::array<float, 3>;
  static constexpr std::array<std::size_t, 1> shape() { return {3}; }
#ifdef HOIL_CONTROL
  static constexpr std::size_t flat_size() { return 3; }
#endif
};

int main() {
  std::vector<Sizeless::value_type> observations(2);
  hoil::Matrix<float> batch;
  hoil::write_batch(Sizeless{}, std::span<const Sizeless::value_type>(observations), batch);
}
