// Run-time settings of the HOIL learners and what one training iteration reports. Defaults are
// the paper's appendix where it gives a value; the others say why they are what they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "hoil/loss/importance_weights.hpp"
#include "hoil/loss/rejection.hpp"
#include "hoil/nn/learning_rate.hpp"
#include "hoil/process/behaviour_cloning.hpp"
#include "hoil/process/diagnostics.hpp"
#include "hoil/process/query_budget.hpp"
#include "hoil/rl/ppo.hpp"

namespace hoil::process {

struct DiscriminatorSettings {
  double learning_rate = 3e-4;           // appendix: Adam 3e-4
  std::size_t minibatch_size = 256;      // appendix: batch 256
  // PPO iterations per pass of D over the last rollout. The appendix gives a learner:discriminator
  // update ratio of 3:1 without saying what one update is. Measured on Hopper's O_L (2M steps,
  // seeds 1-3, pi_1 at 1359, with the decay below; mean final return): with a pass every 3
  // iterations every learner reached ~1000 and then fell to ~250 by the end (IWRE 253, GAIL 257);
  // every 9: IWRE 829, GAIL 425, IW 236; every 27: IWRE 1001, GAIL 275.
  std::size_t discriminator_every = 9;
  // Appendix: "the rejection model and discriminator were updated using Adam with a decayed
  // learning rate of 3e-4". On: D (D2 and g2 in the adversarial family, AdversarialImitation's D)
  // steps at learning_rate x remaining_fraction(env steps, the run's), to zero at the end as the
  // policy's PPO does; off: constant. TPIL's and GAMA's models keep a constant rate. Measured on
  // Hopper with a pass every 3 iterations: IWRE 178 -> 253, GAIL 200 -> 257 (mean final return,
  // seeds 1-3).
  bool decay_learning_rate = true;
};

// 1 - done / total, in [0, 1]: the share of a run still ahead (PPO's linear decay to zero).
[[nodiscard]] inline double remaining_fraction(std::uint64_t done, std::uint64_t total) noexcept {
  return nn::LinearDecay{.total_steps = total}.rate(1.0, done);
}

struct LearnerSettings {
  rl::PpoSettings ppo{};
  DiscriminatorSettings discriminator{};
  // The paper reports budgets as ratios of pi_2's samples (appendix, budget figure) without
  // naming the default; 0.1 is the middle of that figure's range.
  QueryBudget budget = QueryBudget::ratio(0.1);
  double weight_bound = loss::default_weight_bound;
  loss::rejection_options<float> rejection{};  // c = 0.8, lambda = 1 (appendix)
  // D1 and g1 on O_E, demonstrations against initial data; they learn in this pretraining only,
  // at this learning rate. The paper gives no epoch count for them; 20 passes fit a 100-100
  // discriminator to 20 + 20 trajectories without driving every weight to the clip bound, and
  // take a few seconds. TPIL's encoder takes these epochs and minibatches too, but keeps one
  // optimiser, at discriminator.learning_rate, for its pretraining and its training.
  SupervisedSettings expert_pretraining{.epochs = 20, .minibatch_size = 256, .learning_rate = 3e-4};
  // pi_2 by behaviour cloning on the initial data's O_L view (appendix: 100 epochs, all methods).
  SupervisedSettings policy_pretraining{};
  // Passes of D2 (and IWRE's g2) over the initial data before pi_2's cloning and training, in
  // the adversarial learners (IWRE, GAIL, IW, GAIL-Rand, IW-Rand; AdversarialLearner's
  // pretrain_learner_side); the others have no D2 of this kind and take no pretraining of it.
  // Appendix: "D_w2, pi_2, and the encoder (for TPIL/GAMA) were pretrained for 100 epochs for all
  // methods using evolving data". 0: D2 starts from its random initialisation. Measured on
  // Hopper (2M steps, seeds 1-5, mean final return): IWRE 751.9 from the random start, 581.9
  // after 10 passes (Welch's t 0.6) and 222.5 after 100 (t 2.4, every seed at 159-269); IW
  // 259.9, and 213.6 after 100.
  std::size_t d2_pretraining_epochs = 0;
  // LBC's DAgger-style updates of pi_2 on the teacher's labels (appendix: "each time the buffer
  // is full ... LBC will update pi_2 for 100 epochs with batch size 256 using ... the mean-square
  // loss for MuJoCo"; the learning rate is not given, so Adam's 3e-4 of the other networks).
  SupervisedSettings lbc{};
  std::size_t query_buffer = 5000;  // appendix: queried samples collected before D2/g2 (LBC: pi_2) learn from them
  std::size_t query_epochs = 4;     // appendix: passes over a full query buffer
  double query_threshold = 0.5;     // appendix: D2 > 0.5 and g2 > 0.5 (TPIL/GAMA: domain output > 0.5)
  // IWRE: when on, a queried sample labelled H (latent demonstration) also joins D2's positives,
  // so that D2's regular updates, which see it among pi_2's negatives, do not undo its label.
  // Off (the default, algorithm 2 line 7 read literally): the label reaches D2 and g2 only
  // through the query buffer's updates. Measured at 1M steps: on raised Hopper's mean final
  // return over 3 seeds from 794 to 1016; on Reacher, seed 1, it fell from -26.5 to -75 (D1
  // calls pi_2's out-of-support samples expert-like and the adopted positives feed that back).
  // At 2M steps over 5 seeds it lowered Hopper's from 752 to 469 (README, Hopper results).
  bool adopt_latent_demonstrations = false;
  // IWRE: when on, every rollout queries as many samples as the budget allows, those with the
  // highest D2 * g2 first, past the thresholds or not (RejectionQuery::fill_budget). Off (the
  // default, algorithm 2 line 6): only samples with D2 > 0.5 and g2 > 0.5 are queried.
  // Hopper, 2M steps, 5 seeds: 772 +- 222 against the default's 752 +- 502; with
  // adopt_latent_demonstrations as well, 1026 +- 21, IW-Rand's level.
  bool query_fill_budget = false;
  // H/O/N figures in the report of every this many iterations (0: never; the learner's
  // last_rollout_regions() gives the last rollout's when asked). They read the hidden O_E view
  // through the evaluation-only path and cost D1's and g1's passes over the rollout.
  std::size_t diagnostics_every = 1;
};

struct LearnerIteration {
  rl::PpoIteration ppo{};          // env_steps, wall_seconds, episodes, mean (normalised) reward...
  std::uint64_t queries = 0;       // through the coexistence channel, so far
  std::uint64_t new_queries = 0;   // in this iteration
  std::optional<RegionFigures> regions;  // when diagnostics ran this iteration
};

}  // namespace hoil::process
