// A fixed pool of threads that runs one indexed job at a time: for_each_index(n, f) calls f(i)
// for every i in [0, n) and returns when all calls have finished. The caller works too, so a pool
// of T threads starts T - 1 workers. Which thread runs which index varies; jobs whose calls touch
// disjoint data (one environment copy each) therefore give the same results for any T.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "hoil/core/error.hpp"

namespace hoil {

class ThreadPool {
public:
  // Throws invalid_argument unless threads >= 1.
  explicit ThreadPool(std::size_t threads) {
    if (threads == 0) throw invalid_argument("ThreadPool: the number of threads must be at least 1");
    workers_.reserve(threads - 1);
    for (std::size_t i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ThreadPool(ThreadPool&&) = delete;
  ThreadPool& operator=(ThreadPool&&) = delete;
  ~ThreadPool() {
    stopping_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& worker : workers_) worker.join();
  }

  [[nodiscard]] std::size_t size() const noexcept { return workers_.size() + 1; }

  // Calls task(i) for each i in [0, count) on the pool's threads. If calls throw, the first
  // exception is rethrown here after every call has finished. Not reentrant: one job at a time.
  template <typename F>
  void for_each_index(std::size_t count, F&& task) {
    job_ = &task;
    invoke_ = [](void* job, std::size_t i) { (*static_cast<std::remove_reference_t<F>*>(job))(i); };
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    pending_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    run_indices();
    for (std::uint32_t left = pending_.load(std::memory_order_acquire); left != 0;
         left = pending_.load(std::memory_order_acquire)) {
      spin_then_wait(pending_, left);
    }
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  }

private:
  // Workers start before any job exists, at generation 0; starting from a fresh load instead
  // could skip a job issued while the thread was being created.
  void work() {
    std::uint32_t seen = 0;
    for (;;) {
      spin_then_wait(generation_, seen);
      seen = generation_.load(std::memory_order_acquire);
      if (stopping_.load(std::memory_order_relaxed)) return;
      run_indices();
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
    }
  }

  // A job of environment steps lasts tens of microseconds; being woken by the kernel costs
  // several. Spinning briefly first (about 10 microseconds) keeps short jobs from paying it,
  // and a thread that finds nothing to do then sleeps as before.
  static void spin_then_wait(const std::atomic<std::uint32_t>& value, std::uint32_t old) {
    for (int i = 0; i < 256; ++i) {
      if (value.load(std::memory_order_acquire) != old) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    value.wait(old, std::memory_order_acquire);
  }

  void run_indices() {
    for (std::size_t i = next_.fetch_add(1, std::memory_order_relaxed); i < count_;
         i = next_.fetch_add(1, std::memory_order_relaxed)) {
      try {
        invoke_(job_, i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
    }
  }

  // The current job; written by the caller before the generation is bumped (release), read by
  // workers after they see the new generation (acquire).
  void* job_ = nullptr;
  void (*invoke_)(void*, std::size_t) = nullptr;
  std::size_t count_ = 0;

  std::atomic<std::size_t> next_{0};
  std::atomic<std::uint32_t> pending_{0};
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<bool> stopping_{false};
  std::mutex failure_mutex_;
  std::exception_ptr failure_;
  std::vector<std::thread> workers_;
};

}  // namespace hoil
