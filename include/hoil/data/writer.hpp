// write_dataset: stores a Dataset as an HDF5 file in the layout of layout.hpp, atomically.
//
// The dataset is checked first (validate.hpp), so nothing is written for an inconsistent one.
// HDF5 builds the file in memory; it is sealed (seal.hpp), written as `path`.tmp, synced and
// renamed over `path`: an interrupted or failed write leaves whatever was at `path` as it was,
// and a reader never sees a half-written file under the final name.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <span>
#include <system_error>
#include <utility>
#include <vector>

#include "hoil/core/error.hpp"
#include "hoil/data/dataset.hpp"
#include "hoil/data/hdf5.hpp"
#include "hoil/data/layout.hpp"
#include "hoil/data/posix_file.hpp"
#include "hoil/data/seal.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/validate.hpp"

namespace hoil::data {

namespace detail {

class FileWriter {
public:
  FileWriter(std::filesystem::path target, std::filesystem::path temporary)
      : target_(std::move(target)), temporary_(std::move(temporary)) {}

  [[noreturn]] void fail(std::string_view where, std::string_view what) const {
    const std::string cause = hdf5::last_error();
    throw file_error(hoil::detail::concat("cannot write dataset '", target_.string(), "': ", where, ": ", what,
                                          cause.empty() ? "" : " (HDF5: ", cause, cause.empty() ? "" : ")"));
  }

  // An HDF5 file in memory only (the core driver without a backing store): HDF5 never writes to
  // disk, so a failing disk cannot leave HDF5 with a half-closed file; the bytes are ours to
  // seal and write.
  hdf5::Handle create_file() const {
    hdf5::Handle creation = hdf5::property_list(H5Pcreate(H5P_FILE_CREATE));
    if (!creation.valid() || H5Pset_userblock(creation.get(), layout::user_block_bytes) < 0) {
      fail("/", "cannot set up the user block");
    }
    hdf5::Handle access = hdf5::property_list(H5Pcreate(H5P_FILE_ACCESS));
    if (!access.valid() || H5Pset_fapl_core(access.get(), std::size_t{1} << 20, 0) < 0) {
      fail("/", "cannot set up the in-memory file");
    }
    hdf5::Handle file = hdf5::file(H5Fcreate(target_.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()));
    if (!file.valid()) fail("/", "cannot create the file in memory");
    return file;
  }

  // The finished file's bytes. HDF5's image starts at the superblock: the user block before it
  // is left to us (zeros here, for the seal to fill).
  std::vector<std::byte> image(hid_t file) const {
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) fail("/", "cannot flush the file");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) fail("/", "cannot size the file image");
    std::vector<std::byte> bytes(layout::user_block_bytes + static_cast<std::size_t>(size));
    if (H5Fget_file_image(file, bytes.data() + layout::user_block_bytes, static_cast<std::size_t>(size)) != size) {
      fail("/", "cannot copy the file image");
    }
    return bytes;
  }

  [[noreturn]] void fail_io(const std::string& what, int cause) const {
    throw file_error(hoil::detail::concat("cannot write dataset '", target_.string(), "': ", what, " (",
                                          std::strerror(cause), ")"));
  }

  // Writes `bytes` to the temporary file, syncs and closes it.
  void store(std::span<const std::byte> bytes) const {
    posix::Descriptor fd(::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) fail_io(hoil::detail::concat("cannot create the temporary file ", temporary_.string()), errno);
    if (!posix::write_all(fd.get(), bytes)) fail_io(hoil::detail::concat("write to ", temporary_.string(), " failed"), errno);
    if (::fsync(fd.get()) != 0) fail_io("sync failed", errno);
    if (!fd.close()) fail_io("close failed", errno);
  }

