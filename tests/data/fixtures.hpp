// What the data tests share: small datasets with known values, a scratch folder, byte-level file
// access, and a way to alter a written file with HDF5 and seal it again, so that the reader's own
// checks (not just the seal) are what refuses the altered file.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "hoil/data.hpp"

namespace hoil::test {

// The value stored at step t, feature j of a view: distinct for every (episode, view, t, j), so a
// transposed or shifted read cannot pass.
inline float observation_value(std::size_t episode, data::View view, Eigen::Index t, Eigen::Index j) {
  return static_cast<float>(1000 * episode + 100 * data::index(view)) + static_cast<float>(t) +
         0.01F * static_cast<float>(j);
}
inline float action_value(std::size_t episode, Eigen::Index t, Eigen::Index j) {
  return -static_cast<float>(episode) - 0.5F * static_cast<float>(t) + 0.125F * static_cast<float>(j);
}

// Features 3 (expert), 4 (learner), 6 (full); continuous actions of size 2, or 5 discrete ones.
inline data::DatasetSpec small_spec(data::ActionKind kind) {
  return {.features = {3, 4, 6}, .action = {kind, kind == data::ActionKind::continuous ? 2U : 5U}};
}

// An episode of `steps` steps that ends by termination (`terminated`) or by truncation.
inline data::Episode make_episode(const data::DatasetSpec& spec, std::size_t number, Eigen::Index steps,
                                  bool terminated) {
  data::Episode episode;
  episode.seed = 7000 + number;
  for (const data::View view : data::all_views) {
    if (!spec.has(view)) continue;
    auto& values = episode.view(view);
    values.resize(static_cast<Eigen::Index>(spec.features_of(view)), steps + 1);
    for (Eigen::Index t = 0; t <= steps; ++t) {
      for (Eigen::Index j = 0; j < values.rows(); ++j) values(j, t) = observation_value(number, view, t, j);
    }
  }
  if (spec.action.kind == data::ActionKind::continuous) {
    episode.actions.resize(static_cast<Eigen::Index>(spec.action.size), steps);
    for (Eigen::Index t = 0; t < steps; ++t) {
      for (Eigen::Index j = 0; j < episode.actions.rows(); ++j) episode.actions(j, t) = action_value(number, t, j);
    }
  } else {
    episode.action_indices.resize(steps);
    for (Eigen::Index t = 0; t < steps; ++t) {
      episode.action_indices[t] = static_cast<std::int64_t>((number + static_cast<std::size_t>(t)) % spec.action.size);
    }
  }
  episode.rewards.resize(steps);
  for (Eigen::Index t = 0; t < steps; ++t) episode.rewards[t] = 0.25 * static_cast<double>(t) - static_cast<double>(number);
  episode.terminations = data::Flags::Zero(steps);
  episode.truncations = data::Flags::Zero(steps);
  (terminated ? episode.terminations : episode.truncations)[steps - 1] = 1;
  return episode;
}

// Three episodes (5 steps terminated, 7 truncated, 1 terminated) in every view.
inline data::Dataset make_dataset(data::ActionKind kind) {
  data::Dataset dataset;
  dataset.spec = small_spec(kind);
  dataset.metadata = {.dataset_id = "test/small-v0",
                      .task = "Small",
                      .seed = 42,
                      .policy = "a fixture, not a policy",
                      .settings = "--steps 5 --episodes 3\nline two",
                      .hoil_version = ""};
  dataset.episodes.push_back(make_episode(dataset.spec, 0, 5, true));
  dataset.episodes.push_back(make_episode(dataset.spec, 1, 7, false));
  dataset.episodes.push_back(make_episode(dataset.spec, 2, 1, true));
  return dataset;
}

// A fresh folder under the system's temporary one, removed with everything in it at scope exit.
class ScratchFolder {
public:
  explicit ScratchFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] std::filesystem::path operator/(const std::string& file) const { return path_ / file; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

private:
  std::filesystem::path path_;
};

inline std::vector<char> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Opens the file read-write with HDF5, lets `alter` change it, closes it and seals it again.
inline void tamper(const std::filesystem::path& path, const std::function<void(hid_t file)>& alter) {
  {
    const data::hdf5::Handle file = data::hdf5::file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    if (!file.valid()) throw std::runtime_error("tamper: cannot open " + path.string());
    alter(file.get());
  }
  std::vector<char> bytes = file_bytes(path);
  data::seal::apply(std::as_writable_bytes(std::span(bytes)));
  write_bytes(path, bytes);
}

// Replaces dataset `name` (a path inside the file) with one of `type` and `dims` holding `values`
// (converted by HDF5 from `memory_type`).
inline void replace_dataset(hid_t file, const std::string& name, hid_t type, hid_t memory_type,
                            const std::vector<hsize_t>& dims, const void* values) {
  H5Ldelete(file, name.c_str(), H5P_DEFAULT);
  const data::hdf5::Handle space =
      data::hdf5::dataspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  const data::hdf5::Handle set =
      data::hdf5::dataset(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!set.valid() || H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0) {
    throw std::runtime_error("replace_dataset: cannot write " + name);
  }
}

}  // namespace hoil::test
