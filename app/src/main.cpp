// mavex: command line front end (DESIGN §4).
// Exit codes: 0 done; 2 usage or config error; 3 runtime error (plugin, I/O, world).
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/core/version.h"

namespace {

constexpr int kExitConfig = 2;
constexpr int kExitRuntime = 3;

void AddConfigOptions(CLI::App& command, mavex::cli::ConfigArgs& args, bool config_required) {
  auto* config = command.add_option("config", args.config, "experiment config (YAML)");
  if (config_required) config->required();
  command.add_option("--set", args.overrides, "override a config key: KEY.PATH=VALUE (VALUE is YAML)")
      ->allow_extra_args(false)
      ->take_all();
  command.add_option("--unset", args.unsets, "remove a key of the config file: KEY.PATH (before every --set)")
      ->allow_extra_args(false)
      ->take_all();
}

int Report(const char* kind, const std::exception& error, int code) {
  std::cerr << "mavex: " << kind << ":\n" << error.what() << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) makes writes past it fail (EFBIG), which every write reports
  // as an error naming its file, instead of killing the process with half-written files.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"mavex " + std::string(mavex::Version()) +
               ": autonomous exploration and coverage of unknown 3D worlds by a simulated MAV"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mavex ") + mavex::Version());

  mavex::cli::RunArgs run_args;
  run_args.config.config = "configs/default.yaml";
  std::string seed;  // checked as the config's seed is: CLI11 clamped 1e23 to 2^63 - 1
  CLI::App* run = app.add_subcommand("run", "fly one closed-loop exploration run from a config");
  AddConfigOptions(*run, run_args.config, false);
  run->add_option("--out", run_args.out_dir, "the run directory (default: a new folder under the config's output.dir)");
  run->add_flag("--force", run_args.force, "replace the finished run that --out holds");
  run->add_option("--seed", seed, "run seed (same as --set seed=N)");

  mavex::cli::ValidateArgs validate_args;
  CLI::App* validate = app.add_subcommand("validate", "check a config and its plugins; runs nothing");
  AddConfigOptions(*validate, validate_args.config, true);
  validate->add_option("--effective", validate_args.effective,
                       "write the effective config (defaults filled in) to FILE, or '-' for stdout");

  mavex::cli::PluginsArgs plugins_args;
  CLI::App* plugins = app.add_subcommand("plugins", "list every plugin found, with its parameters");
  plugins->add_flag("--json", plugins_args.json, "machine-readable output");
  plugins->add_option("--plugin-path", plugins_args.plugin_paths, "extra folder searched first (repeatable)");

  mavex::cli::WorldArgs world_args;
  CLI::App* world =
      app.add_subcommand("world", "world statistics: bounding box, triangles, explorable volume, surface faces");
  world->add_option("world", world_args.world_or_config, "shipped world name, world file, or experiment config")
      ->required();
  world->add_option("--resolution", world_args.resolution_m,
                    "ground-truth voxel edge, m (default: the config's, else 0.1)");
  world
      ->add_option("--start", world_args.start,
                   "flood-fill start x,y,z, m (default: the config's mission.start, else the bounds' centre 1 m up)")
      ->delimiter(',')
      ->expected(3);
  world
      ->add_option("--explorable", world_args.explorable,
                   "explorable set: flood_fill, or enclosed for open meshes (default: the config's metrics.explorable, "
                   "else flood_fill)")
      ->check(CLI::IsMember({"flood_fill", "enclosed"}));
  world->add_flag("--include-optional", world_args.include_optional, "also load the world's optional elements");
  world->add_flag("--json", world_args.json, "machine-readable output");

  mavex::cli::SweepArgs sweep_args;
  CLI::App* sweep =
      app.add_subcommand("sweep", "run the runs of a sweep file (a base config and axes), resumably, N at a time");
  sweep->add_option("sweep", sweep_args.sweep, "sweep file (YAML; configs/sweeps/)")->required();
  sweep->add_option("--out", sweep_args.out_dir,
                    "the sweep folder: manifest.jsonl and runs/<id>/ (default: runs/<sweep name>)");
  sweep->add_option("--jobs,-j", sweep_args.jobs, "runs at once (with --emit slurm: the array's limit)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--emit", sweep_args.emit, "write job files for another engine and run nothing")
      ->check(CLI::IsMember({"gnu-parallel", "slurm"}));
  sweep->add_flag("--dry-run", sweep_args.dry_run, "write the manifest and list every run with its state; run nothing");

