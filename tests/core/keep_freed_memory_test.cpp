// keep_freed_memory() takes effect on glibc: before it, a 64 MB buffer is an mmap of its own
// (mallinfo2's hblkhd grows by it); after it, the buffer comes from the heap, and freeing it
// returns nothing to the system (the heap's arena keeps its size). Under AddressSanitizer malloc is
// the sanitizer's, whose mallopt does nothing, and keep_freed_memory() must say it took no effect.
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "check.hpp"
#include "hoil/core/keep_freed_memory.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define HOIL_TEST_ASAN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HOIL_TEST_ASAN_ALLOCATOR 1
#endif
#endif

namespace {

constexpr std::size_t large = std::size_t(64) << 20;

#if defined(__GLIBC__) && !defined(HOIL_TEST_ASAN_ALLOCATOR)
// Bytes in mmapped blocks while a large buffer is held, less those before it.
std::size_t mapped_by_large_buffer() {
  const std::size_t before = mallinfo2().hblkhd;
  void* buffer = std::malloc(large);
  HOIL_CHECK(buffer != nullptr);
  std::memset(buffer, 1, 4096);
  const std::size_t during = mallinfo2().hblkhd;
  std::free(buffer);
  return during - before;
}

void large_buffers_come_from_the_heap() {
  HOIL_CHECK_MSG(mapped_by_large_buffer() >= large, "without the setting a 64 MB buffer should be an mmap of its own");
  HOIL_CHECK(hoil::keep_freed_memory());
  HOIL_CHECK_MSG(mapped_by_large_buffer() == 0, "after keep_freed_memory() a 64 MB buffer was still mmapped");
  const std::size_t arena = mallinfo2().arena;
  HOIL_CHECK_MSG(arena >= large, "the freed 64 MB buffer was returned to the system");
}
#endif

}  // namespace

int main() {
  return hoil::test::run("keep_freed_memory_test", [] {
#if defined(HOIL_TEST_ASAN_ALLOCATOR)
    HOIL_CHECK_MSG(!hoil::keep_freed_memory(), "under AddressSanitizer's allocator the setting cannot take effect");
#elif defined(__GLIBC__)
    large_buffers_come_from_the_heap();
#else
    HOIL_CHECK(!hoil::keep_freed_memory());
#endif
  });
}
