#include "mavex/sim/ground_truth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "mavex/core/errors.h"

namespace mavex::sim {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string Text(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

const Eigen::Vector3i kFaceSteps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

bool TriangleBoxOverlap(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v[3] = {a - centre, b - centre, c - centre};
  // The box's face normals: the triangle's AABB against the box.
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({v[0][k], v[1][k], v[2][k]});
    const double hi = std::max({v[0][k], v[1][k], v[2][k]});
    if (lo > half[k] || hi < -half[k]) return false;
  }
  // The triangle's plane against the box.
  const Eigen::Vector3d e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  const Eigen::Vector3d normal = e[0].cross(e[1]);
  if (std::abs(normal.dot(v[0])) > half.dot(normal.cwiseAbs())) return false;
  // The nine cross products of the triangle's edges with the box's axes.
  for (const Eigen::Vector3d& edge : e) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = edge.cross(Eigen::Vector3d::Unit(k));
      const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
      const double radius = half.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius) return false;
    }
  }
  return true;
}

bool IsEnclosed(const MeshWorld& world, const Eigen::Vector3d& p_W) {
  static const Eigen::Vector3d kDown = Eigen::Vector3d(-0.0071, 0.0123, -1.0).normalized();  // off vertical wall edges
  return !world.RayEscapes(p_W, kDown) && world.HorizontalHits(p_W) >= kEnclosedHits;
}

void ThrowIfCancelled(const std::atomic<bool>* cancel, const char* phase) {
  if (cancel && cancel->load()) throw RuntimeError(std::string("interrupted by a signal while ") + phase);
}

double GroundTruthVoxels(const Aabb& bounds_W, double resolution_m) {
  return (bounds_W.Size() / resolution_m - Eigen::Vector3d::Constant(1e-9)).array().ceil().max(1.0).prod();
}

