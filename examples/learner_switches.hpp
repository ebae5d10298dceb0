// The HOIL learners' switches that hoil-mujoco and hoil-atari both take: IWRE's query rule and
// what its queried H samples teach D2, the importance weights' clip bound, and D2 and g2's
// cadence and learning rate. Their defaults are LearnerSettings'.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>

#include <hoil/process/learner_settings.hpp>
#include <hoil/process/learner_settings_check.hpp>

#include "cli_switch.hpp"

namespace hoil::examples {

struct LearnerSwitches {
  bool adopt_latent_demonstrations = process::LearnerSettings{}.adopt_latent_demonstrations;
  bool query_fill_budget = process::LearnerSettings{}.query_fill_budget;
  double weight_bound = process::LearnerSettings{}.weight_bound;  // clip bound of alpha = exp(z1)
  std::size_t discriminator_every = process::DiscriminatorSettings{}.discriminator_every;  // PPO iterations per D2 (g2) pass
  bool discriminator_decay = process::DiscriminatorSettings{}.decay_learning_rate;  // D2 and g2's rate decays with pi_2's steps
};

inline void add_learner_switches(CLI::App& app, LearnerSwitches& s) {
  add_switch(app, "--adopt-latent", s.adopt_latent_demonstrations,
             "IWRE: queried samples labelled H also join D2's positives (1) or teach D2 only through the query buffer (0, default)");
  add_switch(app, "--query-fill-budget", s.query_fill_budget,
             "IWRE: every rollout queries what the budget allows, highest D2*g2 first (1), or only samples with D2 and g2 above 0.5 (0, default)");
  app.add_option("--weight-bound", s.weight_bound, "IW, IWRE, IW-Rand: clip bound of the importance weights alpha = exp(z1)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discriminator-every", s.discriminator_every,
                 "PPO iterations per pass of D2 and g2 (TPIL, GAMA: of their models) over the rollout; hoil-mujoco's pi_1 (GAIL on O_E) keeps the default")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_switch(app, "--discriminator-decay", s.discriminator_decay,
             "D2 and g2 (adversarial family) learn at a rate decayed linearly to zero over pi_2's steps (1) or at a constant one (0); hoil-mujoco's pi_1 keeps the default");
}

// Sets the switches in `settings`.
inline void apply(const LearnerSwitches& s, process::LearnerSettings& settings) {
  settings.adopt_latent_demonstrations = s.adopt_latent_demonstrations;
  settings.query_fill_budget = s.query_fill_budget;
  settings.weight_bound = s.weight_bound;
  settings.discriminator.discriminator_every = s.discriminator_every;
  settings.discriminator.decay_learning_rate = s.discriminator_decay;
}

// The learners' own check of the switches, before any training (CLI11's PositiveNumber lets NaN
// through); throws invalid_argument naming the bad setting.
inline void check_learner_switches(const LearnerSwitches& s) {
  process::LearnerSettings settings;
  apply(s, settings);
  (void)process::checked_learner_settings(settings);
}

}  // namespace hoil::examples