  hdf5::Handle create_group(hid_t parent, const std::string& name, std::string_view where) const {
    hdf5::Handle group = hdf5::group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!group.valid()) fail(where, "cannot create the group");
    return group;
  }

  // A scalar attribute of a numeric type: `file_type` on disk, `memory_type` in `value`.
  void attribute(hid_t owner, std::string_view where, const char* name, hid_t file_type, hid_t memory_type,
                 const void* value) const {
    hdf5::Handle space = hdf5::dataspace(H5Screate(H5S_SCALAR));
    hdf5::Handle attr = hdf5::attribute(
        space.valid() ? H5Acreate2(owner, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT) : -1);
    if (!attr.valid() || H5Awrite(attr.get(), memory_type, value) < 0) {
      fail(where, hoil::detail::concat("cannot write attribute '", name, "'"));
    }
  }
  void attribute(hid_t owner, std::string_view where, const char* name, std::int64_t value) const {
    attribute(owner, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
  }
  void attribute(hid_t owner, std::string_view where, const char* name, std::uint64_t value) const {
    attribute(owner, where, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
  }
  void attribute(hid_t owner, std::string_view where, const char* name, std::string_view text) const {
    hdf5::Handle type = hdf5::string_type(text.size());
    if (!type.valid()) fail(where, hoil::detail::concat("cannot make the string type of attribute '", name, "'"));
    // One NUL byte stands for the empty string, which HDF5 cannot size.
    const std::string stored = text.empty() ? std::string(1, '\0') : std::string(text);
    attribute(owner, where, name, type.get(), type.get(), stored.data());
  }

  // A dataset of `rank` dimensions `dims`, row-major, from `data`.
  void array(hid_t parent, const char* name, std::string_view where, hid_t file_type, hid_t memory_type,
             int rank, const std::array<hsize_t, 2>& dims, const void* data) const {
    hdf5::Handle space = hdf5::dataspace(H5Screate_simple(rank, dims.data(), nullptr));
    hdf5::Handle set = hdf5::dataset(
        space.valid() ? H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
                      : -1);
    if (!set.valid()) fail(where, "cannot create the dataset");
    if (H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail(where, "cannot write the dataset");
    }
    if (!set.close()) fail(where, "cannot close the dataset");
  }

  void episode(hid_t file, std::size_t i, const Episode& episode, const DatasetSpec& spec, hid_t flag_type) const {
    const std::string group_name = layout::episode_group(i);
    hdf5::Handle group = create_group(file, group_name, group_name);
    const auto steps = static_cast<hsize_t>(episode.steps());
    attribute(group.get(), group_name, layout::episode_id, static_cast<std::int64_t>(i));
    attribute(group.get(), group_name, layout::total_steps, static_cast<std::int64_t>(steps));
    attribute(group.get(), group_name, layout::seed, episode.seed);

    const std::string observations_name = group_name + "/" + layout::observations;
    hdf5::Handle observations = create_group(group.get(), layout::observations, observations_name);
    for (const View view : all_views) {
      if (!spec.has(view)) continue;
      // Eigen's column-major features x (T + 1) matrix is, byte for byte, the row-major
      // (T + 1, features) array h5py users expect: column t (step t) is row t. No copy needed.
      const Matrix<float>& values = episode.view(view);
      array(observations.get(), std::string(name(view)).c_str(),
            hoil::detail::concat(observations_name, "/", name(view)), H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 2,
            {steps + 1, static_cast<hsize_t>(values.rows())}, values.data());
    }
    const std::string actions_name = group_name + "/" + layout::actions;
    if (spec.action.kind == ActionKind::continuous) {
      array(group.get(), layout::actions, actions_name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 2,
            {steps, static_cast<hsize_t>(episode.actions.rows())}, episode.actions.data());
    } else {
      array(group.get(), layout::actions, actions_name, H5T_STD_I64LE, H5T_NATIVE_INT64, 1, {steps, 0},
            episode.action_indices.data());
    }
    array(group.get(), layout::rewards, group_name + "/" + layout::rewards, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1,
          {steps, 0}, episode.rewards.data());
    // The flags hold only 0 and 1 (checked before writing), the bytes of the enum's FALSE/TRUE.
    array(group.get(), layout::terminations, group_name + "/" + layout::terminations, flag_type, flag_type, 1,
          {steps, 0}, episode.terminations.data());
    array(group.get(), layout::truncations, group_name + "/" + layout::truncations, flag_type, flag_type, 1,
          {steps, 0}, episode.truncations.data());
  }

  void root(hid_t file, const Dataset& dataset) const {
    const Metadata& m = dataset.metadata;
    const DatasetSpec& spec = dataset.spec;
    const std::string_view where = "/";
    attribute(file, where, layout::total_episodes, static_cast<std::int64_t>(dataset.episodes.size()));
    attribute(file, where, layout::total_steps, static_cast<std::int64_t>(dataset.total_steps()));
    attribute(file, where, layout::dataset_id, m.dataset_id);
    attribute(file, where, layout::algorithm_name, m.policy);
    attribute(file, where, layout::data_format, "hdf5");
    attribute(file, where, layout::hoil_format, layout::format_tag);
    attribute(file, where, layout::hoil_format_version, layout::format_version);
    attribute(file, where, layout::hoil_version_attribute, layout::hoil_version);
    attribute(file, where, layout::task, m.task);
    attribute(file, where, layout::seed, m.seed);
    attribute(file, where, layout::settings, m.settings);
    std::string views;
    for (const View view : all_views) {
      if (!spec.has(view)) continue;
      if (!views.empty()) views += ',';
      views += name(view);
      attribute(file, where, layout::features_attribute(view).c_str(),
                static_cast<std::int64_t>(spec.features_of(view)));
    }
    attribute(file, where, layout::views, views);
    attribute(file, where, layout::action_kind, name(spec.action.kind));
    attribute(file, where, layout::action_size, static_cast<std::int64_t>(spec.action.size));
  }

private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
};

// Removes the temporary file unless the write got as far as renaming it. Only a regular file:
// anything else at `path`.tmp (a folder, which made the write fail) was not made by the writer.
class RemoveUnlessKept {
public:
  explicit RemoveUnlessKept(std::filesystem::path path) : path_(std::move(path)) {}
  RemoveUnlessKept(const RemoveUnlessKept&) = delete;
  RemoveUnlessKept& operator=(const RemoveUnlessKept&) = delete;
  ~RemoveUnlessKept() {
    std::error_code ignored;
    if (!kept_ && std::filesystem::is_regular_file(path_, ignored)) std::filesystem::remove(path_, ignored);
  }
  void keep() noexcept { kept_ = true; }

private:
  std::filesystem::path path_;
  bool kept_ = false;
};

}  // namespace detail

