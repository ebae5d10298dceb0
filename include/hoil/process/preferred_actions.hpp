// What a discriminator of (observation; discrete action) instances has learnt about actions: for
// each instance, the action whose logit is highest with that instance's observation, and how
// often that is the instance's own action. On the demonstrations this asks whether D1 knows what
// the expert does in a state (its preferred action is the expert's) or only which states the
// expert visits (it prefers one action everywhere, and agrees with the expert as often as that
// action's share). Evaluation only: nothing here is fed to pi_2.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/core/matrix.hpp"

namespace hoil::process {

struct PreferredActions {
  std::size_t instances = 0;        // how many were looked at
  double agreement = 0;             // the share whose own action is the preferred one
  std::vector<double> preferred;    // per action: the share of instances that prefer it
  std::vector<double> taken;        // per action: the share of instances that take it
  [[nodiscard]] double most_taken() const { return taken.empty() ? 0.0 : *std::ranges::max_element(taken); }
};

// `instances`: one column each, the action's index in the last row, in [0, action_count).
// `logits(batch)` gives the classifier's logits (1 x batch.cols()) of a batch laid out as
// `instances`. At most `sample` instances are looked at, evenly spaced over the columns, in
// batches of `batch_columns` (times action_count) so that pixel instances fit in memory. Ties
// go to the lowest action index.
template <typename T, typename Logits>
PreferredActions preferred_actions(const MatrixRef<T>& instances, std::size_t action_count, Logits&& logits,
                                   std::size_t sample = 2048, Eigen::Index batch_columns = 256) {
  if (action_count < 2) throw invalid_argument("preferred_actions: needs two actions or more");
  if (instances.cols() == 0 || instances.rows() < 2) throw invalid_argument("preferred_actions: no instances");
  const auto n = std::size_t(instances.cols());
  const std::size_t m = std::min(n, std::max<std::size_t>(sample, 1));
  const Eigen::Index action_row = instances.rows() - 1;
  PreferredActions out{.instances = m, .preferred = std::vector<double>(action_count), .taken = std::vector<double>(action_count)};
  Matrix<T> batch;
  std::size_t agreeing = 0;
  for (std::size_t first = 0; first < m; first += std::size_t(batch_columns)) {
    const auto count = Eigen::Index(std::min<std::size_t>(std::size_t(batch_columns), m - first));
    // Column k * count + j: instance j of this batch with action k.
    batch.resize(instances.rows(), count * Eigen::Index(action_count));
    std::vector<std::size_t> taken(static_cast<std::size_t>(count));
    for (Eigen::Index j = 0; j < count; ++j) {
      const Eigen::Index column = Eigen::Index((first + std::size_t(j)) * n / m);
      const T action = instances(action_row, column);
      if (!(action >= 0 && action < T(action_count)) || action != T(std::size_t(action))) {
        throw invalid_argument(hoil::detail::concat("preferred_actions: instance ", column, "'s action is ", action,
                                                    "; expected an index in [0, ", action_count, ")"));
      }
      taken[std::size_t(j)] = std::size_t(action);
      for (std::size_t k = 0; k < action_count; ++k) {
        batch.col(Eigen::Index(k) * count + j) = instances.col(column);
        batch(action_row, Eigen::Index(k) * count + j) = T(k);
      }
    }
    const Matrix<T> z = logits(batch);
    require_size("preferred_actions: logits", std::size_t(z.cols()), std::size_t(batch.cols()));
    for (Eigen::Index j = 0; j < count; ++j) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < action_count; ++k) {
        if (z(0, Eigen::Index(k) * count + j) > z(0, Eigen::Index(best) * count + j)) best = k;
      }
      out.preferred[best] += 1;
      out.taken[taken[std::size_t(j)]] += 1;
      agreeing += best == taken[std::size_t(j)];
    }
  }
  for (double& share : out.preferred) share /= double(m);
  for (double& share : out.taken) share /= double(m);
  out.agreement = double(agreeing) / double(m);
  return out;
}

}  // namespace hoil::process
