// An environment without the expert's view of its state is not a heterogeneous environment.
#include <cstdint>

#include "hoil/core/environment.hpp"
#include "hoil/core/spaces/box.hpp"

struct OneView {
  using state_type = int;
  using expert_space = hoil::Box<2>;
  using learner_space = hoil::Box<1>;
  using action_space = hoil::Box<1>;
  void reset(std::uint64_t) {}
  hoil::StepResult step(const action_space::value_type&) { return {}; }
  const state_type& state() const { return s; }
  learner_space::value_type learner_view(const state_type&) const { return {}; }
#ifdef HOIL_CONTROL
  expert_space::value_type expert_view(const state_type&) const { return {}; }
#endif
  int s = 0;
};

static_assert(hoil::check_heterogeneous_environment<OneView>());
int main() {}
