// Fuzz target: hoil::data's reader against well-formed HDF5 files with the wrong things in them.
//
// libhdf5 cannot be fuzzed safely from raw bytes (hoil_fuzz_dataset_hdf5 finds its own bugs),
// so this target never gives it malformed bytes: the input is a recipe of alterations that the
// target applies through HDF5's own API to a valid hoil dataset (fixtures.hpp): links deleted or
// made soft or external, attributes of other types, values and lengths, datasets of other
// types, ranks and shapes (up to 2^62 elements, declared but never stored), chunked or
// compressed, single values poked (NaN, a flag of 2, an action index out of range), groups and
// datasets swapped, episodes copied, objects added to the root, an episode claiming up to 2^63
// steps with every dataset declared in the shape that claim implies. The result is sealed and read
// with read_info and read_dataset, which must load it or throw a hoil::error naming the file;
// what HDF5 parses is always a well-formed file, so what is found is hoil's.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "fixtures.hpp"
#include "fuzz_support.hpp"
#include "hoil/data/hdf5.hpp"
#include "hoil/data/reader.hpp"
#include "hoil/data/seal.hpp"
#include "hoil/data/validate.hpp"
#include "hoil/data/writer.hpp"

namespace {

namespace h5 = hoil::data::hdf5;
using hoil::data::ActionKind;

constexpr const char* objects[] = {
    ".",
    "episode_0",
    "episode_0/observations",
    "episode_0/observations/expert",
    "episode_0/observations/learner",
    "episode_0/observations/full",
    "episode_0/actions",
    "episode_0/rewards",
    "episode_0/terminations",
    "episode_0/truncations",
    "episode_1",
    "episode_1/observations",
    "episode_1/observations/expert",
    "episode_1/observations/full",
    "episode_1/actions",
    "episode_1/rewards",
    "episode_1/terminations",
    "episode_1/truncations",
    "episode_2",
};
constexpr const char* datasets[] = {
    "episode_0/observations/expert", "episode_0/observations/learner", "episode_0/observations/full",
    "episode_0/actions",             "episode_0/rewards",              "episode_0/terminations",
    "episode_0/truncations",         "episode_1/observations/expert",  "episode_1/actions",
    "episode_1/rewards",             "episode_1/terminations",
};
constexpr const char* attributes[] = {
    "total_episodes", "total_steps", "dataset_id", "algorithm_name", "data_format", "hoil_format",
    "hoil_format_version", "hoil_version", "task", "settings", "seed", "views", "expert_features",
    "learner_features", "full_features", "action_kind", "action_size", "id",
};
constexpr const char* texts[] = {
    "hoil.dataset", "hdf5", "continuous", "discrete", "expert", "learner", "full", "expert,learner",
    "expert,full", "expert,learner,full", "learner,expert", "expert,expert", "", ",", "expert,", ",expert",
    "Expert", "hoil.dataset\n", "expert,learner,full,extra",
};

std::int64_t interesting_int(FuzzedDataProvider& in) {
  constexpr std::int64_t table[] = {0, 1, -1, 2, 3, 4, 5, 6, 7, 1LL << 31, 1LL << 32, 1LL << 40, 1LL << 62,
                                    std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min()};
  return in.ConsumeBool() ? in.PickValueInArray(table) : in.ConsumeIntegral<std::int64_t>();
}

hsize_t interesting_extent(FuzzedDataProvider& in) {
  constexpr hsize_t table[] = {0, 1, 2, 3, 4, 5, 6, 7, 1ULL << 20, 1ULL << 31, 1ULL << 40, 1ULL << 62};
  return in.ConsumeBool() ? in.PickValueInArray(table) : in.ConsumeIntegralInRange<hsize_t>(0, 64);
}

h5::Handle open_object(hid_t file, const char* path) {
  return {H5Oopen(file, path, H5P_DEFAULT), H5Oclose};
}

// A file type for an attribute or a dataset; `strings` allows fixed and variable-length text.
h5::Handle pick_type(FuzzedDataProvider& in, bool strings) {
  switch (in.ConsumeIntegralInRange(0, strings ? 9 : 7)) {
    case 0: return h5::datatype(H5Tcopy(H5T_IEEE_F32LE));
    case 1: return h5::datatype(H5Tcopy(H5T_IEEE_F64LE));
    case 2: return h5::datatype(H5Tcopy(H5T_STD_I64LE));
    case 3: return h5::datatype(H5Tcopy(H5T_STD_U64LE));
    case 4: return h5::datatype(H5Tcopy(H5T_STD_U8LE));
    case 5: return h5::datatype(H5Tcopy(H5T_STD_I32BE));
    case 6: return h5::bool_type();
    case 7: return h5::datatype(H5Tcopy(H5T_IEEE_F32BE));
    case 8: return h5::string_type(in.ConsumeIntegralInRange<std::size_t>(1, 300));
    default: {
      h5::Handle type = h5::datatype(H5Tcopy(H5T_C_S1));
      H5Tset_size(type.get(), H5T_VARIABLE);
      return type;
    }
  }
}

void delete_link(FuzzedDataProvider& in, hid_t file) { H5Ldelete(file, in.PickValueInArray(objects), H5P_DEFAULT); }

// Replaces attribute `name` of an object by a scalar int64 (the type the reader wants for
// numbers) holding an interesting value.
void set_int_attribute(FuzzedDataProvider& in, hid_t file) {
  const h5::Handle owner = open_object(file, in.PickValueInArray(objects));
  const char* name = in.PickValueInArray(attributes);
  const std::int64_t value = interesting_int(in);
  if (!owner.valid()) return;
  H5Adelete(owner.get(), name);
  const h5::Handle space = h5::dataspace(H5Screate(H5S_SCALAR));
  const h5::Handle attr =
      h5::attribute(H5Acreate2(owner.get(), name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (attr.valid()) H5Awrite(attr.get(), H5T_NATIVE_INT64, &value);
}

void set_text_attribute(FuzzedDataProvider& in, hid_t file) {
  const h5::Handle owner = open_object(file, in.PickValueInArray(objects));
  const char* name = in.PickValueInArray(attributes);
  const std::string text = in.ConsumeBool() ? std::string(in.PickValueInArray(texts)) : in.ConsumeRandomLengthString(64);
  if (!owner.valid()) return;
  H5Adelete(owner.get(), name);
  const h5::Handle type = h5::string_type(text.size());
  const h5::Handle space = h5::dataspace(H5Screate(H5S_SCALAR));
  const h5::Handle attr = h5::attribute(H5Acreate2(owner.get(), name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const std::string stored = text.empty() ? std::string(1, '\0') : text;
  if (attr.valid()) H5Awrite(attr.get(), type.get(), stored.data());
}

// An attribute of another type or shape: a number of another type, an array of several values,
// an empty (null) dataspace, a variable-length string; written with zeros where it has data.
void odd_attribute(FuzzedDataProvider& in, hid_t file) {
  const h5::Handle owner = open_object(file, in.PickValueInArray(objects));
  const char* name = in.PickValueInArray(attributes);
  const h5::Handle type = pick_type(in, true);
  const int shape = in.ConsumeIntegralInRange(0, 2);
  const hsize_t count = in.ConsumeIntegralInRange<hsize_t>(0, 4);
  if (!owner.valid() || !type.valid()) return;
  H5Adelete(owner.get(), name);
  const h5::Handle space = h5::dataspace(shape == 0   ? H5Screate(H5S_SCALAR)
                                         : shape == 1 ? H5Screate(H5S_NULL)
                                                      : H5Screate_simple(1, &count, nullptr));
  const h5::Handle attr = h5::attribute(H5Acreate2(owner.get(), name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || shape == 1 || H5Tis_variable_str(type.get()) > 0) return;
  const std::vector<unsigned char> zeros(H5Tget_size(type.get()) * 4 + 8, 0);
  H5Awrite(attr.get(), type.get(), zeros.data());
}

// Replaces a dataset by one of a picked type, rank and shape: stored (zeros, or ones) when it
// is small, declared but never written when it is large (HDF5 allocates contiguous storage
// late, so nothing is stored), optionally chunked and compressed.
void replace_dataset(FuzzedDataProvider& in, hid_t file) {
  const char* path = in.PickValueInArray(datasets);
  const h5::Handle type = pick_type(in, false);
  const int rank = in.ConsumeIntegralInRange(0, 3);
  std::array<hsize_t, 3> dims{};
  for (int d = 0; d < rank; ++d) dims[static_cast<std::size_t>(d)] = interesting_extent(in);
  const int layout = in.ConsumeIntegralInRange(0, 2);  // contiguous, chunked, chunked + deflate
  const bool write = in.ConsumeBool();
  const unsigned char fill = in.ConsumeBool() ? 0 : 1;
  if (!type.valid()) return;
  H5Ldelete(file, path, H5P_DEFAULT);
  const h5::Handle space = h5::dataspace(rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr));
  if (!space.valid()) return;
  const h5::Handle create = h5::property_list(H5Pcreate(H5P_DATASET_CREATE));
  bool small = true;
  std::uint64_t elements = 1;
  for (int d = 0; d < rank; ++d) {
    const hsize_t extent = dims[static_cast<std::size_t>(d)];
    small = small && extent <= 4096 && elements * std::max<hsize_t>(extent, 1) <= 4096;
    elements *= std::max<hsize_t>(extent, 1);
  }
  if (layout != 0 && rank > 0 && small) {
    std::array<hsize_t, 3> chunk{};
    for (int d = 0; d < rank; ++d) chunk[static_cast<std::size_t>(d)] = std::max<hsize_t>(1, dims[static_cast<std::size_t>(d)]);
    H5Pset_chunk(create.get(), rank, chunk.data());
    if (layout == 2) H5Pset_deflate(create.get(), 1);
  }
  const h5::Handle set = h5::dataset(H5Dcreate2(file, path, type.get(), space.get(), H5P_DEFAULT, create.get(), H5P_DEFAULT));
  if (!set.valid() || !small || !write) return;
  // Bytes in the file type itself, so HDF5 copies them without conversion: 0x01 bytes make
  // odd but finite numbers and flags of 1; zeros make 0.
  const std::vector<unsigned char> bytes(elements * H5Tget_size(type.get()), fill);
  H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
}

// Writes one element of an existing dataset, in the dataset's own type where it matters: NaN,
// infinity, a huge number, a flag of 2, an action index out of range.
void poke(FuzzedDataProvider& in, hid_t file) {
  const h5::Handle set = h5::dataset(H5Dopen2(file, in.PickValueInArray(datasets), H5P_DEFAULT));
  const hsize_t at = in.ConsumeIntegralInRange<hsize_t>(0, 20);
  const std::size_t kind = in.ConsumeIntegralInRange<std::size_t>(0, 4);
  if (!set.valid()) return;
  const h5::Handle space = h5::dataspace(H5Dget_space(set.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  // Writing into a large dataset declared but not stored would make HDF5 store all of it.
  if (rank < 0 || count <= 0 || count > 4096) return;
  // Element `at` (modulo the size) of the array in row-major order, as coordinates.
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)), 1);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  std::vector<hsize_t> coordinates(dims.size());
  hsize_t rest = at % static_cast<hsize_t>(count);
  for (std::size_t d = dims.size(); d-- > 0;) {
    coordinates[d] = rest % std::max<hsize_t>(1, dims[d]);
    rest /= std::max<hsize_t>(1, dims[d]);
  }
  if (rank > 0 && H5Sselect_elements(space.get(), H5S_SELECT_SET, 1, coordinates.data()) < 0) return;
  const h5::Handle one = h5::dataspace(H5Screate(H5S_SCALAR));
  const double doubles[] = {std::nan(""), std::numeric_limits<double>::infinity(), -1e300, 2, -1};
  const std::int64_t ints[] = {2, -1, 3, std::numeric_limits<std::int64_t>::min(), 255};
  const h5::Handle type = h5::datatype(H5Dget_type(set.get()));
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT:
      H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, one.get(), space.get(), H5P_DEFAULT, &doubles[kind]);
      break;
    case H5T_ENUM: {
      // The enum's own type, so that a value no member has (2) is stored as it is.
      const auto value = static_cast<signed char>(ints[kind]);
      H5Dwrite(set.get(), type.get(), one.get(), space.get(), H5P_DEFAULT, &value);
      break;
    }
    default:
      H5Dwrite(set.get(), H5T_NATIVE_INT64, one.get(), space.get(), H5P_DEFAULT, &ints[kind]);
      break;
  }
}

void soft_or_external_link(FuzzedDataProvider& in, hid_t file) {
  const char* path = in.PickValueInArray(objects);
  const char* target = in.PickValueInArray(objects);
  const bool external = in.ConsumeBool();
  if (std::string_view(path) == ".") return;
  H5Ldelete(file, path, H5P_DEFAULT);
  if (external) {
    // A file that does not exist: were the reader to follow it, HDF5 would fail, not hang.
    H5Lcreate_external("/nonexistent/hoil-fuzz.h5", target, file, path, H5P_DEFAULT, H5P_DEFAULT);
  } else {
    H5Lcreate_soft(target[0] == '.' ? "/" : target, file, path, H5P_DEFAULT, H5P_DEFAULT);
  }
}

void swap_kind(FuzzedDataProvider& in, hid_t file) {
  const char* path = in.PickValueInArray(objects);
  if (std::string_view(path) == ".") return;
  const h5::Handle object = open_object(file, path);
  const bool was_group = object.valid() && H5Iget_type(object.get()) == H5I_GROUP;
  H5Ldelete(file, path, H5P_DEFAULT);
  if (was_group) {
    const hsize_t three = 3;
    const h5::Handle space = h5::dataspace(H5Screate_simple(1, &three, nullptr));
    const h5::Handle set = h5::dataset(H5Dcreate2(file, path, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  } else {
    const h5::Handle group = h5::group(H5Gcreate2(file, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  }
}

void copy_object(FuzzedDataProvider& in, hid_t file) {
  const char* from = in.PickValueInArray(objects);
  const std::string to = in.ConsumeBool() ? hoil::data::layout::episode_group(in.ConsumeIntegralInRange(0, 4))
                                          : std::string(in.PickValueInArray(objects));
  if (std::string_view(from) == "." || to == ".") return;
  H5Ldelete(file, to.c_str(), H5P_DEFAULT);
  H5Ocopy(file, from, file, to.c_str(), H5P_DEFAULT, H5P_DEFAULT);
}

void add_to_root(FuzzedDataProvider& in, hid_t file) {
  const std::string name = in.ConsumeBool() ? std::string("extra") : in.ConsumeRandomLengthString(16);
  if (name.empty() || name.find('/') != std::string::npos || name == ".") return;
  const h5::Handle group = h5::group(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
}

// Makes an episode claim `steps` steps and every dataset of it the shape that goes with them
// ((steps + 1, features) or (steps, ...)), of its own type: stored when small, declared only when
// large. The reader's shape checks then pass, and only what the file stores can stop it from
// sizing arrays by the claim.
void declare_episode_length(FuzzedDataProvider& in, hid_t file) {
  const std::string episode = hoil::data::layout::episode_group(in.ConsumeIntegralInRange(0, 1));
  const std::int64_t steps = std::max<std::int64_t>(1, interesting_int(in));
  const bool write = in.ConsumeBool();
  {
    const h5::Handle owner = open_object(file, episode.c_str());
    if (!owner.valid()) return;
    H5Adelete(owner.get(), "total_steps");
    const h5::Handle space = h5::dataspace(H5Screate(H5S_SCALAR));
    const h5::Handle attr =
        h5::attribute(H5Acreate2(owner.get(), "total_steps", H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
    if (attr.valid()) H5Awrite(attr.get(), H5T_NATIVE_INT64, &steps);
  }
  for (const char* member : {"observations/expert", "observations/learner", "observations/full", "actions", "rewards",
                             "terminations", "truncations"}) {
    const std::string path = episode + "/" + member;
    if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) continue;
    h5::Handle type;
    std::array<hsize_t, 2> dims{};
    int rank = 0;
    {
      const h5::Handle set = h5::dataset(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
      if (!set.valid()) continue;
      type = h5::datatype(H5Dget_type(set.get()));
      const h5::Handle space = h5::dataspace(H5Dget_space(set.get()));
      rank = H5Sget_simple_extent_ndims(space.get());
      if (rank < 1 || rank > 2) continue;
      H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    }
    dims[0] = static_cast<hsize_t>(steps) + (std::string_view(member).starts_with("observations") ? 1 : 0);
    H5Ldelete(file, path.c_str(), H5P_DEFAULT);
    const h5::Handle space = h5::dataspace(H5Screate_simple(rank, dims.data(), nullptr));
    const h5::Handle set =
        h5::dataset(H5Dcreate2(file, path.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const hsize_t elements = dims[0] * (rank == 2 ? dims[1] : 1);
    if (set.valid() && write && dims[0] <= 4096 && elements <= 4096) {
      const std::vector<unsigned char> zeros(elements * H5Tget_size(type.get()), 0);
      H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    }
  }
}

using Alteration = void (*)(FuzzedDataProvider&, hid_t);
constexpr Alteration alterations[] = {delete_link, set_int_attribute, set_text_attribute, odd_attribute,
                                      replace_dataset, poke, soft_or_external_link, swap_kind, copy_object,
                                      add_to_root, declare_episode_length};

// The bytes of the two base files, written once.
const std::vector<std::byte>& base(const hoil::fuzz::ScratchFile& file, ActionKind kind) {
  static const auto make = [&](ActionKind k) {
    hoil::data::write_dataset(file.path(), hoil::fuzz::small_dataset(k));
    return file.read();
  };
  static const std::vector<std::byte> continuous = make(ActionKind::continuous);
  static const std::vector<std::byte> discrete = make(ActionKind::discrete);
  return kind == ActionKind::continuous ? continuous : discrete;
}

}  // namespace

// As in dataset_fuzz.cpp: libhdf5's allocation failures are errors it handles, its own leaks
// are not reported (this target's files are well formed, but HDF5 still fails on, and may leak
// after, what the alterations make of them).
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hoil::fuzz::ScratchFile file("hoil-fuzz-structure");
  FuzzedDataProvider in(data, size);
  const ActionKind kind = in.ConsumeBool() ? ActionKind::continuous : ActionKind::discrete;
  const bool expert_only = in.ConsumeBool();
  file.write(base(file, kind));
  {
    const h5::QuietErrors quiet;
    const h5::Handle handle = h5::file(H5Fopen(file.path().c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    hoil::fuzz::require(handle.valid(), "cannot open the base file for writing");
    for (int n = 0, count = in.ConsumeIntegralInRange(1, 8); n < count && in.remaining_bytes() > 0; ++n) {
      const Alteration alteration = in.PickValueInArray(alterations);
      // H5Ocopy only as the first alteration: HDF5 1.10.8 can fail to copy an object into
      // space freed earlier in the same session (its metadata cache then holds two tags for one
      // address: "can't insert duplicate key"), cannot close the file after that, and crashes
      // in H5close at exit. A failure of libhdf5's writer, not of the reader under test.
      if (alteration == copy_object && n > 0) continue;
      alteration(in, handle.get());
    }
  }
  hoil::fuzz::require(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0, "the alterations left an HDF5 object open");
  std::vector<std::byte> bytes = file.read();
  hoil::data::seal::apply(bytes);
  file.write(bytes);

  const std::string name = file.path().string();
  try {
    const hoil::data::DatasetInfo info = hoil::data::read_info(file.path());
    hoil::data::DatasetSpec expected = info.spec;
    if (expert_only && info.spec.has(hoil::data::View::expert)) expected = info.spec.only({hoil::data::View::expert});
    const hoil::data::Dataset dataset = hoil::data::read_dataset(file.path(), expected);
    hoil::data::check(dataset);
    hoil::fuzz::require(dataset.total_steps() == info.total_steps, "loaded steps differ from total_steps");
  } catch (const hoil::invalid_argument& e) {
    std::fprintf(stderr, "invalid_argument from a file's own spec: %s\n", e.what());
    std::abort();
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
  hoil::fuzz::require(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0, "the reader left an HDF5 object open");
#if defined(HOIL_FUZZ_H5CLOSE)
  H5close();  // diagnosis: shut the library down after every input, so state it broke shows now
#endif
  return 0;
}
