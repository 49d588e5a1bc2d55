#pragma once
// A run's replay (docs/viewer.md): what `mavex view` needs to rebuild the map, the candidates
// and the paths at any moment of a run, written beside the run's other files in `replay/`:
//   meta.json          grid, sensor and recording settings (written first)
//   map_changes.bin    the map's voxel states as they changed, at most every `map_period_s`
//   iterations.jsonl   per planning iteration: candidates, goal, path, frontier blocks
// Frames are counted from 0, one per row of trajectory.tum.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/sensor.h"
#include "mavex/core/types.h"

namespace mavex::sim {

/// The voxel grid a replay records: every voxel the sensor can reach from inside the bounds.
struct ReplayGrid {
  double resolution_m = 0.1;
  Eigen::Vector3i first_voxel = Eigen::Vector3i::Zero();  // index of voxel (0, 0, 0) in the map's grid
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();         // voxels along x, y, z

  /// The bounds grown by `margin_m`, in whole voxels of the map's grid (voxel v is [v r, (v+1) r)).
  static ReplayGrid Around(const Aabb& bounds_W, double margin_m, double resolution_m);
  std::int64_t size() const { return static_cast<std::int64_t>(dims.x()) * dims.y() * dims.z(); }
  std::int64_t Linear(const Eigen::Vector3i& v) const;  // x fastest; of a voxel inside the grid
  Eigen::Vector3i Voxel(std::int64_t linear) const;
};

/// One recorded change: the voxel (linear index in the grid) took `state` at `frame`.
struct VoxelChange {
  std::uint32_t frame = 0;
  std::int64_t voxel = 0;
  VoxelState state = VoxelState::kUnknown;
};

struct ReplayOptions {
  double map_period_s = 0.5;  // simulated time between two map scans (0: every frame)
};

/// Writes a run's replay as the run goes; every write is flushed, so an interrupted run keeps
/// what it recorded. The map is scanned only where frames (or Touch) may have changed it: the
/// box around each frame's view pyramid, at most every map_period_s, and all of it at Finish().
class ReplayRecorder {
 public:
  /// Creates dir/replay/ and writes meta.json. Throws RuntimeError when it cannot write.
  ReplayRecorder(const std::filesystem::path& run_dir, const Map& map, const SensorSpecs& sensor, const Aabb& bounds_W,
                 const ReplayOptions& options);

  /// Space changed by other means than a frame (Map::MarkFree).
  void Touch(const Aabb& box_W);
  /// After the map integrated `frame`, the frame-th of the run.
  void Frame(const Map& map, const DepthFrame& frame, std::uint32_t index);
  /// One planning iteration's selection, made after `frame` frames.
  void Iteration(std::size_t iteration, double t_s, std::uint32_t frame, const GoalResult& goal, const Map& map);
  /// Scans what is left; the recorded map then equals `map` in the grid.
  void Finish(const Map& map);

  /// The grid a recorder of this map and sensor keeps: the bounds grown by the sensor's
  /// pyramid (its far corners) and two voxels, at the map's resolution.
  static ReplayGrid GridFor(double resolution_m, const SensorSpecs& sensor, const Aabb& bounds_W);

  const ReplayGrid& grid() const { return grid_; }
  double wall_ms() const { return wall_ms_; }  // wall time spent recording (scans and selections)

 private:
  void Scan(const Map& map, std::uint32_t frame);
  std::filesystem::path dir_;
  ReplayGrid grid_;
  ReplayOptions options_;
  int block_size_voxels_;
  std::vector<VoxelState> states_;  // as last recorded, over the grid
  std::vector<VoxelState> buffer_;  // StatesInBox's answer
  Eigen::AlignedBox3i dirty_;       // voxels to scan at the next scan (inclusive corners)
  double last_scan_s_ = -1e300;
  std::uint32_t last_frame_ = 0;
  std::ofstream changes_, iterations_;
  double wall_ms_ = 0.0;
};

/// Reads map_changes.bin of a replay: its grid and its changes in frame order. Throws
/// RuntimeError naming the file when it is missing, not a replay or truncated mid-record (a
/// run cut short may end after any whole scan).
std::vector<VoxelChange> ReadMapChanges(const std::filesystem::path& file, ReplayGrid& grid);

}  // namespace mavex::sim
