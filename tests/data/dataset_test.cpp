// The in-memory side: the rules an episode keeps (the writer refuses what breaks them), the
// recorder a collector fills step by step, subsets by view and by episode count, and the spec
// derived from an environment's types.
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"
#include "hoil/core/spaces/index_split.hpp"
#include "hoil/process/hoil_data.hpp"

namespace {

using hoil::data::ActionKind;
using hoil::data::View;

void rules() {
  const hoil::data::Dataset good = hoil::test::make_dataset(ActionKind::continuous);
  hoil::data::check(good);
  // Episode 2 has one step, episode 1 seven.
  const auto broken = [&](auto change, std::size_t episode = 2) {
    hoil::data::Dataset d = good;
    change(d.episodes[episode]);
    return d;
  };
  HOIL_CHECK_THROWS(hoil::invalid_argument,
                    hoil::data::check(broken([](auto& e) { e.view(View::full).conservativeResize(6, 1); })),
                    "episode 2: observations/full: has shape (1, 6), expected (2, 6)");
  HOIL_CHECK_THROWS(hoil::invalid_argument,
                    hoil::data::check(broken([](auto& e) { e.actions.conservativeResize(3, 1); })),
                    "actions: has shape (1, 3), expected (1, 2)");
  HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::check(broken([](auto& e) { e.truncations[0] = 1; }, 1)),
                    "episode 1: truncations: [0] ends the episode before its last step 6");
  HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::check(broken([](auto& e) { e.terminations[0] = 0; })),
                    "neither terminates nor truncates");
  HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::check(broken([](auto& e) { e.terminations[0] = 3; })),
                    "a flag is 0 or 1");
  HOIL_CHECK_THROWS(hoil::invalid_argument,
                    hoil::data::check(broken([](auto& e) { e.action_indices = hoil::data::ActionIndices::Zero(1); })),
                    "holds data the dataset's spec says is absent");
  hoil::data::Dataset discrete = hoil::test::make_dataset(ActionKind::discrete);
  discrete.episodes[0].action_indices[1] = 5;
  HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::check(discrete), "actions: [1] is 5, outside 0 .. 4");
  hoil::data::Dataset no_view = good;
  no_view.spec.features = {};
  HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::check(no_view), "no observation view");
  // A dataset made in memory reaches the learner through hoil_data: checked there too (an episode
  // with fewer actions than steps was read past its end; one with another action size is refused
  // as well).
  HOIL_CHECK_THROWS(hoil::invalid_argument,
                    (void)hoil::process::hoil_data(good, broken([](auto& e) { e.actions.conservativeResize(Eigen::NoChange, 3); }, 1)),
                    "dataset episode 1: actions: has shape (3, 2), expected (7, 2)");
  HOIL_CHECK_THROWS(hoil::invalid_argument,
                    (void)hoil::process::hoil_data(good, broken([](auto& e) { e.actions.conservativeResize(3, 1); })),
                    "dataset episode 2: actions: has shape (1, 3), expected (1, 2)");
  HOIL_CHECK(hoil::process::hoil_data(good, good).initial_learner.cols() == hoil::process::instances(good, View::expert).cols());
}

