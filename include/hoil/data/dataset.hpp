// A dataset: episodes of one task in the views its spec names, with what is known of how they
// were made. The writer stores it, the reader returns it, subset.hpp narrows it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hoil/data/spec.hpp"
#include "hoil/data/trajectory.hpp"

namespace hoil::data {

struct Metadata {
  // Minari's `dataset_id` (e.g. "hopper/expert-v0"); may be empty.
  std::string dataset_id;
  // The task the episodes come from ("Hopper").
  std::string task;
  // The collection's seed (each episode also records its own reset seed).
  std::uint64_t seed = 0;
  // What chose the actions (Minari's `algorithm_name`): "PPO expert, 2M steps", "pi_1 (GAIL)".
  std::string policy;
  // Free-form text: the command line, hyper-parameters, anything a reader of the file should know.
  std::string settings;
  // The hoil version that wrote the file. The reader fills it in; the writer ignores it and
  // records its own version (layout.hpp), so a file never claims a version that did not write it.
  std::string hoil_version;
};

struct Dataset {
  Metadata metadata;
  DatasetSpec spec;
  std::vector<Episode> episodes;

  [[nodiscard]] std::uint64_t total_steps() const noexcept {
    std::uint64_t steps = 0;
    for (const Episode& episode : episodes) steps += static_cast<std::uint64_t>(episode.steps());
    return steps;
  }
};

}  // namespace hoil::data
