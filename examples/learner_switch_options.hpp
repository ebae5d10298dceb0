// The command-line options of the learners' switches (learner_switches.hpp), as hoil-mujoco and
// hoil-atari both take them.
#pragma once

#include <CLI/CLI.hpp>

#include "cli_switch.hpp"
#include "cli_values.hpp"
#include "learner_switches.hpp"

namespace hoil::examples {

inline void add_learner_switches(CLI::App& app, LearnerSwitches& s) {
  add_switch(app, "--adopt-latent", s.adopt_latent_demonstrations,
             "IWRE: queried samples labelled H also join D2's positives (1) or teach D2 only through the query buffer (0, default)");
  add_switch(app, "--query-fill-budget", s.query_fill_budget,
             "IWRE: every rollout queries what the budget allows, highest D2*g2 first (1), or only samples with D2 and g2 above 0.5 (0, default)");
  app.add_option("--weight-bound", s.weight_bound, "IW, IWRE, IW-Rand: clip bound of the importance weights alpha = exp(z1)")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  app.add_option("--discriminator-every", s.discriminator_every,
                 "PPO iterations per pass of the learner's discriminators (D2 and g2; TPIL's and GAMA's models) over the rollout; pi_1's training, where there is one, keeps its own")
      ->check(hoil::examples::positive)
      ->capture_default_str();
  add_switch(app, "--discriminator-decay", s.discriminator_decay,
             "D2 and g2 (adversarial family) learn at a rate decayed linearly to zero over pi_2's steps (1) or at a constant one (0); pi_1's training, where there is one, keeps its own");
  app.add_option("--d2-pretraining-epochs", s.d2_pretraining_epochs,
                 "IWRE, GAIL, IW, GAIL-Rand, IW-Rand: passes of D2 (and IWRE's g2) over the initial data, standing in for pi_2's samples, before pi_2's cloning and training (0: none); the other algorithms have no such D2")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
}

}  // namespace hoil::examples
