// Every way a file can be wrong is refused with a hoil::file_error naming the file and, where the
// fault is inside, the group, dataset or attribute: missing, empty, foreign, another tool's HDF5,
// truncated at many lengths, a flipped byte anywhere; and, in files altered with HDF5 and sealed
// again (so that the reader's own checks must find them), a missing group, dataset or attribute,
// wrong shapes, wrong element types, NaN, a flag of 2, totals that do not add up.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"

namespace {

using hoil::data::ActionKind;
namespace h5 = hoil::data::hdf5;

const hoil::data::DatasetSpec spec = hoil::test::small_spec(ActionKind::continuous);

void read(const std::filesystem::path& path) { (void)hoil::data::read_dataset(path, spec); }

void whole_file_faults(const hoil::test::ScratchFolder& folder, const std::filesystem::path& good) {
  const std::string good_name = good.string();
  HOIL_CHECK_THROWS(hoil::file_error, read(folder / "absent.hdf5"), "does not exist");
  HOIL_CHECK_THROWS(hoil::file_error, read(folder / "absent.hdf5"), "absent.hdf5");

  const auto text = folder / "notes.hdf5";
  hoil::test::write_bytes(text, {'h', 'e', 'l', 'l', 'o', '\n'});
  HOIL_CHECK_THROWS(hoil::file_error, read(text), "not HDF5");

  // An HDF5 file written by another tool (no hoil seal) is recognised as such.
  const auto foreign = folder / "foreign.hdf5";
  {
    const h5::QuietErrors quiet;
    const h5::Handle file = h5::file(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    HOIL_CHECK(file.valid());
  }
  HOIL_CHECK_THROWS(hoil::file_error, read(foreign), "not one written by hoil");

  const std::vector<char> bytes = hoil::test::file_bytes(good);
  HOIL_CHECK(bytes.size() > 2048);
  // Cut short at many lengths, from nothing to one byte short: each is refused as truncated.
  const auto cut = folder / "cut.hdf5";
  for (const std::size_t length : {std::size_t{0}, std::size_t{4}, std::size_t{23}, std::size_t{100},
                                   std::size_t{512}, std::size_t{1000}, bytes.size() / 2, bytes.size() - 1}) {
    hoil::test::write_bytes(cut, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(length)));
    HOIL_CHECK_THROWS(hoil::file_error, read(cut), "truncated");
  }
  // A flipped byte is found wherever it is: in the seal, its padding, HDF5's metadata, the data.
  const auto flipped = folder / "flipped.hdf5";
  int refused = 0;
  int tried = 0;
  for (std::size_t at = 0; at < bytes.size(); at += 97) {
    std::vector<char> changed = bytes;
    changed[at] = static_cast<char>(changed[at] ^ 0x10);
    hoil::test::write_bytes(flipped, changed);
    ++tried;
    try {
      read(flipped);
    } catch (const hoil::file_error& e) {
      refused += std::string(e.what()).find("flipped.hdf5") != std::string::npos ? 1 : 0;
    }
  }
  HOIL_CHECK_MSG(refused == tried, std::to_string(tried - refused) + " of " + std::to_string(tried) +
                                       " flipped bytes were not refused");
  std::vector<char> middle = bytes;
  middle[bytes.size() / 2] = static_cast<char>(~middle[bytes.size() / 2]);
  hoil::test::write_bytes(flipped, middle);
  HOIL_CHECK_THROWS(hoil::file_error, read(flipped), "checksum mismatch");
  // Bytes appended after the end are refused too.
  std::vector<char> longer = bytes;
  longer.push_back('x');
  hoil::test::write_bytes(flipped, longer);
  HOIL_CHECK_THROWS(hoil::file_error, read(flipped), "trailing bytes");
}

// Copies the good file, alters the copy, and checks the reader's message names `fragment`.
void refused_after(const hoil::test::ScratchFolder& folder, const std::filesystem::path& good, const char* label,
                   const std::function<void(hid_t)>& alter, const std::string& fragment) {
  const auto path = folder / (std::string(label) + ".hdf5");
  std::filesystem::copy_file(good, path, std::filesystem::copy_options::overwrite_existing);
  {
    const h5::QuietErrors quiet;
    hoil::test::tamper(path, alter);
  }
  bool thrown = false;
  try {
    read(path);
  } catch (const hoil::file_error& e) {
    thrown = true;
    const std::string message = e.what();
    HOIL_CHECK_MSG(message.find(fragment) != std::string::npos && message.find(path.string()) != std::string::npos,
                   std::string(label) + ": message lacks \"" + fragment + "\" or the file name: " + message);
  }
  HOIL_CHECK_MSG(thrown, std::string(label) + ": the altered file was read without error");
}

// Through the opened object: HDF5 1.10 cannot write an attribute opened with H5Aopen_by_name.
void write_int_attribute(hid_t file, const char* object, const char* name, std::int64_t value) {
  const h5::Handle owner(H5Oopen(file, object, H5P_DEFAULT), H5Oclose);
  const h5::Handle attr = h5::attribute(H5Aopen(owner.get(), name, H5P_DEFAULT));
  if (H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) throw std::runtime_error("cannot write attribute");
}

void structural_faults(const hoil::test::ScratchFolder& folder, const std::filesystem::path& good) {
  using hoil::test::replace_dataset;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  refused_after(folder, good, "no-group", [](hid_t f) { H5Ldelete(f, "episode_1", H5P_DEFAULT); },
                "holds 2 objects, but total_episodes is 3");
  refused_after(folder, good, "renamed-group",
                [](hid_t f) { H5Lmove(f, "episode_1", f, "episode_9", H5P_DEFAULT, H5P_DEFAULT); },
                "episode_1: the group is missing");
  refused_after(folder, good, "no-rewards", [](hid_t f) { H5Ldelete(f, "episode_2/rewards", H5P_DEFAULT); },
                "episode_2/rewards: the dataset is missing");
  refused_after(folder, good, "no-learner-view",
                [](hid_t f) { H5Ldelete(f, "episode_0/observations/learner", H5P_DEFAULT); },
                "episode_0/observations/learner: the dataset is missing");
  refused_after(folder, good, "no-observations",
                [](hid_t f) { H5Ldelete(f, "episode_1/observations", H5P_DEFAULT); },
                "episode_1/observations: the group is missing");
  refused_after(folder, good, "no-seed", [](hid_t f) { H5Adelete(f, "seed"); }, "attribute 'seed' is missing");

  // Episode 0 has 5 steps: actions of 4 rows, observations of 5 rows (not T + 1), 2 features
  // where the expert view has 3.
  refused_after(folder, good, "short-actions",
                [](hid_t f) {
                  const std::vector<float> v(4 * 2, 0.F);
                  replace_dataset(f, "episode_0/actions", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {4, 2}, v.data());
                },
                "episode_0/actions: has shape (4, 2), expected (5, 2)");
  refused_after(folder, good, "observations-not-T-plus-1",
                [](hid_t f) {
                  const std::vector<float> v(5 * 3, 0.F);
                  replace_dataset(f, "episode_0/observations/expert", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {5, 3},
                                  v.data());
                },
                "episode_0/observations/expert: has shape (5, 3), expected (6, 3)");
  refused_after(folder, good, "fewer-features",
                [](hid_t f) {
                  const std::vector<float> v(6 * 2, 0.F);
                  replace_dataset(f, "episode_0/observations/expert", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {6, 2},
                                  v.data());
                },
                "episode_0/observations/expert: has shape (6, 2), expected (6, 3)");
  refused_after(folder, good, "flat-rewards",
                [](hid_t f) {
                  const std::vector<double> v(5, 0.0);
                  replace_dataset(f, "episode_0/rewards", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {5, 1}, v.data());
                },
                "episode_0/rewards: has shape (5, 1), expected (5,)");
  // Another view than the one asked for is checked too, though not loaded.
  refused_after(folder, good, "full-view-shape",
                [](hid_t f) {
                  const std::vector<float> v(2 * 6, 0.F);
                  replace_dataset(f, "episode_2/observations/full", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {2, 5},
                                  v.data());
                },
                "episode_2/observations/full: has shape (2, 5), expected (2, 6)");

  refused_after(folder, good, "double-observations",
                [](hid_t f) {
                  const std::vector<double> v(6 * 3, 0.0);
                  replace_dataset(f, "episode_0/observations/expert", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {6, 3},
                                  v.data());
                },
                "episode_0/observations/expert: has elements of another type than float32");
  refused_after(folder, good, "integer-flags",
                [](hid_t f) {
                  const std::vector<std::uint8_t> v(8, 0);
                  replace_dataset(f, "episode_1/truncations", H5T_STD_U8LE, H5T_NATIVE_UINT8, {7}, v.data());
                },
                "episode_1/truncations: has elements of another type");
  refused_after(folder, good, "float-total-steps",
                [](hid_t f) {
                  H5Adelete_by_name(f, "episode_1", "total_steps", H5P_DEFAULT);
                  const h5::Handle space = h5::dataspace(H5Screate(H5S_SCALAR));
                  const h5::Handle attr = h5::attribute(
                      H5Acreate_by_name(f, "episode_1", "total_steps", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                        H5P_DEFAULT, H5P_DEFAULT));
                  const double seven = 7.0;
                  H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &seven);
                },
                "episode_1: attribute 'total_steps' is not int64");

