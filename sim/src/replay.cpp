#include "mavex/sim/replay.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "mavex/core/errors.h"
#include "mavex/sim/files.h"

namespace mavex::sim {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

constexpr char kMagic[8] = {'M', 'A', 'V', 'E', 'X', 'M', 'C', '1'};

void PutVarint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

template <class T>
void Put(std::string& out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));  // little-endian machines only (x86-64, aarch64)
  out.append(bytes, sizeof(T));
}

Json Round(double v, double unit) { return std::round(v / unit) * unit; }

Json PoseJson(const Pose& p) {
  return Json::array({Round(p.position_W.x(), 1e-4), Round(p.position_W.y(), 1e-4), Round(p.position_W.z(), 1e-4),
                      Round(p.yaw_rad, 1e-4)});
}

std::ofstream OpenOut(const fs::path& file, std::ios::openmode mode) {
  std::ofstream out(file, mode);
  if (!out) throw RuntimeError(file.string() + ": cannot write (" + std::strerror(errno) + ")");
  return out;
}

}  // namespace

ReplayGrid ReplayGrid::Around(const Aabb& bounds_W, double margin_m, double resolution_m) {
  ReplayGrid grid;
  grid.resolution_m = resolution_m;
  const Eigen::Vector3d lo = (bounds_W.min_W.array() - margin_m) / resolution_m;
  const Eigen::Vector3d hi = (bounds_W.max_W.array() + margin_m) / resolution_m;
  for (int a = 0; a < 3; ++a) {
    grid.first_voxel[a] = static_cast<int>(std::floor(lo[a]));
    grid.dims[a] = static_cast<int>(std::ceil(hi[a])) - grid.first_voxel[a];
  }
  return grid;
}

std::int64_t ReplayGrid::Linear(const Eigen::Vector3i& v) const {
  const Eigen::Vector3i l = v - first_voxel;
  return (static_cast<std::int64_t>(l.z()) * dims.y() + l.y()) * dims.x() + l.x();
}

Eigen::Vector3i ReplayGrid::Voxel(std::int64_t linear) const {
  const std::int64_t x = linear % dims.x(), yz = linear / dims.x();
  return first_voxel +
         Eigen::Vector3i(static_cast<int>(x), static_cast<int>(yz % dims.y()), static_cast<int>(yz / dims.y()));
}

ReplayGrid ReplayRecorder::GridFor(double resolution_m, const SensorSpecs& sensor, const Aabb& bounds_W) {
  // A pyramid's far corners lie beyond max range along their rays; two voxels for the band
  // behind a return and a footprint's neighbours.
  const CameraIntrinsics& k = sensor.intrinsics;
  const double tan_x = std::max(k.cx_px, k.width_px - k.cx_px) / k.fx_px,
               tan_y = std::max(k.cy_px, k.height_px - k.cy_px) / k.fy_px;
  const double corner = std::hypot(1.0, std::hypot(tan_x, tan_y));
  return ReplayGrid::Around(bounds_W, sensor.max_range_m * corner + 2.0 * resolution_m, resolution_m);
}

ReplayRecorder::ReplayRecorder(const fs::path& run_dir, const Map& map, const SensorSpecs& sensor, const Aabb& bounds_W,
                               const ReplayOptions& options)
    : dir_(run_dir / "replay"), options_(options), block_size_voxels_(map.specs().block_size_voxels) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RuntimeError(dir_.string() + ": cannot create (" + ec.message() + ")");
  const double r = map.specs().resolution_m;
  const CameraIntrinsics& k = sensor.intrinsics;
  grid_ = GridFor(r, sensor, bounds_W);
  states_.assign(static_cast<std::size_t>(grid_.size()), VoxelState::kUnknown);

  Json meta;
  meta["format"] = "mavex-replay 1";
  meta["map"] = {{"resolution_m", r}, {"block_size_voxels", block_size_voxels_}};
  meta["grid"] = {{"first_voxel", {grid_.first_voxel.x(), grid_.first_voxel.y(), grid_.first_voxel.z()}},
                  {"dims", {grid_.dims.x(), grid_.dims.y(), grid_.dims.z()}}};
  meta["bounds_m"] = {{"min", {bounds_W.min_W.x(), bounds_W.min_W.y(), bounds_W.min_W.z()}},
                      {"max", {bounds_W.max_W.x(), bounds_W.max_W.y(), bounds_W.max_W.z()}}};
  const Eigen::Matrix4d X_BS = sensor.X_BS.matrix();
  Json mount = Json::array();
  for (int i = 0; i < 4; ++i) mount.push_back({X_BS(i, 0), X_BS(i, 1), X_BS(i, 2), X_BS(i, 3)});
  meta["sensor"] = {{"width_px", k.width_px},
                    {"height_px", k.height_px},
                    {"fx_px", k.fx_px},
                    {"fy_px", k.fy_px},
                    {"cx_px", k.cx_px},
                    {"cy_px", k.cy_px},
                    {"min_range_m", sensor.min_range_m},
                    {"max_range_m", sensor.max_range_m},
                    {"rate_hz", sensor.rate_hz},
                    {"X_BS", mount}};
  meta["map_period_s"] = options_.map_period_s;
  WriteFileAtomically(dir_ / "meta.json", meta.dump(1) + "\n");

  changes_ = OpenOut(dir_ / "map_changes.bin", std::ios::binary | std::ios::trunc);
  std::string header(kMagic, sizeof(kMagic));
  Put(header, grid_.resolution_m);
  for (int a = 0; a < 3; ++a) Put(header, static_cast<std::int32_t>(grid_.first_voxel[a]));
  for (int a = 0; a < 3; ++a) Put(header, static_cast<std::int32_t>(grid_.dims[a]));
  changes_.write(header.data(), static_cast<std::streamsize>(header.size()));
  FlushChecked(changes_, dir_ / "map_changes.bin");
  iterations_ = OpenOut(dir_ / "iterations.jsonl", std::ios::trunc);
}

