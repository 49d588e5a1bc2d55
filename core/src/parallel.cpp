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

void WorkerPool::StartWorkers(int count) {
  while (static_cast<int>(workers_.size()) < count) workers_.emplace_back([this] { Work(); });
}

void WorkerPool::Finish(std::unique_lock<std::mutex>& lock, Call& call) {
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

void WorkerPool::Run(int count, int bands, const std::function<void(int, int)>& work) {
  bands = std::clamp(bands, 1, std::max(count, 1));
  Call call;
  call.work = &work;
  call.unfinished = bands;
  std::unique_lock<std::mutex> lock(mutex_);
  StartWorkers(bands - 1);
  // Ahead of queued Async jobs: a caller waits for its bands, nobody waits for a job yet.
  for (int b = bands - 1; b >= 1; --b) queue_.push_front(Band{&call, count * b / bands, count * (b + 1) / bands});
  lock.unlock();
  wake_.notify_all();
  lock.lock();
  Execute(lock, Band{&call, 0, count / bands});
  Finish(lock, call);  // this call's bands no worker took yet, then those still running
}

WorkerPool::Task WorkerPool::Async(std::function<void()> job) {
  auto call = std::make_unique<Call>();
  call->owned = [job = std::move(job)](int, int) { job(); };
  call->work = &call->owned;
  call->unfinished = 1;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    StartWorkers(1);
    queue_.push_back(Band{call.get(), 0, 1});
  }
  wake_.notify_one();
  return Task(this, std::move(call));
}

WorkerPool::Task& WorkerPool::Task::operator=(Task&& other) noexcept {
  if (this != &other) {
    try {
      Wait();
    } catch (...) {  // as when destroyed
    }
    pool_ = other.pool_;
    call_ = std::move(other.call_);
  }
  return *this;
}

WorkerPool::Task::~Task() {
  try {
    Wait();
  } catch (...) {  // a destructor does not throw: the job's exception is dropped
  }
}

void WorkerPool::Task::Wait() {
  if (!call_) return;
  const std::unique_ptr<Call> call = std::move(call_);
  std::unique_lock<std::mutex> lock(pool_->mutex_);
  pool_->Finish(lock, *call);
}

}  // namespace mavex
