// Supervised training of a PPO agent's policy network on (observation, action) pairs: behaviour
// cloning (BC, and pi_2's pretraining on the initial data, paper appendix: "pi_2 ... pretrained
// for 100 epochs ... using evolving data") and LBC's DAgger-style updates on teacher labels.
// Continuous actions: mean squared error of the Gaussian's mean (LBC's "mean-square loss for
// MuJoCo"); discrete actions: cross-entropy of the logits against the action's index.
#pragma once

#include <string_view>
#include <string>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "hoil/core/checkpoint.hpp"
#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/process/minibatches.hpp"

namespace hoil::process {

struct SupervisedSettings {
  std::size_t epochs = 100;          // appendix: pretraining and LBC's updates, 100 epochs
  std::size_t minibatch_size = 256;  // appendix: batch 256
  double learning_rate = 3e-4;       // appendix: Adam 3e-4
};

template <typename Agent>
class BehaviourCloning {
  using T = typename Agent::T;
  using Input = typename Agent::Input;
  using PolicyNet = std::remove_cvref_t<decltype(std::declval<Agent&>().policy())>;
  using Head = std::remove_cvref_t<decltype(std::declval<Agent&>().head())>;
  // A Gaussian head's outputs are the action means, one per action row; a categorical head has
  // one logit per action and one row holding the index.
  static constexpr bool continuous = Head::output_size == Head::action_rows;

public:
  BehaviourCloning(SupervisedSettings settings, std::uint64_t seed)
      : settings_(checked(settings)),
        optimizer_(PolicyNet::parameter_count, {.learning_rate = settings.learning_rate}),
        rng_(seed) {}

  // `epochs` passes over the pairs (columns of `observations` and `actions`, raw observations as
  // the environment gives them) in shuffled minibatches; returns the last epoch's mean loss. The
  // agent's observation normaliser must already know these observations (Agent::observe).
  double train(Agent& agent, const MatrixRef<Input>& observations, const MatrixRef<T>& actions, std::size_t epochs) {
    require_size("BehaviourCloning: action columns", std::size_t(actions.cols()), std::size_t(observations.cols()));
    require_size("BehaviourCloning: action rows", std::size_t(actions.rows()), Head::action_rows);
    const auto n = std::size_t(observations.cols());
    if (n == 0) throw invalid_argument("BehaviourCloning: no training pairs");
    if constexpr (!continuous) require_action_indices(actions);
    const std::size_t m = std::min(settings_.minibatch_size, n);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    Matrix<Input> batch(observations.rows(), Eigen::Index(m));
    Matrix<T> targets(actions.rows(), Eigen::Index(m)), gradient;
    double epoch_loss = 0;
    for (std::size_t epoch = 0; epoch < epochs; ++epoch) {
      shuffle(order, rng_);
      epoch_loss = 0;
      std::size_t batches = 0;
      for (std::size_t start = 0; start + m <= n; start += m, ++batches) {
        for (std::size_t k = 0; k < m; ++k) {
          batch.col(Eigen::Index(k)) = observations.col(Eigen::Index(order[start + k]));
          targets.col(Eigen::Index(k)) = actions.col(Eigen::Index(order[start + k]));
        }
        auto& policy = agent.policy();
        const Matrix<T>& out = policy.forward(agent.policy_input(batch));
        epoch_loss += loss_and_gradient(out, targets, gradient);
        policy.zero_gradients();
        policy.backward(gradient);
        optimizer_.step(policy.parameters(), policy.gradients());
      }
      epoch_loss /= double(batches);
    }
    return epoch_loss;
  }

  // For checkpoints: the optimizer and the shuffling generator.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    optimizer_.save_state(writer, std::string(prefix) + "optimizer/");
    save_rng(writer, std::string(prefix) + "rng", rng_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    auto optimizer = optimizer_;
    optimizer.load_state(reader, std::string(prefix) + "optimizer/");
    const Rng rng = read_rng(reader, std::string(prefix) + "rng");
    optimizer_ = std::move(optimizer);
    rng_ = rng;
  }

private:
  static SupervisedSettings checked(const SupervisedSettings& s) {
    if (s.minibatch_size == 0 || !(s.learning_rate > 0)) {
      throw invalid_argument("BehaviourCloning: minibatch_size and learning_rate must be positive");
    }
    return s;
  }

  // A categorical head's targets index its logits: each must be a whole number in range, checked
  // before any step (an index outside them read and wrote past the logits).
  static void require_action_indices(const MatrixRef<T>& actions) {
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      const T action = actions(0, j);
      if (!(action >= 0 && action < T(Head::output_size)) || action != std::floor(action)) {
        throw invalid_argument(hoil::detail::concat("BehaviourCloning: target action ", action, " of pair ", j,
                                                    " is not an action index in [0, ", Head::output_size, ")"));
      }
    }
  }

  // Mean over the batch of the per-sample loss; `gradient` = its derivative w.r.t. `out`.
  static double loss_and_gradient(const Matrix<T>& out, const Matrix<T>& targets, Matrix<T>& gradient) {
    const T scale = T(1) / T(out.cols());
    if constexpr (continuous) {
      gradient = (out - targets) * (T(2) * scale);  // sum over action entries of the squared error
      return double((out - targets).squaredNorm()) * double(scale);
    } else {
      gradient.resize(out.rows(), out.cols());
      double loss = 0;
      for (Eigen::Index b = 0; b < out.cols(); ++b) {
        const auto index = Eigen::Index(targets(0, b));
        const T top = out.col(b).maxCoeff();
        const auto e = (out.col(b).array() - top).exp();
        const T total = e.sum();
        loss += double(std::log(total) + top - out(index, b));
        gradient.col(b) = (e / total).matrix() * scale;
        gradient(index, b) -= scale;
      }
      return loss * double(scale);
    }
  }

  SupervisedSettings settings_;
  nn::Adam<T> optimizer_;
  Rng rng_;
};

}  // namespace hoil::process
