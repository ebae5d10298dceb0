// Fuzz target: hoil::data's HDF5 dataset reader on bytes. HDF5 reads files, not memory, so each
// input is written to a per-process file on a RAM disk (fuzz_support.hpp's ScratchFile), then
// read_info and read_dataset (expecting what the file says it holds: all its views, or only the
// expert view, chosen by the input's last byte) must load it or throw a hoil::error naming it.
//
// Built twice:
//   hoil_fuzz_dataset       the input as it is: the damage a disk, a copy or another tool does.
//                           The seal (seal.hpp) must refuse it before HDF5 parses a byte.
//   hoil_fuzz_dataset_hdf5  (HOIL_FUZZ_RESEAL) the input sealed again first, as a forger would:
//                           the mutations then reach libhdf5's parser, which is C, not
//                           instrumented, and not robust against crafted files (see the README's
//                           "Fuzzing"). Its findings are mostly libhdf5's; ctest does not run it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hoil/data/reader.hpp"
#include "hoil/data/seal.hpp"
#include "hoil/data/validate.hpp"

namespace {

void exercise(std::span<const std::byte> bytes, bool expert_only) {
  static const hoil::fuzz::ScratchFile file("hoil-fuzz-dataset");
  file.write(bytes);
  const std::string name = file.path().string();
  try {
    const hoil::data::DatasetInfo info = hoil::data::read_info(file.path());
    hoil::data::DatasetSpec expected = info.spec;
    if (expert_only && info.spec.has(hoil::data::View::expert)) expected = info.spec.only({hoil::data::View::expert});
    const hoil::data::Dataset dataset = hoil::data::read_dataset(file.path(), expected);
    hoil::data::check(dataset);  // what was loaded keeps every rule, by the writer's own check
    hoil::fuzz::require(dataset.total_steps() == info.total_steps, "loaded steps differ from total_steps");
  } catch (const hoil::invalid_argument& e) {
    // The expectation came from the file: read_info passed a spec read_dataset calls invalid.
    std::fprintf(stderr, "invalid_argument from a file's own spec: %s\n", e.what());
    std::abort();
  } catch (const hoil::error& e) {
    hoil::fuzz::require_names(e, name);
  }
  // Every handle the reader opened is closed, whatever it refused.
  hoil::fuzz::require(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0, "the reader left an HDF5 object open");
}

}  // namespace

// libhdf5 is C, uninstrumented and not ours; two of its habits on malformed files would stop
// every run without telling us anything about hoil's reader:
// - it mallocs sizes read from the file (a heap claiming 2^64 bytes) and handles a NULL return
//   as an error: allocator_may_return_null=1 gives it the NULL a real malloc gives. C++
//   allocations (operator new: every vector and string of ours) still fail the run;
// - it leaks on some of its error paths (an object-header cache entry when H5Fopen fails,
//   HDF5 1.10.8): leaks whose stack passes through libhdf5 are not reported. hoil asks HDF5 for
//   no memory it must free itself, so a leak of ours has no libhdf5 frame.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> input = hoil::fuzz::as_bytes(data, size);
  const bool expert_only = size != 0 && (data[size - 1] & 1U) != 0;
#if defined(HOIL_FUZZ_RESEAL)
  if (input.size() < hoil::data::layout::user_block_bytes) return 0;
  std::vector<std::byte> sealed(input.begin(), input.end());
  hoil::data::seal::apply(sealed);
  exercise(sealed, expert_only);
#else
  exercise(input, expert_only);
#endif
  return 0;
}
