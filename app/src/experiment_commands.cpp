// `mavex sweep` and `mavex report` (docs/experiments.md).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/experiments/report.h"
#include "mavex/experiments/runner.h"
#include "mavex/experiments/sweep.h"

namespace mavex::cli {
namespace fs = std::filesystem;
namespace ex = mavex::experiments;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnStop(int) { g_stop.store(true); }

std::string Describe(const ex::RunSpec& run) {
  std::string text = run.config.string();
  for (const std::string& o : run.overrides) text += " --set " + o;
  return text;
}

// Every run's config must be valid before the first one starts. Returns each run's effective
// config, as `mavex run` will write it into config.yaml.
std::vector<std::string> ValidateRuns(const ex::Sweep& sweep, const std::vector<ex::RunSpec>& runs) {
  Registry registry;
  std::vector<std::string> effective;
  std::set<std::string> preflown;  // the blocks the preflight reads, of each run checked
  for (const ex::RunSpec& run : runs) {
    try {
      const Experiment experiment = LoadExperiment(ConfigArgs{run.config, run.overrides, {}}, registry);
      const std::vector<std::string> missing = experiment.MissingForRun();
      if (!missing.empty())
        throw ConfigError("a run needs the blocks " + JoinNames(missing) + ", which the config does not give");
      std::string key;
      for (const char* block : {"world", "map", "sensor", "vehicle", "mission", "metrics"})
        key += YAML::Dump(Lookup(experiment.document.root(), block)) + "\n---\n";
      if (preflown.insert(key).second) PreflightCheck(experiment, registry);
      effective.push_back(experiment.EffectiveYaml(registry));
    } catch (const ConfigError& e) {
      throw ConfigError(sweep.file.string() + ": run '" + run.id + "' (" + Describe(run) + ") has a bad config:\n" +
                        e.what());
    }
  }
  return effective;
}

// A complete run whose config.yaml is not today's effective config (a plugin's default, a base
// config or a world changed since) would be mistaken for a result of this sweep.
bool Stale(const ex::RunSpec& run, const std::string& effective) {
  std::ifstream in(run.run_dir / "config.yaml", std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return written != effective;
}

// Holds OUT/.sweep.lock while this sweep runs. The descriptor is inherited by the runs, so a
// sweep that was killed keeps the folder locked until its last run has ended.
int LockFolder(const fs::path& out_dir) {
  const fs::path lock = out_dir / ".sweep.lock";
  const int fd = open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0) throw RuntimeError(lock.string() + ": cannot open the sweep's lock file");
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    std::cerr << "mavex sweep: " << out_dir.string()
              << " is in use by another sweep (or by runs of a killed one); waiting\n";
    while (flock(fd, LOCK_EX) != 0) {
      if (errno != EINTR || g_stop.load())
        throw RuntimeError(out_dir.string() + ": gave up waiting for the folder's lock");
    }
  }
  return fd;
}

std::string Number(const nlohmann::json& value, int precision, double scale = 1.0) {
  if (!value.is_number()) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value.get<double>() * scale;
  return out.str();
}

std::string Outcome(const ex::RunOutcome& outcome, bool stopping) {
  std::ostringstream line;
  if (stopping && outcome.state != ex::RunState::kComplete) {
    line << "stopped " << outcome.run->id << "  summary " << ex::ToString(outcome.state);
  } else if (outcome.state == ex::RunState::kComplete) {
    std::ifstream in(outcome.run->run_dir / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
    line << "done    " << outcome.run->id << "  " << s.value("termination", std::string("?")) << ", explored "
         << Number(s["explored_fraction"], 1, 100.0) << " %, 95 % at " << Number(s["time_to_95_s"], 1) << " s";
  } else {
    line << "FAILED  " << outcome.run->id << "  ";
    if (outcome.signal) {
      line << "killed by signal " << outcome.signal;
    } else {
      line << "exit " << outcome.exit_code;
    }
    line << ", summary " << ex::ToString(outcome.state) << "; see " << (outcome.run->run_dir / "run.log").string();
  }
  line << "  (" << std::fixed << std::setprecision(1) << outcome.wall_s << " s wall)";
  return line.str();
}

}  // namespace

