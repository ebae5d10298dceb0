// The library's own types model the concepts, and small user-written types do too: a toy
// environment with two views of one state and a query strategy. (That a type missing a piece is
// refused, with our message, is checked by the compile-fail tests.)
#include <algorithm>
#include <cstdint>
#include <vector>

#include "check.hpp"
#include "hoil/core/environment.hpp"
#include "hoil/core/network.hpp"
#include "hoil/core/optimizer.hpp"
#include "hoil/core/query_strategy.hpp"
#include "hoil/core/single_view.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/nn/adam.hpp"
#include "hoil/nn/mlp.hpp"
#include "hoil/nn/nature_cnn.hpp"
#include "hoil/nn/sgd.hpp"

namespace {

using namespace hoil;

// A walk on a line: the expert sees the position, the learner sees its distance to the goal.
struct LineWalk {
  using state_type = std::int32_t;
  using expert_space = Box<1>;
  using learner_space = Box<1>;
  using action_space = Discrete<2>;

  void reset(std::uint64_t seed) { position_ = static_cast<std::int32_t>(Rng(seed).below(5)); }
  StepResult step(action_space::value_type action) {
    position_ += action == 1 ? 1 : -1;
    return {.reward = position_ == 10 ? 1.0 : 0.0, .terminated = position_ == 10, .truncated = false};
  }
  [[nodiscard]] const state_type& state() const { return position_; }
  [[nodiscard]] expert_space::value_type expert_view(const state_type& s) const { return {float(s)}; }
  [[nodiscard]] learner_space::value_type learner_view(const state_type& s) const { return {float(10 - s)}; }

private:
  std::int32_t position_ = 0;
};

// Queries the samples D2 finds most expert-like.
struct TopQuery {
  void select(const QueryScores& scores, std::size_t budget, Rng&, std::vector<std::size_t>& chosen) {
    chosen.resize(scores.discriminator.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = i;
    std::ranges::sort(chosen, [&](std::size_t a, std::size_t b) { return scores.discriminator[a] > scores.discriminator[b]; });
    chosen.resize(std::min(budget, chosen.size()));
  }
};

static_assert(HeterogeneousEnvironment<LineWalk> && check_heterogeneous_environment<LineWalk>());
static_assert(QueryStrategy<TopQuery> && check_query_strategy<TopQuery>());
static_assert(Network<nn::Mlp<float, nn::Tanh, 17, 64, 64, 1>> && Network<nn::NatureCnn<float, 6>> &&
              Network<nn::ByteMlp<float, nn::Relu, 128, 64, 1>>);
static_assert(check_network<nn::Mlp<double, nn::Relu, 3, 1>>());
static_assert(Optimizer<nn::Adam<float>> && Optimizer<nn::Sgd<double>> && check_optimizer<nn::Adam<double>>());
static_assert(!HeterogeneousEnvironment<Box<3>> && !Network<Box<3>> && !Optimizer<Box<3>> && !QueryStrategy<Box<3>>);

// A single view of a heterogeneous environment is an Environment on that view's space; the
// learner's view offers no way back to the expert's.
static_assert(SingleViewEnvironment<ExpertView<LineWalk>> && SingleViewEnvironment<LearnerView<LineWalk>>);
static_assert(std::is_same_v<LearnerView<LineWalk>::observation_space, LineWalk::learner_space>);
template <typename V>
concept reaches_state = requires(const V& v) { v.state(); };
template <typename V>
concept reaches_expert_view = requires(const V& v, const LineWalk::state_type& s) { v.expert_view(s); };
static_assert(!reaches_state<LearnerView<LineWalk>> && !reaches_expert_view<LearnerView<LineWalk>>);
static_assert(reaches_state<LineWalk> && reaches_expert_view<LineWalk>);  // the probes can succeed

void views_observe_their_side() {
  ExpertView<LineWalk> expert;
  LearnerView<LineWalk> learner;
  expert.reset(3);
  learner.reset(3);
  expert.step(1);
  learner.step(1);
  HOIL_CHECK(expert.observation()[0] + learner.observation()[0] == 10.0f);
}

void toy_models_work() {
  LineWalk env;
  env.reset(3);
  const auto start = env.state();
  const StepResult r = env.step(1);
  HOIL_CHECK(env.state() == start + 1 && !r.terminated);
  HOIL_CHECK(env.expert_view(env.state())[0] + env.learner_view(env.state())[0] == 10.0f);

  TopQuery query;
  Rng rng(1);
  const std::vector<float> d2{0.1f, 0.9f, 0.5f};
  std::vector<std::size_t> chosen;
  query.select({.discriminator = d2, .coverage = {}}, 2, rng, chosen);
  HOIL_CHECK(chosen == (std::vector<std::size_t>{1, 2}));
}

}  // namespace

int main() {
  return hoil::test::run("concepts_test", [] {
    toy_models_work();
    views_observe_their_side();
  });
}