  mavex::cli::ReportArgs report_args;
  CLI::App* report = app.add_subcommand(
      "report", "tables and plots from sweep folders and run directories, grouped by the sweeps' axes");
  report->add_option("folders", report_args.folders, "sweep folders, run directories, or folders holding them")
      ->required();
  report->add_option("--out", report_args.out_dir,
                     "report folder (default: FOLDER/report for one folder, else ./report)");
  report->add_flag("!--no-plots", report_args.plots, "tables only (no matplotlib needed)");

  mavex::cli::ViewArgs view_args;
  CLI::App* view = app.add_subcommand(
      "view", "replay runs in a browser: one self-contained HTML file (map, path, candidates, frustum, curves)");
  view->add_option("runs", view_args.run_dirs, "run directories (several: side by side on one clock)")
      ->required()
      ->check(CLI::ExistingDirectory);
  view->add_option("--out", view_args.out_file,
                   "the HTML file (default: RUN_DIR/replay.html, or ./view.html for several runs)");
  view->add_flag("--open", view_args.open, "open the page (xdg-open, else chromium)");
  view->add_option("--free-stride", view_args.free_stride,
                   "free space: every n-th voxel along each axis (default: at most 400,000 points)")
      ->check(CLI::PositiveNumber);
  view->add_flag("!--no-world", view_args.world, "leave out the world's wireframe (the world is not loaded)");

  CLI::App* bench = app.add_subcommand("bench", "benchmarks, side by side with their anchors");
  bench->require_subcommand(1);
  mavex::cli::BenchRunArgs bench_run_args;
  bench_run_args.run.config.config = "configs/default.yaml";
  std::string bench_seed;
  CLI::App* bench_run = bench->add_subcommand(
      "run", "one run as `mavex run` makes it, then its wall time per stage (render, integrate, judge, plan, record)");
  AddConfigOptions(*bench_run, bench_run_args.run.config, false);
  bench_run->add_option("--out", bench_run_args.run.out_dir,
                        "the run directory (default: a new folder under the config's output.dir)");
  bench_run->add_flag("--force", bench_run_args.run.force, "replace the finished run that --out holds");
  bench_run->add_option("--seed", bench_seed, "run seed (same as --set seed=N)");
  bench_run->add_flag("--json", bench_run_args.json, "machine-readable output");

  mavex::cli::BenchSensorArgs bench_sensor_args;
  CLI::App* bench_sensor =
      bench->add_subcommand("sensor", "depth camera: median ms per frame along a fixed trajectory, Mrays/s");
  bench_sensor->add_option("--world", bench_sensor_args.world, "shipped world name or world file");
  bench_sensor->add_option("--frames", bench_sensor_args.frames, "frames per measurement")->check(CLI::PositiveNumber);
  bench_sensor->add_option("--width", bench_sensor_args.width_px, "image width, pixels")->check(CLI::PositiveNumber);
  bench_sensor->add_option("--height", bench_sensor_args.height_px, "image height, pixels")->check(CLI::PositiveNumber);
  bench_sensor->add_flag("--json", bench_sensor_args.json, "machine-readable output");

  mavex::cli::BenchMapArgs bench_map_args;
  CLI::App* bench_map =
      bench->add_subcommand("map", "map backends on the same rendered frames: ms per frame, memory, known voxels");
  bench_map->add_option("--world", bench_map_args.world, "shipped world name or world file");
  bench_map->add_option("--resolution", bench_map_args.resolution_m, "voxel edge, m")->check(CLI::PositiveNumber);
  bench_map->add_option("--frames", bench_map_args.frames, "frames integrated")->check(CLI::PositiveNumber);
  bench_map
      ->add_option("--repeat", bench_map_args.repeat, "passes over the frames per backend; a frame counts its best")
      ->check(CLI::PositiveNumber);
  bench_map
      ->add_option("--backends", bench_map_args.backends, "map plugins to compare (default: octree, block, octomap)")
      ->delimiter(',');
  bench_map
      ->add_option("--queries", bench_map_args.queries,
                   "sphere queries on the integrated map, at random centres within 3 m (0.6 m vertically)")
      ->check(CLI::PositiveNumber);
  bench_map->add_option("--query-radius", bench_map_args.query_radius_m, "radius of the sphere queries, m")
      ->check(CLI::PositiveNumber);
  bench_map->add_flag("--json", bench_map_args.json, "machine-readable output");

