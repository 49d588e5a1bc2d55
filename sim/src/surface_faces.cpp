// The judge's surface faces (DESIGN §6): which faces a view observes, and which some allowed
// pose could observe at all.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <tuple>

#include "mavex/core/errors.h"
#include "mavex/sim/ground_truth.h"

namespace mavex::sim {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

FaceObserver::FaceObserver(const GroundTruth& truth, const World& world, const CameraModel& camera,
                           const FaceObservationOptions& options)
    : truth_(truth),
      world_(world),
      camera_(camera),
      options_(options),
      cos_max_incidence_(std::cos(options.max_incidence_deg * M_PI / 180.0)),
      min_face_pixels_(options.min_face_pixels),
      observed_(truth.faces().size(), 0),
      pending_(truth.faces().size(), 0) {
  // Chunks of 8^3 voxels, so a frame tests only the faces near its frustum.
  const double chunk_m = 8.0 * truth.resolution_m();
  std::map<std::tuple<int, int, int>, std::size_t> index;
  const auto& faces = truth.faces();
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Eigen::Vector3d c = faces[f].centre_W.cast<double>();
    const Eigen::Vector3i key = ((c - truth.origin_W()) / chunk_m).array().floor().cast<int>();
    auto [it, inserted] = index.emplace(std::make_tuple(key.x(), key.y(), key.z()), chunks_.size());
    if (inserted) chunks_.push_back(Chunk{Aabb{c, c}, {}});
    Chunk& chunk = chunks_[it->second];
    chunk.box_W.min_W = chunk.box_W.min_W.cwiseMin(c);
    chunk.box_W.max_W = chunk.box_W.max_W.cwiseMax(c);
    chunk.faces.push_back(static_cast<std::uint32_t>(f));
    ++counts_[0].total;
    ++counts_[faces[f].axis == 2 ? 2 : 1].total;
  }
}

FaceObserver::Test FaceObserver::Check(const SurfaceFace& face, const Eigen::Isometry3d& X_WS) const {
  return Check(face, X_WS, X_WS.inverse());
}

FaceObserver::Test FaceObserver::Check(const SurfaceFace& face, const Eigen::Isometry3d& X_WS,
                                       const Eigen::Isometry3d& X_SW) const {
  const Eigen::Vector3d c_W = face.centre_W.cast<double>();
  const Eigen::Vector3d c_S = X_SW * c_W;
  if (c_S.z() <= 0.0) return Test::kBehind;
  if (c_S.z() < camera_.min_range_m || c_S.z() > camera_.max_range_m) return Test::kOutOfRange;
  const CameraIntrinsics& k = camera_.intrinsics;
  const double u = k.fx_px * c_S.x() / c_S.z() + k.cx_px, v = k.fy_px * c_S.y() / c_S.z() + k.cy_px;
  if (u < 0.0 || v < 0.0 || u > k.width_px || v > k.height_px) return Test::kOutOfImage;
  const Eigen::Vector3d view = (c_W - X_WS.translation()).normalized();
  if (-view.dot(face.Normal()) < cos_max_incidence_) return Test::kGrazing;
  // Projected area of the face's square, by the shoelace formula over its projected corners.
  const int a1 = (face.axis + 1) % 3, a2 = (face.axis + 2) % 3;
  const double h = 0.5 * truth_.resolution_m();
  double px[4], py[4];
  const double du[4] = {-h, h, h, -h}, dv[4] = {-h, -h, h, h};
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d corner = c_W;
    corner[a1] += du[i];
    corner[a2] += dv[i];
    const Eigen::Vector3d p = X_SW * corner;
    if (p.z() <= 0.0) return Test::kBehind;
    px[i] = k.fx_px * p.x() / p.z();
    py[i] = k.fy_px * p.y() / p.z();
  }
  double twice_area = 0.0;
  for (int i = 0; i < 4; ++i) twice_area += px[i] * py[(i + 1) % 4] - px[(i + 1) % 4] * py[i];
  if (0.5 * std::abs(twice_area) < min_face_pixels_) return Test::kTooSmall;
  return Test::kVisible;
}

