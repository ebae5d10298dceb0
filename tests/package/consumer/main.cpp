// Uses the installed headers (networks, optimizers, files) and MuJoCo, which hoil::hoil brings.
#include <cstdio>
#include <filesystem>

#include <mujoco/mujoco.h>

#include <hoil/core.hpp>
#include <hoil/nn.hpp>

int main() {
  hoil::nn::Mlp<float, hoil::nn::Tanh, 4, 8, 1> net(1);
  hoil::nn::Adam<float> adam(net.parameter_count);
  const hoil::Matrix<float> x = hoil::Matrix<float>::Ones(4, 2);
  net.zero_gradients();
  net.forward(x);
  net.backward(hoil::Matrix<float>::Ones(1, 2));
  adam.step(net.parameters(), net.gradients());
  const auto file = std::filesystem::temp_directory_path() / "hoil_consumer.hoil";
  hoil::nn::save(file, net, adam);
  hoil::nn::load(file, net, adam);
  std::filesystem::remove(file);
  std::printf("consumer: hoil works, MuJoCo %d\n", mj_version());
  return adam.steps() == 1 ? 0 : 1;
}
