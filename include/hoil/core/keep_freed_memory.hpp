// keep_freed_memory(): an opt-in allocator setting for a process that trains on large batches of
// screens (hoil-atari calls it first thing). glibc's malloc gives every buffer above 32 MB its own
// mmap and unmaps it when it is freed, so a buffer whose size changes (a minibatch of screens, then
// a pass of another size: Eigen reallocates a matrix whenever its size changes) takes fresh pages,
// a page fault each, every time. This makes malloc serve every size from its heap (M_MMAP_MAX 0) and
// keep freed memory for reuse (M_TRIM_THRESHOLD at its maximum): the process holds on to its peak
// footprint instead of returning memory to the system. Results do not change; only where the
// memory comes from. Measured: a step of TPIL's encoder pretraining (512 screens, then 256) took
// 0.91 s without it and 0.39 s with it, the same numbers to the bit.
// Returns whether the setting took effect (false where the C library is not glibc).
#pragma once

#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hoil {

inline bool keep_freed_memory() noexcept {
#if defined(__GLIBC__)
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
#else
  return false;
#endif
}

}  // namespace hoil
