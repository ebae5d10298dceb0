// A transport for hoil::parallel::Communicator between threads of one process: N "ranks" run as
// threads and all-gather through shared slots. It lets the data-parallel tests run (and run under
// the sanitizers) where MPI is not installed; tests/parallel/mpi_test.cpp runs the same checks
// over MPI.
#pragma once

#include <barrier>
#include <cstddef>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "hoil/parallel/communicator.hpp"

namespace hoil::test {

class ThreadGroup {
public:
  explicit ThreadGroup(int size) : size_(size), barrier_(size), slots_(std::size_t(size)), members_(std::size_t(size)) {
    for (int r = 0; r < size; ++r) members_[std::size_t(r)] = {this, r};
  }

  // Runs body(communicator) on `size` threads, one per rank; rethrows the first exception.
  // A rank that throws leaves the others waiting, so the checks run inside must not throw
  // between collectives on one rank only (HOIL_CHECK records instead of throwing).
  void run(const std::function<void(const parallel::Communicator&)>& body) {
    std::vector<std::thread> threads;
    std::exception_ptr failure;
    std::mutex failure_mutex;
    for (int r = 0; r < size_; ++r) {
      threads.emplace_back([&, r] {
        try {
          body(parallel::Communicator(r, size_, &all_gather, &members_[std::size_t(r)]));
        } catch (...) {
          const std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      });
    }
    for (auto& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
  }

private:
  struct Member {
    ThreadGroup* group;
    int rank;
  };

  static void all_gather(void* handle, const void* mine, void* all, std::size_t bytes) {
    const auto& member = *static_cast<Member*>(handle);
    ThreadGroup& g = *member.group;
    auto& slot = g.slots_[std::size_t(member.rank)];
    slot.assign(static_cast<const std::byte*>(mine), static_cast<const std::byte*>(mine) + bytes);
    g.barrier_.arrive_and_wait();  // every slot written
    for (std::size_t r = 0; r < g.slots_.size(); ++r) std::memcpy(static_cast<std::byte*>(all) + r * bytes, g.slots_[r].data(), bytes);
    g.barrier_.arrive_and_wait();  // every slot read before any is written again
  }

  int size_;
  std::barrier<> barrier_;
  std::vector<std::vector<std::byte>> slots_;
  std::vector<Member> members_;
};

}  // namespace hoil::test
