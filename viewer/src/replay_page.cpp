#include "mavex/viewer/replay_page.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/experiments/report.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/loaded_world.h"
#include "mavex/sim/replay.h"
#include "viewer_assets.h"

namespace mavex::viewer {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RuntimeError(file.string() + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Base64(const void* data, std::size_t size) {
  static const char* const kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t n =
        (bytes[i] << 16) | (i + 1 < size ? bytes[i + 1] << 8 : 0) | (i + 2 < size ? bytes[i + 2] : 0);
    out.push_back(kDigits[(n >> 18) & 63]);
    out.push_back(kDigits[(n >> 12) & 63]);
    out.push_back(i + 1 < size ? kDigits[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < size ? kDigits[n & 63] : '=');
  }
  return out;
}
template <class T>
std::string Base64(const std::vector<T>& values) {
  return Base64(values.data(), values.size() * sizeof(T));
}

// t x y z yaw per frame, from trajectory.tum.
std::vector<float> Trajectory(const fs::path& file) {
  std::istringstream in(ReadText(file));
  std::vector<float> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t, x, y, z, qx, qy, qz, qw;
    std::istringstream row(line);
    if (!(row >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
      throw RuntimeError(file.string() + ": a row that is not 't x y z qx qy qz qw': " + line);
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    for (const double v : {t, x, y, z, yaw}) out.push_back(static_cast<float>(v));
  }
  return out;
}

// The occupied (or free) layer: the voxels that were ever in the state, and when they entered
// and left it.
struct Layer {
  std::vector<std::uint16_t> voxels;  // grid coordinates, x y z per slot
  std::vector<std::uint32_t> frames, slots;
  std::vector<std::uint8_t> on;
  std::unordered_map<std::int64_t, std::uint32_t> slot_of;
  std::int64_t on_now = 0;

  void Change(const sim::ReplayGrid& grid, std::int64_t voxel, std::uint32_t frame, bool is_on) {
    auto [it, inserted] = slot_of.emplace(voxel, static_cast<std::uint32_t>(slot_of.size()));
    if (inserted) {
      const Eigen::Vector3i v = grid.Voxel(voxel) - grid.first_voxel;
      for (int a = 0; a < 3; ++a) voxels.push_back(static_cast<std::uint16_t>(v[a]));
    }
    frames.push_back(frame);
    slots.push_back(it->second);
    on.push_back(is_on);
    on_now += is_on ? 1 : -1;
  }
  Json ToJson() const {
    return {{"count", slot_of.size()},
            {"voxels", Base64(voxels)},
            {"frames", Base64(frames)},
            {"slots", Base64(slots)},
            {"on", Base64(on)}};
  }
};

// The world's triangles as unique edges, for a wireframe.
Json WorldMesh(const fs::path& config_file, const PageOptions& options, PageStats& stats) {
  if (!options.world_mesh) {
    stats.mesh_note = "left out (--no-world)";
    return nullptr;
  }
  try {
    const ConfigDocument document = ConfigDocument::Load(config_file);
    Diagnostics diagnostics = document.problems();
    const HostBlocks host = ReadHostBlocks(document, diagnostics);
    diagnostics.ThrowIfAny();
    if (!host.world) throw ConfigError("no world block");
    const sim::LoadedWorld loaded = sim::LoadWorld(*host.world, &document);
    const sim::TriangleMesh& mesh = loaded.world->mesh();
    std::vector<std::uint64_t> edges;
    edges.reserve(mesh.size() * 3);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t a = t[c], b = t[(c + 1) % 3];
        if (a != b) edges.push_back(static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b));
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    if (static_cast<std::int64_t>(edges.size()) > options.max_mesh_edges) {
      stats.mesh_note =
          "left out: " + std::to_string(edges.size()) + " edges, more than " + std::to_string(options.max_mesh_edges);
      return nullptr;
    }
    std::vector<float> vertices;
    for (const Eigen::Vector3f& v : mesh.vertices) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    std::vector<std::uint32_t> pairs;
    for (const std::uint64_t e : edges)
      pairs.insert(pairs.end(), {static_cast<std::uint32_t>(e >> 32), static_cast<std::uint32_t>(e)});
    stats.mesh_edges = static_cast<std::int64_t>(edges.size());
    return {{"vertices", Base64(vertices)}, {"edges", Base64(pairs)}};
  } catch (const std::exception& e) {  // the replay stands without it
    stats.mesh_note = std::string("left out: ") + e.what();
    return nullptr;
  }
}

Json RunData(const fs::path& dir, const PageOptions& options, PageStats& stats) {
  const fs::path replay = dir / "replay";
  if (!fs::is_directory(replay)) {
    throw RuntimeError(
        dir.string() +
        ": no replay/ folder (the run was made with output.recording: false, or before mavex recorded replays)");
  }
  Json run;
  run["name"] = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  const fs::path summary_file = dir / "summary.json";
  run["summary"] = fs::exists(summary_file) ? Json::parse(ReadText(summary_file), nullptr, false) : Json(nullptr);
  if (run["summary"].is_discarded()) throw RuntimeError(summary_file.string() + ": not valid JSON");
  run["config_yaml"] = ReadText(dir / "config.yaml");
  const Json meta = Json::parse(ReadText(replay / "meta.json"), nullptr, false);
  if (meta.is_discarded() || !meta.contains("sensor"))
    throw RuntimeError((replay / "meta.json").string() + ": not a replay's meta.json");
  run["meta"] = meta;

  const std::vector<float> trajectory = Trajectory(dir / "trajectory.tum");
  stats.frames = static_cast<std::int64_t>(trajectory.size() / 5);
  if (stats.frames == 0) throw RuntimeError((dir / "trajectory.tum").string() + ": no frames");
  run["trajectory"] = Base64(trajectory);
  const experiments::Series explored = experiments::ReadSeries(dir / "timeseries.csv", "t_s", "explored_fraction");
  const std::vector<double> coverage = experiments::ReadColumn(dir / "timeseries.csv", "coverage_fraction");
  std::vector<float> curves;  // t, explored, coverage per row
  for (std::size_t i = 0; i < std::min(explored.t.size(), coverage.size()); ++i) {
    for (const double v : {explored.t[i], explored.value[i], coverage[i]}) curves.push_back(static_cast<float>(v));
  }
  run["curves"] = Base64(curves);

  sim::ReplayGrid grid;
  const std::vector<sim::VoxelChange> changes = sim::ReadMapChanges(replay / "map_changes.bin", grid);
  run["grid"] = {{"resolution_m", grid.resolution_m},
                 {"first_voxel", {grid.first_voxel.x(), grid.first_voxel.y(), grid.first_voxel.z()}},
                 {"dims", {grid.dims.x(), grid.dims.y(), grid.dims.z()}}};
  std::unordered_set<std::int64_t> ever_free;
  for (const sim::VoxelChange& c : changes) {
    if (c.state == VoxelState::kFree) ever_free.insert(c.voxel);
  }
  const auto free_ever = static_cast<std::int64_t>(ever_free.size());
  int stride = options.free_stride;
  if (stride <= 0) {
    stride = 1;
    while (free_ever / (static_cast<std::int64_t>(stride) * stride * stride) > options.max_free_points) ++stride;
  }
  stats.free_stride = stride;
  Layer occupied, free;
  std::unordered_map<std::int64_t, VoxelState> state;
  for (const sim::VoxelChange& c : changes) {
    VoxelState& old = state[c.voxel];
    if (old == VoxelState::kOccupied || c.state == VoxelState::kOccupied)
      occupied.Change(grid, c.voxel, c.frame, c.state == VoxelState::kOccupied);
    if (old == VoxelState::kFree || c.state == VoxelState::kFree) {
      const Eigen::Vector3i v = grid.Voxel(c.voxel);
      if (v.x() % stride == 0 && v.y() % stride == 0 && v.z() % stride == 0)
        free.Change(grid, c.voxel, c.frame, c.state == VoxelState::kFree);
    }
    old = c.state;
  }
  stats.occupied_final = occupied.on_now;
  stats.occupied_ever = static_cast<std::int64_t>(occupied.slot_of.size());
  stats.free_points = static_cast<std::int64_t>(free.slot_of.size());
  run["occupied"] = occupied.ToJson();
  run["free"] = free.ToJson();
  run["free"]["stride"] = stride;

  Json iterations = Json::array();
  std::istringstream lines(ReadText(replay / "iterations.jsonl"));
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (line.empty()) continue;
    Json it = Json::parse(line, nullptr, false);
    if (it.is_discarded()) {
      if (lines.peek() == EOF) break;  // the last line of a run cut short mid-write
      throw RuntimeError((replay / "iterations.jsonl").string() + ":" + std::to_string(number) + ": not valid JSON");
    }
    Json candidates = Json::array();  // [x, y, z, yaw, gain, utility, cost_s, status]
    for (const Json& c : it["candidates"]) {
      Json row = c["pose"];
      for (const char* key : {"gain", "utility", "cost_s", "status"}) row.push_back(c[key]);
      candidates.push_back(std::move(row));
    }
    it["candidates"] = std::move(candidates);
    Json blocks = Json::array();
    for (const Json& b : it["frontier_blocks"]) {
      for (const Json& v : b) blocks.push_back(v);
    }
    it["frontier_blocks"] = std::move(blocks);  // flat: bx, by, bz, voxels, ...
    iterations.push_back(std::move(it));
  }
  stats.iterations = static_cast<std::int64_t>(iterations.size());
  run["iterations"] = std::move(iterations);
  run["world_mesh"] = WorldMesh(dir / "config.yaml", options, stats);
  run["stats"] = {{"frames", stats.frames},
                  {"occupied_final", stats.occupied_final},
                  {"occupied_ever", stats.occupied_ever},
                  {"free_points", stats.free_points},
                  {"free_stride", stats.free_stride},
                  {"mesh_note", stats.mesh_note}};
  return run;
}

void ReplaceAll(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw RuntimeError("the viewer's page template has no " + from);
  text.replace(at, from.size(), to);
}

}  // namespace

