// Networks and optimizers: the library's MLP training step against the same maths written
// directly in Eigen (measured in the same binary, so the ratio is meaningful on a shared machine),
// single-sample inference, and the Nature CNN's forward pass.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "hoil/core/random.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/nature_cnn.hpp"

namespace {

using hoil::Matrix;

Matrix<float> random_batch(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  hoil::Rng rng(seed);
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.normal());
  return m;
}

// 17 -> 64 -> 64 -> 1 with tanh: a MuJoCo-sized discriminator or value network.
void BM_MlpTrainStep(benchmark::State& state) {
  const auto batch = static_cast<Eigen::Index>(state.range(0));
  hoil::nn::Mlp<float, hoil::nn::Tanh, 17, 64, 64, 1> net(1);
  hoil::nn::Adam<float> adam(net.parameter_count);
  const Matrix<float> x = random_batch(17, batch, 2);
  const Matrix<float> target = random_batch(1, batch, 3);
  Matrix<float> output_gradient(1, batch);
  for (auto _ : state) {
    net.zero_gradients();
    const Matrix<float>& y = net.forward(x);
    output_gradient.noalias() = (y - target) * (2.0f / float(batch));  // d mean squared error
    net.backward(output_gradient);
    adam.step(net.parameters(), net.gradients());
    benchmark::DoNotOptimize(net.parameters().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}

// The same network, loss and Adam written directly with Eigen matrices, as one would by hand.
class ReferenceMlp {
public:
  ReferenceMlp() {
    const auto init = [](Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
      const float bound = std::sqrt(6.0f / float(rows + cols));
      return Matrix<float>(random_batch(rows, cols, seed).array().tanh() * bound);
    };
    w_[0] = init(64, 17, 10), w_[1] = init(64, 64, 11), w_[2] = init(1, 64, 12);
    for (int l = 0; l < 3; ++l) {
      b_[l] = Eigen::VectorXf::Zero(w_[l].rows());
      for (Matrix<float>* m : {&mw_[l], &vw_[l], &gw_[l]}) *m = Matrix<float>::Zero(w_[l].rows(), w_[l].cols());
      for (Eigen::VectorXf* v : {&mb_[l], &vb_[l], &gb_[l]}) *v = Eigen::VectorXf::Zero(w_[l].rows());
    }
  }

  void train_step(const Matrix<float>& x, const Matrix<float>& target) {
    const float batch = float(x.cols());
    a1_.noalias() = w_[0] * x;
    a1_.colwise() += b_[0];
    a1_.array() = a1_.array().tanh();
    a2_.noalias() = w_[1] * a1_;
    a2_.colwise() += b_[1];
    a2_.array() = a2_.array().tanh();
    y_.noalias() = w_[2] * a2_;
    y_.colwise() += b_[2];

    g3_.noalias() = (y_ - target) * (2.0f / batch);
    gw_[2].noalias() = g3_ * a2_.transpose();
    gb_[2] = g3_.rowwise().sum();
    g2_.noalias() = w_[2].transpose() * g3_;
    g2_.array() *= 1 - a2_.array().square();
    gw_[1].noalias() = g2_ * a1_.transpose();
    gb_[1] = g2_.rowwise().sum();
    g1_.noalias() = w_[1].transpose() * g2_;
    g1_.array() *= 1 - a1_.array().square();
    gw_[0].noalias() = g1_ * x.transpose();
    gb_[0] = g1_.rowwise().sum();

    ++t_;
    const float step = 3e-4f * std::sqrt(1 - std::pow(0.999f, float(t_))) / (1 - std::pow(0.9f, float(t_)));
    const float eps = 1e-8f * std::sqrt(1 - std::pow(0.999f, float(t_)));
    for (int l = 0; l < 3; ++l) {
      adam(w_[l].array(), gw_[l].array(), mw_[l].array(), vw_[l].array(), step, eps);
      adam(b_[l].array(), gb_[l].array(), mb_[l].array(), vb_[l].array(), step, eps);
    }
  }

  [[nodiscard]] const float* weights() const { return w_[0].data(); }

private:
  template <typename P, typename G, typename M, typename V>
  static void adam(P&& p, const G& g, M&& m, V&& v, float step, float eps) {
    m = 0.9f * m + 0.1f * g;
    v = 0.999f * v + 0.001f * g.square();
    p -= step * m / (v.sqrt() + eps);
  }

  Matrix<float> w_[3], mw_[3], vw_[3], gw_[3];
  Eigen::VectorXf b_[3], mb_[3], vb_[3], gb_[3];
  Matrix<float> a1_, a2_, y_, g1_, g2_, g3_;
  int t_ = 0;
};

void BM_MlpTrainStepReference(benchmark::State& state) {
  const auto batch = static_cast<Eigen::Index>(state.range(0));
  ReferenceMlp net;
  const Matrix<float> x = random_batch(17, batch, 2);
  const Matrix<float> target = random_batch(1, batch, 3);
  for (auto _ : state) {
    net.train_step(x, target);
    benchmark::DoNotOptimize(net.weights());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}

// One observation through a 17 -> 64 -> 64 -> 6 policy: the per-step cost of acting.
void BM_MlpForward1(benchmark::State& state) {
  hoil::nn::Mlp<float, hoil::nn::Tanh, 17, 64, 64, 6> net(1);
  const Matrix<float> x = random_batch(17, 1, 2);
  for (auto _ : state) {
    const Matrix<float>& y = net.forward(x);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_NatureCnnForward(benchmark::State& state) {
  const auto batch = static_cast<Eigen::Index>(state.range(0));
  using Cnn = hoil::nn::NatureCnn<float, 6>;
  Cnn cnn(1);
  hoil::Rng rng(2);
  Matrix<std::uint8_t> frames(Cnn::input_size, batch);
  for (Eigen::Index i = 0; i < frames.size(); ++i) frames.data()[i] = static_cast<std::uint8_t>(rng.below(256));
  for (auto _ : state) {
    const Matrix<float>& y = cnn.forward(frames);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}

}  // namespace

BENCHMARK(BM_MlpTrainStep)->Arg(256)->Arg(2048);
BENCHMARK(BM_MlpTrainStepReference)->Arg(256)->Arg(2048);
BENCHMARK(BM_MlpForward1);
BENCHMARK(BM_NatureCnnForward)->Arg(1)->Arg(32)->Unit(benchmark::kMillisecond);
