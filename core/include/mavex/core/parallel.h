#pragma once
// Splitting per-frame work over threads (sensors, map integration), the result the same on any
// number of them, on threads started once per process (WorkerPool), not once per call.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "mavex/core/export.h"

namespace mavex {

/// The threads a `threads` setting asks for: itself, or one per core for 0.
inline int ThreadsFor(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Worker threads that run the bands of a loop, and jobs beside the caller. A caller hands over
/// its bands and, while it waits, runs those no worker has taken yet, so callers on several
/// threads at once (a render beside an integration) neither deadlock nor start threads; a band
/// always runs whole on one thread. Bands go ahead of queued jobs (their caller is waiting).
/// Thread-safe.
class MAVEX_API WorkerPool {
 public:
  WorkerPool() = default;
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Calls work(begin, end) for `bands` contiguous bands of [0, count) (at least one item each),
  /// the first on the calling thread; returns when all have. Keeps bands - 1 workers
  /// (started at the first call that needs them). The first exception a band throws is rethrown.
  void Run(int count, int bands, const std::function<void(int, int)>& work);

  class Task;
  /// Hands `job` to a worker to run beside the caller (the pool keeps at least one worker);
  /// Task::Wait() runs it on the waiting thread if no worker has started it by then.
  Task Async(std::function<void()> job);

  /// The process's pool (one per process: the core library is loaded once).
  static WorkerPool& Shared();

 private:
  struct Call {
    std::function<void(int, int)> owned;  // an Async job's (Run's work is the caller's)
    const std::function<void(int, int)>* work = nullptr;
    int unfinished = 0;  // bands not yet run to the end
    std::exception_ptr error;
  };
  struct Band {
    Call* call;
    int begin, end;
  };
  void Work();
  void Execute(std::unique_lock<std::mutex>& lock, const Band& band);
  void StartWorkers(int count);  // under the lock
  // Runs the call's bands still queued on this thread, waits for the others, rethrows the first error.
  void Finish(std::unique_lock<std::mutex>& lock, Call& call);

  std::mutex mutex_;
  std::condition_variable wake_;  // a band was queued, or the pool stops
  std::condition_variable done_;  // a call's last band ended
  std::deque<Band> queue_;
  std::vector<std::thread> workers_;
  bool stopping_ = false;
};

/// A job of WorkerPool::Async. Wait() returns when it has run (rethrowing what it threw); a Task
/// not waited for is waited for when it is destroyed (its exception then dropped). Movable.
class MAVEX_API WorkerPool::Task {
 public:
  Task() = default;
  Task(Task&& other) noexcept = default;
  Task& operator=(Task&& other) noexcept;
  ~Task();
  void Wait();
  bool pending() const { return call_ != nullptr; }  // handed over and not yet waited for

 private:
  friend class WorkerPool;
  Task(WorkerPool* pool, std::unique_ptr<Call> call) : pool_(pool), call_(std::move(call)) {}
  WorkerPool* pool_ = nullptr;
  std::unique_ptr<Call> call_;
};

/// Calls work(begin, end) for `threads` bands of [0, count) (at least one item each), the first
/// on the calling thread, the others on WorkerPool::Shared(); returns when all have.
template <class Work>
void ForBands(int count, int threads, const Work& work) {
  threads = std::clamp(threads, 1, std::max(count, 1));
  if (threads == 1) {
    work(0, count);
    return;
  }
  WorkerPool::Shared().Run(count, threads, work);
}

}  // namespace mavex
