// A dataset written and read back is the same dataset: every view, continuous and discrete
// actions, episodes ending by termination and by truncation, the metadata. Reading only some
// views loads only those; a file of another spec is refused by name.
#include <string>

#include "check.hpp"
#include "fixtures.hpp"

namespace {

using hoil::data::ActionKind;
using hoil::data::View;

void check_same(const hoil::data::Episode& a, const hoil::data::Episode& b, const hoil::data::DatasetSpec& spec) {
  HOIL_CHECK(a.seed == b.seed);
  for (const View view : hoil::data::all_views) {
    if (spec.has(view)) {
      HOIL_CHECK_MSG(a.view(view) == b.view(view), std::string("view ") + std::string(name(view)) + " differs");
    } else {
      HOIL_CHECK_MSG(b.view(view).size() == 0, std::string("view ") + std::string(name(view)) + " was loaded");
    }
  }
  HOIL_CHECK(a.actions == b.actions);
  HOIL_CHECK(a.action_indices == b.action_indices);
  HOIL_CHECK(a.rewards == b.rewards);
  HOIL_CHECK(a.terminations == b.terminations);
  HOIL_CHECK(a.truncations == b.truncations);
}

void round_trip(ActionKind kind) {
  const hoil::test::ScratchFolder folder("hoil-data-round-trip");
  const auto path = folder / "data.hdf5";
  const hoil::data::Dataset written = hoil::test::make_dataset(kind);
  hoil::data::write_dataset(path, written);
  HOIL_CHECK(!std::filesystem::exists(folder / "data.hdf5.tmp"));

  const hoil::data::Dataset read = hoil::data::read_dataset(path, written.spec);
  HOIL_CHECK(read.spec == written.spec);
  HOIL_CHECK(read.metadata.dataset_id == written.metadata.dataset_id);
  HOIL_CHECK(read.metadata.task == written.metadata.task);
  HOIL_CHECK(read.metadata.seed == written.metadata.seed);
  HOIL_CHECK(read.metadata.policy == written.metadata.policy);
  HOIL_CHECK(read.metadata.settings == written.metadata.settings);
  // The file records the version that wrote it, which is the project's.
  HOIL_CHECK(read.metadata.hoil_version == HOIL_PROJECT_VERSION);
  HOIL_CHECK(read.episodes.size() == written.episodes.size());
  for (std::size_t i = 0; i < read.episodes.size() && i < written.episodes.size(); ++i) {
    check_same(written.episodes[i], read.episodes[i], written.spec);
  }
  // The endings survive: episode 0 terminated, episode 1 was truncated.
  HOIL_CHECK(read.episodes[0].terminations[4] == 1 && read.episodes[0].truncations[4] == 0);
  HOIL_CHECK(read.episodes[1].terminations[6] == 0 && read.episodes[1].truncations[6] == 1);

  const hoil::data::DatasetInfo info = hoil::data::read_info(path);
  HOIL_CHECK(info.spec == written.spec);
  HOIL_CHECK(info.total_episodes == 3);
  HOIL_CHECK(info.total_steps == 13);

  // What the HOIL learner reads of the demonstrations: the expert view and the actions only.
  const hoil::data::DatasetSpec expert_only = written.spec.only({View::expert});
  const hoil::data::Dataset demonstrations = hoil::data::read_dataset(path, expert_only);
  HOIL_CHECK(demonstrations.spec == expert_only);
  for (std::size_t i = 0; i < demonstrations.episodes.size(); ++i) {
    check_same(written.episodes[i], demonstrations.episodes[i], expert_only);
  }

  // Expectations of another task are refused, saying what differs.
  hoil::data::DatasetSpec other = written.spec;
  other.features[hoil::data::index(View::learner)] = 5;
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_dataset(path, other),
                    "the learner view has 4 features, expected 5");
  other = written.spec;
  other.action.size += 1;
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_dataset(path, other), "the actions are");
  other = written.spec;
  other.action.kind = kind == ActionKind::continuous ? ActionKind::discrete : ActionKind::continuous;
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_dataset(path, other), "another task");

  // A file without the full view cannot serve a reader that expects one.
  const auto partial = folder / "partial.hdf5";
  hoil::data::write_dataset(partial, hoil::data::with_views(written, {View::expert, View::learner}));
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_dataset(partial, written.spec),
                    "the file has no full view");
  const hoil::data::Dataset two_views = hoil::data::read_dataset(partial, written.spec.only({View::expert, View::learner}));
  HOIL_CHECK(two_views.episodes.size() == 3);
  HOIL_CHECK(two_views.episodes[1].view(View::learner) == written.episodes[1].view(View::learner));

  // An empty dataset is a valid file too.
  hoil::data::Dataset empty = written;
  empty.episodes.clear();
  hoil::data::write_dataset(folder / "empty.hdf5", empty);
  HOIL_CHECK(hoil::data::read_dataset(folder / "empty.hdf5", written.spec).episodes.empty());
}

}  // namespace

int main() {
  return hoil::test::run("data_round_trip", [] {
    round_trip(ActionKind::continuous);
    round_trip(ActionKind::discrete);
    // Writing twice replaces the file (the rename goes over an existing target).
    const hoil::test::ScratchFolder folder("hoil-data-round-trip-twice");
    hoil::data::Dataset dataset = hoil::test::make_dataset(ActionKind::continuous);
    hoil::data::write_dataset(folder / "d.hdf5", dataset);
    dataset.metadata.task = "Replaced";
    hoil::data::write_dataset(folder / "d.hdf5", dataset);
    HOIL_CHECK(hoil::data::read_info(folder / "d.hdf5").metadata.task == "Replaced");
  });
}