  refused_after(folder, good, "nan-observation",
                [&](hid_t f) {
                  std::vector<float> v(8 * 4, 1.F);
                  v[3 * 4 + 2] = nan;  // step 3, feature 2
                  replace_dataset(f, "episode_1/observations/learner", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {8, 4},
                                  v.data());
                },
                "episode_1/observations/learner: [3][2] is nan");
  refused_after(folder, good, "infinite-reward",
                [](hid_t f) {
                  std::vector<double> v(1, std::numeric_limits<double>::infinity());
                  replace_dataset(f, "episode_2/rewards", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {1}, v.data());
                },
                "episode_2/rewards: [0] is inf");
  refused_after(folder, good, "flag-two",
                [](hid_t f) {
                  const h5::Handle set = h5::dataset(H5Dopen2(f, "episode_0/terminations", H5P_DEFAULT));
                  const h5::Handle type = h5::datatype(H5Dget_type(set.get()));
                  // Written in the file's own type, so HDF5 stores the byte without converting it.
                  const std::vector<std::uint8_t> v = {0, 0, 2, 0, 1};
                  H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
                },
                "episode_0/terminations: [2] is 2; a flag is 0 or 1");
  refused_after(folder, good, "ends-early",
                [](hid_t f) {
                  const h5::Handle set = h5::dataset(H5Dopen2(f, "episode_1/truncations", H5P_DEFAULT));
                  const h5::Handle type = h5::datatype(H5Dget_type(set.get()));
                  const std::vector<std::uint8_t> v = {0, 1, 0, 0, 0, 0, 1};
                  H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
                },
                "episode_1/truncations: [1] ends the episode before its last step");