void recorder() {
  const hoil::data::DatasetSpec spec = hoil::test::small_spec(ActionKind::continuous);
  const hoil::data::Episode expected = hoil::test::make_episode(spec, 4, 3, false);
  hoil::data::EpisodeRecorder recorder(spec, expected.seed);
  const auto observe = [&](Eigen::Index t) {
    std::array<std::vector<float>, 3> columns;
    for (const View view : hoil::data::all_views) {
      const auto& values = expected.view(view);
      columns[index(view)].assign(values.col(t).data(), values.col(t).data() + values.rows());
    }
    recorder.observe({std::span<const float>(columns[0]), std::span<const float>(columns[1]),
                      std::span<const float>(columns[2])});
  };
  observe(0);
  HOIL_CHECK_THROWS(hoil::invalid_argument, observe(0), "observe() called twice");
  for (Eigen::Index t = 0; t < 3; ++t) {
    const std::vector<float> action(expected.actions.col(t).data(), expected.actions.col(t).data() + 2);
    recorder.act(action, expected.rewards[t], expected.terminations[t] != 0, expected.truncations[t] != 0);
    observe(t + 1);
  }
  HOIL_CHECK_THROWS(hoil::invalid_argument, recorder.act(std::int64_t{1}, 0.0, false, false), "an index on a dataset of continuous actions");
  const hoil::data::Episode recorded = std::move(recorder).finish();
  HOIL_CHECK(recorded.seed == expected.seed);
  for (const View view : hoil::data::all_views) HOIL_CHECK(recorded.view(view) == expected.view(view));
  HOIL_CHECK(recorded.actions == expected.actions);
  HOIL_CHECK(recorded.rewards == expected.rewards);
  HOIL_CHECK(recorded.truncations == expected.truncations);
  HOIL_CHECK(recorded.terminations == expected.terminations);

  hoil::data::EpisodeRecorder wrong(spec, 0);
  const std::vector<float> short_view(2, 0.F);
  const std::vector<float> learner(4, 0.F);
  const std::vector<float> full(6, 0.F);
  HOIL_CHECK_THROWS(hoil::invalid_argument, wrong.observe({short_view, learner, full}), "expert observation size");
  hoil::data::EpisodeRecorder unfinished(spec, 0);
  const std::vector<float> expert(3, 0.F);
  unfinished.observe({expert, learner, full});
  unfinished.act(std::vector<float>(2, 0.F), 1.0, false, false);
  unfinished.observe({expert, learner, full});
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)std::move(unfinished).finish(), "neither terminates");
}

void subsets() {
  const hoil::data::Dataset all = hoil::test::make_dataset(ActionKind::discrete);
  const hoil::data::Dataset demonstrations = hoil::data::with_views(all, {View::expert});
  HOIL_CHECK(demonstrations.spec.has(View::expert));
  HOIL_CHECK(!demonstrations.spec.has(View::learner) && !demonstrations.spec.has(View::full));
  for (std::size_t i = 0; i < all.episodes.size(); ++i) {
    HOIL_CHECK(demonstrations.episodes[i].view(View::expert) == all.episodes[i].view(View::expert));
    HOIL_CHECK(demonstrations.episodes[i].view(View::learner).size() == 0);
    HOIL_CHECK(demonstrations.episodes[i].view(View::full).size() == 0);
    HOIL_CHECK(demonstrations.episodes[i].action_indices == all.episodes[i].action_indices);
  }
  hoil::data::check(demonstrations);
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)hoil::data::with_views(demonstrations, {View::learner}),
                    "the dataset has no learner view");

  const hoil::data::Dataset first_two = hoil::data::first_episodes(all, 2);
  HOIL_CHECK(first_two.episodes.size() == 2);
  HOIL_CHECK(first_two.total_steps() == 12);
  HOIL_CHECK_THROWS(hoil::invalid_argument, (void)hoil::data::first_episodes(all, 4), "the dataset has 3");
}

struct ToyEnvironment {
  using expert_space = hoil::IndexSplit<7, 3>;
  using learner_space = hoil::IndexSplit<7, 4>;
  using observation_space = hoil::Box<7>;
  using action_space = hoil::Discrete<6>;
};

void spec_from_types() {
  const hoil::data::DatasetSpec spec = hoil::data::spec_for<ToyEnvironment>({View::expert, View::full});
  HOIL_CHECK(spec.features_of(View::expert) == 3);
  HOIL_CHECK(spec.features_of(View::learner) == 0);
  HOIL_CHECK(spec.features_of(View::full) == 7);
  HOIL_CHECK((spec.action == hoil::data::ActionSpec{ActionKind::discrete, 6}));
}

}  // namespace

int main() {
  return hoil::test::run("data_dataset", [] {
    rules();
    recorder();
    subsets();
    spec_from_types();
  });
}
