// A binary classifier on instances (one column each) as the HOIL process uses them: a network
// with one logit output, its Adam optimiser, and a fixed standardisation of its inputs. D1, g1
// (on O_E) and D2, g2 (on O_L) are each one of these; what they learn is decided by the loss the
// caller evaluates on their logits (hoil/loss/objectives.hpp).
//
// Use: forward(batch) gives the logits; the caller evaluates its objective into a gradient
// w.r.t. those logits; learn(gradient) backpropagates it and takes one Adam step. logits(batch)
// and probabilities(batch) only infer, in chunks, so that a batch of any size fits in memory
// (a convolutional network's workspace grows with its batch: hundreds of bytes per pixel).
//
// Under data-parallel training (share_updates), learn() averages the gradient over the ranks
// before the step, so a classifier that starts the same on every rank stays the same.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/parallel/communicator.hpp"
#include "hoil/process/inference_passes.hpp"
#include "hoil/process/probabilities.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace hoil::process {

template <typename Net>
class Classifier {
  static_assert(check_network<Net>());
  static_assert(Net::output_size == 1, "hoil::process::Classifier: the network outputs one logit");

public:
  using T = typename Net::scalar_type;
  static_assert(std::is_same_v<typename Net::input_scalar, T>,
                "hoil::process::Classifier: the network takes real-valued instances");
  static constexpr std::size_t input_size = Net::input_size;
  // Columns per inference pass (inference_passes.hpp).
  static constexpr Eigen::Index inference_chunk = inference_columns(input_size);

  // The inputs are standardised with the statistics of `reference` (features x samples), fixed
  // from then on, so that the classifier's view of an instance never drifts.
  Classifier(std::uint64_t seed, double learning_rate, const Matrix<T>& reference)
      : Classifier(seed, learning_rate, std::span<const MatrixRef<T>>(std::array{MatrixRef<T>(reference)})) {}

  // The same with the reference in parts (features x samples each), as one batch of all their
  // columns in order.
  Classifier(std::uint64_t seed, double learning_rate, std::span<const MatrixRef<T>> reference)
      : Classifier(seed, learning_rate, statistics_of(reference)) {}

  // The same with the statistics another classifier took of the same reference
  // (input_statistics()), for classifiers of the same instances without a second pass over them.
  Classifier(std::uint64_t seed, double learning_rate, const rl::RunningNormalizer<T>& input_statistics)
      : net_(seed), optimizer_(Net::parameter_count, {.learning_rate = learning_rate}), normalizer_(input_statistics) {
    require_size("hoil::process::Classifier: input statistics' feature count", normalizer_.features(), input_size);
  }

  [[nodiscard]] const rl::RunningNormalizer<T>& input_statistics() const noexcept { return normalizer_; }

  // Logits, one column per instance (kept until the next forward). A class index in the last
  // row (an action the network one-hot codes, nn/one_hot.hpp) is passed as it is.
  const Matrix<T>& forward(const MatrixRef<T>& instances) {
    normalizer_.normalize(instances, normalized_);
    if constexpr (nn::last_input_row_is_class_index<Net>) normalized_.bottomRows(1) = instances.bottomRows(1);
    return net_.forward(normalized_);
  }

  // Every rank of `communicator` learns with this classifier from its own batches; learn()
  // steps on their mean gradient.
  void share_updates(const parallel::Communicator& communicator) noexcept { communicator_ = communicator; }

  // What a learn() call's batch is: this rank's own (the gradient is averaged over the ranks),
  // or the same on every rank (no averaging needed).
  enum class Batch { own, same_on_every_rank };

  // Backpropagates dLoss/dlogit of the last forward's batch and takes one optimiser step.
  // Collective under share_updates for Batch::own.
  void learn(std::span<const T> gradient, Batch batch = Batch::own) {
    net_.zero_gradients();
    net_.backward(Eigen::Map<const Matrix<T>>(gradient.data(), 1, Eigen::Index(gradient.size())));
    if (batch == Batch::own) communicator_.average(net_.gradients());
    optimizer_.step(net_.parameters(), net_.gradients());
  }

  // Logits of `instances` (1 x B) for inference: forward passes of at most inference_chunk
  // columns. Kept until the next call; learn() does not apply to them.
  const Matrix<T>& logits(const MatrixRef<T>& instances) {
    const Eigen::Index n = instances.cols();
    if (n <= inference_chunk) return logits_ = forward(instances);
    logits_.resize(1, n);
    for_each_inference_pass(n, inference_chunk, [&](Eigen::Index first, Eigen::Index count) {
      logits_.middleCols(first, count) = forward(instances.middleCols(first, count));
    });
    return logits_;
  }

  // sigmoid of the logits of `instances`.
  void probabilities(const MatrixRef<T>& instances, std::vector<float>& out) {
    sigmoid_probabilities(logits(instances), out);
  }

  // The next learn() steps at this fraction of the base learning rate (1 until set); the HOIL
  // learners lower it with training progress (DiscriminatorSettings::decay_learning_rate).
  void set_learning_rate_fraction(double fraction) { optimizer_.schedule().set_fraction(fraction); }
  [[nodiscard]] double learning_rate() const noexcept { return optimizer_.current_learning_rate(); }

  [[nodiscard]] Net& network() noexcept { return net_; }

  // For checkpoints: the network, its optimiser and the input statistics.
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    nn::write_parameters(writer, p + "network/", net_);
    optimizer_.save_state(writer, p + "optimizer/");
    normalizer_.save_state(writer, p + "normalizer/");
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    auto parameters = nn::read_parameters(reader, p + "network/", net_);
    auto optimizer = optimizer_;
    optimizer.load_state(reader, p + "optimizer/");
    auto normalizer = normalizer_;
    normalizer.load_state(reader, p + "normalizer/");
    nn::commit_parameters(net_, parameters);
    optimizer_ = std::move(optimizer);
    normalizer_ = std::move(normalizer);
  }

private:
  static rl::RunningNormalizer<T> statistics_of(std::span<const MatrixRef<T>> reference) {
    for (const auto& part : reference) {
      require_size("hoil::process::Classifier: reference instance size", std::size_t(part.rows()), input_size);
    }
    rl::RunningNormalizer<T> statistics(input_size);
    statistics.update(reference);
    return statistics;
  }

  Net net_;
  nn::Adam<T, nn::ProgressDecay> optimizer_;
  parallel::Communicator communicator_;
  rl::RunningNormalizer<T> normalizer_;
  Matrix<T> normalized_;
  Matrix<T> logits_;
};

}  // namespace hoil::process
