// The policies an adversarial HOIL algorithm is composed of (paper table tab:contender and
// section 5.1), each a small type the learner reads at compile time:
//   weighting  NoWeighting | ImportanceWeighting   D2's positives weighted by alpha = exp(z1)?
//   rejection  NoRejection | SelectiveRejection    g2 trained with D2 by eq. 17?
//   query      NeverQuery | RandomQuery | RejectionQuery (hoil/process/query_strategies.hpp)
//   labels     what a queried sample's O_E view is used for:
//              NoLabels                nothing is queried;
//              ExpertLikePositives     D1 > 0.5 on it makes it one of D2's positives (GAIL-Rand, IW-Rand);
//              RegionLabels            its H/O/N label from D1 and g1 goes to the query buffer, from which
//                                      D2 and g2 learn when it is full (IWRE); optionally an H sample
//                                      also joins D2's positives (LearnerSettings::adopt_latent_demonstrations).
#pragma once

#include "hoil/process/query_strategies.hpp"

namespace hoil::process {

struct NoWeighting {
  static constexpr bool importance = false;
};
struct ImportanceWeighting {
  static constexpr bool importance = true;
};

struct NoRejection {
  static constexpr bool selective = false;
};
struct SelectiveRejection {
  static constexpr bool selective = true;
};

struct NoLabels {};
struct ExpertLikePositives {};
struct RegionLabels {};

template <typename Algorithm, typename Env, typename Networks>
class AdversarialLearner;

// The adversarial family: every algorithm built from these four policies is trained by
// AdversarialLearner, one class for all of them.
template <typename Weighting, typename Rejection, typename Query, typename Labels>
struct Adversarial {
  using weighting = Weighting;
  using rejection = Rejection;
  using query = Query;
  using labels = Labels;
  template <typename Algorithm, typename Env, typename Networks>
  using learner = AdversarialLearner<Algorithm, Env, Networks>;
};

}  // namespace hoil::process
