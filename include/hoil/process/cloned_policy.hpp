// A policy on one view cloned from (observation; action) instances by behaviour cloning: pi_1 on
// O_E as a network when pi_1 is known only through its data. hoil-atari's LBC teacher is one:
// there pi_1 is the scripted expert acting at random half the time, which reads the game's state,
// and LBC needs pi_1 "on O_E" (paper section 5.1) to label pi_2's samples from their screens, so
// a Nature CNN is cloned from pi_1's play on the screen (its O_E view and actions), chunk by chunk.
//
// The inputs are multiplied by a fixed `input_scale` (1/255 for pixels, as the Nature CNN takes
// them) rather than standardised by the training data's statistics: a pixel that never changes
// in pi_1's data would standardise to the clip bound wherever pi_2's screens differ there, and the
// teacher labels pi_2's screens, not pi_1's.
//
// Training is BehaviourCloning's (cross-entropy of the logits for a categorical head, squared
// error of the mean for a Gaussian one); act() gives the head's mode, in passes of at most
// inference_chunk columns.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/process/behaviour_cloning.hpp"
#include "hoil/process/inference_passes.hpp"

namespace hoil::process {

template <typename Net, typename Head>
class ClonedPolicy {
  static_assert(check_network<Net>());
  static_assert(Net::output_size == Head::output_size, "hoil::process::ClonedPolicy: the network's outputs feed the head");

  // What BehaviourCloning trains through: the network, the head, the scaled inputs.
  struct Trainee {
    using T = typename Net::scalar_type;
    using Input = T;
    Net net;
    Head output_head{};
    T input_scale;
    Matrix<T> scaled{};
    Net& policy() noexcept { return net; }
    Head& head() noexcept { return output_head; }
    const Matrix<T>& policy_input(const MatrixRef<T>& raw) { return scaled = raw * input_scale; }
  };

public:
  using T = typename Net::scalar_type;
  static constexpr std::size_t features = Net::input_size;
  static constexpr std::size_t action_rows = Head::action_rows;
  static constexpr Eigen::Index inference_chunk = inference_columns(features);  // inference_passes.hpp

  // The network's initial weights and the cloning's shuffling come from `seed`.
  ClonedPolicy(std::uint64_t seed, T input_scale, const SupervisedSettings& settings = {})
      : trainee_{.net = Net(Rng::derive(seed, 0).next()), .input_scale = checked_scale(input_scale)},
        cloning_(settings, Rng::derive(seed, 1).next()) {}

  // `epochs` passes of behaviour cloning over `instances` (rows: the view's features, then the
  // action's rows; one column per sample); returns the last epoch's mean loss. Calls continue one
  // training (the optimizer's state carries over), so data can come in chunks.
  double clone(const MatrixRef<T>& instances, std::size_t epochs) {
    checked_instances(instances, "ClonedPolicy::clone");
    return cloning_.train(trainee_, instances.topRows(Eigen::Index(features)),
                          instances.bottomRows(Eigen::Index(action_rows)), epochs);
  }

  // The head's mode on each column of `observations` (features x B): `actions` becomes action_rows x B.
  void act(const MatrixRef<T>& observations, Matrix<T>& actions) {
    require_size("ClonedPolicy::act: observation rows", std::size_t(observations.rows()), features);
    const Eigen::Index n = observations.cols();
    actions.resize(Eigen::Index(action_rows), n);
    for_each_inference_pass(n, inference_chunk, [&](Eigen::Index first, Eigen::Index count) {
      trainee_.output_head.mode(trainee_.net.forward(trainee_.policy_input(observations.middleCols(first, count))), chunk_actions_);
      actions.middleCols(first, count) = chunk_actions_;
    });
  }

  // The share of `instances` (as clone() takes them) whose action is the one act() gives.
  double agreement(const MatrixRef<T>& instances) {
    checked_instances(instances, "ClonedPolicy::agreement");
    act(instances.topRows(Eigen::Index(features)), agreement_actions_);
    const auto same = (agreement_actions_.array() == instances.bottomRows(Eigen::Index(action_rows)).array()).colwise().all();
    return double(same.count()) / double(instances.cols());
  }

  [[nodiscard]] Net& network() noexcept { return trainee_.net; }

private:
  static T checked_scale(T input_scale) {
    if (!(input_scale > 0)) throw invalid_argument("ClonedPolicy: input_scale must be positive");
    return input_scale;
  }
  static void checked_instances(const MatrixRef<T>& instances, const char* what) {
    require_size(std::size_t(instances.rows()), features + action_rows, what,
                 ": instance rows (the view's features, then the action's)");
    if (instances.cols() == 0) throw invalid_argument(hoil::detail::concat(what, ": no instances"));
    if (!instances.allFinite()) throw invalid_argument(hoil::detail::concat(what, ": the instances hold NaN or infinity"));
  }

  Trainee trainee_;
  BehaviourCloning<Trainee> cloning_;
  Matrix<T> chunk_actions_, agreement_actions_;
};

}  // namespace hoil::process
