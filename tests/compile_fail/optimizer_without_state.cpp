// An optimizer that cannot save its state is refused when a network is saved with it.
#include <span>

#include "hoil/nn/mlp.hpp"
#include "hoil/nn/serialize.hpp"

struct Stateless {
  using scalar_type = float;
  void step(std::span<float>, std::span<const float>) {}
#ifdef HOIL_CONTROL
  void save_state(hoil::ArchiveWriter&, std::string_view) const {}
  void load_state(const hoil::ArchiveReader&, std::string_view) {}
#endif
};

int main() {
  hoil::nn::Mlp<float, hoil::nn::Tanh, 2, 1> net(1);
  hoil::nn::save("x.hoil", net, Stateless{});
}
