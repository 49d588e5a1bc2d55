#include "mavex/sim/mission/watchdog.h"

#include <cstdio>
#include <cstdlib>

#include "mavex/core/params.h"

namespace mavex::sim {

Watchdog::Watchdog(std::optional<double> timeout_s, const std::atomic<bool>* interrupt)
    : timeout_s_(timeout_s), interrupt_(interrupt) {
  state_.lock();
  thread_ = std::thread([this] { Watch(); });
}

Watchdog::~Watchdog() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  state_.unlock();
}

void Watchdog::SetLastWords(LastWords last_words) { last_words_ = std::move(last_words); }

void Watchdog::Enter(const PluginObject* plugin, const char* what, bool timed) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    inside_ = true;
    timed_ = timed;
    plugin_ = plugin;
    what_ = what;
    since_ = Clock::now();
  }
  state_.unlock();
}

void Watchdog::Leave() {
  state_.lock();  // waits forever while the last words are spoken
  const std::lock_guard<std::mutex> lock(mutex_);
  inside_ = false;
}

void Watchdog::Watch() {
  std::optional<Clock::time_point> interrupted_at;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    // Signals cannot notify: the interrupt flag is polled.
    wake_.wait_for(lock, std::chrono::milliseconds(50));
    if (stopping_ || !inside_) continue;
    const Clock::time_point now = Clock::now();
    if (!interrupted_at && interrupt_ && interrupt_->load()) interrupted_at = now;
    const auto seconds = [&](Clock::time_point t) { return std::chrono::duration<double>(now - t).count(); };
    const std::string what = plugin_ ? plugin_->origin() + " " + what_ : std::string(what_);
    std::string termination, detail;
    if (interrupted_at && seconds(std::max(*interrupted_at, since_)) > kGraceS) {
      termination = "interrupted";
      detail = "interrupted by a signal; " + what + " had not returned " + FormatNumber(kGraceS) + " s later";
    } else if (timed_ && timeout_s_ && seconds(since_) > *timeout_s_) {
      termination = "error";
      detail = what + " did not return within " + FormatNumber(*timeout_s_) + " s (mission.plugin_timeout_s)";
    } else {
      continue;
    }
    // The main thread is inside the call and does not hold the state's lock, unless it has just
    // left: then this is no longer a hang.
    lock.unlock();
    if (state_.try_lock()) {
      lock.lock();
      if (inside_ && !stopping_) Speak(termination, detail);
      lock.unlock();
      state_.unlock();
    }
    lock.lock();
  }
}

void Watchdog::Speak(const std::string& termination, const std::string& detail) {
  int code = 3;
  try {
    if (last_words_) code = last_words_(termination, detail);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mavex: %s\n", e.what());
  }
  std::fprintf(stderr, "mavex: %s\n", detail.c_str());
  std::fflush(nullptr);
  std::_Exit(code);
}

}  // namespace mavex::sim
