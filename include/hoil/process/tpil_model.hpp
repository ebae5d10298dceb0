// TPIL's networks (third-person imitation learning, Stadie et al. 2017; DESIGN.md "Baselines"): a
// shared encoder whose features feed a class head (expert-like or not) and, through a
// gradient-reversal layer, a domain head (which view the features came from).
//
// One encoder for two views of different sizes: each view has its own input layer, E_E on O_E
// instances and E_L on O_L instances, into one shared trunk S, so the features are
// f = S(E_v(x)). Nothing in f says which input layer made it. Zero-padding both views to one
// width, or appending a view flag, would hand the domain head its answer (the flag, or which
// entries are zero) and leave the encoder nothing it could confuse; here the two input layers
// must learn codes that the trunk makes alike. Instances are (view; action), as every
// discriminator of the process takes them, each view standardised by fixed statistics of its
// reference data, except an action index that an input layer one-hot codes.
//
// Signs (DESIGN.md): sigmoid(class logit) is the probability of the expert-like class;
// sigmoid(domain logit) the probability that the features came from O_L, so a domain output
// > 0.5 on one of pi_2's samples means that the domain head sees through the encoder (the
// appendix's query condition).
//
// learn(): one Adam step of the class loss  mean_pos softplus(-zc) + mean_neg softplus(zc)  and
// the domain loss  mean_{O_L} softplus(-zd) + mean_{O_E} softplus(zd).  Each head descends its
// own loss; the encoder descends  class loss - factor * domain loss,  the reversal layer at the
// domain head's input turning the domain loss's gradient round.
// align(): one Adam step of E_L on paired views of the same samples,
//   mean over pairs and features of (f_L - f_E)^2 / 2,
// with f_E held fixed: the O_E side stays where the class loss on the demonstrations put it (so
// the term cannot pull both views onto one point), and the O_L input layer learns to reach it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/gradient_reversal.hpp"
#include "hoil/nn/one_hot.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/nn/sequential.hpp"
#include "hoil/process/probabilities.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace hoil::process {

namespace detail {
// Whether a network's first layer is a gradient reversal.
template <typename Net>
struct starts_with_reversal : std::false_type {};
template <typename Input, typename T, std::size_t N, typename Factor, typename... Rest>
struct starts_with_reversal<nn::Sequential<Input, nn::GradientReversal<T, N, Factor>, Rest...>> : std::true_type {};
}  // namespace detail

// Networks: tpil_expert_input (E_E), tpil_learner_input (E_L), tpil_trunk (S), tpil_class_head
// and tpil_domain_head (whose first layer is nn::GradientReversal), as in DefaultNetworks.
template <typename Networks>
class TpilModel {
  using ExpertInput = typename Networks::tpil_expert_input;
  using LearnerInput = typename Networks::tpil_learner_input;
  using Trunk = typename Networks::tpil_trunk;
  using ClassHead = typename Networks::tpil_class_head;
  using DomainHead = typename Networks::tpil_domain_head;
  static_assert(check_network<ExpertInput>() && check_network<LearnerInput>() && check_network<Trunk>() &&
                check_network<ClassHead>() && check_network<DomainHead>());
  static_assert(ExpertInput::output_size == Trunk::input_size && LearnerInput::output_size == Trunk::input_size,
                "hoil::process::TpilModel: both views' input layers feed the shared trunk");
  static_assert(ClassHead::input_size == Trunk::output_size && DomainHead::input_size == Trunk::output_size,
                "hoil::process::TpilModel: both heads read the trunk's features");
  static_assert(ClassHead::output_size == 1 && DomainHead::output_size == 1,
                "hoil::process::TpilModel: each head outputs one logit");
  static_assert(detail::starts_with_reversal<DomainHead>::value,
                "hoil::process::TpilModel: the domain head must start with nn::GradientReversal, through which "
                "the encoder learns to confuse it");

public:
  using T = typename Trunk::scalar_type;
  static constexpr std::size_t expert_instance_size = ExpertInput::input_size;
  static constexpr std::size_t learner_instance_size = LearnerInput::input_size;

  struct Losses {
    T class_loss;
    T domain_loss;
  };

  // `expert_reference` (instances, one column each, in parts taken as one batch) and
  // `learner_reference` fix the views' standardisation.
  TpilModel(std::uint64_t seed, double learning_rate, std::span<const MatrixRef<T>> expert_reference,
            const Matrix<T>& learner_reference)
      : expert_input_(Rng::derive(seed, 0).next()),
        learner_input_(Rng::derive(seed, 1).next()),
        trunk_(Rng::derive(seed, 2).next()),
        class_head_(Rng::derive(seed, 3).next()),
        domain_head_(Rng::derive(seed, 4).next()),
        expert_input_optimizer_(ExpertInput::parameter_count, {.learning_rate = learning_rate}),
        learner_input_optimizer_(LearnerInput::parameter_count, {.learning_rate = learning_rate}),
        trunk_optimizer_(Trunk::parameter_count, {.learning_rate = learning_rate}),
        class_head_optimizer_(ClassHead::parameter_count, {.learning_rate = learning_rate}),
        domain_head_optimizer_(DomainHead::parameter_count, {.learning_rate = learning_rate}),
        expert_normalizer_(expert_instance_size),
        learner_normalizer_(learner_instance_size) {
    expert_normalizer_.update(expert_reference);
    learner_normalizer_.update(learner_reference);
  }

