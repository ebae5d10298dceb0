// The file on disk is what Minari and h5py users expect, checked with HDF5's own C API and no
// hoil reader: the group and dataset names, row-major shapes with the step first, element [t][j]
// being feature j at step t, the element types, and the root and episode attributes.
#include <array>
#include <string>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"

namespace {

using hoil::data::ActionKind;
using hoil::data::View;
namespace h5 = hoil::data::hdf5;

std::vector<hsize_t> shape_of(hid_t file, const std::string& name) {
  const h5::Handle set = h5::dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  HOIL_CHECK_MSG(set.valid(), "dataset " + name + " does not open");
  if (!set.valid()) return {};
  const h5::Handle space = h5::dataspace(H5Dget_space(set.get()));
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.get())));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

template <typename T>
std::vector<T> values_of(hid_t file, const std::string& name, hid_t memory_type) {
  const h5::Handle set = h5::dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  const h5::Handle space = h5::dataspace(H5Dget_space(set.get()));
  std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  HOIL_CHECK(H5Dread(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
  return out;
}

bool type_is(hid_t file, const std::string& name, hid_t expected) {
  const h5::Handle set = h5::dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  const h5::Handle type = h5::datatype(H5Dget_type(set.get()));
  return H5Tequal(type.get(), expected) > 0;
}

std::int64_t int_attribute(hid_t owner, const char* name) {
  const h5::Handle attr = h5::attribute(H5Aopen(owner, name, H5P_DEFAULT));
  std::int64_t value = -1;
  HOIL_CHECK_MSG(attr.valid() && H5Aread(attr.get(), H5T_NATIVE_INT64, &value) >= 0,
                 std::string("attribute ") + name + " unreadable");
  return value;
}

std::string string_attribute(hid_t owner, const char* name) {
  const h5::Handle attr = h5::attribute(H5Aopen(owner, name, H5P_DEFAULT));
  const h5::Handle type = h5::datatype(H5Aget_type(attr.get()));
  std::string value(H5Tget_size(type.get()), '\0');
  HOIL_CHECK(H5Aread(attr.get(), type.get(), value.data()) >= 0);
  return value.substr(0, value.find('\0'));
}

void check_layout(ActionKind kind) {
  const hoil::test::ScratchFolder folder("hoil-data-layout");
  const auto path = folder / "data.hdf5";
  const hoil::data::Dataset dataset = hoil::test::make_dataset(kind);
  hoil::data::write_dataset(path, dataset);

  const h5::QuietErrors quiet;
  const h5::Handle file = h5::file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  HOIL_CHECK(file.valid());
  if (!file.valid()) return;

  // HDF5's data starts after the 512-byte user block that holds hoil's seal.
  {
    const h5::Handle creation = h5::property_list(H5Fget_create_plist(file.get()));
    hsize_t user_block = 0;
    H5Pget_userblock(creation.get(), &user_block);
    HOIL_CHECK(user_block == 512);
  }

  // The root: only episode_0 .. episode_2, and Minari's totals.
  H5G_info_t root{};
  H5Gget_info(file.get(), &root);
  HOIL_CHECK(root.nlinks == 3);
  for (const char* group : {"episode_0", "episode_1", "episode_2"}) {
    HOIL_CHECK_MSG(H5Lexists(file.get(), group, H5P_DEFAULT) > 0, std::string(group) + " is missing");
  }
  HOIL_CHECK(int_attribute(file.get(), "total_episodes") == 3);
  HOIL_CHECK(int_attribute(file.get(), "total_steps") == 13);
  HOIL_CHECK(string_attribute(file.get(), "data_format") == "hdf5");
  HOIL_CHECK(string_attribute(file.get(), "dataset_id") == "test/small-v0");
  HOIL_CHECK(string_attribute(file.get(), "algorithm_name") == "a fixture, not a policy");
  HOIL_CHECK(string_attribute(file.get(), "hoil_format") == "hoil.dataset");
  HOIL_CHECK(string_attribute(file.get(), "views") == "expert,learner,full");
  HOIL_CHECK(int_attribute(file.get(), "expert_features") == 3);
  HOIL_CHECK(int_attribute(file.get(), "full_features") == 6);
  HOIL_CHECK(string_attribute(file.get(), "action_kind") == std::string(name(kind)));

  for (std::size_t e = 0; e < dataset.episodes.size(); ++e) {
    const hoil::data::Episode& episode = dataset.episodes[e];
    const auto steps = static_cast<hsize_t>(episode.steps());
    const std::string group = "episode_" + std::to_string(e);
    {
      const h5::Handle g = h5::group(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT));
      HOIL_CHECK(int_attribute(g.get(), "id") == static_cast<std::int64_t>(e));
      HOIL_CHECK(int_attribute(g.get(), "total_steps") == static_cast<std::int64_t>(steps));
      std::uint64_t seed = 0;
      const h5::Handle attr = h5::attribute(H5Aopen(g.get(), "seed", H5P_DEFAULT));
      H5Aread(attr.get(), H5T_NATIVE_UINT64, &seed);
      HOIL_CHECK(seed == 7000 + e);
    }
    for (const View view : hoil::data::all_views) {
      const std::string name = group + "/observations/" + std::string(hoil::data::name(view));
      const auto features = static_cast<hsize_t>(dataset.spec.features_of(view));
      HOIL_CHECK_MSG((shape_of(file.get(), name) == std::vector<hsize_t>{steps + 1, features}),
                     name + " is not (T + 1, features)");
      HOIL_CHECK(type_is(file.get(), name, H5T_IEEE_F32LE));
      // Row-major: the flat index of [t][j] is t * features + j.
      const std::vector<float> flat = values_of<float>(file.get(), name, H5T_NATIVE_FLOAT);
      bool in_order = flat.size() == (steps + 1) * features;
      for (hsize_t t = 0; in_order && t <= steps; ++t) {
        for (hsize_t j = 0; in_order && j < features; ++j) {
          in_order = flat[t * features + j] == hoil::test::observation_value(e, view, static_cast<Eigen::Index>(t),
                                                                            static_cast<Eigen::Index>(j));
        }
      }
      HOIL_CHECK_MSG(in_order, name + ": element [t][j] is not feature j at step t");
    }
    const std::string actions = group + "/actions";
    if (kind == ActionKind::continuous) {
      HOIL_CHECK((shape_of(file.get(), actions) == std::vector<hsize_t>{steps, 2}));
      HOIL_CHECK(type_is(file.get(), actions, H5T_IEEE_F32LE));
      const std::vector<float> flat = values_of<float>(file.get(), actions, H5T_NATIVE_FLOAT);
      HOIL_CHECK(flat.size() == steps * 2);
      for (hsize_t t = 0; t < steps && flat.size() == steps * 2; ++t) {
        HOIL_CHECK(flat[t * 2 + 1] == hoil::test::action_value(e, static_cast<Eigen::Index>(t), 1));
      }
    } else {
      HOIL_CHECK((shape_of(file.get(), actions) == std::vector<hsize_t>{steps}));
      HOIL_CHECK(type_is(file.get(), actions, H5T_STD_I64LE));
      const std::vector<std::int64_t> flat = values_of<std::int64_t>(file.get(), actions, H5T_NATIVE_INT64);
      HOIL_CHECK(flat.size() == steps && flat.back() == episode.action_indices[episode.steps() - 1]);
    }
    HOIL_CHECK((shape_of(file.get(), group + "/rewards") == std::vector<hsize_t>{steps}));
    HOIL_CHECK(type_is(file.get(), group + "/rewards", H5T_IEEE_F64LE));
    HOIL_CHECK(values_of<double>(file.get(), group + "/rewards", H5T_NATIVE_DOUBLE).back() ==
               episode.rewards[episode.steps() - 1]);
    // The flags are h5py's bool: an 8-bit enum with FALSE = 0 and TRUE = 1.
    for (const char* field : {"terminations", "truncations"}) {
      const std::string name = group + "/" + field;
      HOIL_CHECK((shape_of(file.get(), name) == std::vector<hsize_t>{steps}));
      const h5::Handle set = h5::dataset(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT));
      const h5::Handle type = h5::datatype(H5Dget_type(set.get()));
      HOIL_CHECK(H5Tget_class(type.get()) == H5T_ENUM && H5Tget_size(type.get()) == 1);
      HOIL_CHECK(H5Tget_nmembers(type.get()) == 2);
      signed char value = -1;
      HOIL_CHECK(H5Tenum_valueof(type.get(), "TRUE", &value) >= 0 && value == 1);
      HOIL_CHECK(H5Tenum_valueof(type.get(), "FALSE", &value) >= 0 && value == 0);
    }
  }
}

}  // namespace

int main() {
  return hoil::test::run("data_layout", [] {
    check_layout(ActionKind::continuous);
    check_layout(ActionKind::discrete);
  });
}