std::int64_t FaceObserver::Observe(const Eigen::Isometry3d& X_WS) {
  return Observe(std::vector<Eigen::Isometry3d>{X_WS});
}

std::int64_t FaceObserver::Observe(const std::vector<Eigen::Isometry3d>& views_WS) {
  if (views_WS.empty()) return 0;
  const CameraIntrinsics& k = camera_.intrinsics;
  std::vector<FrustumCuller> frusta;
  std::vector<Eigen::Isometry3d> inverses;
  Aabb around{views_WS[0].translation(), views_WS[0].translation()};
  for (const Eigen::Isometry3d& X : views_WS) {
    frusta.emplace_back(X, k, camera_.min_range_m, camera_.max_range_m);
    inverses.push_back(X.inverse());
    around = Aabb{around.min_W.cwiseMin(X.translation()), around.max_W.cwiseMax(X.translation())};
  }
  // From the views' bounding sphere: reach (the image's far corners at max range) and the
  // incidence a face may show some view, less the angle a under which the sphere is seen:
  // skipped when cos(incidence) < cos(theta_max + a).
  const Eigen::Vector3d mid = 0.5 * (around.min_W + around.max_W);
  const double spread = 0.5 * around.Size().norm();
  const double tx = std::max(k.cx_px, k.width_px - k.cx_px) / k.fx_px,
               ty = std::max(k.cy_px, k.height_px - k.cy_px) / k.fy_px;
  const double reach = spread + camera_.max_range_m * std::sqrt(1.0 + tx * tx + ty * ty);
  const double cos_max = cos_max_incidence_, sin_max = std::sqrt(std::max(0.0, 1.0 - cos_max * cos_max));
  const auto& faces = truth_.faces();
  std::vector<std::uint32_t> candidates;
  std::vector<Eigen::Vector3d> from;  // the view each candidate is seen from
  std::vector<std::size_t> seen_by;
  for (const Chunk& chunk : chunks_) {
    const Eigen::Vector3d gap = (chunk.box_W.min_W - mid).cwiseMax(mid - chunk.box_W.max_W).cwiseMax(0.0);
    if (gap.squaredNorm() > reach * reach) continue;
    seen_by.clear();
    for (std::size_t v = 0; v < frusta.size(); ++v) {
      if (!frusta[v].Outside(chunk.box_W)) seen_by.push_back(v);
    }
    if (seen_by.empty()) continue;
    for (const std::uint32_t f : chunk.faces) {
      if (observed_[f] || pending_[f]) continue;
      const Eigen::Vector3d to_mid = mid - faces[f].centre_W.cast<double>();
      const double d = to_mid.norm();
      if (d > spread) {
        const double sin_a = spread / d, cos_a = std::sqrt(1.0 - sin_a * sin_a);
        const double cos_limit = cos_max * cos_a - sin_max * sin_a;            // cos(theta_max + a), theta_max + a < pi
        if (to_mid.dot(faces[f].Normal()) < (cos_limit - 1e-9) * d) continue;  // (looser than Check by rounding)
      }
      for (const std::size_t v : seen_by) {
        if (Check(faces[f], views_WS[v], inverses[v]) != Test::kVisible) continue;
        pending_[f] = 1;
        candidates.push_back(f);
        from.push_back(views_WS[v].translation());
        break;
      }
    }
  }
  for (const std::uint32_t f : candidates) pending_[f] = 0;
  if (candidates.empty()) return 0;
  // Occlusion: one ground-truth ray to each candidate's centre.
  std::vector<Eigen::Vector3f> origins(candidates.size()), directions(candidates.size());
  std::vector<float> distances(candidates.size()), hits(candidates.size());
  float longest = 0.0f;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    origins[i] = from[i].cast<float>();
    const Eigen::Vector3d d = faces[candidates[i]].centre_W.cast<double>() - from[i];
    distances[i] = static_cast<float>(d.norm());
    directions[i] = (d / d.norm()).cast<float>();
    longest = std::max(longest, distances[i]);
  }
  world_.CastRays(origins.data(), directions.data(), candidates.size(), 0.0f, longest * 1.001f, hits.data());
  const float tolerance = static_cast<float>(1e-3 * truth_.resolution_m());
  std::int64_t newly = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (hits[i] + tolerance < distances[i]) continue;  // something is in front of the face
    const std::uint32_t f = candidates[i];
    observed_[f] = 1;
    ++newly;
    const bool observable = !observable_.empty() && observable_[f];
    for (Counts* c : {&counts_[0], &counts_[faces[f].axis == 2 ? 2 : 1]}) {
      ++c->observed;
      c->observed_observable += observable;
    }
  }
  return newly;
}

