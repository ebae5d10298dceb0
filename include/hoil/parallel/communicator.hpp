// A group of processes that train one model together (data-parallel training): each process
// (rank) collects its own samples, and the gradients, statistics and counts that decide an update
// are combined across the group so that every rank takes the same step.
//
// Communicator is a small value type over one operation, all-gather, that a transport supplies
// (hoil/parallel/mpi.hpp for MPI); everything else (sums, averages, maxima) is computed from the
// gathered values in rank order, so that every rank gets bitwise the same result whatever order
// the transport combines in. A default-constructed Communicator is this process alone: every
// operation is then the identity and costs nothing, so one rank gives exactly the result of a
// program that never heard of MPI.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "hoil/core/error.hpp"

namespace hoil::parallel {

class Communicator {
public:
  // all_gather(handle, mine, all, bytes): every rank contributes `bytes` bytes and receives the
  // contributions of ranks 0..size-1 in order, `size * bytes` bytes in all. Collective: every
  // rank of the group calls it with the same `bytes`.
  using AllGather = void (*)(void* handle, const void* mine, void* all, std::size_t bytes);

  Communicator() noexcept = default;  // this process alone

  Communicator(int rank, int size, AllGather all_gather, void* handle) : rank_(rank), size_(size), all_gather_(all_gather), handle_(handle) {
    if (size < 1 || rank < 0 || rank >= size || (size > 1 && all_gather == nullptr)) {
      throw invalid_argument(hoil::detail::concat("hoil::parallel::Communicator: rank ", rank, " of ", size,
                                                  " processes is not a valid position in a group"));
    }
  }

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool alone() const noexcept { return size_ == 1; }

  // Every rank's `mine` (the same length on each), rank after rank.
  template <typename T>
  [[nodiscard]] std::vector<T> gather(std::span<const T> mine) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<T> all(mine.size() * std::size_t(size_));
    if (alone()) {
      std::memcpy(all.data(), mine.data(), mine.size_bytes());
    } else {
      all_gather_(handle_, mine.data(), all.data(), mine.size_bytes());
    }
    return all;
  }

  // values <- the sum over ranks of each rank's values, added in rank order.
  template <typename T>
  void sum(std::span<T> values) const {
    if (alone()) return;
    const std::vector<T> all = gather(std::span<const T>(values));
    for (std::size_t i = 0; i < values.size(); ++i) {
      T total = all[i];
      for (std::size_t r = 1; r < std::size_t(size_); ++r) total += all[r * values.size() + i];
      values[i] = total;
    }
  }

  // values <- the mean over ranks (a gradient of a mean loss over the union of the ranks'
  // equally sized batches).
  template <typename T>
  void average(std::span<T> values) const {
    if (alone()) return;
    sum(values);
    const T scale = T(1) / T(size_);
    for (T& v : values) v *= scale;
  }

  // values <- the maximum over ranks of each entry.
  template <typename T>
  void max(std::span<T> values) const {
    if (alone()) return;
    const std::vector<T> all = gather(std::span<const T>(values));
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = all[i];
      for (std::size_t r = 1; r < std::size_t(size_); ++r) values[i] = std::max(values[i], all[r * values.size() + i]);
    }
  }

  // Returns when every rank has called it. Collective.
  void barrier() const {
    const std::uint8_t nothing = 0;
    if (!alone()) (void)gather(std::span<const std::uint8_t>(&nothing, 1));
  }

  // A value every rank must hold equally (a count, a flag): throws invalid_argument naming
  // `what` on a rank where the ranks disagree. Collective.
  void require_same(std::uint64_t value, const char* what) const {
    if (alone()) return;
    const std::vector<std::uint64_t> all = gather(std::span<const std::uint64_t>(&value, 1));
    for (std::size_t r = 0; r < all.size(); ++r) {
      if (all[r] != value) {
        throw invalid_argument(hoil::detail::concat("hoil::parallel: ", what, " is ", value, " on rank ", rank_, " and ",
                                                    all[r], " on rank ", r, "; data-parallel ranks must agree on it"));
      }
    }
  }

private:
  int rank_ = 0;
  int size_ = 1;
  AllGather all_gather_ = nullptr;
  void* handle_ = nullptr;
};

}  // namespace hoil::parallel
