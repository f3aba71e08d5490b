// ThreadPool: persistent workers that help the callers of run() with their tasks.

#include "handseg/core/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>

namespace handseg {
namespace {
thread_local const ThreadPool* pool_of_this_thread = nullptr;  // set on the pool's workers
thread_local Executor* executor_of_this_thread = nullptr;  // an ExecutorScope's, or a worker's pool
}  // namespace

struct ThreadPool::Job {
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t count = 0;
  std::size_t helpers_wanted = 0;  // workers that may join, besides the caller
  std::size_t helpers = 0;         // workers inside run_tasks (guarded by the pool's mutex)
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
};

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::run_tasks(Job& job) {
  for (std::size_t i; (i = job.next.fetch_add(1)) < job.count;) {
    try {
      (*job.task)(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(job.failure_mutex);
      if (!job.failure) job.failure = std::current_exception();
      job.next = job.count;  // skip the rest
    }
  }
}

void ThreadPool::work() {
  pool_of_this_thread = this;
  executor_of_this_thread = this;  // a task's own parallel calls stay on this pool
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    Job* job = nullptr;
    work_ready_.wait(lock, [&] {
      if (stopping_) return true;
      for (Job* j : jobs_)
        if (j->helpers < j->helpers_wanted && j->next.load() < j->count) return (job = j), true;
      return false;
    });
    if (!job) return;  // stopping, nothing left to help with
    ++job->helpers;
    lock.unlock();
    run_tasks(*job);
    lock.lock();
    --job->helpers;
    job_left_.notify_all();
  }
}

void ThreadPool::run(std::size_t count, int limit, const std::function<void(std::size_t)>& task) {
  const std::size_t helpers = std::min({static_cast<std::size_t>(std::max(1, limit)) - 1,
                                        workers_.size(), count == 0 ? 0 : count - 1});
  Job job;
  job.task = &task;
  job.count = count;
  if (helpers == 0 || pool_of_this_thread == this) {  // alone, or nested inside a task of this pool
    run_tasks(job);
  } else {
    job.helpers_wanted = helpers;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(&job);
    }
    if (helpers == 1)
      work_ready_.notify_one();
    else
      work_ready_.notify_all();
    run_tasks(job);
    std::unique_lock<std::mutex> lock(mutex_);
    jobs_.erase(std::find(jobs_.begin(), jobs_.end(), &job));
    job_left_.wait(lock, [&] { return job.helpers == 0; });  // helpers finish their last task
  }
  if (job.failure) std::rethrow_exception(job.failure);
}

ThreadPool& default_thread_pool() {
  static ThreadPool pool(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  return pool;
}

ExecutorScope::ExecutorScope(Executor& executor) : previous_(executor_of_this_thread) {
  executor_of_this_thread = &executor;
}

ExecutorScope::~ExecutorScope() {
  executor_of_this_thread = previous_;
}

Executor& current_executor() {
  return executor_of_this_thread ? *executor_of_this_thread : default_thread_pool();
}

}  // namespace handseg
