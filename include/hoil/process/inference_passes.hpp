// Inference over a batch of any size in passes of a bounded number of columns, so that a
// network's workspace stays small (Classifier::logits, ClonedPolicy::act).
//
// On screens (4096 inputs or more) a pass takes 64 columns: a convolutional network's workspace
// is hundreds of bytes per pixel, and passes of 64 keep each buffer under 32 MB, which glibc's
// allocator reuses whatever the batch's size; larger passes take fresh pages (a page fault each)
// whenever the size changes. 1024 screens through D1 took 4.3 s in passes of 594 and 0.33 s in
// passes of 64, with the same logits to the bit. That is not so for every batch: Eigen multiplies a
// one-column pass by a matrix-vector product, and some remainders take other kernel paths, so a
// logit's last bits can depend on the size of the pass it was in (README, "climb at five seeds").
// Smaller inputs: about 16M input values (64 MB) a pass, at least 256 columns.
#pragma once

#include <algorithm>
#include <cstddef>

#include <Eigen/Core>

namespace hoil::process {

[[nodiscard]] constexpr Eigen::Index inference_columns(std::size_t input_size) noexcept {
  return input_size >= 4096 ? 64 : std::max<Eigen::Index>(256, (Eigen::Index(1) << 24) / Eigen::Index(input_size));
}

// Calls pass(first, count) for consecutive column ranges of at most `columns` covering [0, n).
template <typename Pass>
void for_each_inference_pass(Eigen::Index n, Eigen::Index columns, Pass&& pass) {
  for (Eigen::Index first = 0; first < n; first += columns) pass(first, std::min(columns, n - first));
}

}  // namespace hoil::process
