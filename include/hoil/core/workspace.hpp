// Workspace<T>: a matrix-shaped scratch buffer whose allocation only grows. Sizing it for a
// smaller batch keeps the memory, so a layer that sees batches of alternating sizes (a training
// minibatch, then a pass of another size) reuses its pages instead of taking fresh ones:
// glibc's malloc hands buffers above 32 MB to mmap, and each fresh page is a page fault when
// first written. The contents are unspecified after sizing; callers overwrite them.
#pragma once

#include <cstddef>
#include <vector>

#include "hoil/core/aligned_allocator.hpp"
#include "hoil/core/matrix.hpp"

namespace hoil {

template <typename T>
class Workspace {
public:
  // The buffer as a rows x cols matrix, with at least that capacity.
  Eigen::Map<Matrix<T>> resize(Eigen::Index rows, Eigen::Index cols) {
    const auto size = std::size_t(rows) * std::size_t(cols);
    if (size > storage_.size()) storage_ = std::vector<T, AlignedAllocator<T>>(size);
    rows_ = rows;
    cols_ = cols;
    return matrix();
  }
  [[nodiscard]] Eigen::Map<Matrix<T>> matrix() noexcept { return {storage_.data(), rows_, cols_}; }
  [[nodiscard]] Eigen::Map<const Matrix<T>> matrix() const noexcept { return {storage_.data(), rows_, cols_}; }

private:
  std::vector<T, AlignedAllocator<T>> storage_;
  Eigen::Index rows_ = 0, cols_ = 0;
};

}  // namespace hoil
