// read_dataset: loads a dataset file written by write_dataset (layout.hpp), checking everything.
//
// The caller says what it expects (a DatasetSpec: views with their feature counts, the actions),
// so that a file of another task is refused by name rather than misread. Only the expected views
// are loaded: the HOIL learner asks for the expert view and the actions of the demonstrations and
// never holds their other views. Every failure is a hoil::file_error naming the file and the
// group, dataset or attribute: a missing, foreign, truncated or corrupted file (seal.hpp), a
// missing group or dataset, a wrong shape or element type, NaN or infinity, a flag other than 0
// or 1, totals that do not add up.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/data/dataset.hpp"
#include "hoil/data/hdf5.hpp"
#include "hoil/data/layout.hpp"
#include "hoil/data/seal.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/validate.hpp"

namespace hoil::data {

// What a file's root says, without its episodes.
struct DatasetInfo {
  Metadata metadata;
  DatasetSpec spec;
  std::uint64_t total_episodes = 0;
  std::uint64_t total_steps = 0;
};

namespace detail {

class FileReader {
public:
  // Verifies the seal, then opens the file with HDF5.
  explicit FileReader(std::filesystem::path path) : path_(std::move(path)) {
    seal::verify(path_);
    file_ = hdf5::file(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file_.valid()) fail("/", "HDF5 cannot open the file");
  }

  [[noreturn]] void fail(std::string_view where, std::string_view what) const {
    const std::string cause = hdf5::last_error();
    throw file_error(hoil::detail::concat("cannot read dataset '", path_.string(), "': ", where, ": ", what,
                                          cause.empty() ? "" : " (HDF5: ", cause, cause.empty() ? "" : ")"));
  }

  [[nodiscard]] hid_t root() const noexcept { return file_.get(); }

  [[nodiscard]] DatasetInfo info() const {
    const hid_t r = root();
    const std::string_view where = "/";
    DatasetInfo info;
    if (const std::string tag = text(r, where, layout::hoil_format); tag != layout::format_tag) {
      fail(where, hoil::detail::concat("attribute 'hoil_format' is '", tag, "', expected '", layout::format_tag, "'"));
    }
    if (const std::int64_t v = int64(r, where, layout::hoil_format_version); v != layout::format_version) {
      fail(where, hoil::detail::concat("format version ", v, ", this build reads version ", layout::format_version));
    }
    if (const std::string format = text(r, where, layout::data_format); format != "hdf5") {
      fail(where, hoil::detail::concat("attribute 'data_format' is '", format, "', expected 'hdf5'"));
    }
    info.metadata.dataset_id = text(r, where, layout::dataset_id);
    info.metadata.policy = text(r, where, layout::algorithm_name);
    info.metadata.hoil_version = text(r, where, layout::hoil_version_attribute);
    info.metadata.task = text(r, where, layout::task);
    info.metadata.settings = text(r, where, layout::settings);
    info.metadata.seed = uint64(r, where, layout::seed);

    const std::string views = text(r, where, layout::views);
    std::size_t at = 0;
    while (at <= views.size() && !views.empty()) {
      const std::size_t comma = std::min(views.find(',', at), views.size());
      const std::string_view view_name = std::string_view(views).substr(at, comma - at);
      const View* view = nullptr;
      for (const View& v : all_views) {
        if (name(v) == view_name) view = &v;
      }
      if (view == nullptr || info.spec.has(*view)) {
        fail(where, hoil::detail::concat("attribute 'views' is '", views, "': '", view_name,
                                         "' is not a view or appears twice"));
      }
      info.spec.features[index(*view)] = positive(r, where, layout::features_attribute(*view).c_str());
      at = comma + 1;
    }
    if (views.empty()) fail(where, "attribute 'views' names no view");
    if (const std::string kind = text(r, where, layout::action_kind); kind == name(ActionKind::continuous)) {
      info.spec.action.kind = ActionKind::continuous;
    } else if (kind == name(ActionKind::discrete)) {
      info.spec.action.kind = ActionKind::discrete;
    } else {
      fail(where, hoil::detail::concat("attribute 'action_kind' is '", kind, "', expected 'continuous' or 'discrete'"));
    }
    info.spec.action.size = positive(r, where, layout::action_size);
    // What check(DatasetSpec) requires, refused here as the file's fault: otherwise
    // read_dataset(path, read_info(path).spec) would call its own argument invalid.
    if (info.spec.action.kind == ActionKind::discrete && info.spec.action.size < 2) {
      fail(where, hoil::detail::concat("attribute 'action_size' is ", info.spec.action.size,
                                       ", expected >= 2 for discrete actions"));
    }
    info.total_episodes = nonnegative(r, where, layout::total_episodes);
    info.total_steps = nonnegative(r, where, layout::total_steps);
    return info;
  }

