#include "mavex/experiments/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <thread>

#include "mavex/core/errors.h"

namespace mavex::experiments {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const RunSpec* run;
  Clock::time_point started;
};

// fork + exec of one run. Everything the child needs is prepared before fork().
pid_t Start(const RunSpec& run, const fs::path& mavex) {
  std::error_code ec;
  fs::create_directories(run.run_dir, ec);
  if (ec) throw RuntimeError(run.run_dir.string() + ": cannot create the run directory (" + ec.message() + ")");
  const std::string log = (run.run_dir / "run.log").string();
  const std::vector<std::string> args = RunArgv(run, mavex);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RuntimeError(std::string("cannot start a run: fork failed (") + std::strerror(errno) + ")");
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the sweep died before prctl took effect
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (in < 0 || out < 0) _exit(126);
    dup2(in, STDIN_FILENO);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

fs::path SelfExecutable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeError("cannot find the running executable (/proc/self/exe: " + ec.message() + ")");
  return self;
}

RunnerResult RunAll(const std::vector<RunSpec>& runs, const RunnerOptions& options,
                    const std::function<void(const RunOutcome&)>& on_done) {
  if (options.jobs < 1) throw UsageError("RunAll: jobs must be at least 1");
  RunnerResult result;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  bool stopping = false;
  auto interrupted = [&] { return options.interrupt && options.interrupt->load(); };
  while (next < runs.size() || !running.empty()) {
    if (!stopping && interrupted()) {
      stopping = true;
      result.interrupted = true;
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    }
    while (!stopping && next < runs.size() && static_cast<int>(running.size()) < options.jobs) {
      const RunSpec& run = runs[next++];
      running.emplace(Start(run, options.mavex), Running{&run, Clock::now()});
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      // Poll: a signal to this process must stop the runs at once, not when one ends.
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    if (pid < 0) throw RuntimeError(std::string("waiting for the runs failed: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    RunOutcome outcome;
    outcome.run = it->second.run;
    outcome.wall_s = std::chrono::duration<double>(Clock::now() - it->second.started).count();
    if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
    outcome.state = StateOf(outcome.run->run_dir);
    running.erase(it);
    ++result.finished;
    if (outcome.state == RunState::kComplete) ++result.complete;
    if (on_done) on_done(outcome);
  }
  return result;
}

}  // namespace mavex::experiments
