// The HOIL learners' switches that hoil-mujoco and hoil-atari both take: IWRE's query rule and
// what its queried H samples teach D2, the importance weights' clip bound, and D2 and g2's
// cadence, learning rate and pretraining. Their defaults are LearnerSettings'; their
// command-line options are in learner_switch_options.hpp.
#pragma once

#include <cstddef>

#include <hoil/process/learner_settings.hpp>
#include <hoil/process/learner_settings_check.hpp>

namespace hoil::examples {

struct LearnerSwitches {
  bool adopt_latent_demonstrations = process::LearnerSettings{}.adopt_latent_demonstrations;
  bool query_fill_budget = process::LearnerSettings{}.query_fill_budget;
  double weight_bound = process::LearnerSettings{}.weight_bound;  // clip bound of alpha = exp(z1)
  std::size_t discriminator_every = process::DiscriminatorSettings{}.discriminator_every;  // PPO iterations per D2 (g2) pass
  bool discriminator_decay = process::DiscriminatorSettings{}.decay_learning_rate;  // D2 and g2's rate decays with pi_2's steps
  std::size_t d2_pretraining_epochs = process::LearnerSettings{}.d2_pretraining_epochs;  // D2 (g2) on the initial data first
};

// Sets the switches in `settings`.
inline void apply_learner_switches(const LearnerSwitches& s, process::LearnerSettings& settings) {
  settings.adopt_latent_demonstrations = s.adopt_latent_demonstrations;
  settings.query_fill_budget = s.query_fill_budget;
  settings.weight_bound = s.weight_bound;
  settings.discriminator.discriminator_every = s.discriminator_every;
  settings.discriminator.decay_learning_rate = s.discriminator_decay;
  settings.d2_pretraining_epochs = s.d2_pretraining_epochs;
}

// The learners' own check of the switches, before any training (the command line refuses most
// bad values first, cli_values.hpp; this is the rule the library keeps); throws invalid_argument
// naming the bad setting.
inline void check_learner_switches(const LearnerSwitches& s) {
  process::LearnerSettings settings;
  apply_learner_switches(s, settings);
  (void)process::checked_learner_settings(settings);
}

}  // namespace hoil::examples