  // Reads episode `i` of a file described by `file_spec`, loading the views of `wanted` (a
  // subset of the file's, with the same features and actions).
  [[nodiscard]] Episode episode(std::size_t i, const DatasetSpec& file_spec, const DatasetSpec& wanted) const {
    const std::string where = layout::episode_group(i);
    const hdf5::Handle group = open_group(root(), where, where);
    if (const std::int64_t id = int64(group.get(), where, layout::episode_id); id != static_cast<std::int64_t>(i)) {
      fail(where, hoil::detail::concat("attribute 'id' is ", id, ", expected ", i));
    }
    const std::uint64_t steps = positive(group.get(), where, layout::total_steps);
    const auto t = static_cast<hsize_t>(steps);
    Episode episode;
    episode.seed = uint64(group.get(), where, layout::seed);

    const std::string observations_name = where + "/" + layout::observations;
    const hdf5::Handle observations = open_group(group.get(), layout::observations, observations_name);
    for (const View view : all_views) {
      if (!file_spec.has(view)) continue;
      // Every view the file has is checked for shape and type; only the wanted ones are read.
      const std::string view_name = hoil::detail::concat(observations_name, "/", name(view));
      const auto features = static_cast<hsize_t>(file_spec.features_of(view));
      const hdf5::Handle set = open_array(observations.get(), std::string(name(view)).c_str(), view_name,
                                          H5T_IEEE_F32LE, "float32", {t + 1, features}, 2);
      if (!wanted.has(view)) continue;
      Matrix<float>& values = episode.view(view);
      // The row-major (T + 1, features) array is, byte for byte, Eigen's column-major
      // features x (T + 1) matrix: read it straight in.
      values.resize(static_cast<Eigen::Index>(features), static_cast<Eigen::Index>(t + 1));
      read(set.get(), view_name, H5T_NATIVE_FLOAT, values.data());
    }
    const std::string actions_name = where + "/" + layout::actions;
    if (file_spec.action.kind == ActionKind::continuous) {
      const auto size = static_cast<hsize_t>(file_spec.action.size);
      const hdf5::Handle set =
          open_array(group.get(), layout::actions, actions_name, H5T_IEEE_F32LE, "float32",
                     {t, size}, 2);
      episode.actions.resize(static_cast<Eigen::Index>(size), static_cast<Eigen::Index>(t));
      read(set.get(), actions_name, H5T_NATIVE_FLOAT, episode.actions.data());
    } else {
      const hdf5::Handle set = open_array(group.get(), layout::actions, actions_name, H5T_STD_I64LE, "int64", {t, 0}, 1);
      episode.action_indices.resize(static_cast<Eigen::Index>(t));
      read(set.get(), actions_name, H5T_NATIVE_INT64, episode.action_indices.data());
    }
    const std::string rewards_name = where + "/" + layout::rewards;
    const hdf5::Handle rewards = open_array(group.get(), layout::rewards, rewards_name, H5T_IEEE_F64LE, "float64", {t, 0}, 1);
    episode.rewards.resize(static_cast<Eigen::Index>(t));
    read(rewards.get(), rewards_name, H5T_NATIVE_DOUBLE, episode.rewards.data());

    const hdf5::Handle flag_type = hdf5::bool_type();
    if (!flag_type.valid()) fail(where, "cannot make the bool type");
    for (const auto& [field, flags] : {std::pair{layout::terminations, &episode.terminations},
                                       std::pair{layout::truncations, &episode.truncations}}) {
      const std::string flags_name = where + "/" + field;
      const hdf5::Handle set = open_array(group.get(), field, flags_name, flag_type.get(), "bool (h5py's enum)", {t, 0}, 1);
      flags->resize(static_cast<Eigen::Index>(t));
      // The file's type equals the memory type, so HDF5 copies the bytes unconverted and a value
      // other than 0 or 1 arrives as it is, to be refused below.
      read(set.get(), flags_name, flag_type.get(), flags->data());
    }

    if (const Problem p = find_problem(episode, wanted)) fail(where + "/" + p.where, p.what);
    return episode;
  }

