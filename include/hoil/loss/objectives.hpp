// The objectives the algorithms minimise, written with the terms of this folder. Sign convention
// (DESIGN.md): sigmoid of a discriminator logit is the probability of the positive,
// expert-like class; the paper's eqs. 5 and 9 name the classes the other way round.
#pragma once

#include <type_traits>

#include "hoil/loss/bce.hpp"
#include "hoil/loss/expression.hpp"
#include "hoil/loss/importance_weights.hpp"
#include "hoil/loss/leaves.hpp"
#include "hoil/loss/ppo_terms.hpp"
#include "hoil/loss/rejection.hpp"
#include "hoil/loss/weighting.hpp"

namespace hoil::loss {

// GAIL's discriminator (eq. 1): positives (initial data for D2, or demonstrations when the views
// agree) against the learner's samples, unweighted:
//   mean_pos softplus(-z) + mean_neg softplus(z).
template <leaf Pos, leaf Neg>
auto gail_discriminator_objective(const Pos& positives, const Neg& negatives) {
  return mean(bce(positives, class_label::positive)) + mean(bce(negatives, class_label::negative));
}

// IW (GAIL with importance weighting, paper section 5.1; eq. 9 without rejection): the positives'
// cross-entropies weighted by w = normalised min(exp(z1), bound) from D1's logits on their O_E view:
//   mean_pos w softplus(-z) + mean_neg softplus(z).
template <leaf Pos, leaf Neg, typename D1Batch>
auto iw_discriminator_objective(const Pos& positives, const Neg& negatives, const D1Batch& d1_positive_logits,
                                double weight_bound = default_weight_bound) {
  return mean(importance_weights(d1_positive_logits, weight_bound) * bce(positives, class_label::positive)) +
         mean(bce(negatives, class_label::negative));
}

// Pretraining on O_E (Algorithm 1): D1 by eq. 5 and g1 by eq. 17, "respectively". Positives are
// the demonstrations, negatives the initial data. g1's rejection loss reads D1's per-sample
// cross-entropy as a constant, so D1's gradient is eq. 5's alone and g1's is eq. 17's alone.
template <leaf D1Demo, leaf D1Initial, leaf G1Demo, leaf G1Initial>
auto iwre_d1_g1_objective(const D1Demo& d1_demonstrations, const D1Initial& d1_initial, const G1Demo& g1_demonstrations,
                          const G1Initial& g1_initial,
                          const rejection_options<typename D1Demo::scalar>& rejection = {}) {
  const auto eq5 = mean(bce(d1_demonstrations, class_label::positive)) + mean(bce(d1_initial, class_label::negative));
  const auto eq17 = rejection_loss(rejection, covered(bce(detach(d1_demonstrations), class_label::positive), g1_demonstrations),
                                   covered(bce(detach(d1_initial), class_label::negative), g1_initial));
  return eq5 + eq17;
}

template <std::floating_point T>
struct iwre_d2_options {
  double weight_bound = default_weight_bound;  // clip bound of alpha = exp(z1)
  rejection_options<T> rejection = {};
};

// Training on O_L (Algorithm 2): D2 by eqs. 9 and 17 together, g2 by eq. 17. Positives are the
// initial data, weighted by w = normalised min(exp(z1), bound) from D1's logits on their O_E view;
// negatives are pi_2's samples, unweighted. Eq. 17's per-sample losses are eq. 9's, so D2 also
// learns from the covered risk, and the coverage counts both segments (m = n_pos + n_neg):
//   mean_pos w softplus(-z2) + mean_neg softplus(z2)
//     + [sum_pos w softplus(-z2) g + sum_neg softplus(z2) g] / sum g + lambda max(0, c - mean g)^2.
// The weights are constants (no gradient to D1).
template <leaf D2Initial, leaf D2Learner, leaf G2Initial, leaf G2Learner, typename D1Batch>
auto iwre_d2_g2_objective(const D2Initial& d2_initial, const D2Learner& d2_learner, const G2Initial& g2_initial,
                          const G2Learner& g2_learner, const D1Batch& d1_initial,
                          const iwre_d2_options<typename D2Initial::scalar>& options = {}) {
  const auto weights = importance_weights(d1_initial, options.weight_bound);
  const auto positive = weights * bce(d2_initial, class_label::positive);
  const auto negative = bce(d2_learner, class_label::negative);
  // = mean(positive) + mean(negative) + rejection_loss(...), in one term so that each sample's
  // weighted cross-entropy is computed once per pass.
  return means_plus_rejection_loss(options.rejection, covered(positive, g2_initial), covered(negative, g2_learner));
}

template <std::floating_point T>
struct ppo_options {
  double clip = 0.2;                 // epsilon of the clipped surrogate
  double value_coefficient = 0.5;    // weight of the value loss
  double entropy_coefficient = 0.0;  // weight of the entropy bonus (baselines' MuJoCo default)
};

// PPO's loss: clipped surrogate + c_v * value error - c_H * entropy, each a batch mean.
template <leaf LogP, leaf Values, leaf Entropies, typename Old, typename Adv, typename Returns>
auto ppo_objective(const LogP& new_logp, const Old& old_logp, const Adv& advantages, const Values& values,
                   const Returns& returns, const Entropies& entropies,
                   const ppo_options<typename LogP::scalar>& options = {}) {
  return mean(ppo_surrogate(new_logp, old_logp, advantages, options.clip)) +
         options.value_coefficient * mean(value_error(values, returns)) +
         options.entropy_coefficient * mean(entropy_loss(entropies));
}

}  // namespace hoil::loss
