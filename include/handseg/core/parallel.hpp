#pragma once
// Parallel loops on the library's thread pool (core/thread_pool.hpp). The thread count is the
// caller's, per call, never a global setting (cv::setNumThreads would change every other
// OpenCV user in the process).

#include <algorithm>
#include <cstddef>
#include <functional>
#include <thread>

#include "handseg/core/thread_pool.hpp"

namespace handseg {

/// Threads to use for a request of `threads` (<= 0: every core).
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Runs task(i) for every i in [0, count) on up to `threads` threads of the current executor
/// (current_executor(): the library's pool unless an ExecutorScope says otherwise), tasks taken
/// in order. The first exception thrown by a task is rethrown here.
template <class Task>
void parallel_for(std::size_t count, int threads, Task&& task) {
  const int wanted = resolve_threads(threads);
  if (wanted <= 1 || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) task(i);
    return;
  }
  const std::function<void(std::size_t)> each = [&task](std::size_t i) { task(i); };
  current_executor().run(count, wanted, each);
}

/// Runs body(begin, end) over [0, count) split into about `blocks` contiguous ranges.
template <class Body>
void parallel_ranges(std::size_t count, int threads, Body&& body, std::size_t blocks = 0) {
  if (count == 0) return;
  if (blocks == 0) blocks = static_cast<std::size_t>(resolve_threads(threads)) * 4;
  blocks = std::min(blocks, count);
  parallel_for(blocks, threads,
               [&](std::size_t b) { body(count * b / blocks, count * (b + 1) / blocks); });
}

}  // namespace handseg
