#pragma once
// Runs the runs of a sweep as separate `mavex run` processes, N at a time.
#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "mavex/experiments/sweep.h"

namespace mavex::experiments {

struct RunnerOptions {
  int jobs = 1;                                  // processes at once
  std::filesystem::path mavex;                   // the executable
  const std::atomic<bool>* interrupt = nullptr;  // set: stop the running runs (SIGTERM) and return
};

/// How one run ended.
struct RunOutcome {
  const RunSpec* run = nullptr;
  int exit_code = -1;  // of the process; -1 when it died of a signal
  int signal = 0;      // the signal that ended it, if one did
  double wall_s = 0.0;
  RunState state = RunState::kMissing;  // of its directory afterwards
};

struct RunnerResult {
  int finished = 0;          // processes that ended (any way)
  int complete = 0;          // of those, with a complete summary
  bool interrupted = false;  // stopped by `interrupt`; the runs then running were ended
};

/// Runs `runs` in order with `jobs` workers. Each process gets stdin from /dev/null, its output
/// in <run_dir>/run.log, and SIGTERM when this process dies (PR_SET_PDEATHSIG), so no run
/// outlives a killed sweep by more than its own interrupt handling. `on_done` is called in this
/// thread as each ends. Throws RuntimeError when a process cannot be started.
RunnerResult RunAll(const std::vector<RunSpec>& runs, const RunnerOptions& options,
                    const std::function<void(const RunOutcome&)>& on_done);

/// The running executable (/proc/self/exe).
std::filesystem::path SelfExecutable();

}  // namespace mavex::experiments
