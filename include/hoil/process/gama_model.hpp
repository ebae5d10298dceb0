// GAMA's networks (generative adversarial MDP alignment, Kim et al. 2020, as DESIGN.md adapts it):
// the map psi from O_L observations to O_E observations, through which pi_1 acts for pi_2, and a
// discriminator D on O_E observations that tells psi's mapped views from real ones.
//
// psi works in standardised coordinates on both sides: its input is o_L standardised by the
// reference O_L statistics, its output an O_E observation in the coordinates the reference O_E
// statistics standardise to; expert_views() turns that back into raw O_E observations for pi_1.
// D reads O_E observations in the same coordinates. D sees observations only, no actions: pi_2's
// actions are pi_1's on psi's output, so with them D could tell mapped views from real ones by
// how an action fits its view rather than by where psi puts the view.
//
// Signs, as TPIL's domain head: sigmoid(D) is the probability that an O_E observation is a mapped
// one, psi(o_L), so an output > 0.5 on one of pi_2's samples means D sees through psi (the
// appendix's query condition).
//
// discriminator step: mean_mapped softplus(-z) + mean_real softplus(z), psi held fixed.
// map step: the adversarial term mean_mapped softplus(z) (psi makes D call its views real; the
//   gradient goes through D's input, D unchanged) plus the supervised term on paired views, mean
//   over pairs and features of (psi(o_L) - o_E)^2 / 2, o_E standardised. Both weigh 1: each is a
//   mean, of a cross-entropy and of a squared error in standardised units.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hoil/core/archive.hpp"
#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/random.hpp"
#include "hoil/loss/objectives.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/serialize.hpp"
#include "hoil/process/probabilities.hpp"
#include "hoil/rl/running_normalizer.hpp"

namespace hoil::process {

// Networks: gama_map (psi, O_L observation -> O_E observation) and gama_discriminator (O_E
// observation -> one logit), as in DefaultNetworks.
template <typename Networks>
class GamaModel {
  using Map = typename Networks::gama_map;
  using Discriminator = typename Networks::gama_discriminator;
  static_assert(check_network<Map>() && check_network<Discriminator>());
  static_assert(Discriminator::input_size == Map::output_size && Discriminator::output_size == 1,
                "hoil::process::GamaModel: the discriminator reads psi's O_E observations and outputs one logit");

public:
  using T = typename Map::scalar_type;
  static constexpr std::size_t learner_size = Map::input_size;
  static constexpr std::size_t expert_size = Map::output_size;

  struct MapLosses {
    T adversarial;  // 0 without unpaired observations
    T supervised;   // 0 without pairs
  };

  // `learner_reference` and `expert_reference` (observations, one column each) fix the
  // standardisation of the two views.
  GamaModel(std::uint64_t seed, double learning_rate, const Matrix<T>& learner_reference, const Matrix<T>& expert_reference)
      : map_(Rng::derive(seed, 0).next()),
        discriminator_(Rng::derive(seed, 1).next()),
        map_optimizer_(Map::parameter_count, {.learning_rate = learning_rate}),
        discriminator_optimizer_(Discriminator::parameter_count, {.learning_rate = learning_rate}),
        learner_normalizer_(learner_size),
        expert_normalizer_(expert_size) {
    learner_normalizer_.update(learner_reference);
    expert_normalizer_.update(expert_reference);
    // The inverse of the O_E standardisation (x - mean) / sqrt(variance + epsilon).
    const double epsilon = typename rl::RunningNormalizer<T>::Settings{}.epsilon;
    expert_shift_.resize(Eigen::Index(expert_size));
    expert_scale_.resize(Eigen::Index(expert_size));
    for (std::size_t i = 0; i < expert_size; ++i) {
      expert_shift_(Eigen::Index(i)) = T(expert_normalizer_.mean(i));
      expert_scale_(Eigen::Index(i)) = T(std::sqrt(expert_normalizer_.variance(i) + epsilon));
    }
  }

  // psi(o_L) in standardised O_E coordinates (kept until the next forward).
  const Matrix<T>& map(const MatrixRef<T>& learner_observations) {
    learner_normalizer_.normalize(learner_observations, normalized_);
    return map_.forward(normalized_);
  }

  // psi(o_L) as raw O_E observations, what pi_1 acts on.
  void expert_views(const MatrixRef<T>& learner_observations, Matrix<T>& out) {
    const Matrix<T>& mapped = map(learner_observations);
    out = (mapped.array().colwise() * expert_scale_.array()).colwise() + expert_shift_.array();
  }

  // sigmoid(D(psi(o_L))).
  void mapped_probabilities(const MatrixRef<T>& learner_observations, std::vector<float>& out) {
    sigmoid_probabilities(discriminator_.forward(map(learner_observations)), out);
  }

  // D's gradient (replacing its own) for psi's views of `learner_observations` against the real
  // `expert_observations`; returns the loss.
  T discriminator_gradients(const MatrixRef<T>& learner_observations, const MatrixRef<T>& expert_observations) {
    namespace hl = hoil::loss;
    const Eigen::Index nm = learner_observations.cols(), nr = expert_observations.cols();
    if (nm == 0 || nr == 0) throw invalid_argument("GAMA: a discriminator step needs mapped and real O_E views");
    batch_.resize(Eigen::Index(expert_size), nm + nr);
    batch_.leftCols(nm) = map(learner_observations);
    expert_normalizer_.normalize(expert_observations, normalized_);
    batch_.rightCols(nr) = normalized_;
    const Matrix<T>& z = discriminator_.forward(batch_);
    discriminator_gradient_.resize(std::size_t(nm + nr));
    const std::span<T> dz(discriminator_gradient_);
    const auto m = std::size_t(nm);
    const T loss = hl::gail_discriminator_objective(hl::logits<0>(std::span(z.data(), m), dz.first(m), "GAMA D on mapped views"),
                                                    hl::logits<1>(std::span(z.data() + m, std::size_t(nr)), dz.subspan(m),
                                                                  "GAMA D on real O_E views"))
                       .evaluate();
    discriminator_.zero_gradients();
    discriminator_.backward(Eigen::Map<const Matrix<T>>(dz.data(), 1, nm + nr));
    return loss;
  }