  // Class logits of O_L instances (kept until the next forward).
  const Matrix<T>& class_logits(const MatrixRef<T>& learner_instances) {
    return class_head_.forward(learner_features(learner_instances));
  }

  // sigmoid of the domain logits of O_L instances.
  void domain_probabilities(const MatrixRef<T>& learner_instances, std::vector<float>& out) {
    sigmoid_probabilities(domain_head_.forward(learner_features(learner_instances)), out);
  }

  // The gradients of the class and domain losses (replacing every network's) for `expert_instances`
  // (O_E), whose first `demonstrations` columns are the class's positives, and `learner_instances`
  // (O_L); every other column is a class negative. Returns both losses.
  Losses gradients(const MatrixRef<T>& expert_instances, std::size_t demonstrations, const MatrixRef<T>& learner_instances) {
    namespace hl = hoil::loss;
    const auto ne = std::size_t(expert_instances.cols()), nl = std::size_t(learner_instances.cols()), n = ne + nl;
    if (demonstrations == 0 || demonstrations > ne || nl == 0) {
      throw invalid_argument(hoil::detail::concat("TPIL: a step needs demonstrations among the O_E instances and O_L ",
                                                  "instances; got ", demonstrations, " demonstrations, ", ne,
                                                  " O_E and ", nl, " O_L instances"));
    }
    const Matrix<T>& features = encode(expert_instances, learner_instances);
    const Matrix<T>& zc = class_head_.forward(features);
    const Matrix<T>& zd = domain_head_.forward(features);
    class_gradient_.resize(n);
    domain_gradient_.resize(n);
    const std::span<T> dc(class_gradient_), dd(domain_gradient_);
    const std::size_t d = demonstrations;
    Losses losses{};
    losses.class_loss =
        hl::gail_discriminator_objective(hl::logits<0>(std::span(zc.data(), d), dc.first(d), "TPIL class head on demonstrations"),
                                         hl::logits<1>(std::span(zc.data() + d, n - d), dc.subspan(d),
                                                       "TPIL class head on the other samples"))
            .evaluate();
    losses.domain_loss =
        hl::gail_discriminator_objective(hl::logits<0>(std::span(zd.data() + ne, nl), dd.subspan(ne), "TPIL domain head on O_L"),
                                         hl::logits<1>(std::span(zd.data(), ne), dd.first(ne), "TPIL domain head on O_E"))
            .evaluate();
    zero_gradients();
    feature_gradient_ = class_head_.backward_to_input(Eigen::Map<const Matrix<T>>(dc.data(), 1, Eigen::Index(n)));
    feature_gradient_ += domain_head_.backward_to_input(Eigen::Map<const Matrix<T>>(dd.data(), 1, Eigen::Index(n)));
    const Matrix<T>& hidden_gradient = trunk_.backward_to_input(feature_gradient_);
    expert_input_.backward(hidden_gradient.leftCols(Eigen::Index(ne)));
    learner_input_.backward(hidden_gradient.rightCols(Eigen::Index(nl)));
    return losses;
  }

  Losses learn(const MatrixRef<T>& expert_instances, std::size_t demonstrations, const MatrixRef<T>& learner_instances) {
    const Losses losses = gradients(expert_instances, demonstrations, learner_instances);
    expert_input_optimizer_.step(expert_input_.parameters(), expert_input_.gradients());
    learner_input_optimizer_.step(learner_input_.parameters(), learner_input_.gradients());
    trunk_optimizer_.step(trunk_.parameters(), trunk_.gradients());
    class_head_optimizer_.step(class_head_.parameters(), class_head_.gradients());
    domain_head_optimizer_.step(domain_head_.parameters(), domain_head_.gradients());
    return losses;
  }

  // The alignment loss's gradient (into E_L; every other network's gradient is zero) for
  // paired views: column k of both matrices is one sample. Returns the loss.
  T alignment_gradients(const MatrixRef<T>& learner_instances, const MatrixRef<T>& expert_instances) {
    namespace hl = hoil::loss;
    require_size("TPIL: O_E views of the paired O_L instances", std::size_t(expert_instances.cols()),
                 std::size_t(learner_instances.cols()));
    standardize<ExpertInput>(expert_normalizer_, expert_instances, normalized_expert_);
    target_ = trunk_.forward(expert_input_.forward(normalized_expert_));  // f_E, held fixed
    const Matrix<T>& features = learner_features(learner_instances);
    alignment_gradient_.resize(features.rows(), features.cols());
    const T loss = hl::mean(hl::value_error(hl::logits<0>(features, alignment_gradient_, "TPIL O_L features of paired views"),
                                            target_))
                       .evaluate();
    zero_gradients();
    learner_input_.backward(trunk_.backward_to_input(alignment_gradient_));
    trunk_.zero_gradients();  // the trunk only passes the gradient on
    return loss;
  }

