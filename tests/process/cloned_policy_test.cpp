// ClonedPolicy (hoil/process/cloned_policy.hpp), the policy LBC's teacher on the arcade games is:
// it clones a known rule from labels that are random half the time (as pi_1's are) and then
// follows the rule on samples it never saw, far above chance, also from data in chunks; act() is the head's mode of the
// network on the scaled inputs, the same in passes (one, or several on a screen-sized input) as column by
// column; bad instances are refused.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "check.hpp"
#include "hoil/core/random.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/process/cloned_policy.hpp"
#include "hoil/rl/policy_head.hpp"

namespace {

using namespace hoil;
constexpr std::size_t features = 4, action_count = 3;
using Net = nn::Mlp<float, nn::Tanh, features, 32, action_count>;
using Policy = process::ClonedPolicy<Net, rl::CategoricalHead<float, action_count>>;

// The rule: the action is the index of the largest of the first three features.
int rule(const Matrix<float>& instances, Eigen::Index c) {
  Eigen::Index best = 0;
  instances.col(c).head(action_count).maxCoeff(&best);
  return int(best);
}

// Instances of features in [0, 255) (pixels) and the rule's action, replaced by a uniformly random
// one with probability `epsilon`.
Matrix<float> instances(Eigen::Index n, double epsilon, std::uint64_t seed) {
  Rng rng(seed);
  Matrix<float> m(Eigen::Index(features + 1), n);
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = 0; r < Eigen::Index(features); ++r) m(r, c) = float(rng.below(255));
    m(Eigen::Index(features), c) = float(rng.uniform() < epsilon ? int(rng.below(action_count)) : rule(m, c));
  }
  return m;
}

void clones_the_rule_from_noisy_labels() {
  const Matrix<float> training = instances(4096, 0.5, 1), unseen = instances(2048, 0.0, 2);
  Policy policy(3, 1.0f / 255.0f);
  const double untrained = policy.agreement(unseen);
  const double loss = policy.clone(training, 30);
  const double trained = policy.agreement(unseen);
  std::printf("agreement with the rule on unseen samples: %.3f untrained, %.3f after cloning (loss %.3f)\n", untrained,
              trained, loss);
  HOIL_CHECK_MSG(trained > 0.85, "the cloned policy does not follow the rule on unseen samples");
  HOIL_CHECK_MSG(trained > untrained + 0.3, "cloning did not move the policy towards the rule");
  // Half the training labels are random, so agreement with them is bounded by 1 - 0.5 * 2/3.
  HOIL_CHECK(policy.agreement(training) < 0.75);
  Policy again(3, 1.0f / 255.0f);
  HOIL_CHECK_MSG(again.clone(training, 30) == loss, "the same seeds did not give the same cloning");
}

// The same data and passes in four chunks, each cloned in turn (as hoil-atari streams pi_1's play
// to LBC's teacher).
void clones_chunk_by_chunk() {
  const Matrix<float> training = instances(4096, 0.5, 1), unseen = instances(2048, 0.0, 2);
  Policy policy(3, 1.0f / 255.0f);
  for (Eigen::Index first = 0; first < training.cols(); first += 1024) policy.clone(training.middleCols(first, 1024), 30);
  const double trained = policy.agreement(unseen);
  std::printf("agreement with the rule on unseen samples after four chunks: %.3f\n", trained);
  HOIL_CHECK_MSG(trained > 0.85, "the policy cloned chunk by chunk does not follow the rule on unseen samples");
}

// On F features, n columns: act() on all at once (in passes of inference_chunk) and column by
// column both give the network's argmax on the scaled inputs.
template <std::size_t F>
void acts_on_scaled_inputs_in_passes(Eigen::Index n) {
  using WideNet = nn::Mlp<float, nn::Tanh, F, 32, action_count>;
  using WidePolicy = process::ClonedPolicy<WideNet, rl::CategoricalHead<float, action_count>>;
  Rng rng(5);
  Matrix<float> observations(static_cast<Eigen::Index>(F), n);
  for (Eigen::Index i = 0; i < observations.size(); ++i) observations.data()[i] = float(rng.below(255));
  WidePolicy policy(7, 0.5f);
  Matrix<float> all, one;
  policy.act(observations, all);
  HOIL_CHECK(all.rows() == 1 && all.cols() == n);
  WideNet net = policy.network();  // untrained
  bool same = true;
  for (Eigen::Index c = 0; c < observations.cols(); ++c) {
    const Matrix<float> scaled = observations.col(c) * 0.5f;
    Eigen::Index best = 0;
    net.forward(scaled).col(0).maxCoeff(&best);
    policy.act(observations.col(c), one);
    same = same && one(0, 0) == float(best) && all(0, c) == float(best);
  }
  HOIL_CHECK_MSG(same, "act() on " + std::to_string(F) + " features is not the argmax of the network on the scaled "
                       "inputs, or its passes change it");
}

void bad_instances_are_refused() {
  Policy policy(1, 1.0f);
  Matrix<float> good = instances(8, 0.0, 6);
  HOIL_CHECK_THROWS(invalid_argument, policy.clone(good.topRows(4), 1), "instance rows (the view's features, then the action's)");
  HOIL_CHECK_THROWS(invalid_argument, policy.clone(Matrix<float>(5, 0), 1), "ClonedPolicy::clone: no instances");
  good(2, 3) = std::numeric_limits<float>::quiet_NaN();
  HOIL_CHECK_THROWS(invalid_argument, policy.agreement(good), "ClonedPolicy::agreement: the instances hold NaN");
  Matrix<float> actions;
  HOIL_CHECK_THROWS(invalid_argument, policy.act(Matrix<float>(3, 2), actions), "ClonedPolicy::act: observation rows");
  HOIL_CHECK_THROWS(invalid_argument, Policy(1, 0.0f), "input_scale must be positive");
  // Regression: an action outside the head's indices was read and written past the logits, and
  // a fractional one truncated; both are refused before any step.
  for (const float bad : {3.0f, -1.0f, 1.5f, 100000.0f}) {
    Matrix<float> labelled = instances(8, 0.0, 6);
    labelled(Eigen::Index(features), 5) = bad;
    Policy target(1, 1.0f);
    const std::vector<float> before(target.network().parameters().begin(), target.network().parameters().end());
    HOIL_CHECK_THROWS(invalid_argument, target.clone(labelled, 1), "of pair 5 is not an action index in [0, 3)");
    HOIL_CHECK_MSG(std::ranges::equal(before, target.network().parameters()), "a refused cloning changed the policy");
  }
}

}  // namespace

int main() {
  return hoil::test::run("cloned policy", [] {
    clones_the_rule_from_noisy_labels();
    clones_chunk_by_chunk();
    acts_on_scaled_inputs_in_passes<features>(600);  // one pass
    // A screen-sized input: passes of 64 (inference_passes.hpp), so 150 columns take three.
    static_assert(process::ClonedPolicy<nn::Mlp<float, nn::Tanh, 4096, 32, action_count>,
                                        rl::CategoricalHead<float, action_count>>::inference_chunk == 64);
    acts_on_scaled_inputs_in_passes<4096>(150);
    bad_instances_are_refused();
  });
}
