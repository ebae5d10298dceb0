// The small valid files the fuzz targets start from, made with hoil's own writers: the seed
// corpora (seeds.cpp) and the base files of the structure-aware dataset target.
#pragma once

#include <cstdint>
#include <vector>

#include "hoil/data/dataset.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/trajectory.hpp"

namespace hoil::fuzz {

inline data::Episode small_episode(const data::DatasetSpec& spec, Eigen::Index steps, std::uint64_t seed) {
  data::Episode e;
  e.seed = seed;
  for (const data::View view : data::all_views) {
    if (spec.has(view)) {
      e.view(view) = Matrix<float>::Constant(static_cast<Eigen::Index>(spec.features_of(view)), steps + 1, 0.5F);
    }
  }
  if (spec.action.kind == data::ActionKind::continuous) {
    e.actions = Matrix<float>::Constant(static_cast<Eigen::Index>(spec.action.size), steps, -1.0F);
  } else {
    e.action_indices = data::ActionIndices::Constant(steps, 1);
  }
  e.rewards = data::Rewards::Constant(steps, 1.0);
  e.terminations = data::Flags::Zero(steps);
  e.truncations = data::Flags::Zero(steps);
  e.terminations[steps - 1] = 1;
  return e;
}

// Continuous: expert and learner views, one episode of 2 steps. Discrete: expert and full
// views, episodes of 1 and 2 steps.
inline data::Dataset small_dataset(data::ActionKind kind) {
  data::Dataset dataset;
  dataset.metadata = {.dataset_id = "fuzz/seed-v0", .task = "Seed", .seed = 1, .policy = "seed", .settings = "",
                      .hoil_version = ""};
  if (kind == data::ActionKind::continuous) {
    dataset.spec = {.features = {3, 2, 0}, .action = {kind, 2}};
    dataset.episodes.push_back(small_episode(dataset.spec, 2, 11));
  } else {
    dataset.spec = {.features = {2, 0, 3}, .action = {kind, 3}};
    dataset.episodes.push_back(small_episode(dataset.spec, 1, 12));
    dataset.episodes.push_back(small_episode(dataset.spec, 2, 13));
  }
  return dataset;
}

}  // namespace hoil::fuzz
