// TopDownOf: the final map of a run (OctoMap .bt) sliced through a height band, for reports.
#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/core/octomap_format.h"
#include "mavex/experiments/report.h"

namespace mavex::experiments {
namespace fs = std::filesystem;

namespace {

// Positions of trajectory.tum ("t x y z qx qy qz qw"), '#' lines skipped.
struct Pose {
  double t;
  Eigen::Vector3d p;
};
std::vector<Pose> ReadTrajectory(const fs::path& file) {
  std::vector<Pose> points;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z;
    if (fields >> t >> x >> y >> z) points.push_back({t, Eigen::Vector3d(x, y, z)});
  }
  return points;
}

// mission.sampling_z_m of the run's effective config, if it is [min, max].
bool SamplingBand(const fs::path& config, double& lo, double& hi) {
  try {
    const YAML::Node band = Lookup(Lookup(YAML::LoadFile(config.string()), "mission"), "sampling_z_m");
    if (!band.IsSequence() || band.size() != 2) return false;
    lo = band[0].as<double>();
    hi = band[1].as<double>();
    return lo < hi;
  } catch (const YAML::Exception&) {
    return false;
  }
}

// world.bounds_m of the run's effective config, if given: the picture is clipped to it.
bool ConfigBounds(const fs::path& config, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  try {
    const YAML::Node bounds = Lookup(Lookup(YAML::LoadFile(config.string()), "world"), "bounds_m");
    const YAML::Node min = Lookup(bounds, "min"), max = Lookup(bounds, "max");
    if (!min.IsSequence() || !max.IsSequence() || min.size() != 3 || max.size() != 3) return false;
    lo = Eigen::Vector2d(min[0].as<double>(), min[1].as<double>());
    hi = Eigen::Vector2d(max[0].as<double>(), max[1].as<double>());
    return (hi.array() > lo.array()).all();
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

TopDown TopDownOf(const fs::path& run_dir, int max_cells) {
  const fs::path file = run_dir / "map.bt";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw RuntimeError(file.string() + ": no OctoMap file (a top-down view needs map.bt)");
  CheckOctomapBinaryFile(file);
  octomap::OcTree tree(0.1);
  std::ostringstream discard;  // OctoMap reports errors on std::cerr; keep our own message instead
  std::streambuf* cerr = std::cerr.rdbuf(discard.rdbuf());
  const bool read = tree.readBinary(file.string());
  std::cerr.rdbuf(cerr);
  if (!read) throw RuntimeError(file.string() + ": not an OctoMap binary tree");

  TopDown top;
  const std::vector<Pose> path = ReadTrajectory(run_dir / "trajectory.tum");
  if (!SamplingBand(run_dir / "config.yaml", top.z_min, top.z_max)) {
    top.z_min = 1.0;
    top.z_max = 1.0;
    if (!path.empty()) {
      top.z_min = top.z_max = path.front().p.z();
      for (const Pose& pose : path) {
        top.z_min = std::min(top.z_min, pose.p.z());
        top.z_max = std::max(top.z_max, pose.p.z());
      }
    }
    top.z_min -= 0.1;
    top.z_max += 0.1;
  }
  double x_min, y_min, z_min, x_max, y_max, z_max;
  tree.getMetricMin(x_min, y_min, z_min);
  tree.getMetricMax(x_max, y_max, z_max);
  Eigen::Vector2d lo, hi;
  if (ConfigBounds(run_dir / "config.yaml", lo, hi)) {
    x_min = std::max(x_min, lo.x());
    y_min = std::max(y_min, lo.y());
    x_max = std::min(x_max, hi.x());
    y_max = std::min(y_max, hi.y());
  }
  if (tree.size() == 0 || !(x_max > x_min) || !(y_max > y_min))
    throw RuntimeError(file.string() + ": the map is empty");
  top.resolution_m = tree.getResolution();
  auto cells_along = [&](double extent) { return static_cast<int>(std::ceil(extent / top.resolution_m - 1e-9)); };
  while (static_cast<double>(cells_along(x_max - x_min)) * cells_along(y_max - y_min) > max_cells)
    top.resolution_m *= 2.0;
  // Cells on the map's own grid (voxel v covers [v, v + 1) * resolution), so that no cell centre
  // falls on a voxel face.
  top.x0 = std::floor(x_min / tree.getResolution() + 1e-9) * tree.getResolution();
  top.y0 = std::floor(y_min / tree.getResolution() + 1e-9) * tree.getResolution();
  x_min = top.x0;
  y_min = top.y0;
  top.width = std::max(1, cells_along(x_max - x_min));
  top.height = std::max(1, cells_along(y_max - y_min));
  top.cells.assign(static_cast<std::size_t>(top.width) * top.height, 0);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    if (c.z() + half <= top.z_min || c.z() - half >= top.z_max) continue;
    const std::uint8_t state = tree.isNodeOccupied(*it) ? 2 : 1;
    // Cells whose centres lie inside the leaf's square.
    const int i0 = std::max(0, static_cast<int>(std::ceil((c.x() - half - top.x0) / top.resolution_m - 0.5)));
    const int i1 =
        std::min(top.width - 1, static_cast<int>(std::floor((c.x() + half - top.x0) / top.resolution_m - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((c.y() - half - top.y0) / top.resolution_m - 0.5)));
    const int j1 =
        std::min(top.height - 1, static_cast<int>(std::floor((c.y() + half - top.y0) / top.resolution_m - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        std::uint8_t& cell = top.cells[static_cast<std::size_t>(j) * top.width + i];
        cell = std::max(cell, state);
      }
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, path.size() / 4000);
  for (std::size_t k = 0; k < path.size(); k += stride)
    top.trajectory.push_back({path[k].t, path[k].p.x(), path[k].p.y()});
  if (!path.empty() && (path.size() - 1) % stride != 0)
    top.trajectory.push_back({path.back().t, path.back().p.x(), path.back().p.y()});
  return top;
}

}  // namespace mavex::experiments