int Sweep(const SweepArgs& args) {
  std::signal(SIGINT, OnStop);
  std::signal(SIGTERM, OnStop);
  std::signal(SIGHUP, OnStop);
  const ex::Sweep sweep = ex::LoadSweep(args.sweep);
  const fs::path out_dir =
      fs::absolute(args.out_dir.empty() ? fs::path("runs") / sweep.name : fs::path(args.out_dir)).lexically_normal();
  const std::vector<ex::RunSpec> runs = ex::Expand(sweep, out_dir);
  const std::vector<std::string> effective = ValidateRuns(sweep, runs);

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeError(out_dir.string() + ": cannot create the sweep folder (" + ec.message() + ")");
  const int lock = LockFolder(out_dir);
  const fs::path manifest = ex::ManifestPath(out_dir);
  ex::CheckCompatible(ex::ReadManifest(manifest), runs, manifest);
  ex::WriteManifest(out_dir, runs);

  std::vector<ex::RunSpec> pending;
  std::vector<std::string> states;
  int stale = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ex::RunState state = ex::StateOf(runs[i].run_dir);
    const bool old = state == ex::RunState::kComplete && Stale(runs[i], effective[i]);
    states.push_back(old ? "stale" : ex::ToString(state));
    stale += old;
    if (state != ex::RunState::kComplete || old) pending.push_back(runs[i]);
  }
  const std::size_t complete = runs.size() - pending.size();
  std::cout << "mavex sweep " << sweep.name << ": " << runs.size() << " runs (" << complete << " complete, "
            << pending.size() << " to run"
            << (stale ? ", of which " + std::to_string(stale) +
                            " stale: their config.yaml is not today's effective config (or source id)"
                      : "")
            << "); manifest " << manifest.string() << std::endl;
  const fs::path mavex = ex::SelfExecutable();
  if (args.emit == "gnu-parallel") {
    const fs::path jobs = ex::EmitGnuParallel(pending, out_dir, mavex);
    std::cout << "wrote " << jobs.string() << " (" << pending.size() << " jobs). Run them with\n"
              << "  parallel --jobs " << std::max(1, args.jobs) << " --joblog "
              << (out_dir / "parallel.joblog").string() << " < " << jobs.string() << "\nthen `mavex report "
              << out_dir.string() << "`.\n";
    return 0;
  }
  if (args.emit == "slurm") {
    const fs::path script =
        ex::EmitSlurm(pending, out_dir, mavex, "mavex-" + sweep.name, args.jobs > 1 ? args.jobs : 0);
    std::cout << "wrote " << script.string() << " (an array of " << pending.size() << " tasks over "
              << (out_dir / "jobs.txt").string() << "). Submit it with\n  sbatch " << script.string()
              << "\nthen `mavex report " << out_dir.string() << "`.\n";
    return 0;
  }
  if (args.dry_run) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      std::cout << "  " << std::left << std::setw(12) << states[i] << runs[i].id << "  " << Describe(runs[i]) << "\n";
    }
    return 0;
  }

  std::size_t done = complete;
  int failed = 0, finished = 0;
  double wall_sum_s = 0.0;
  const int width = static_cast<int>(std::to_string(runs.size()).size());
  ex::RunnerOptions options;
  options.jobs = args.jobs;
  options.mavex = mavex;
  options.interrupt = &g_stop;
  const ex::RunnerResult result = ex::RunAll(pending, options, [&](const ex::RunOutcome& outcome) {
    const bool stopping = g_stop.load();
    if (outcome.state == ex::RunState::kComplete) {
      ++done;
    } else if (!stopping) {
      ++failed;
    }
    wall_sum_s += outcome.wall_s;
    ++finished;
    std::cout << "[" << std::setw(width) << done << "/" << runs.size() << "] " << Outcome(outcome, stopping);
    const std::size_t left = pending.size() - finished;
    if (left > 0 && !stopping) {
      // Runs left x mean wall time so far / workers: a rough figure, runs differ.
      const double eta_s = left * (wall_sum_s / finished) / std::min<std::size_t>(left, args.jobs);
      std::cout << "  ~" << std::fixed << std::setprecision(0) << std::max(1.0, eta_s / 60.0) << " min left";
    }
    std::cout << std::endl;
  });
  close(lock);
  if (result.interrupted) {
    std::cout << "mavex sweep: interrupted with " << done << " of " << runs.size()
              << " runs complete; the same command resumes (complete runs are kept)\n";
    return 130;
  }
  std::cout << "mavex sweep " << sweep.name << ": " << done << " of " << runs.size() << " runs complete"
            << (failed ? ", " + std::to_string(failed) + " failed (the same command retries them)" : std::string())
            << "\n"
            << "  report: mavex report " << out_dir.string() << "\n";
  return failed ? 3 : 0;
}

int MakeReport(const ReportArgs& args) {
  ex::ReportOptions options;
  options.out_dir = !args.out_dir.empty()      ? fs::path(args.out_dir)
                    : args.folders.size() == 1 ? args.folders.front() / "report"
                                               : fs::path("report");
  options.plots = args.plots;
  const ex::ReportResult result = ex::WriteReport(args.folders, options);
  std::cout << "mavex report: " << result.runs << " runs in " << result.groups << " groups";
  if (!result.skipped.empty()) std::cout << " (" << result.skipped.size() << " incomplete left out)";
  std::cout << "\n";
  for (const fs::path& file : result.files) std::cout << "  " << file.string() << "\n";
  return 0;
}

}  // namespace mavex::cli
