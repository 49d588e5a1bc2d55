#include "mavex/core/parallel.h"

namespace mavex {

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

WorkerPool& WorkerPool::Shared() {
  static WorkerPool pool;
  return pool;
}

void WorkerPool::Execute(std::unique_lock<std::mutex>& lock, const Band& band) {
  lock.unlock();
  std::exception_ptr error;
  try {
    (*band.call->work)(band.begin, band.end);
  } catch (...) {
    error = std::current_exception();
  }
  lock.lock();
  if (error && !band.call->error) band.call->error = error;
  if (--band.call->unfinished == 0) done_.notify_all();
}

void WorkerPool::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    const Band band = queue_.front();
    queue_.pop_front();
    Execute(lock, band);
  }
}

void WorkerPool::Run(int count, int bands, const std::function<void(int, int)>& work) {
  bands = std::clamp(bands, 1, std::max(count, 1));
  Call call{&work, bands, nullptr};
  std::unique_lock<std::mutex> lock(mutex_);
  while (static_cast<int>(workers_.size()) < bands - 1) workers_.emplace_back([this] { Work(); });
  for (int b = 1; b < bands; ++b) queue_.push_back(Band{&call, count * b / bands, count * (b + 1) / bands});
  lock.unlock();
  wake_.notify_all();
  lock.lock();
  Execute(lock, Band{&call, 0, count / bands});
  // Run this call's bands that no worker took yet, then wait for those that are running.
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (it->call != &call) {
      ++it;
      continue;
    }
    const Band band = *it;
    queue_.erase(it);
    Execute(lock, band);
    it = queue_.begin();  // the queue may have changed while the lock was released
  }
  done_.wait(lock, [&] { return call.unfinished == 0; });
  if (call.error) std::rethrow_exception(call.error);
}

}  // namespace mavex
