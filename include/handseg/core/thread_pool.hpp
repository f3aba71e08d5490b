#pragma once
// The library's threads: one pool, started once, that every parallel stage runs on
// (docs/performance.md, "Threads"). A call's `threads` argument limits how many of the pool's
// threads it uses, the calling thread included; several callers share the pool at once. A
// program with threads of its own runs the library's stages on them instead: an Executor of
// its own (or a ThreadPool it made), installed for a scope with ExecutorScope.

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace handseg {

/// Where parallel stages run: run(count, limit, task) calls task(i) for every i in [0, count)
/// on at most `limit` threads, the calling one included, returns when all are done and
/// rethrows the first exception a task threw.
class Executor {
 public:
  virtual ~Executor() = default;
  /// Threads a call can use, the caller included.
  virtual int size() const = 0;
  virtual void run(std::size_t count, int limit, const std::function<void(std::size_t)>& task) = 0;
};

class ThreadPool : public Executor {
 public:
  /// A pool of `threads` threads in all: the caller of run() and threads - 1 workers.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const override { return static_cast<int>(workers_.size()) + 1; }

  /// Runs task(i) for every i in [0, count) on the calling thread and up to limit - 1 of the
  /// pool's workers, tasks taken in order; returns when all are done and rethrows the first
  /// exception a task threw (the remaining tasks are skipped). Called from inside a task of
  /// this pool, it runs the tasks on the calling thread.
  void run(std::size_t count, int limit, const std::function<void(std::size_t)>& task) override;

 private:
  struct Job;
  void work();
  static void run_tasks(Job& job);

  std::mutex mutex_;
  std::condition_variable work_ready_, job_left_;
  std::vector<Job*> jobs_;  // jobs with tasks left, oldest first
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// The pool every parallel stage of the library runs on unless an ExecutorScope says
/// otherwise: one thread per core, started at its first use and stopped at exit.
ThreadPool& default_thread_pool();

/// While it lives, the library's parallel stages called from this thread run on `executor`
/// (scopes nest; each restores the one before). Tasks that call into the library again run on
/// the same executor.
class ExecutorScope {
 public:
  explicit ExecutorScope(Executor& executor);
  ~ExecutorScope();
  ExecutorScope(const ExecutorScope&) = delete;
  ExecutorScope& operator=(const ExecutorScope&) = delete;

 private:
  Executor* previous_;
};

/// The executor of this thread's innermost ExecutorScope, else the pool whose task this thread
/// runs, else default_thread_pool().
Executor& current_executor();

}  // namespace handseg
