// pi_2 steps a CoexistingView: it observes O_L, and the view offers no way to the wrapped
// environment's state or O_E (those reach the coexistence channel only, through the tape).
#include <array>
#include <cstdint>

#include "hoil/core/spaces/box.hpp"
#include "hoil/process/coexisting_view.hpp"

struct TwoViews {
  using state_type = std::array<float, 2>;
  using expert_space = hoil::Box<1>;
  using learner_space = hoil::Box<1>;
  using action_space = hoil::Box<1>;
  void reset(std::uint64_t) {}
  hoil::StepResult step(const action_space::value_type&) { return {}; }
  [[nodiscard]] const state_type& state() const { return s; }
  [[nodiscard]] expert_space::value_type expert_view(const state_type& x) const { return {x[0]}; }
  [[nodiscard]] learner_space::value_type learner_view(const state_type& x) const { return {x[1]}; }
  state_type s{};
};

int main() {
  hoil::ExpertViewTape<hoil::Box<1>> tape;
  hoil::process::CoexistingView<TwoViews> view(TwoViews{}, tape);
#ifdef HOIL_CONTROL
  (void)view.observation();
#else
  (void)view.expert_view(TwoViews::state_type{});
#endif
}