void ReplayRecorder::Touch(const Aabb& box_W) {
  const double r = grid_.resolution_m;
  Eigen::AlignedBox3i box;
  for (int a = 0; a < 3; ++a) {
    box.min()[a] = static_cast<int>(std::floor(box_W.min_W[a] / r)) - 1;
    box.max()[a] = static_cast<int>(std::floor(box_W.max_W[a] / r)) + 1;
  }
  const Eigen::AlignedBox3i grid(grid_.first_voxel, grid_.first_voxel + grid_.dims - Eigen::Vector3i::Ones());
  const Eigen::AlignedBox3i in_grid = box.intersection(grid);
  if (!in_grid.isEmpty()) dirty_.extend(in_grid);
}

void ReplayRecorder::Frame(const Map& map, const DepthFrame& frame, std::uint32_t index) {
  // The view pyramid out to max range along z (the depth convention), plus what clear-to-range
  // and the beam model reach: the corners at depth max_range, the camera centre.
  const CameraIntrinsics& k = frame.intrinsics;
  Aabb box{frame.X_WS.translation(), frame.X_WS.translation()};
  const double z = frame.max_range_m;
  for (const double u : {0.0, static_cast<double>(k.width_px)}) {
    for (const double v : {0.0, static_cast<double>(k.height_px)}) {
      const Eigen::Vector3d corner =
          frame.X_WS * Eigen::Vector3d((u - k.cx_px) / k.fx_px * z, (v - k.cy_px) / k.fy_px * z, z);
      box.min_W = box.min_W.cwiseMin(corner);
      box.max_W = box.max_W.cwiseMax(corner);
    }
  }
  const double margin = 2.0 * grid_.resolution_m;
  box.min_W.array() -= margin;
  box.max_W.array() += margin;
  Touch(box);
  last_frame_ = index;
  if (frame.time_s - last_scan_s_ + 1e-9 >= options_.map_period_s) {
    Scan(map, index);
    last_scan_s_ = frame.time_s;
  }
}