  // The number of links in the root group (episodes, if the file is well formed).
  [[nodiscard]] hsize_t root_links() const {
    H5G_info_t group_info{};
    if (H5Gget_info(root(), &group_info) < 0) fail("/", "cannot list the root group");
    return group_info.nlinks;
  }

private:
  // Opens object `name` of `parent`, checking that it is reached by a hard link and is a `kind`
  // (H5I_GROUP or H5I_DATASET; `noun` names it in messages). hoil writes only hard links: a
  // soft link can loop, and an external one would have HDF5 open whatever file it names. One
  // open and a query of the opened object's type, not H5Oget_info, which would also walk the
  // object's attributes, B-tree and heap to size them: no more of a file is parsed than the
  // reader needs.
  [[nodiscard]] hdf5::Handle open_object(hid_t parent, const char* name, const std::string& where, H5I_type_t kind,
                                         const char* noun) const {
    const htri_t exists = H5Lexists(parent, name, H5P_DEFAULT);
    if (exists < 0) fail(where, hoil::detail::concat("cannot look the ", noun, " up"));
    if (exists == 0) fail(where, hoil::detail::concat("the ", noun, " is missing"));
    H5L_info_t link{};
    if (H5Lget_info(parent, name, &link, H5P_DEFAULT) < 0) fail(where, "cannot read the link");
    if (link.type != H5L_TYPE_HARD) fail(where, hoil::detail::concat("is a soft or external link, not a ", noun));
    hdf5::Handle object(H5Oopen(parent, name, H5P_DEFAULT), H5Oclose);
    if (!object.valid()) fail(where, hoil::detail::concat("cannot open the ", noun));
    if (H5Iget_type(object.get()) != kind) fail(where, hoil::detail::concat("is not a ", noun));
    return object;
  }

  [[nodiscard]] hdf5::Handle open_group(hid_t parent, const std::string& name, const std::string& where) const {
    return open_object(parent, name.c_str(), where, H5I_GROUP, "group");
  }

