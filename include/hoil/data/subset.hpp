// Narrowing a dataset: fewer views, fewer episodes. The HOIL process hands the learner the
// demonstrations' expert view and actions only (paper §3.2); with_views drops the other views'
// data from memory, so code downstream cannot hold what it must not see.
//
// Both take the dataset by value: pass an rvalue (std::move) to narrow without copying what is
// kept, or an lvalue to keep the original.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <utility>

#include "hoil/core/error.hpp"
#include "hoil/data/dataset.hpp"
#include "hoil/data/spec.hpp"

namespace hoil::data {

// `dataset` with only `views`. Throws invalid_argument naming a view the dataset does not have.
[[nodiscard]] inline Dataset with_views(Dataset dataset, std::initializer_list<View> views) {
  for (const View view : views) {
    if (!dataset.spec.has(view)) {
      throw invalid_argument(hoil::detail::concat("with_views: the dataset has no ", name(view), " view (it holds ",
                                            describe(dataset.spec), ")"));
    }
  }
  dataset.spec = dataset.spec.only(views);
  for (Episode& episode : dataset.episodes) {
    for (const View view : all_views) {
      // Assigning an empty matrix frees the storage (resize(0, 0) would too, but says less).
      if (!dataset.spec.has(view)) episode.view(view) = Matrix<float>();
    }
  }
  return dataset;
}

// `dataset` with its first `count` episodes. Throws invalid_argument if it has fewer.
[[nodiscard]] inline Dataset first_episodes(Dataset dataset, std::size_t count) {
  if (count > dataset.episodes.size()) {
    throw invalid_argument(hoil::detail::concat("first_episodes: asked for ", count, " episodes, the dataset has ",
                                          dataset.episodes.size()));
  }
  dataset.episodes.resize(count);
  dataset.episodes.shrink_to_fit();
  return dataset;
}

}  // namespace hoil::data