  mavex::cli::BenchUtilityArgs bench_utility_args;
  CLI::App* bench_utility = bench->add_subcommand(
      "utility", "utilities on the same views of one map: us per evaluation, agreement with brute force");
  bench_utility->add_option("--world", bench_utility_args.world, "shipped world name or world file");
  bench_utility->add_option("--resolution", bench_utility_args.resolution_m, "voxel edge, m")
      ->check(CLI::PositiveNumber);
  bench_utility
      ->add_option("--map", bench_utility_args.map_file,
                   "a recorded map to score views in (a run's map.bt; default: the bench trajectory's frames)")
      ->check(CLI::ExistingFile);
  bench_utility->add_option("--frames", bench_utility_args.frames, "frames integrated when no --map is given")
      ->check(CLI::PositiveNumber);
  bench_utility->add_option("--views", bench_utility_args.views, "views scored by every utility")
      ->check(CLI::PositiveNumber);
  bench_utility
      ->add_option("--reference-views", bench_utility_args.reference_views,
                   "of those, views scored by the brute-force reference too")
      ->check(CLI::NonNegativeNumber);
  bench_utility
      ->add_option("--utilities", bench_utility_args.utilities,
                   "utility plugins (default: lattice_info_gain, zbuffer_coverage, sparse_entropy)")
      ->delimiter(',');
  bench_utility->add_flag("--json", bench_utility_args.json, "machine-readable output");

  mavex::cli::BenchOrienteeringArgs bench_orienteering_args;
  CLI::App* bench_orienteering = bench->add_subcommand(
      "orienteering", "orienteering instances recorded from lattice_coverage runs: the heuristic against CBC");
  bench_orienteering
      ->add_option("--instances", bench_orienteering_args.instances,
                   "folder of recorded instances (*.json; lattice_coverage's record_dir)")
      ->check(CLI::ExistingDirectory);
  bench_orienteering
      ->add_option("--cbc-seconds", bench_orienteering_args.cbc_seconds, "CBC's time limit per instance, s")
      ->check(CLI::PositiveNumber);
  bench_orienteering->add_flag("--json", bench_orienteering_args.json, "machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitConfig;
  }

  try {
    if (*run) {
      if (!seed.empty()) run_args.config.overrides.push_back("seed=" + seed);
      return mavex::cli::Run(run_args);
    }
    if (*validate) return mavex::cli::Validate(validate_args);
    if (*sweep) return mavex::cli::Sweep(sweep_args);
    if (*report) return mavex::cli::MakeReport(report_args);
    if (*view) return mavex::cli::View(view_args);
    if (*plugins) return mavex::cli::Plugins(plugins_args);
    if (*world) return mavex::cli::World(world_args);
    if (*bench_run) {
      if (!bench_seed.empty()) bench_run_args.run.config.overrides.push_back("seed=" + bench_seed);
      return mavex::cli::BenchRun(bench_run_args);
    }
    if (*bench_sensor) return mavex::cli::BenchSensor(bench_sensor_args);
    if (*bench_map) return mavex::cli::BenchMap(bench_map_args);
    if (*bench_utility) return mavex::cli::BenchUtility(bench_utility_args);
    if (*bench_orienteering) return mavex::cli::BenchOrienteering(bench_orienteering_args);
  } catch (const mavex::ConfigError& e) {
    return Report("config error", e, kExitConfig);
  } catch (const mavex::PluginLoadError& e) {
    return Report("plugin error", e, kExitRuntime);
  } catch (const std::exception& e) {
    return Report("error", e, kExitRuntime);
  } catch (...) {
    std::cerr << "mavex: error: an exception that is not a std::exception\n";
    return kExitRuntime;
  }
  return kExitConfig;
}
