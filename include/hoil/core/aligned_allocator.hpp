// An allocator whose memory starts on a 64-byte boundary (a cache line, and the widest vector
// register of AVX-512), whatever vector width Eigen was compiled for: network parameters and
// gradients live in such arrays, sliced at 64-byte offsets.
#pragma once

#include <cstddef>
#include <new>

namespace hoil {

template <typename T, std::size_t Alignment = 64>
struct AlignedAllocator {
  static_assert(Alignment >= alignof(T) && (Alignment & (Alignment - 1)) == 0,
                "hoil::AlignedAllocator: the alignment must be a power of two, at least alignof(T)");
  using value_type = T;

  template <typename U>
  struct rebind {
    using other = AlignedAllocator<U, Alignment>;
  };

  AlignedAllocator() noexcept = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U, Alignment>&) noexcept {}  // NOLINT: allocators convert implicitly

  [[nodiscard]] T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{Alignment}));
  }
  void deallocate(T* p, [[maybe_unused]] std::size_t n) noexcept {
    // Sized deallocation is C++14, but clang (before 19) declares the sized operator delete only
    // with -fsized-deallocation; it announces the declaration with this macro.
#if defined(__cpp_sized_deallocation)
    ::operator delete(p, n * sizeof(T), std::align_val_t{Alignment});
#else
    ::operator delete(p, std::align_val_t{Alignment});
#endif
  }

  template <typename U>
  friend bool operator==(const AlignedAllocator&, const AlignedAllocator<U, Alignment>&) noexcept {
    return true;
  }
};

}  // namespace hoil
