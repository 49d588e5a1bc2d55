#pragma once
// The subcommands of the mavex CLI (DESIGN §4). Each returns the process exit code and throws
// mavex errors, which main() maps to exit codes: ConfigError 2, everything else 3.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/registry.h"
#include "mavex/sim/experiment.h"

namespace mavex::cli {

struct ConfigArgs {
  std::filesystem::path config;
  std::vector<std::string> overrides;  // --set KEY.PATH=VALUE, in order
  std::vector<std::string> unsets;     // --unset KEY.PATH, applied before every --set
};
/// Checks the config, then that a named world is shipped (the core does not know the catalog).
Experiment LoadExperiment(const ConfigArgs& args, Registry& registry);

/// What a run checks before it writes anything (sim::Preflight: the world and its meshes load,
/// the start, the ground truth's size), for an experiment with every block a run needs. Throws
/// ConfigError; returns a line saying what was checked.
std::string PreflightCheck(const Experiment& experiment, const Registry& registry);

struct RunArgs {
  ConfigArgs config;
  std::string out_dir;  // --out; empty: output.dir of the config
  bool force = false;   // --force: replace a finished run in --out
};
int Run(const RunArgs& args);

/// `mavex bench run`: a run as `mavex run` makes it, then where its wall time went, stage by
/// stage (the summary's wall_ms), as a table or JSON.
struct BenchRunArgs {
  RunArgs run;
  bool json = false;
};
int BenchRun(const BenchRunArgs& args);

struct ValidateArgs {
  ConfigArgs config;
  std::string effective;  // --effective FILE ("-" for stdout); empty: not written
};
int Validate(const ValidateArgs& args);

struct PluginsArgs {
  bool json = false;
  std::vector<std::string> plugin_paths;  // --plugin-path, searched first
};
int Plugins(const PluginsArgs& args);

struct WorldArgs {
  std::string world_or_config;         // shipped name, world file or experiment config
  std::optional<double> resolution_m;  // --resolution
  std::vector<double> start;           // --start x,y,z (empty: the config's, else the bounds' centre)
  std::string explorable;              // --explorable flood_fill|enclosed (empty: the config's, else flood_fill)
  bool include_optional = false;
  bool json = false;
};
int World(const WorldArgs& args);

struct BenchSensorArgs {
  std::string world = "apartment";
  int frames = 60;
  int width_px = 640;
  int height_px = 480;
  bool json = false;
};
int BenchSensor(const BenchSensorArgs& args);

struct BenchMapArgs {
  std::string world = "apartment";
  double resolution_m = 0.1;
  int frames = 30;
  int repeat = 3;                     // integrations of the frame sequence per backend (best per frame)
  std::vector<std::string> backends;  // empty: every registered one of octree, block, octomap
  int queries = 20000;                // sphere queries on the integrated map
  double query_radius_m = 0.5;        // the planners' safety radius
  bool json = false;
};
int BenchMap(const BenchMapArgs& args);

struct BenchUtilityArgs {
  std::string world = "apartment";
  double resolution_m = 0.1;
  std::filesystem::path map_file;      // a recorded map (a run's map.bt); empty: the bench trajectory's frames
  int frames = 30;                     // frames integrated when no map file is given
  int views = 200;                     // views scored by every utility
  int reference_views = 20;            // of those, views also scored by the brute-force reference
  std::vector<std::string> utilities;  // empty: lattice_info_gain and sparse_entropy
  bool json = false;
};
int BenchUtility(const BenchUtilityArgs& args);

struct BenchOrienteeringArgs {
  std::filesystem::path instances = "tests/data/orienteering";  // recorded instances (*.json)
  double cbc_seconds = 30.0;  // CBC's time limit per instance (from the straight route)
  bool json = false;
};
int BenchOrienteering(const BenchOrienteeringArgs& args);

struct SweepArgs {
  std::filesystem::path sweep;  // the sweep file
  std::string out_dir;          // --out; empty: runs/<sweep name>
  int jobs = 1;
  std::string emit;  // "", "gnu-parallel" or "slurm"
  bool dry_run = false;
};
int Sweep(const SweepArgs& args);

struct ReportArgs {
  std::vector<std::filesystem::path> folders;
  std::string out_dir;  // --out; empty: FOLDER/report for one folder, else ./report
  bool plots = true;
};
int MakeReport(const ReportArgs& args);

struct ViewArgs {
  std::vector<std::filesystem::path> run_dirs;  // one, or several side by side
  std::string out_file;                         // --out; empty: RUN_DIR/replay.html for one run, else ./view.html
  bool open = false;                            // --open: hand the page to xdg-open (or chromium)
  int free_stride = 0;                          // --free-stride; 0: chosen
  bool world = true;                            // !--no-world
};
int View(const ViewArgs& args);

}  // namespace mavex::cli
