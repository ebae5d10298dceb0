// What a discriminator of (observation; discrete action) instances has learnt about actions: for
// each instance, the action whose logit is highest with that instance's observation, and how
// often that is the instance's own action. On the demonstrations this asks whether D1 knows what
// the expert does in a state (its preferred action is the expert's) or only which states the
// expert visits (it prefers one action everywhere, and agrees with the expert as often as that
// action's share). A diagnostic of ours, not one of the paper's; evaluation only, nothing here is
// fed to pi_2.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"

namespace hoil::process {

struct PreferredActions {
  std::vector<std::size_t> choices;     // per instance looked at, in order: the preferred action
  double agreement = 0;                 // the share whose own action is the preferred one
  std::vector<double> preferred;        // per action: the share of instances on which it is preferred
  std::vector<double> taken;            // per action: the share of instances that take it
  std::size_t ties = 0;                 // instances whose highest logit two actions or more share
  [[nodiscard]] std::size_t instances() const noexcept { return choices.size(); }
  [[nodiscard]] double most_taken() const { return taken.empty() ? 0.0 : *std::ranges::max_element(taken); }
};

namespace detail {
inline double share_alike(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, const char* what) {
  require_size(what, b.size(), a.size());
  if (a.empty()) throw invalid_argument(hoil::detail::concat(what, ": no instances"));
  std::size_t alike = 0;
  for (std::size_t i = 0; i < a.size(); ++i) alike += a[i] == b[i];
  return double(alike) / double(a.size());
}
}  // namespace detail

// The figures of PreferredActions from each looked-at instance's preferred action (`choices`,
// by a classifier or by anyone who chooses, such as a scripted expert) and its own action.
inline PreferredActions tally_preferences(std::vector<std::size_t> choices, const std::vector<std::size_t>& own_actions,
                                          std::size_t action_count, std::size_t ties = 0) {
  const double agreement = detail::share_alike(choices, own_actions, "tally_preferences: own actions");
  PreferredActions out{.choices = std::move(choices),
                       .agreement = agreement,
                       .preferred = std::vector<double>(action_count),
                       .taken = std::vector<double>(action_count),
                       .ties = ties};
  const std::vector<std::size_t>& chosen = out.choices;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (chosen[i] >= action_count || own_actions[i] >= action_count) {
      throw invalid_argument(hoil::detail::concat("tally_preferences: instance ", i, " has action ", chosen[i], " preferred and ",
                                                  own_actions[i], " taken; expected indices below ", action_count));
    }
    out.preferred[chosen[i]] += 1;
    out.taken[own_actions[i]] += 1;
  }
  for (double& share : out.preferred) share /= double(chosen.size());
  for (double& share : out.taken) share /= double(chosen.size());
  return out;
}

// How often two classifiers prefer the same action, over the same instances looked at (two
// results of preferred_actions on one sample, say D2 on pi_2's O_L views and D1 on their O_E views).
inline double preference_agreement(const PreferredActions& a, const PreferredActions& b) {
  return detail::share_alike(a.choices, b.choices, "preference_agreement: instances of the second");
}

// How many instances preferred_actions looks at by default: enough for shares within about 1%.
inline constexpr std::size_t preferred_actions_sample = 2048;

// The j-th of the m columns, evenly spaced over n (m <= n), that preferred_actions looks at.
inline Eigen::Index sampled_column(std::size_t j, std::size_t n, std::size_t m) { return Eigen::Index(j * n / m); }

// `instances`: one column each, the action's index in the last row, in [0, action_count).
// `logits(batch)` gives the classifier's logits (1 x batch.cols()) of a batch laid out as
// `instances`. At most `sample` instances are looked at, evenly spaced over the columns
// (sampled_column), in batches of `batch_columns`, each batch given to `logits` once per action
// (so that pixel instances fit in memory whatever the number of actions). Ties go to the lowest
// action index and are counted.
template <typename T, typename Logits>
PreferredActions preferred_actions(const MatrixRef<T>& instances, std::size_t action_count, Logits&& logits,
                                   std::size_t sample = preferred_actions_sample, std::size_t batch_columns = 256) {
  if (action_count < 2) throw invalid_argument("preferred_actions: needs two actions or more");
  if (instances.rows() < 2) throw invalid_argument("preferred_actions: instances need an observation and an action row");
  if (instances.cols() == 0) throw invalid_argument("preferred_actions: no instances");
  if (sample == 0 || batch_columns == 0) throw invalid_argument("preferred_actions: sample and batch_columns must be positive");
  const auto n = std::size_t(instances.cols());
  const std::size_t m = std::min(n, sample);
  const Eigen::Index action_row = instances.rows() - 1;
  std::vector<std::size_t> choices(m), own_actions(m);
  std::size_t ties = 0;
  Matrix<T> batch;
  std::vector<T> best_logit;
  std::vector<bool> tied;  // the best logit so far shared by two actions or more
  for (std::size_t first = 0; first < m; first += batch_columns) {
    const std::size_t count = std::min(batch_columns, m - first);
    batch.resize(instances.rows(), Eigen::Index(count));
    for (std::size_t j = 0; j < count; ++j) {
      const Eigen::Index column = sampled_column(first + j, n, m);
      const T action = instances(action_row, column);
      if (!(action >= 0 && action < T(action_count)) || action != T(std::size_t(action))) {
        throw invalid_argument(hoil::detail::concat("preferred_actions: instance ", column, "'s action is ", action,
                                                    "; expected an index in [0, ", action_count, ")"));
      }
      own_actions[first + j] = std::size_t(action);
      batch.col(Eigen::Index(j)) = instances.col(column);
    }
    best_logit.assign(count, T(0));
    tied.assign(count, false);
    for (std::size_t k = 0; k < action_count; ++k) {
      batch.row(action_row).setConstant(T(k));
      const Matrix<T>& z = logits(batch);
      require_size("preferred_actions: logit rows", std::size_t(z.rows()), 1);
      require_size("preferred_actions: logits", std::size_t(z.cols()), count);
      for (std::size_t j = 0; j < count; ++j) {
        const T logit = z(0, Eigen::Index(j));
        if (!std::isfinite(logit)) {
          throw numeric_error(hoil::detail::concat("preferred_actions: the logit of action ", k, " on instance ",
                                                   sampled_column(first + j, n, m), " is ", logit));
        }
        if (k == 0 || logit > best_logit[j]) {
          best_logit[j] = logit, choices[first + j] = k, tied[j] = false;
        } else if (logit == best_logit[j]) {
          tied[j] = true;
        }
      }
    }
    ties += std::size_t(std::ranges::count(tied, true));
  }
  return tally_preferences(std::move(choices), own_actions, action_count, ties);
}

}  // namespace hoil::process