  // Opens dataset `name`, checking that its element type equals `type` and its shape is `dims`
  // (the first `rank` of them).
  [[nodiscard]] hdf5::Handle open_array(hid_t parent, const char* name, const std::string& where, hid_t type,
                                        const char* type_name, const std::array<hsize_t, 2>& dims, int rank) const {
    hdf5::Handle set = open_object(parent, name, where, H5I_DATASET, "dataset");
    const hdf5::Handle file_type = hdf5::datatype(H5Dget_type(set.get()));
    if (!file_type.valid()) fail(where, "cannot read the element type");
    if (H5Tequal(file_type.get(), type) <= 0) {
      fail(where, hoil::detail::concat("has elements of another type than ", type_name));
    }
    const hdf5::Handle space = hdf5::dataspace(H5Dget_space(set.get()));
    std::array<hsize_t, H5S_MAX_RANK> found{};
    const int found_rank = space.valid() ? H5Sget_simple_extent_dims(space.get(), found.data(), nullptr) : -1;
    if (found_rank < 0) fail(where, "cannot read the shape");
    const auto shape = [](const auto& extent, int n) {
      std::string out = "(";
      for (int d = 0; d < n; ++d) {
        out += hoil::detail::concat(d == 0 ? "" : ", ", extent[static_cast<std::size_t>(d)]);
      }
      return out + (n == 1 ? ",)" : ")");
    };
    bool same = found_rank == rank;
    for (int d = 0; same && d < rank; ++d) same = found[static_cast<std::size_t>(d)] == dims[static_cast<std::size_t>(d)];
    if (!same) {
      fail(where, hoil::detail::concat("has shape ", shape(found, found_rank), ", expected ", shape(dims, rank)));
    }
    // The shape says how much the caller is about to allocate, and a file can declare any shape
    // without storing it (HDF5 allocates storage late and reads unwritten data as fill values):
    // refuse a dataset whose stored bytes are not those of its shape before anything is sized
    // from it. hoil writes every dataset contiguous, uncompressed and whole.
    const std::size_t element_bytes = H5Tget_size(file_type.get());
    std::uint64_t needed = element_bytes;
    bool overflow = element_bytes == 0;
    for (int d = 0; d < rank; ++d) {
      const std::uint64_t extent = dims[static_cast<std::size_t>(d)];
      overflow = overflow || (extent != 0 && needed > std::numeric_limits<std::uint64_t>::max() / extent);
      needed = overflow ? 0 : needed * extent;
    }
    // Eigen sizes its matrices with a signed index.
    if (overflow || needed > static_cast<std::uint64_t>(std::numeric_limits<Eigen::Index>::max())) {
      fail(where, hoil::detail::concat("has shape ", shape(dims, rank), ", more data than any file holds"));
    }
    if (const hsize_t stored = H5Dget_storage_size(set.get()); stored != needed) {
      fail(where, hoil::detail::concat("stores ", stored, " bytes, its shape needs ", needed,
                                       " (hoil writes every dataset whole and uncompressed)"));
    }
    return set;
  }

  void read(hid_t set, const std::string& where, hid_t memory_type, void* out) const {
    if (H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) fail(where, "cannot read the data");
  }

  // Opens attribute `name` of `owner`, checking it holds one value of a type equal to `type`.
  [[nodiscard]] hdf5::Handle open_attribute(hid_t owner, std::string_view where, const char* name) const {
    const htri_t exists = H5Aexists(owner, name);
    if (exists < 0) fail(where, hoil::detail::concat("cannot look attribute '", name, "' up"));
    if (exists == 0) fail(where, hoil::detail::concat("attribute '", name, "' is missing"));
    hdf5::Handle attr = hdf5::attribute(H5Aopen(owner, name, H5P_DEFAULT));
    if (!attr.valid()) fail(where, hoil::detail::concat("cannot open attribute '", name, "'"));
    const hdf5::Handle space = hdf5::dataspace(H5Aget_space(attr.get()));
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) {
      fail(where, hoil::detail::concat("attribute '", name, "' is not a single value"));
    }
    return attr;
  }

  template <typename T>
  [[nodiscard]] T number(hid_t owner, std::string_view where, const char* name, hid_t file_type,
                         hid_t memory_type, const char* type_name) const {
    const hdf5::Handle attr = open_attribute(owner, where, name);
    const hdf5::Handle type = hdf5::datatype(H5Aget_type(attr.get()));
    if (!type.valid() || H5Tequal(type.get(), file_type) <= 0) {
      fail(where, hoil::detail::concat("attribute '", name, "' is not ", type_name));
    }
    T value{};
    if (H5Aread(attr.get(), memory_type, &value) < 0) fail(where, hoil::detail::concat("cannot read attribute '", name, "'"));
    return value;
  }

  [[nodiscard]] std::int64_t int64(hid_t owner, std::string_view where, const char* name) const {
    return number<std::int64_t>(owner, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, "int64");
  }
  [[nodiscard]] std::uint64_t uint64(hid_t owner, std::string_view where, const char* name) const {
    return number<std::uint64_t>(owner, where, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, "uint64");
  }
  [[nodiscard]] std::uint64_t nonnegative(hid_t owner, std::string_view where, const char* name) const {
    const std::int64_t value = int64(owner, where, name);
    if (value < 0) fail(where, hoil::detail::concat("attribute '", name, "' is ", value, ", expected >= 0"));
    return static_cast<std::uint64_t>(value);
  }
  [[nodiscard]] std::uint64_t positive(hid_t owner, std::string_view where, const char* name) const {
    const std::int64_t value = int64(owner, where, name);
    if (value <= 0) fail(where, hoil::detail::concat("attribute '", name, "' is ", value, ", expected > 0"));
    return static_cast<std::uint64_t>(value);
  }