  T align(const MatrixRef<T>& learner_instances, const MatrixRef<T>& expert_instances) {
    const T loss = alignment_gradients(learner_instances, expert_instances);
    learner_input_optimizer_.step(learner_input_.parameters(), learner_input_.gradients());
    return loss;
  }

  [[nodiscard]] ExpertInput& expert_input() noexcept { return expert_input_; }
  [[nodiscard]] LearnerInput& learner_input() noexcept { return learner_input_; }
  [[nodiscard]] Trunk& trunk() noexcept { return trunk_; }
  [[nodiscard]] ClassHead& class_head() noexcept { return class_head_; }
  [[nodiscard]] DomainHead& domain_head() noexcept { return domain_head_; }

  // For checkpoints: the five networks with their optimizers (the standardisations are fixed by
  // the constructor's references).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    nn::write_trained(writer, p + "expert_input/", expert_input_, expert_input_optimizer_);
    nn::write_trained(writer, p + "learner_input/", learner_input_, learner_input_optimizer_);
    nn::write_trained(writer, p + "trunk/", trunk_, trunk_optimizer_);
    nn::write_trained(writer, p + "class_head/", class_head_, class_head_optimizer_);
    nn::write_trained(writer, p + "domain_head/", domain_head_, domain_head_optimizer_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    auto expert_input = nn::read_trained(reader, p + "expert_input/", expert_input_, expert_input_optimizer_);
    auto learner_input = nn::read_trained(reader, p + "learner_input/", learner_input_, learner_input_optimizer_);
    auto trunk = nn::read_trained(reader, p + "trunk/", trunk_, trunk_optimizer_);
    auto class_head = nn::read_trained(reader, p + "class_head/", class_head_, class_head_optimizer_);
    auto domain_head = nn::read_trained(reader, p + "domain_head/", domain_head_, domain_head_optimizer_);
    expert_input.commit(expert_input_, expert_input_optimizer_);
    learner_input.commit(learner_input_, learner_input_optimizer_);
    trunk.commit(trunk_, trunk_optimizer_);
    class_head.commit(class_head_, class_head_optimizer_);
    domain_head.commit(domain_head_, domain_head_optimizer_);
  }

private:
  // Features of O_E and O_L instances, in that column order, in one trunk pass.
  const Matrix<T>& encode(const MatrixRef<T>& expert_instances, const MatrixRef<T>& learner_instances) {
    const Eigen::Index ne = expert_instances.cols(), nl = learner_instances.cols();
    hidden_.resize(Eigen::Index(Trunk::input_size), ne + nl);
    standardize<ExpertInput>(expert_normalizer_, expert_instances, normalized_expert_);
    hidden_.leftCols(ne) = expert_input_.forward(normalized_expert_);
    standardize<LearnerInput>(learner_normalizer_, learner_instances, normalized_learner_);
    hidden_.rightCols(nl) = learner_input_.forward(normalized_learner_);
    return trunk_.forward(hidden_);
  }

  const Matrix<T>& learner_features(const MatrixRef<T>& learner_instances) {
    standardize<LearnerInput>(learner_normalizer_, learner_instances, normalized_learner_);
    return trunk_.forward(learner_input_.forward(normalized_learner_));
  }

  // Instances standardised for the input layer `Net`; a class index in their last row (an
  // action the layer one-hot codes, nn/one_hot.hpp) is passed as it is.
  template <typename Net>
  static void standardize(const rl::RunningNormalizer<T>& normalizer, const MatrixRef<T>& instances, Matrix<T>& out) {
    normalizer.normalize(instances, out);
    if constexpr (nn::last_input_row_is_class_index<Net>) out.bottomRows(1) = instances.bottomRows(1);
  }

  void zero_gradients() noexcept {
    expert_input_.zero_gradients();
    learner_input_.zero_gradients();
    trunk_.zero_gradients();
    class_head_.zero_gradients();
    domain_head_.zero_gradients();
  }

  ExpertInput expert_input_;
  LearnerInput learner_input_;
  Trunk trunk_;
  ClassHead class_head_;
  DomainHead domain_head_;
  nn::Adam<T> expert_input_optimizer_, learner_input_optimizer_, trunk_optimizer_, class_head_optimizer_,
      domain_head_optimizer_;
  rl::RunningNormalizer<T> expert_normalizer_, learner_normalizer_;
  // One standardised batch per view: a shared one would change size (screens, then RAM) twice a step.
  Matrix<T> normalized_expert_, normalized_learner_, hidden_, feature_gradient_, target_, alignment_gradient_;
  std::vector<T> class_gradient_, domain_gradient_;
};

}  // namespace hoil::process
