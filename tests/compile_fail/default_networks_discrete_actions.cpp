// DefaultNetworks (continuous actions) refuses an environment with discrete actions by its own
// message, not by a missing member of the action space.
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/process/networks.hpp"

struct TwoViewEnvironment {
  using expert_space = hoil::Box<3>;
  using learner_space = hoil::Box<2>;
#ifdef HOIL_CONTROL
  using action_space = hoil::Box<2>;
#else
  using action_space = hoil::Discrete<3>;
#endif
};

static_assert(hoil::process::DefaultNetworks<TwoViewEnvironment>::action_size > 0);
int main() {}
