#pragma once
// Sweeps (docs/experiments.md): a sweep file names a base experiment config and axes; it expands
// into a manifest of runs, one `mavex run` each, in one output folder:
//   OUT/manifest.jsonl    one JSON object per run (id, config, overrides, axes, run_dir)
//   OUT/runs/<id>/        the run directory of DESIGN §5, plus run.log (the run's stdout+stderr)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace mavex::experiments {

/// One value of an axis.
struct AxisValue {
  std::string label;                   // in run ids: "octree", "seed3", "apartment"
  std::string text;                    // in reports: "octree", "3", "apartment"
  std::filesystem::path base;          // a variant's own base config (absolute); empty: keep
  std::vector<std::string> overrides;  // "KEY.PATH=YAML", applied after the sweep's `set`
};

/// An axis: a config key path with its values (`map.type: [octree, block]`), or named variants
/// (`world: {apartment: {base: ..., set: {...}}, ...}`).
struct Axis {
  std::string name;
  std::vector<AxisValue> values;
};

struct Sweep {
  std::string name;              // `name:`, else the file's stem
  std::filesystem::path file;    // absolute
  std::filesystem::path base;    // absolute; empty when every run takes one from a variant
  std::vector<std::string> set;  // overrides of every run
  std::vector<Axis> axes;        // the runs are their Cartesian product, first axis slowest
};

/// Reads a sweep file strictly. Throws ConfigError naming file:line:column, the key and what is
/// allowed, for every problem of the file at once.
Sweep LoadSweep(const std::filesystem::path& file);

/// One run of a sweep: everything `mavex run` needs, and the axis values reports group by.
struct RunSpec {
  std::string id;                                         // unique in the sweep; a folder name
  std::filesystem::path config;                           // absolute
  std::vector<std::string> overrides;                     // "KEY.PATH=YAML", in order
  std::vector<std::pair<std::string, std::string>> axes;  // (axis name, value text), axis order
  std::filesystem::path run_dir;                          // absolute: OUT/runs/<id>

  /// The manifest line; run_dir is written relative to `out_dir`, so that a sweep folder can be
  /// moved (results copied back from a cluster) and still be read.
  nlohmann::ordered_json ToJson(const std::filesystem::path& out_dir) const;
  static RunSpec FromJson(const nlohmann::ordered_json& json,
                          const std::filesystem::path& out_dir);  // throws on bad lines
  bool SameRun(const RunSpec& other) const { return config == other.config && overrides == other.overrides; }
};

/// The runs of a sweep with their folders under `out_dir`. Throws ConfigError when two runs
/// would share an id or a run has no base config.
std::vector<RunSpec> Expand(const Sweep& sweep, const std::filesystem::path& out_dir);

std::filesystem::path ManifestPath(const std::filesystem::path& out_dir);  // OUT/manifest.jsonl
/// Writes the manifest atomically (a temporary file renamed over the old one).
void WriteManifest(const std::filesystem::path& out_dir, const std::vector<RunSpec>& runs);
/// The runs of a manifest; empty when there is none. Throws RuntimeError naming the line of a
/// malformed one.
std::vector<RunSpec> ReadManifest(const std::filesystem::path& manifest);
/// Throws ConfigError when a run of `previous` has the id of a run in `runs` but another config
/// or other overrides: its results would be taken for the new run's. New and dropped ids are fine.
void CheckCompatible(const std::vector<RunSpec>& previous, const std::vector<RunSpec>& runs,
                     const std::filesystem::path& manifest);

/// What a run directory holds.
enum class RunState {
  kMissing,       // no summary.json (never run, running, or killed without one)
  kUnreadable,    // summary.json that does not parse or has no termination
  kInterrupted,   // termination "interrupted"
  kFailed,        // termination "error"
  kInconsistent,  // a result whose files do not hold the rows and bytes its summary vouches for
  kComplete,      // no_frontiers, time_limit or stuck: a result
};
RunState StateOf(const std::filesystem::path& run_dir);
/// Why the row files of a run disagree with its summary's `files` record ("" when they agree, or
/// when the summary predates the record).
std::string FilesDisagree(const std::filesystem::path& run_dir, const nlohmann::json& summary);
const char* ToString(RunState state);

/// argv of the `mavex run` of a run (argv[0] = `mavex`).
std::vector<std::string> RunArgv(const RunSpec& run, const std::filesystem::path& mavex);
/// The same as one POSIX shell command, with its output going to <run_dir>/run.log.
std::string RunShellCommand(const RunSpec& run, const std::filesystem::path& mavex);

/// Job files for external engines, for the runs given (the incomplete ones): each line of
/// OUT/jobs.txt is one RunShellCommand. Returns the file written.
std::filesystem::path EmitGnuParallel(const std::vector<RunSpec>& runs, const std::filesystem::path& out_dir,
                                      const std::filesystem::path& mavex);
/// OUT/jobs.txt and OUT/slurm.sbatch: a job array whose task i runs line i of jobs.txt;
/// `max_parallel` > 0 limits the tasks running at once (%N). Returns the script.
std::filesystem::path EmitSlurm(const std::vector<RunSpec>& runs, const std::filesystem::path& out_dir,
                                const std::filesystem::path& mavex, const std::string& job_name, int max_parallel);

}  // namespace mavex::experiments