GroundTruth::GroundTruth(const MeshWorld& world, const GroundTruthOptions& options)
    : resolution_m_(options.resolution_m), origin_W_(options.bounds_W.min_W) {
  const TriangleMesh& mesh = world.mesh();
  const Aabb& bounds = options.bounds_W;
  if (!(resolution_m_ > 0.0) || !bounds.IsValid() || (bounds.Size().array() <= 0.0).any()) {
    throw ConfigError("ground truth: the exploration bounds " + Text(bounds.min_W) + " - " + Text(bounds.max_W) +
                      " are empty or the resolution " + std::to_string(resolution_m_) + " m is not > 0");
  }
  const Eigen::Vector3d cells =
      (bounds.Size() / resolution_m_ - Eigen::Vector3d::Constant(1e-9)).array().ceil().max(1.0);
  if (GroundTruthVoxels(bounds, resolution_m_) > kMaxGroundTruthVoxels) {
    throw ConfigError("ground truth: " + std::to_string(static_cast<long long>(cells.prod())) + " voxels at " +
                      std::to_string(resolution_m_) + " m is too many; use a coarser metrics.resolution_m");
  }
  dims_ = cells.cast<int>();
  labels_.assign(static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z(), kFree);

  // GT-occupied: every voxel whose closed cube meets a (non-degenerate) triangle.
  auto start_time = Clock::now();
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * resolution_m_);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (t % 256 == 0) ThrowIfCancelled(options.cancel, "building the ground truth");
    const Eigen::Vector3d a = mesh.Vertex(t, 0).cast<double>(), b = mesh.Vertex(t, 1).cast<double>(),
                          c = mesh.Vertex(t, 2).cast<double>();
    if ((b - a).cross(c - a).squaredNorm() <= 0.0) continue;
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    // Closed cubes: a triangle on the plane between two voxels meets both.
    const Eigen::Vector3i first = (((lo - origin_W_) / resolution_m_).array().ceil() - 1.0).cast<int>().max(0);
    const Eigen::Vector3i last = ((hi - origin_W_) / resolution_m_).array().floor().cast<int>().min(dims_.array() - 1);
    if ((first.array() > last.array()).any()) continue;
    for (int z = first.z(); z <= last.z(); ++z) {
      for (int y = first.y(); y <= last.y(); ++y) {
        for (int x = first.x(); x <= last.x(); ++x) {
          const Eigen::Vector3i index(x, y, z);
          std::uint8_t& label = labels_[Linear(index)];
          if (label == kOccupied) continue;
          if (TriangleBoxOverlap(Centre(index), half, a, b, c)) {
            label = kOccupied;
            ++occupied_;
          }
        }
      }
    }
  }
  timings_.occupied_ms = MsSince(start_time);

  // Explorable: free voxels 6-connected to the start (through enclosed ones with enclosed_only),
  // plus the occupied voxels next to them.
  start_time = Clock::now();
  if (!options.start_W.allFinite())
    throw ConfigError("ground truth: the start " + Text(options.start_W) + " is not finite");
  const Eigen::Vector3i start = IndexOf(options.start_W);
  if (!Inside(start)) {
    throw ConfigError("ground truth: the start " + Text(options.start_W) + " is outside the exploration bounds " +
                      Text(bounds.min_W) + " - " + Text(bounds.max_W));
  }
  if (labels_[Linear(start)] != kFree) {
    throw ConfigError("ground truth: the start " + Text(options.start_W) +
                      " is in a voxel that meets the world's "
                      "geometry; choose a start in free space (mission.start, or --start)");
  }
  if (world.IsInsideSolid(options.start_W)) {
    throw ConfigError("ground truth: the start " + Text(options.start_W) +
                      " is inside a solid (most rays from it meet the back of a face first), whose inside would be "
                      "the explorable set; choose a start in free space (mission.start, or --start)");
  }
  const auto enclosed = [&](const Eigen::Vector3i& voxel) {
    return !options.enclosed_only || IsEnclosed(world, Centre(voxel));
  };
  if (!enclosed(start)) {
    throw ConfigError("ground truth: the start " + Text(options.start_W) +
                      " is not enclosed by the world (no floor under it, "
                      "or fewer than " +
                      std::to_string(kEnclosedHits) + " of " + std::to_string(MeshWorld::kHorizontalRays) +
                      " horizontal rays from it meet a surface), which metrics.explorable: enclosed needs");
  }
  std::vector<Eigen::Vector3i> queue{start};
  labels_[Linear(start)] = kReached;
  std::int64_t reached_free = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (head % (1 << 16) == 0) ThrowIfCancelled(options.cancel, "building the ground truth");
    const Eigen::Vector3i voxel = queue[head];
    ++reached_free;
    for (const Eigen::Vector3i& step : kFaceSteps) {
      const Eigen::Vector3i next = voxel + step;
      if (!Inside(next)) continue;
      std::uint8_t& label = labels_[Linear(next)];
      if (label == kFree) {
        if (enclosed(next)) {
          label = kReached;
          queue.push_back(next);
        } else {
          label = kOpen;
          ++open_;
        }
      } else if (label == kOccupied) {
        label = kOccupied | kReached;
      }
    }
  }
  explorable_ = reached_free;
  for (const std::uint8_t label : labels_) explorable_ += label == (kOccupied | kReached);
  timings_.explorable_ms = MsSince(start_time);

  // Surface faces: between a reached free voxel and an occupied neighbour, facing the free one.
  start_time = Clock::now();
  for (const Eigen::Vector3i& voxel : queue) {
    for (int s = 0; s < 6; ++s) {
      const Eigen::Vector3i next = voxel + kFaceSteps[s];
      if (!Inside(next) || !(labels_[Linear(next)] & kOccupied)) continue;
      SurfaceFace face;
      face.axis = static_cast<std::int8_t>(s / 2);
      face.sign = static_cast<std::int8_t>(s % 2 == 0 ? -1 : 1);  // from the occupied voxel towards the free one
      face.centre_W = (Centre(voxel) + 0.5 * resolution_m_ * kFaceSteps[s].cast<double>()).cast<float>();
      faces_.push_back(face);
    }
  }
  timings_.faces_ms = MsSince(start_time);
}

double GroundTruth::explorable_volume_m3() const {
  return static_cast<double>(explorable_) * std::pow(resolution_m_, 3);
}

bool GroundTruth::IsOccupied(const Eigen::Vector3i& index) const {
  return Inside(index) && (labels_[Linear(index)] & kOccupied);
}

bool GroundTruth::IsExplorable(const Eigen::Vector3i& index) const {
  return Inside(index) && (labels_[Linear(index)] & kReached);
}

