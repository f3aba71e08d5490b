#pragma once
// A tiny task loop on plain std::thread: the thread count is the caller's, never a global
// setting (cv::setNumThreads would change every other OpenCV user in the process).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace handseg {

/// Threads to use for a request of `threads` (<= 0: every core).
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Runs task(i) for every i in [0, count) on up to `threads` threads, tasks taken in order
/// from a shared counter. The first exception thrown by a task is rethrown here.
template <class Task>
void parallel_for(std::size_t count, int threads, Task&& task) {
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)), count);
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) task(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// Runs body(begin, end) over [0, count) split into about `blocks` contiguous ranges.
template <class Body>
void parallel_ranges(std::size_t count, int threads, Body&& body, std::size_t blocks = 0) {
  if (count == 0) return;
  if (blocks == 0) blocks = static_cast<std::size_t>(resolve_threads(threads)) * 4;
  blocks = std::min(blocks, count);
  parallel_for(blocks, threads, [&](std::size_t b) {
    body(count * b / blocks, count * (b + 1) / blocks);
  });
}

}  // namespace handseg
