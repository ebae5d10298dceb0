// What the HOIL process learns from (paper section 3.2): the expert's demonstrations in O_E with
// their actions, and the initial data of the auxiliary policy pi_1 with both views. Samples are
// instances x = (observation; action), one column each, as the discriminators take them.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <utility>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"
#include "hoil/data/dataset.hpp"
#include "hoil/data/validate.hpp"

namespace hoil::process {

struct HoilData {
  Matrix<float> demonstrations;   // (O_E; action) of the expert, tilde T_{pi_E}
  Matrix<float> initial_expert;   // (O_E; action) of pi_1, tilde T_{pi_1}
  Matrix<float> initial_learner;  // (O_L; action) of the same samples, bar T_{pi_1}, column for column
  // pi_1 acting deterministically on O_E: observations (columns) -> actions (columns). Needed by
  // the algorithms that use pi_1 as a teacher or act through it (LBC, GAMA); may be empty else.
  std::function<void(const Matrix<float>& expert_observations, Matrix<float>& actions)> auxiliary_policy;
};

namespace detail {
// instances() of a dataset that data::check has passed.
[[nodiscard]] inline Matrix<float> checked_instances(const data::Dataset& dataset, data::View view) {
  const Eigen::Index features = dataset.episodes.front().view(view).rows();
  if (features == 0) {
    throw invalid_argument(hoil::detail::concat("hoil::process::instances: the dataset has no ", data::name(view),
                                                " view"));
  }
  const bool discrete = dataset.episodes.front().actions.size() == 0;
  const Eigen::Index action_rows = discrete ? 1 : dataset.episodes.front().actions.rows();
  Eigen::Index columns = 0;
  for (const auto& e : dataset.episodes) columns += e.steps();
  Matrix<float> out(features + action_rows, columns);
  Eigen::Index at = 0;
  for (const auto& e : dataset.episodes) {
    const Eigen::Index t = e.steps();
    out.block(0, at, features, t) = e.view(view).leftCols(t);
    if (discrete) out.block(features, at, 1, t) = e.action_indices.cast<float>();
    else out.block(features, at, action_rows, t) = e.actions;
    at += t;
  }
  return out;
}

}  // namespace detail

// The instances (observation in `view`; action) of every step of `dataset`, one column each.
// Discrete actions become one row holding the action's index. The dataset is checked first
// (data::check: every episode's fields of the spec's shapes), since a dataset made in memory has
// not been through the reader's checks.
[[nodiscard]] inline Matrix<float> instances(const data::Dataset& dataset, data::View view) {
  if (dataset.episodes.empty()) throw invalid_argument("hoil::process::instances: the dataset has no episodes");
  data::check(dataset);
  return detail::checked_instances(dataset, view);
}

// Demonstrations from `demonstrations` (needs the expert view), initial data from `initial`
// (needs both views); each dataset checked once.
[[nodiscard]] inline HoilData hoil_data(const data::Dataset& demonstrations, const data::Dataset& initial) {
  Matrix<float> demonstration_instances = instances(demonstrations, data::View::expert);
  if (initial.episodes.empty()) throw invalid_argument("hoil::process::hoil_data: the initial data have no episodes");
  data::check(initial);
  return {.demonstrations = std::move(demonstration_instances),
          .initial_expert = detail::checked_instances(initial, data::View::expert),
          .initial_learner = detail::checked_instances(initial, data::View::learner),
          .auxiliary_policy = {}};
}

// Throws invalid_argument, naming the part, unless `data` fits an environment whose views have
// `expert_size` and `learner_size` features and whose actions take `action_rows` rows.
inline void validate(const HoilData& data, std::size_t expert_size, std::size_t learner_size, std::size_t action_rows) {
  const auto check = [](const Matrix<float>& m, std::size_t rows, const char* what) {
    if (std::size_t(m.rows()) != rows) {
      throw invalid_argument(hoil::detail::concat("HOIL data: ", what, " have ", m.rows(),
                                                  " rows, the task needs ", rows, " (observation + action)"));
    }
    if (m.cols() == 0) throw invalid_argument(hoil::detail::concat("HOIL data: no ", what));
    if (!m.allFinite()) throw invalid_argument(hoil::detail::concat("HOIL data: ", what, " hold a non-finite value"));
  };
  check(data.demonstrations, expert_size + action_rows, "demonstrations (O_E)");
  check(data.initial_expert, expert_size + action_rows, "initial data (O_E)");
  check(data.initial_learner, learner_size + action_rows, "initial data (O_L)");
  if (data.initial_expert.cols() != data.initial_learner.cols() ||
      data.initial_expert.bottomRows(Eigen::Index(action_rows)) !=
          data.initial_learner.bottomRows(Eigen::Index(action_rows))) {
    throw invalid_argument("HOIL data: the initial data's O_E and O_L instances are not the same samples");
  }
}

// `data` itself once validate() has accepted it, for a learner's member initialisers.
[[nodiscard]] inline HoilData validated(HoilData data, std::size_t expert_size, std::size_t learner_size,
                                       std::size_t action_rows) {
  validate(data, expert_size, learner_size, action_rows);
  return data;
}

// Every O_E instance of `data`, the demonstrations then the initial data, as two parts that refer
// to `data` (a copy of both is gigabytes of screens): the reference whose statistics D1, g1 and
// TPIL's O_E input layer standardise their inputs with.
[[nodiscard]] inline std::array<MatrixRef<float>, 2> expert_reference(const HoilData& data) {
  return {data.demonstrations, data.initial_expert};
}

}  // namespace hoil::process