  T learn_discriminator(const MatrixRef<T>& learner_observations, const MatrixRef<T>& expert_observations) {
    const T loss = discriminator_gradients(learner_observations, expert_observations);
    discriminator_optimizer_.step(discriminator_.parameters(), discriminator_.gradients());
    return loss;
  }

  // psi's gradient (replacing its own; D's stays zero) for the adversarial term on `unpaired`
  // O_L observations and the supervised term on pairs (column k of `paired_learner` and of
  // `paired_expert` are the two views of one sample). Either set may be empty, not both.
  MapLosses map_gradients(const MatrixRef<T>& unpaired, const MatrixRef<T>& paired_learner,
                          const MatrixRef<T>& paired_expert) {
    namespace hl = hoil::loss;
    const Eigen::Index nu = unpaired.cols(), np = paired_learner.cols();
    require_size("GAMA: O_E views of the paired O_L observations", std::size_t(paired_expert.cols()), std::size_t(np));
    if (nu + np == 0) throw invalid_argument("GAMA: a step of psi needs unpaired or paired observations");
    input_.resize(Eigen::Index(learner_size), nu + np);
    learner_normalizer_.normalize(unpaired, normalized_);
    input_.leftCols(nu) = normalized_;
    learner_normalizer_.normalize(paired_learner, normalized_);
    input_.rightCols(np) = normalized_;
    const Matrix<T>& mapped = map_.forward(input_);
    map_gradient_.resize(mapped.rows(), mapped.cols());
    MapLosses losses{T(0), T(0)};
    if (nu > 0) {
      const Matrix<T>& z = discriminator_.forward(mapped.leftCols(nu));
      adversarial_gradient_.resize(std::size_t(nu));
      losses.adversarial =
          hl::mean(hl::bce(hl::logits<0>(z, adversarial_gradient_, "GAMA D on psi's views"), hl::class_label::negative))
              .evaluate();
      discriminator_.zero_gradients();
      map_gradient_.leftCols(nu) =
          discriminator_.backward_to_input(Eigen::Map<const Matrix<T>>(adversarial_gradient_.data(), 1, nu));
      discriminator_.zero_gradients();  // D only passes the gradient on
    }
    if (np > 0) {
      paired_mapped_ = mapped.rightCols(np);
      expert_normalizer_.normalize(paired_expert, target_);
      supervised_gradient_.resize(paired_mapped_.rows(), paired_mapped_.cols());
      losses.supervised =
          hl::mean(hl::value_error(hl::logits<0>(paired_mapped_, supervised_gradient_, "GAMA psi on paired O_L views"), target_))
              .evaluate();
      map_gradient_.rightCols(np) = supervised_gradient_;
    }
    map_.zero_gradients();
    map_.backward(map_gradient_);
    return losses;
  }

  MapLosses learn_map(const MatrixRef<T>& unpaired, const MatrixRef<T>& paired_learner, const MatrixRef<T>& paired_expert) {
    const MapLosses losses = map_gradients(unpaired, paired_learner, paired_expert);
    map_optimizer_.step(map_.parameters(), map_.gradients());
    return losses;
  }

  // psi and both standardisations: with pi_1, what acting as pi_2 needs.
  void save(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    nn::write_parameters(writer, p + "map/", map_);
    learner_normalizer_.save_state(writer, p + "learner_normalizer/");
    expert_normalizer_.save_state(writer, p + "expert_normalizer/");
  }

  // For checkpoints: psi and D with their optimizers (the standardisations are fixed by the
  // constructor's references).
  void save_state(ArchiveWriter& writer, std::string_view prefix) const {
    const std::string p(prefix);
    nn::write_trained(writer, p + "map/", map_, map_optimizer_);
    nn::write_trained(writer, p + "discriminator/", discriminator_, discriminator_optimizer_);
  }
  void load_state(const ArchiveReader& reader, std::string_view prefix) {
    const std::string p(prefix);
    auto map = nn::read_trained(reader, p + "map/", map_, map_optimizer_);
    auto discriminator = nn::read_trained(reader, p + "discriminator/", discriminator_, discriminator_optimizer_);
    map.commit(map_, map_optimizer_);
    discriminator.commit(discriminator_, discriminator_optimizer_);
  }

  [[nodiscard]] Map& map_network() noexcept { return map_; }
  [[nodiscard]] Discriminator& discriminator() noexcept { return discriminator_; }

private:
  Map map_;
  Discriminator discriminator_;
  nn::Adam<T> map_optimizer_, discriminator_optimizer_;
  rl::RunningNormalizer<T> learner_normalizer_, expert_normalizer_;
  Eigen::Vector<T, Eigen::Dynamic> expert_shift_, expert_scale_;
  Matrix<T> normalized_, input_, batch_, map_gradient_, paired_mapped_, target_, supervised_gradient_;
  std::vector<T> discriminator_gradient_, adversarial_gradient_;
};

}  // namespace hoil::process
