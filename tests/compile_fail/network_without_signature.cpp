// A network type without signature() cannot be saved.
#include <span>
#include <string>
#include <vector>

#include "hoil/nn/serialize.hpp"

struct NoSignature {
  using scalar_type = float;
  using input_scalar = float;
  static constexpr std::size_t input_size = 2, output_size = 1;
  const hoil::Matrix<float>& forward(const hoil::Matrix<float>&) { return out; }
  void backward(const hoil::Matrix<float>&) {}
  std::span<float> parameters() { return p; }
  std::span<const float> parameters() const { return p; }
  std::span<float> gradients() { return p; }
  void zero_gradients() {}
#ifdef HOIL_CONTROL
  static std::string signature() { return "NoSignature"; }
#endif
  hoil::Matrix<float> out;
  std::vector<float> p;
};

int main() { hoil::nn::save("x.hoil", NoSignature{}); }