// For a program that records for a long time before it writes: refuse at once a `path` that
// write_dataset could not write. require_file_name refuses a folder's name (or one ending in '/')
// and touches nothing; require_writable also refuses a folder where the temporary file cannot be
// made (it makes one and removes it).
inline void require_file_name(const std::filesystem::path& path) {
  if (!path.has_filename() || std::filesystem::is_directory(path)) {
    throw file_error(hoil::detail::concat("'", path.string(), "' is a folder, not a file name"));
  }
}
inline void require_writable(const std::filesystem::path& path) {
  require_file_name(path);
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  const bool existed = std::filesystem::exists(temporary);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw file_error(hoil::detail::concat("cannot create the temporary file ", temporary.string(), ": ", std::strerror(errno)));
  }
  ::close(fd);
  if (!existed) ::unlink(temporary.c_str());
}

// Writes `dataset` to `path` (see layout.hpp). Throws invalid_argument, before touching the disk,
// if the dataset breaks a rule of validate.hpp; file_error naming the file (and the group or
// dataset, if HDF5 fails) if writing fails, in which case `path` is unchanged and no temporary
// file remains. The file is built in memory first: it needs about its own size in memory again.
inline void write_dataset(const std::filesystem::path& path, const Dataset& dataset) {
  check(dataset);
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  const detail::FileWriter writer(path, temporary);
  std::vector<std::byte> bytes;
  {
    const hdf5::QuietErrors quiet;
    hdf5::Handle file = writer.create_file();
    const hdf5::Handle flag_type = hdf5::bool_type();
    if (!flag_type.valid()) writer.fail("/", "cannot make the bool type");
    writer.root(file.get(), dataset);
    for (std::size_t i = 0; i < dataset.episodes.size(); ++i) {
      writer.episode(file.get(), i, dataset.episodes[i], dataset.spec, flag_type.get());
    }
    bytes = writer.image(file.get());
  }
  seal::apply(bytes);
  detail::RemoveUnlessKept cleanup(temporary);
  writer.store(bytes);
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    writer.fail_io(hoil::detail::concat("cannot rename ", temporary.string(), " over it"), errno);
  }
  cleanup.keep();
  // Make the rename itself durable.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace hoil::data