  [[nodiscard]] std::string text(hid_t owner, std::string_view where, const char* name) const {
    const hdf5::Handle attr = open_attribute(owner, where, name);
    const hdf5::Handle type = hdf5::datatype(H5Aget_type(attr.get()));
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
      fail(where, hoil::detail::concat("attribute '", name, "' is not a fixed-length string"));
    }
    std::string value(H5Tget_size(type.get()), '\0');
    if (value.empty() || H5Aread(attr.get(), type.get(), value.data()) < 0) {
      fail(where, hoil::detail::concat("cannot read attribute '", name, "'"));
    }
    // NUL padding (and the single NUL that stands for an empty string) is not part of the text.
    value.resize(value.find_last_not_of('\0') == std::string::npos ? 0 : value.find_last_not_of('\0') + 1);
    return value;
  }

  std::filesystem::path path_;
  hdf5::Handle file_;
};

// Throws file_error unless the file's spec has every view `expected` has, with the same feature
// counts, and the same actions.
inline void require_match(const FileReader& reader, const DatasetSpec& file, const DatasetSpec& expected) {
  const auto mismatch = [&](const std::string& what) {
    reader.fail("/", hoil::detail::concat(what, " (the file holds ", describe(file), "; expected ", describe(expected),
                                          "; is it a dataset of another task?)"));
  };
  for (const View view : all_views) {
    if (!expected.has(view)) continue;
    if (!file.has(view)) mismatch(hoil::detail::concat("the file has no ", name(view), " view"));
    if (file.features_of(view) != expected.features_of(view)) {
      mismatch(hoil::detail::concat("the ", name(view), " view has ", file.features_of(view), " features, expected ",
                                    expected.features_of(view)));
    }
  }
  if (file.action != expected.action) {
    mismatch(hoil::detail::concat("the actions are ", name(file.action.kind), " of size ", file.action.size,
                                  ", expected ", name(expected.action.kind), " of size ", expected.action.size));
  }
}

}  // namespace detail

// The root attributes of a dataset file: metadata, spec and totals. Throws file_error as
// read_dataset does for the file and its root.
[[nodiscard]] inline DatasetInfo read_info(const std::filesystem::path& path) {
  const hdf5::QuietErrors quiet;
  const detail::FileReader reader(path);
  return reader.info();
}

// Loads the dataset at `path`, keeping only the views `expected` has. Throws invalid_argument if
// `expected` is not a valid spec, file_error (naming the file and the group, dataset or
// attribute) if the file is not a valid dataset of that spec.
[[nodiscard]] inline Dataset read_dataset(const std::filesystem::path& path, const DatasetSpec& expected) {
  check(expected);
  const hdf5::QuietErrors quiet;
  const detail::FileReader reader(path);
  const DatasetInfo info = reader.info();
  detail::require_match(reader, info.spec, expected);
  if (reader.root_links() != info.total_episodes) {
    reader.fail("/", hoil::detail::concat("holds ", reader.root_links(), " objects, but total_episodes is ",
                                          info.total_episodes, " (only episode groups belong in the root)"));
  }
  // No reserve(total_episodes): the count is the file's word (HDF5 reports a dense group's link
  // count from its heap header), and a forged one would ask for terabytes before any episode
  // is read. Each episode read is a real group, so the vector grows with what the file holds.
  Dataset dataset{.metadata = info.metadata, .spec = expected, .episodes = {}};
  for (std::size_t i = 0; i < info.total_episodes; ++i) {
    dataset.episodes.push_back(reader.episode(i, info.spec, expected));
  }
  if (dataset.total_steps() != info.total_steps) {
    reader.fail("/", hoil::detail::concat("attribute 'total_steps' is ", info.total_steps,
                                          ", but the episodes' total_steps add up to ", dataset.total_steps()));
  }
  return dataset;
}

}  // namespace hoil::data
