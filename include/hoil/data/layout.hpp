// The on-disk layout of a hoil dataset file: the names the writer writes and the reader expects.
//
//   [user block, 512 bytes: hoil's seal, see seal.hpp]                               (hoil)
//   /                      attributes:
//       total_episodes     int64                                                     (Minari)
//       total_steps        int64, the sum of the episodes' total_steps               (Minari)
//       dataset_id         string                                                    (Minari)
//       algorithm_name     string, the policy that acted                             (Minari)
//       data_format        string "hdf5"                                             (Minari)
//       hoil_format        string "hoil.dataset", hoil_format_version int64 1        (hoil)
//       hoil_version, task, settings   strings; seed uint64                          (hoil)
//       views              string, the views present, comma-separated in View order  (hoil)
//       <view>_features    int64 for each view present ("expert_features")           (hoil)
//       action_kind        string "continuous" or "discrete"; action_size int64      (hoil)
//   /episode_<i>           group, i = 0 .. total_episodes - 1                        (Minari)
//       attributes: id int64 (= i), total_steps int64 (= T), seed uint64             (Minari)
//       observations/      group with one dataset per view present               (Minari's Dict
//           expert, learner, full   float32 (T + 1, features)                    space encoding)
//       actions            float32 (T, action_size), or int64 (T,) for discrete      (Minari)
//       rewards            float64 (T,)                                              (Minari)
//       terminations, truncations  h5py's bool (8-bit enum FALSE/TRUE), (T,)         (Minari)
//
// Minari stores a Dict observation space as a group with one dataset per key; the three views are
// such a Dict, so `minari`/h5py code reading observations["expert"] works unchanged. Arrays are
// row-major with the step first, as h5py users expect: element [t][j] is feature j at step t.
// Strings are fixed-length UTF-8 (h5py returns them as bytes; .decode() gives the text).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hoil/core/error.hpp"
#include "hoil/data/spec.hpp"

namespace hoil::data::layout {

// The library version recorded in every file; it must equal project(VERSION) in CMakeLists.txt
// (tests/data checks it against the value CMake passes in).
inline constexpr std::string_view hoil_version = "0.1.0";

inline constexpr std::string_view format_tag = "hoil.dataset";
// Raise when the layout changes in a way an older reader would misread.
inline constexpr std::int64_t format_version = 1;

inline constexpr const char* total_episodes = "total_episodes";
inline constexpr const char* total_steps = "total_steps";
inline constexpr const char* dataset_id = "dataset_id";
inline constexpr const char* algorithm_name = "algorithm_name";
inline constexpr const char* data_format = "data_format";
inline constexpr const char* hoil_format = "hoil_format";
inline constexpr const char* hoil_format_version = "hoil_format_version";
inline constexpr const char* hoil_version_attribute = "hoil_version";
inline constexpr const char* task = "task";
inline constexpr const char* seed = "seed";
inline constexpr const char* settings = "settings";
inline constexpr const char* views = "views";
inline constexpr const char* action_kind = "action_kind";
inline constexpr const char* action_size = "action_size";

inline constexpr const char* episode_id = "id";
inline constexpr const char* observations = "observations";
inline constexpr const char* actions = "actions";
inline constexpr const char* rewards = "rewards";
inline constexpr const char* terminations = "terminations";
inline constexpr const char* truncations = "truncations";

[[nodiscard]] inline std::string episode_group(std::size_t i) { return hoil::detail::concat("episode_", i); }
[[nodiscard]] inline std::string features_attribute(View view) { return hoil::detail::concat(name(view), "_features"); }

// HDF5 starts its own data after this many bytes (a user block; HDF5 needs a power of two of at
// least 512). hoil keeps its seal there; HDF5, h5py and Minari skip it.
inline constexpr std::size_t user_block_bytes = 512;

}  // namespace hoil::data::layout