Eigen::Vector3i GroundTruth::IndexOf(const Eigen::Vector3d& p_W) const {
  return ((p_W - origin_W_) / resolution_m_).array().floor().cast<int>();
}

Eigen::Vector3d GroundTruth::Centre(const Eigen::Vector3i& index) const {
  return origin_W_ + (index.cast<double>().array() + 0.5).matrix() * resolution_m_;
}

template <class F>
void GroundTruth::VisitExplorable(const Map& map, const F& f) const {
  constexpr std::size_t kBatch = 4096;
  std::vector<Eigen::Vector3d> centres;
  std::vector<std::uint8_t> labels;
  std::vector<VoxelState> states(kBatch);
  centres.reserve(kBatch);
  auto flush = [&] {
    map.States(centres.data(), centres.size(), states.data());
    for (std::size_t i = 0; i < centres.size(); ++i) f(labels[i], states[i]);
    centres.clear();
    labels.clear();
  };
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x) {
        const std::uint8_t label = labels_[Linear({x, y, z})];
        if (!(label & kReached)) continue;
        centres.push_back(Centre({x, y, z}));
        labels.push_back(label);
        if (centres.size() == kBatch) flush();
      }
    }
  }
  flush();
}

std::int64_t GroundTruth::CountExplored(const Map& map) const {
  std::int64_t known = 0;
  VisitExplorable(map, [&](std::uint8_t, VoxelState state) { known += state != VoxelState::kUnknown; });
  return known;
}

GroundTruth::MapErrors GroundTruth::CountMapErrors(const Map& map) const {
  MapErrors errors;
  VisitExplorable(map, [&](std::uint8_t label, VoxelState state) {
    const bool solid = label & kOccupied;
    errors.false_free += solid && state == VoxelState::kFree;
    errors.false_occupied += !solid && state == VoxelState::kOccupied;
  });
  return errors;
}

bool ExplorableSpaceHolds(const GroundTruth& truth, const MeshWorld& world, double radius_m) {
  const Eigen::Vector3i& dims = truth.dims();
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int x = 0; x < dims.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        if (truth.IsExplorable(i) && !truth.IsOccupied(i) &&
            world.DistanceToSurface(truth.Centre(i), radius_m) >= radius_m)
          return true;
      }
    }
  }
  return false;
}

Openness MeasureOpenness(const GroundTruth& truth, const MeshWorld& world, std::int64_t max_samples) {
  Openness out;
  const Eigen::Vector3i& dims = truth.dims();
  const auto each_free = [&](const auto& visit) {  // explorable free voxels in grid order
    for (int z = 0; z < dims.z(); ++z) {
      for (int y = 0; y < dims.y(); ++y) {
        for (int x = 0; x < dims.x(); ++x) {
          const Eigen::Vector3i i(x, y, z);
          if (truth.IsExplorable(i)) visit(i, !truth.IsOccupied(i));
        }
      }
    }
  };
  std::int64_t free = 0;
  Eigen::Vector3i lo = dims, hi = Eigen::Vector3i::Constant(-1);
  each_free([&](const Eigen::Vector3i& i, bool is_free) {
    lo = lo.cwiseMin(i);
    hi = hi.cwiseMax(i);
    free += is_free;
  });
  if ((hi.array() >= 0).all()) {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(truth.resolution_m());
    out.explorable_box_W = Aabb{truth.Centre(lo) - 0.5 * r, truth.Centre(hi) + 0.5 * r};
  }
  const Eigen::Vector3d up = Eigen::Vector3d(0.0123, -0.0071, 1.0).normalized();  // off the vertical edges of walls
  const std::int64_t stride =
      std::max<std::int64_t>(1, (free + max_samples - 1) / std::max<std::int64_t>(1, max_samples));
  std::int64_t k = 0;
  each_free([&](const Eigen::Vector3i& i, bool is_free) {
    if (!is_free || k++ % stride != 0) return;
    const Eigen::Vector3d p = truth.Centre(i);
    ++out.sampled;
    out.not_enclosed += !IsEnclosed(world, p);
    out.open_above += world.RayEscapes(p, up);
  });
  const double face_m2 = truth.resolution_m() * truth.resolution_m();
  for (const SurfaceFace& f : truth.faces()) {
    if (f.axis != 2) continue;
    (f.sign > 0 ? out.floor_m2 : out.ceiling_m2) += face_m2;
  }
  return out;
}

