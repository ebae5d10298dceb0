// Layers whose sizes do not chain are refused at compile time.
#include "hoil/nn/dense.hpp"
#include "hoil/nn/sequential.hpp"

#ifdef HOIL_CONTROL
constexpr std::size_t second_input = 4;
#else
constexpr std::size_t second_input = 5;
#endif

int main() {
  hoil::nn::Sequential<hoil::nn::RealInput, hoil::nn::Dense<float, 3, 4>, hoil::nn::Dense<float, second_input, 1>> net(1);
  (void)net;
}
