// EpisodeRecorder: builds an Episode step by step while a policy acts, as a collector does:
//
//   EpisodeRecorder recorder(spec, seed);             // after env.reset(seed)
//   recorder.observe({expert, learner, full});        // the first observation, one span per view
//   while (...) {
//     const StepResult r = env.step(action);
//     recorder.act(action, r.reward, r.terminated, r.truncated);
//     recorder.observe({...});                         // the observation the step led to
//   }
//   dataset.episodes.push_back(std::move(recorder).finish());
//
// Steps accumulate in vectors (amortised growth) and become the Episode's matrices once, at the
// end. Sizes are checked on every call; finish() checks the whole episode (validate.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/trajectory.hpp"
#include "hoil/data/validate.hpp"

namespace hoil::data {

class EpisodeRecorder {
public:
  // Throws invalid_argument if `spec` is not valid.
  EpisodeRecorder(const DatasetSpec& spec, std::uint64_t seed) : spec_(spec), seed_(seed) { check(spec_); }

  // One observation in every view of the spec, indexed by index(View); views the spec does not
  // have must be empty spans. Throws invalid_argument on a wrong size, or when an observation
  // comes where an action is due.
  void observe(const std::array<std::span<const float>, view_count>& views) {
    if (observations_ != steps_) fail("observe() called twice without act() between");
    for (const View view : all_views) {
      require_size(hoil::detail::concat("EpisodeRecorder: ", name(view), " observation size"),
                   views[index(view)].size(), spec_.features_of(view));
      auto& values = values_[index(view)];
      values.insert(values.end(), views[index(view)].begin(), views[index(view)].end());
    }
    ++observations_;
  }

  // The action taken from the last observation (continuous spec) and what the step returned.
  void act(std::span<const float> action, double reward, bool terminated, bool truncated) {
    if (spec_.action.kind != ActionKind::continuous) fail("act() with a vector on a dataset of discrete actions");
    require_size("EpisodeRecorder: action size", action.size(), spec_.action.size);
    before_act();
    actions_.insert(actions_.end(), action.begin(), action.end());
    after_act(reward, terminated, truncated);
  }

  // As above, for a discrete action.
  void act(std::int64_t action, double reward, bool terminated, bool truncated) {
    if (spec_.action.kind != ActionKind::discrete) fail("act() with an index on a dataset of continuous actions");
    before_act();
    indices_.push_back(action);
    after_act(reward, terminated, truncated);
  }

  // The recorded episode. Throws invalid_argument if it is not complete and valid (it must end
  // with an observation, on a step that terminated or truncated).
  [[nodiscard]] Episode finish() && {
    if (observations_ != steps_ + 1) fail("finish() before the observation that follows the last act()");
    Episode episode;
    episode.seed = seed_;
    const auto t = static_cast<Eigen::Index>(steps_);
    for (const View view : all_views) {
      if (!spec_.has(view)) continue;
      episode.view(view) = Eigen::Map<const Matrix<float>>(
          values_[index(view)].data(), static_cast<Eigen::Index>(spec_.features_of(view)), t + 1);
    }
    if (spec_.action.kind == ActionKind::continuous) {
      episode.actions =
          Eigen::Map<const Matrix<float>>(actions_.data(), static_cast<Eigen::Index>(spec_.action.size), t);
    } else {
      episode.action_indices = Eigen::Map<const ActionIndices>(indices_.data(), t);
    }
    episode.rewards = Eigen::Map<const Rewards>(rewards_.data(), t);
    episode.terminations = Eigen::Map<const Flags>(terminations_.data(), t);
    episode.truncations = Eigen::Map<const Flags>(truncations_.data(), t);
    if (const Problem p = find_problem(episode, spec_)) fail(hoil::detail::concat(p.where, ": ", p.what));
    return episode;
  }

  [[nodiscard]] std::size_t steps() const noexcept { return steps_; }

private:
  [[noreturn]] static void fail(const std::string& what) {
    throw invalid_argument(hoil::detail::concat("EpisodeRecorder: ", what));
  }
  void before_act() const {
    if (observations_ != steps_ + 1) fail("act() without an observation before it");
  }
  void after_act(double reward, bool terminated, bool truncated) {
    rewards_.push_back(reward);
    terminations_.push_back(terminated ? 1 : 0);
    truncations_.push_back(truncated ? 1 : 0);
    ++steps_;
  }

  DatasetSpec spec_;
  std::uint64_t seed_;
  std::array<std::vector<float>, view_count> values_;
  std::vector<float> actions_;
  std::vector<std::int64_t> indices_;
  std::vector<double> rewards_;
  std::vector<std::uint8_t> terminations_;
  std::vector<std::uint8_t> truncations_;
  std::size_t observations_ = 0;
  std::size_t steps_ = 0;
};

}  // namespace hoil::data