void ReplayRecorder::Scan(const Map& map, std::uint32_t frame) {
  if (dirty_.isEmpty()) return;
  const auto start = std::chrono::steady_clock::now();
  std::string record;
  Put(record, frame);
  Put(record, std::uint32_t{0});  // the count, set below
  std::uint32_t count = 0;
  std::int64_t previous = -1;
  // Slabs of whole z layers keep the buffer small; changes come out in linear order.
  const Eigen::Vector3i size = dirty_.sizes() + Eigen::Vector3i::Ones();
  const int layers = std::max(1, static_cast<int>(4'000'000 / (static_cast<std::int64_t>(size.x()) * size.y())));
  for (int z0 = dirty_.min().z(); z0 <= dirty_.max().z(); z0 += layers) {
    const Eigen::Vector3i first(dirty_.min().x(), dirty_.min().y(), z0);
    const Eigen::Vector3i slab(size.x(), size.y(), std::min(layers, dirty_.max().z() - z0 + 1));
    buffer_.resize(static_cast<std::size_t>(slab.prod()));
    map.StatesInBox(first, slab, buffer_.data());
    std::size_t i = 0;
    for (int dz = 0; dz < slab.z(); ++dz) {
      for (int dy = 0; dy < slab.y(); ++dy) {
        const std::int64_t row = grid_.Linear(first + Eigen::Vector3i(0, dy, dz));
        for (int dx = 0; dx < slab.x(); ++dx, ++i) {
          VoxelState& recorded = states_[static_cast<std::size_t>(row + dx)];
          if (buffer_[i] == recorded) continue;
          recorded = buffer_[i];
          PutVarint(record,
                    (static_cast<std::uint64_t>(row + dx - previous) << 2) | static_cast<std::uint64_t>(recorded));
          previous = row + dx;
          ++count;
        }
      }
    }
  }
  dirty_.setEmpty();
  if (count > 0) {
    std::memcpy(record.data() + sizeof(std::uint32_t), &count, sizeof(count));
    changes_.write(record.data(), static_cast<std::streamsize>(record.size()));
    FlushChecked(changes_, dir_ / "map_changes.bin");
  }
  wall_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void ReplayRecorder::Iteration(std::size_t iteration, double t_s, std::uint32_t frame, const GoalResult& goal,
                               const Map& map) {
  const auto start = std::chrono::steady_clock::now();
  Json line;
  line["iteration"] = iteration;
  line["t_s"] = t_s;
  line["frame"] = frame;
  line["status"] = ToString(goal.status);
  const bool found = goal.status == GoalResult::Status::kFound;
  line["goal"] = found ? PoseJson(goal.goal_W) : Json(nullptr);
  line["utility"] = found ? Json(goal.utility) : Json(nullptr);
  line["target_block"] = goal.target_block;
  Json candidates = Json::array();
  for (const GoalCandidate& c : goal.candidates) {
    candidates.push_back({{"pose", PoseJson(c.pose_W)},
                          {"gain", c.gain},
                          {"utility", c.utility},
                          {"cost_s", c.cost_s},
                          {"status", ToString(c.plan_status)},
                          {"block", c.block},
                          {"counts_against_block", c.CountsAgainstBlock()}});
  }
  line["candidates"] = std::move(candidates);
  Json path = Json::array();
  if (found) {
    for (const Pose& p : goal.path_W.waypoints_W) path.push_back(PoseJson(p));
  }
  line["path"] = std::move(path);
  Json blocks = Json::array();  // [bx, by, bz, frontier voxels]: the block's cube is [b s r, (b + 1) s r)
  for (const FrontierBlock& b : map.FrontierBlocks())
    blocks.push_back({b.block_index.x(), b.block_index.y(), b.block_index.z(), b.frontier_voxels});
  line["frontier_blocks"] = std::move(blocks);
  iterations_ << line.dump() << '\n';
  FlushChecked(iterations_, dir_ / "iterations.jsonl");
  wall_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void ReplayRecorder::Finish(const Map& map) { Scan(map, last_frame_); }

std::vector<VoxelChange> ReadMapChanges(const fs::path& file, ReplayGrid& grid) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RuntimeError(file.string() + ": cannot read (no replay: was the run recorded? output.recording)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header = sizeof(kMagic) + sizeof(double) + 6 * sizeof(std::int32_t);
  if (bytes.size() < header || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw RuntimeError(file.string() + ": not a mavex map-change file");
  }
  std::size_t at = sizeof(kMagic);
  auto get = [&](auto& v) {
    if (at + sizeof(v) > bytes.size()) throw RuntimeError(file.string() + ": truncated at byte " + std::to_string(at));
    std::memcpy(&v, bytes.data() + at, sizeof(v));
    at += sizeof(v);
  };
  get(grid.resolution_m);
  for (int a = 0; a < 3; ++a) get(grid.first_voxel[a]);
  for (int a = 0; a < 3; ++a) get(grid.dims[a]);
  if (!(grid.resolution_m > 0.0) || (grid.dims.array() <= 0).any())
    throw RuntimeError(file.string() + ": a grid with no voxels");
  std::vector<VoxelChange> changes;
  std::uint32_t last_frame = 0;
  while (at < bytes.size()) {
    std::uint32_t frame = 0, count = 0;
    get(frame);
    get(count);
    if (frame < last_frame) throw RuntimeError(file.string() + ": frames out of order at byte " + std::to_string(at));
    last_frame = frame;
    std::int64_t voxel = -1;
    for (std::uint32_t i = 0; i < count; ++i) {
      std::uint64_t v = 0;
      for (int shift = 0;; shift += 7) {
        if (at >= bytes.size() || shift > 63)
          throw RuntimeError(file.string() + ": truncated at byte " + std::to_string(at));
        const auto byte = static_cast<std::uint8_t>(bytes[at++]);
        v |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
        if (!(byte & 0x80)) break;
      }
      voxel += static_cast<std::int64_t>(v >> 2);
      const auto state = static_cast<VoxelState>(v & 3);
      if ((v >> 2) == 0 || voxel >= grid.size() || state > VoxelState::kOccupied) {
        throw RuntimeError(file.string() + ": a change outside the grid at byte " + std::to_string(at));
      }
      changes.push_back({frame, voxel, state});
    }
  }
  return changes;
}

}  // namespace mavex::sim