  refused_after(folder, good, "total-steps",
                [](hid_t f) { write_int_attribute(f, ".", "total_steps", 14); },
                "attribute 'total_steps' is 14, but the episodes' total_steps add up to 13");
  refused_after(folder, good, "episode-id", [](hid_t f) { write_int_attribute(f, "episode_2", "id", 5); },
                "episode_2: attribute 'id' is 5, expected 2");
  refused_after(folder, good, "episode-steps",
                [](hid_t f) { write_int_attribute(f, "episode_1", "total_steps", 6); },
                "episode_1/observations/expert: has shape (8, 3), expected (7, 3)");
  refused_after(folder, good, "format-version",
                [](hid_t f) { write_int_attribute(f, ".", "hoil_format_version", 2); },
                "format version 2, this build reads version 1");
}

// Files a forger could make (altered with HDF5, sealed again) that the reader must refuse before
// it sizes or follows anything from them.
void forged_faults(const hoil::test::ScratchFolder& folder, const std::filesystem::path& good) {
  // Regression: a dataset can declare a shape without storing it (HDF5 allocates storage late).
  // Episode 2 claiming 2^40 steps, with an expert view of (2^40 + 1, 3) declared and never
  // written, had the reader allocate 13 TB for it (std::bad_alloc, or an abort under ASan).
  refused_after(folder, good, "declared-not-stored",
                [](hid_t f) {
                  write_int_attribute(f, "episode_2", "total_steps", std::int64_t{1} << 40);
                  H5Ldelete(f, "episode_2/observations/expert", H5P_DEFAULT);
                  const std::array<hsize_t, 2> dims = {(hsize_t{1} << 40) + 1, 3};
                  const h5::Handle space = h5::dataspace(H5Screate_simple(2, dims.data(), nullptr));
                  const h5::Handle set = h5::dataset(H5Dcreate2(f, "episode_2/observations/expert", H5T_IEEE_F32LE,
                                                                space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
                  if (!set.valid()) throw std::runtime_error("cannot create the declared dataset");
                },
                "episode_2/observations/expert: stores 0 bytes, its shape needs 13194139533324");
  // hoil writes datasets whole and uncompressed: a compressed one is not its file.
  refused_after(folder, good, "compressed",
                [](hid_t f) {
                  H5Ldelete(f, "episode_0/rewards", H5P_DEFAULT);
                  const hsize_t steps = 5;
                  const h5::Handle space = h5::dataspace(H5Screate_simple(1, &steps, nullptr));
                  const h5::Handle create = h5::property_list(H5Pcreate(H5P_DATASET_CREATE));
                  H5Pset_chunk(create.get(), 1, &steps);
                  H5Pset_deflate(create.get(), 9);
                  const h5::Handle set = h5::dataset(H5Dcreate2(f, "episode_0/rewards", H5T_IEEE_F64LE, space.get(),
                                                                H5P_DEFAULT, create.get(), H5P_DEFAULT));
                  const std::vector<double> zeros(5, 0.0);
                  H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
                },
                "its shape needs 40 (hoil writes every dataset whole and uncompressed)");
  // Links hoil does not write are not followed: a soft link can loop, an external one would
  // have HDF5 open whatever file it names.
  refused_after(folder, good, "soft-link",
                [](hid_t f) {
                  H5Ldelete(f, "episode_1", H5P_DEFAULT);
                  H5Lcreate_soft("/episode_0", f, "episode_1", H5P_DEFAULT, H5P_DEFAULT);
                },
                "episode_1: is a soft or external link, not a group");
  refused_after(folder, good, "external-link",
                [](hid_t f) {
                  H5Ldelete(f, "episode_2/rewards", H5P_DEFAULT);
                  H5Lcreate_external("/nonexistent/other.h5", "/rewards", f, "episode_2/rewards", H5P_DEFAULT,
                                     H5P_DEFAULT);
                },
                "episode_2/rewards: is a soft or external link, not a dataset");

  // Regression: read_info accepted discrete actions of size 1, so that
  // read_dataset(path, read_info(path).spec) threw invalid_argument about its own argument.
  const auto one_action = folder / "one-action.hdf5";
  std::filesystem::copy_file(good, one_action, std::filesystem::copy_options::overwrite_existing);
  {
    const h5::QuietErrors quiet;
    hoil::test::tamper(one_action, [](hid_t f) {
      H5Adelete(f, "action_kind");
      const h5::Handle type = h5::string_type(8);
      const h5::Handle space = h5::dataspace(H5Screate(H5S_SCALAR));
      const h5::Handle attr = h5::attribute(H5Acreate2(f, "action_kind", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
      H5Awrite(attr.get(), type.get(), "discrete");
      write_int_attribute(f, ".", "action_size", 1);
    });
  }
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_info(one_action),
                    "attribute 'action_size' is 1, expected >= 2 for discrete actions");
  HOIL_CHECK_THROWS(hoil::file_error, (void)hoil::data::read_info(one_action), one_action.string());
}

}  // namespace

int main() {
  return hoil::test::run("data_corrupt", [] {
    const hoil::test::ScratchFolder folder("hoil-data-corrupt");
    const auto good = folder / "good.hdf5";
    hoil::data::write_dataset(good, hoil::test::make_dataset(ActionKind::continuous));
    (void)hoil::data::read_dataset(good, spec);
    whole_file_faults(folder, good);
    structural_faults(folder, good);
    forged_faults(folder, good);
  });
}
