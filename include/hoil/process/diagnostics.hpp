// The H/O/N diagnostics of the paper's appendix (eqs. H_acc .. N_per): how well pi_2's side,
// I[D2] g2 on the O_L view, agrees with the O_E side, I[D1] g1 on the hidden O_E view, over a
// batch of pi_2's samples.
//   Accuracy_X = #{label1 = X and label2 = X} / #{label1 = X},   Ratio_X = #{label1 = X} / m.
// An accuracy whose region is empty in the batch is NaN. The O_E labels come from the hidden
// view, for evaluation only: nothing computed here may reach pi_2, D2 or g2.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <ranges>
#include <span>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/process/labels.hpp"

namespace hoil::process {

struct RegionFigures {
  // Indexed by region: [0] H (latent), [1] O (observed), [2] N (non-expert).
  std::array<double, 3> accuracy{};
  std::array<double, 3> ratio{};
};

[[nodiscard]] constexpr std::size_t figure_index(Region r) noexcept {
  return r == Region::latent ? 0 : r == Region::observed ? 1 : 2;
}

// `expert_side[i]` = I[D1] g1 on sample i's O_E view, `learner_side[i]` = I[D2] g2 on its O_L view.
[[nodiscard]] inline RegionFigures region_figures(std::span<const Region> expert_side,
                                                  std::span<const Region> learner_side) {
  require_size(learner_side.size(), expert_side.size(), "region_figures: learner-side labels");
  std::array<std::size_t, 3> in_region{}, agreed{};
  for (std::size_t i = 0; i < expert_side.size(); ++i) {
    const std::size_t k = figure_index(expert_side[i]);
    ++in_region[k];
    if (learner_side[i] == expert_side[i]) ++agreed[k];
  }
  RegionFigures f;
  const auto m = static_cast<double>(expert_side.size());
  for (std::size_t k = 0; k < 3; ++k) {
    f.accuracy[k] = in_region[k] == 0 ? std::nan("") : double(agreed[k]) / double(in_region[k]);
    f.ratio[k] = m == 0 ? std::nan("") : double(in_region[k]) / m;
  }
  return f;
}

// The hidden O_E instances (view; action) of a rollout's samples, for the expert side of the
// figures: read without counting through EvaluationAccess. `actions` holds one column per handle.
template <ObservationSpace ExpertSpace, typename Source, typename T>
void hidden_expert_instances(const CoexistenceChannel<ExpertSpace, Source>& channel,
                             std::span<const ExpertViewHandle> handles,
                             const MatrixRef<T>& actions, Matrix<T>& out) {
  require_size(std::size_t(actions.cols()), handles.size(), "hidden_expert_instances: action columns");
  constexpr auto features = Eigen::Index(ExpertSpace::flat_size());
  out.resize(features + actions.rows(), actions.cols());
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const auto& view = EvaluationAccess<ExpertSpace, Source>::view(channel, handles[i]);
    std::ranges::copy(view, out.col(Eigen::Index(i)).data());
  }
  out.bottomRows(actions.rows()) = actions;
}

}  // namespace hoil::process
