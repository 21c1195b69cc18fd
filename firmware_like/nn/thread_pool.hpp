// A fixed set of worker threads made once at start-up, for splitting a layer's work.
//
// run(n, task) calls task(0..n-1) spread over the workers and the calling thread and returns
// when all are done. It allocates nothing (the task is passed by reference, not as a
// std::function), so the control thread may call it after start-up. Which thread runs which
// index is not fixed; callers make results independent of that (see float_kernels.hpp).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {

class ThreadPool {
 public:
  // `threads` counts the caller: 1 means no worker threads at all.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  template <class Task>
  void run(int n, Task&& task) {
    if (n <= 0) return;
    if (workers_.empty() || n == 1) {
      for (int i = 0; i < n; ++i) task(i);
      return;
    }
    run_erased(n, &task, [](void* t, int i) { (*static_cast<Task*>(t))(i); });
  }

 private:
  using Trampoline = void (*)(void*, int);
  void run_erased(int n, void* task, Trampoline call);
  void work_until_done();
  void worker_main();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped per run(); workers wait for a new one
  bool stopping_ = false;
  int busy_ = 0;  // workers still inside the current run

  // The current job; valid while a run() is in progress.
  void* task_ = nullptr;
  Trampoline call_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
};

// Part `part` of `parts` near-equal consecutive pieces of `r` (the first ones one longer).
constexpr Range split(Range r, int part, int parts) {
  const int n = r.size();
  const int base = n / parts;
  const int extra = n % parts;
  const int begin = r.begin + part * base + (part < extra ? part : extra);
  return Range{begin, begin + base + (part < extra ? 1 : 0)};
}

}  // namespace bcnav::fw::nn
