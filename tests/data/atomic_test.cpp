// A failed write leaves the file already at the path as it was and no temporary file behind:
// refused before the disk is touched (an invalid dataset), the temporary cannot be created (a
// folder stands in its way; a missing folder), or the disk fills up in the middle of the write
// (a file-size limit, which also works when the tests run as root and permissions do not).
#include <sys/resource.h>

#include <csignal>
#include <limits>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"

namespace {

using hoil::data::ActionKind;

// Lowers the file-size limit for its lifetime; writes beyond it fail with EFBIG (SIGXFSZ, which
// would kill the process, is ignored meanwhile).
class FileSizeLimit {
public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &lowered);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }

private:
  rlimit saved_{};
  void (*previous_handler_)(int) = nullptr;
};

}  // namespace

int main() {
  return hoil::test::run("data_atomic", [] {
    const hoil::test::ScratchFolder folder("hoil-data-atomic");
    const auto path = folder / "data.hdf5";
    const auto temporary = folder / "data.hdf5.tmp";
    const hoil::data::Dataset original = hoil::test::make_dataset(ActionKind::continuous);
    hoil::data::write_dataset(path, original);
    const std::vector<char> before = hoil::test::file_bytes(path);

    // A larger dataset of the same task: what the failed writes below try to put in its place.
    hoil::data::Dataset larger = original;
    larger.metadata.task = "Larger";
    for (std::size_t i = 0; i < 40; ++i) {
      larger.episodes.push_back(hoil::test::make_episode(larger.spec, 3 + i, 200, i % 2 == 0));
    }

    // Refused before the disk is touched.
    hoil::data::Dataset invalid = larger;
    invalid.episodes[1].view(hoil::data::View::expert)(0, 0) = std::numeric_limits<float>::quiet_NaN();
    HOIL_CHECK_THROWS(hoil::invalid_argument, hoil::data::write_dataset(path, invalid),
                      "dataset episode 1: observations/expert: [0][0] is nan");
    HOIL_CHECK(hoil::test::file_bytes(path) == before);
    HOIL_CHECK(!std::filesystem::exists(temporary));

    // The temporary file cannot be created: a folder stands where it would go. The folder is not
    // the writer's to remove, and stays.
    std::filesystem::create_directory(temporary);
    HOIL_CHECK_THROWS(hoil::file_error, hoil::data::write_dataset(path, larger), "data.hdf5.tmp");
    HOIL_CHECK(hoil::test::file_bytes(path) == before);
    HOIL_CHECK(std::filesystem::is_directory(temporary));
    std::filesystem::remove(temporary);

    // No such folder.
    HOIL_CHECK_THROWS(hoil::file_error, hoil::data::write_dataset(folder / "missing" / "d.hdf5", larger),
                      "cannot create the temporary file");

    // The disk fills up in the middle of the write.
    {
      const FileSizeLimit limit(static_cast<rlim_t>(before.size()) + 4096);
      HOIL_CHECK_THROWS(hoil::file_error, hoil::data::write_dataset(path, larger), "cannot write dataset");
    }
    HOIL_CHECK(hoil::test::file_bytes(path) == before);
    HOIL_CHECK(!std::filesystem::exists(temporary));
    HOIL_CHECK(hoil::data::read_dataset(path, original.spec).metadata.task == "Small");

    // A temporary file left by a write that was killed is not read and is replaced next time.
    hoil::test::write_bytes(temporary, {'p', 'a', 'r', 't'});
    HOIL_CHECK(hoil::data::read_dataset(path, original.spec).episodes.size() == 3);
    hoil::data::write_dataset(path, larger);
    HOIL_CHECK(!std::filesystem::exists(temporary));
    HOIL_CHECK(hoil::data::read_dataset(path, original.spec).episodes.size() == 43);
  });
}