void FaceObserver::SetObservable(const std::vector<std::uint8_t>& observable) {
  if (observable.size() != truth_.faces().size() || observed() > 0) {
    throw std::logic_error("FaceObserver::SetObservable: one flag per face, before any observation");
  }
  observable_ = observable;
  for (Counts& c : counts_) c.observable = 0;
  for (std::size_t f = 0; f < observable.size(); ++f) {
    if (!observable[f]) continue;
    ++counts_[0].observable;
    ++counts_[truth_.faces()[f].axis == 2 ? 2 : 1].observable;
  }
}

double FaceObserver::coverage_observable_fraction() const {
  return counts_[0].observable ? static_cast<double>(counts_[0].observed_observable) / counts_[0].observable : 0.0;
}

ObservableFaces FindObservableFaces(const GroundTruth& truth, const World& world, const CameraModel& camera,
                                    const FaceObservationOptions& options, const ObservableOptions& poses) {
  const Clock::time_point start = Clock::now();
  FaceObserver observer(truth, world, camera, options);
  const double r = truth.resolution_m();
  const Eigen::Vector3d lo = truth.origin_W(), hi = lo + r * truth.dims().cast<double>();
  const double height = std::max(0.0, poses.max_z_m - poses.min_z_m);
  const int levels = height > 0.0 ? static_cast<int>(std::ceil(height / poses.level_stride_m - 1e-9)) + 1 : 1;
  const int n = static_cast<int>(std::ceil(poses.planning_radius_m / r)) + 1;
  // An explorable GT-free voxel whose sphere covers no GT-occupied one.
  const auto allowed = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i c = truth.IndexOf(p);
    if (!truth.IsExplorable(c) || truth.IsOccupied(c)) return false;
    for (int z = -n; z <= n; ++z) {
      for (int y = -n; y <= n; ++y) {
        for (int x = -n; x <= n; ++x) {
          const Eigen::Vector3i v = c + Eigen::Vector3i(x, y, z);
          if (truth.IsOccupied(v) && SphereCoversVoxel(p, poses.planning_radius_m, truth.Centre(v), r)) return false;
        }
      }
    }
    return true;
  };
  ObservableFaces out;
  for (int k = 0; k < levels; ++k) {
    const double z = levels > 1 ? poses.min_z_m + height * k / (levels - 1) : poses.min_z_m;
    if (z < lo.z() || z > hi.z()) continue;
    for (double y = lo.y() + 0.5 * poses.stride_m; y < hi.y(); y += poses.stride_m) {
      for (double x = lo.x() + 0.5 * poses.stride_m; x < hi.x(); x += poses.stride_m) {
        const Eigen::Vector3d p(x, y, z);
        if (!allowed(p)) continue;
        ThrowIfCancelled(poses.cancel, "finding the observable faces");
        ++out.positions;
        std::vector<Eigen::Isometry3d> views;
        for (int i = 0; i < poses.yaws; ++i)
          views.push_back(Pose(p, 2.0 * M_PI * i / poses.yaws).ToIsometry() * poses.X_BS);
        observer.Observe(views);
      }
    }
  }
  out.observable.resize(truth.faces().size());
  for (std::size_t f = 0; f < out.observable.size(); ++f) out.observable[f] = observer.IsObserved(f);
  out.count = observer.observed();
  out.ms = MsSince(start);
  return out;
}

}  // namespace mavex::sim
