#pragma once
// The run's watchdog: it ends a run whose main thread does not come back out of a plugin. A
// call still running `timeout_s` after it began (mission.plugin_timeout_s: a plugin that hangs),
// or `kGraceS` after an interrupt (a plugin that ignores its stop condition, a long MarkFree or
// Save), makes its thread speak the run's last words — the summary, from what the mission
// recorded, without touching a plugin — and end the process with the code they return.
//
// The mission's state is guarded by the watchdog's lock: the main thread holds it except inside
// a Call(), so the last words never race the mission's own writes, and a call that returns while
// they are spoken waits for the end of the process.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "mavex/core/errors.h"

namespace mavex::sim {

class Watchdog {
 public:
  static constexpr double kGraceS = 0.5;  // after an interrupt, s

  /// What ends the run: given the termination ("error", "interrupted") and one sentence on why,
  /// writes what it can and returns the exit code.
  using LastWords = std::function<int(const std::string& termination, const std::string& detail)>;

  /// Watches from now on; the calling thread is the main thread (it holds the lock). No
  /// timeout: only interrupts are watched. Until SetLastWords, the run ends with nothing written
  /// (exit 3).
  Watchdog(std::optional<double> timeout_s, const std::atomic<bool>* interrupt);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void SetLastWords(LastWords last_words);

  /// Runs `call` under watch: `plugin`'s call named `what` (said as "map (octree, /.../lib.so)
  /// Integrate"), or with no plugin a phase (`what`: "building the plugins"). `timed`: the
  /// timeout applies (else only interrupts do).
  template <class F>
  decltype(auto) Call(const PluginObject* plugin, const char* what, F&& call, bool timed = true) {
    const Inside inside(*this, plugin, what, timed);
    return call();
  }

 private:
  struct Inside {
    Inside(Watchdog& dog, const PluginObject* plugin, const char* what, bool timed) : dog_(dog) {
      dog_.Enter(plugin, what, timed);
    }
    ~Inside() { dog_.Leave(); }
    Watchdog& dog_;
  };
  void Enter(const PluginObject* plugin, const char* what, bool timed);
  void Leave();
  void Watch();
  [[noreturn]] void Speak(const std::string& termination, const std::string& detail);

  using Clock = std::chrono::steady_clock;
  const std::optional<double> timeout_s_;
  const std::atomic<bool>* interrupt_;
  LastWords last_words_;
  std::mutex state_;  // the mission's state: the main thread's outside a Call()
  std::mutex mutex_;  // what follows
  std::condition_variable wake_;
  bool stopping_ = false;
  bool inside_ = false, timed_ = false;
  const PluginObject* plugin_ = nullptr;
  const char* what_ = "";
  Clock::time_point since_;
  std::thread thread_;
};

}  // namespace mavex::sim