std::string ReplayPage(const std::vector<fs::path>& run_dirs, const PageOptions& options,
                       std::vector<PageStats>* stats) {
  if (run_dirs.empty()) throw UsageError("ReplayPage: no run directory");
  Json data;
  data["format"] = "mavex-view 1";
  data["runs"] = Json::array();
  std::vector<PageStats> all(run_dirs.size());
  for (std::size_t i = 0; i < run_dirs.size(); ++i) data["runs"].push_back(RunData(run_dirs[i], options, all[i]));
  std::string json = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  // Inside <script>: no "</" may close it early.
  for (std::size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3) json.replace(at, 2, "<\\/");
  std::string page = kViewerHtml;
  ReplaceAll(page, "/*MAVEX_CSS*/", kViewerCss);
  ReplaceAll(page, "/*MAVEX_THREE*/", kThreeJs);
  ReplaceAll(page, "/*MAVEX_ORBIT_CONTROLS*/", kOrbitControlsJs);
  ReplaceAll(page, "/*MAVEX_VIEWER_UTIL*/", kViewerUtilJs);
  ReplaceAll(page, "/*MAVEX_RUN_VIEW*/", kRunViewJs);
  ReplaceAll(page, "/*MAVEX_VIEWER*/", kViewerJs);
  ReplaceAll(page, "/*MAVEX_DATA*/", json);
  for (PageStats& s : all) s.bytes = page.size();
  if (stats) *stats = std::move(all);
  return page;
}

}  // namespace mavex::viewer
