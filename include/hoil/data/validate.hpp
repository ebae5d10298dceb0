// The rules an episode keeps, checked in one place for both directions: the writer refuses to
// store an episode that breaks one (invalid_argument), the reader refuses a file whose episode
// breaks one (file_error). Messages use the on-disk names and the on-disk index order [t][j]
// (step, feature), so that a message about a file can be followed in h5py.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "hoil/core/error.hpp"
#include "hoil/data/dataset.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/trajectory.hpp"

namespace hoil::data {

// What is wrong with an episode: `where` is a dataset path inside the episode group
// ("observations/expert", "terminations"), `what` says how. Empty `what` means nothing is wrong.
struct Problem {
  std::string where;
  std::string what;

  [[nodiscard]] explicit operator bool() const noexcept { return !what.empty(); }
};

namespace detail {

inline Problem shape_problem(std::string where, const auto& array, Eigen::Index rows, Eigen::Index cols) {
  if (array.rows() == rows && array.cols() == cols) return {};
  // Report the shape as stored on disk (rows and columns swapped back from Eigen's layout).
  return {std::move(where), hoil::detail::concat("has shape (", array.cols(), ", ", array.rows(),
                                                 "), expected (", cols, ", ", rows, ")")};
}

inline Problem length_problem(std::string where, Eigen::Index size, Eigen::Index expected) {
  if (size == expected) return {};
  return {std::move(where), hoil::detail::concat("has shape (", size, ",), expected (", expected, ",)")};
}

inline Problem finite_problem(std::string where, const Matrix<float>& values) {
  for (Eigen::Index t = 0; t < values.cols(); ++t) {
    for (Eigen::Index j = 0; j < values.rows(); ++j) {
      if (!std::isfinite(values(j, t))) {
        return {std::move(where),
                hoil::detail::concat("[", t, "][", j, "] is ", values(j, t), "; every value must be finite")};
      }
    }
  }
  return {};
}

inline Problem flag_problem(std::string where, const Flags& flags) {
  for (Eigen::Index t = 0; t < flags.size(); ++t) {
    if (flags[t] > 1) {
      return {std::move(where), hoil::detail::concat("[", t, "] is ", static_cast<int>(flags[t]),
                                                     "; a flag is 0 or 1")};
    }
  }
  return {};
}

inline Problem absent_problem(std::string where, Eigen::Index size) {
  if (size == 0) return {};
  return {std::move(where), "holds data the dataset's spec says is absent"};
}

}  // namespace detail

// The first rule `episode` breaks under `spec`, or an empty Problem.
[[nodiscard]] inline Problem find_problem(const Episode& episode, const DatasetSpec& spec) {
  using detail::shape_problem;
  const Eigen::Index steps = episode.steps();
  if (steps < 1) return {"rewards", "is empty; an episode has at least one step"};
  for (const View view : all_views) {
    const std::string where = hoil::detail::concat("observations/", name(view));
    const Matrix<float>& values = episode.view(view);
    if (!spec.has(view)) {
      if (Problem p = detail::absent_problem(where, values.size())) return p;
      continue;
    }
    const auto features = static_cast<Eigen::Index>(spec.features_of(view));
    if (Problem p = shape_problem(where, values, features, steps + 1)) return p;
    if (Problem p = detail::finite_problem(where, values)) return p;
  }
  const auto action_size = static_cast<Eigen::Index>(spec.action.size);
  if (spec.action.kind == ActionKind::continuous) {
    if (Problem p = detail::absent_problem("action indices", episode.action_indices.size())) return p;
    if (Problem p = shape_problem("actions", episode.actions, action_size, steps)) return p;
    if (Problem p = detail::finite_problem("actions", episode.actions)) return p;
  } else {
    if (Problem p = detail::absent_problem("continuous actions", episode.actions.size())) return p;
    if (Problem p = detail::length_problem("actions", episode.action_indices.size(), steps)) return p;
    for (Eigen::Index t = 0; t < steps; ++t) {
      if (const std::int64_t a = episode.action_indices[t]; a < 0 || a >= action_size) {
        return {"actions", hoil::detail::concat("[", t, "] is ", a, ", outside 0 .. ", action_size - 1)};
      }
    }
  }
  for (Eigen::Index t = 0; t < steps; ++t) {
    if (!std::isfinite(episode.rewards[t])) {
      return {"rewards", hoil::detail::concat("[", t, "] is ", episode.rewards[t], "; every value must be finite")};
    }
  }
  if (Problem p = detail::length_problem("terminations", episode.terminations.size(), steps)) return p;
  if (Problem p = detail::length_problem("truncations", episode.truncations.size(), steps)) return p;
  if (Problem p = detail::flag_problem("terminations", episode.terminations)) return p;
  if (Problem p = detail::flag_problem("truncations", episode.truncations)) return p;
  // An episode is one reset to one end: no earlier step may end it, and its last step must.
  for (Eigen::Index t = 0; t + 1 < steps; ++t) {
    if (episode.terminations[t] != 0 || episode.truncations[t] != 0) {
      return {episode.terminations[t] != 0 ? "terminations" : "truncations",
              hoil::detail::concat("[", t, "] ends the episode before its last step ", steps - 1)};
    }
  }
  if (episode.terminations[steps - 1] == 0 && episode.truncations[steps - 1] == 0) {
    return {"terminations", hoil::detail::concat("[", steps - 1, "]: the last step neither terminates "
                                                 "nor truncates the episode")};
  }
  return {};
}

// Throws invalid_argument naming the episode and the field unless `dataset` is consistent: a
// valid spec, and every episode keeps every rule of find_problem.
inline void check(const Dataset& dataset) {
  check(dataset.spec);
  for (std::size_t i = 0; i < dataset.episodes.size(); ++i) {
    if (const Problem p = find_problem(dataset.episodes[i], dataset.spec)) {
      throw invalid_argument(hoil::detail::concat("dataset episode ", i, ": ", p.where, ": ", p.what));
    }
  }
}

}  // namespace hoil::data