// ---- FrustumCuller, ExploredCounter ---------------------------------------------------------

FrustumCuller::FrustumCuller(const Eigen::Isometry3d& X_WS, const CameraIntrinsics& k, double min_range_m,
                             double max_range_m) {
  const Eigen::Matrix3d R = X_WS.linear();
  const Eigen::Vector3d o = X_WS.translation();
  const double x0 = -k.cx_px / k.fx_px, x1 = (k.width_px - k.cx_px) / k.fx_px;
  const double y0 = -k.cy_px / k.fy_px, y1 = (k.height_px - k.cy_px) / k.fy_px;
  const Eigen::Vector3d sides_S[4] = {Eigen::Vector3d(1, 0, -x0).normalized(), Eigen::Vector3d(-1, 0, x1).normalized(),
                                      Eigen::Vector3d(0, 1, -y0).normalized(), Eigen::Vector3d(0, -1, y1).normalized()};
  for (int p = 0; p < 4; ++p) {
    normals_W_[p] = R * sides_S[p];
    offsets_[p] = normals_W_[p].dot(o);
  }
  const Eigen::Vector3d axis_W = R.col(2);
  normals_W_[4] = axis_W;
  offsets_[4] = axis_W.dot(o) + min_range_m;
  normals_W_[5] = -axis_W;
  offsets_[5] = -(axis_W.dot(o) + max_range_m);
}

bool FrustumCuller::Outside(const Aabb& box_W, double margin_m) const {
  const Eigen::Vector3d centre = 0.5 * (box_W.min_W + box_W.max_W);
  const Eigen::Vector3d half = 0.5 * box_W.Size();
  for (int p = 0; p < 6; ++p) {
    if (normals_W_[p].dot(centre) + half.dot(normals_W_[p].cwiseAbs()) < offsets_[p] - margin_m) return true;
  }
  return false;
}

ExploredCounter::ExploredCounter(const GroundTruth& truth, double margin_m) : truth_(truth), margin_m_(margin_m) {
  const Eigen::Vector3i& dims = truth.dims();
  const Eigen::Vector3i chunks = (dims.array() + 7) / 8;
  const double r = truth.resolution_m();
  for (int cz = 0; cz < chunks.z(); ++cz) {
    for (int cy = 0; cy < chunks.y(); ++cy) {
      for (int cx = 0; cx < chunks.x(); ++cx) {
        Chunk chunk;
        const Eigen::Vector3i lo(8 * cx, 8 * cy, 8 * cz);
        const Eigen::Vector3i hi = (lo.array() + 8).min(dims.array());
        chunk.box_W = Aabb{truth.origin_W() + lo.cast<double>() * r, truth.origin_W() + hi.cast<double>() * r};
        for (int z = lo.z(); z < hi.z(); ++z) {
          for (int y = lo.y(); y < hi.y(); ++y) {
            for (int x = lo.x(); x < hi.x(); ++x) {
              if (truth.IsExplorable({x, y, z})) chunk.unknown_W.push_back(truth.Centre({x, y, z}));
            }
          }
        }
        if (!chunk.unknown_W.empty()) chunks_.push_back(std::move(chunk));
      }
    }
  }
}

std::int64_t ExploredCounter::Update(const Map& map, const DepthFrame& frame) {
  const FrustumCuller frustum(frame.X_WS, frame.intrinsics, 0.0, frame.max_range_m);
  std::vector<VoxelState> states;
  for (Chunk& chunk : chunks_) {
    if (chunk.unknown_W.empty() || frustum.Outside(chunk.box_W, margin_m_)) continue;
    states.resize(chunk.unknown_W.size());
    map.States(chunk.unknown_W.data(), chunk.unknown_W.size(), states.data());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < chunk.unknown_W.size(); ++i) {
      if (states[i] == VoxelState::kUnknown) chunk.unknown_W[kept++] = chunk.unknown_W[i];
    }
    explored_ += static_cast<std::int64_t>(chunk.unknown_W.size() - kept);
    chunk.unknown_W.resize(kept);
  }
  return explored_;
}

// ---- FaceObserver ----------------------------------------------------------------------------

}  // namespace mavex::sim
