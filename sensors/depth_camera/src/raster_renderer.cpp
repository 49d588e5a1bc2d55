#include "raster_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mavex/core/parallel.h"

namespace mavex::depth_camera {
namespace {

// Triangles are clipped at this depth, m: nearer surfaces (a ray caster's first hit within it
// would give NaN all the same) are left out.
constexpr double kNearM = 1e-4;

// A convex polygon of a clipped triangle: at most 4 vertices.
struct Polygon {
  std::array<Eigen::Vector3d, 4> v_S;
  int size = 0;
};

bool Before(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// The point at depth kNearM on the segment, computed from its endpoints in one canonical order,
// so the two triangles sharing an edge clip it at the same point.
Eigen::Vector3d NearCrossing(Eigen::Vector3d a, Eigen::Vector3d b) {
  if (Before(b, a)) std::swap(a, b);
  const double t = (kNearM - a.z()) / (b.z() - a.z());
  Eigen::Vector3d p = a + t * (b - a);
  p.z() = kNearM;
  return p;
}

// Sutherland-Hodgman against z >= kNearM.
Polygon ClipNear(const std::array<Eigen::Vector3d, 3>& t) {
  Polygon out;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = t[i];
    const Eigen::Vector3d& b = t[(i + 1) % 3];
    const bool a_in = a.z() >= kNearM, b_in = b.z() >= kNearM;
    if (a_in) out.v_S[out.size++] = a;
    if (a_in != b_in) out.v_S[out.size++] = NearCrossing(a, b);
  }
  return out;
}

// One edge of a projected polygon, its endpoints in canonical order (lower y first, then lower
// x): the two polygons sharing an edge compute the same crossing of every row, so a pixel centre
// on the edge belongs to both and none falls between them.
struct Edge {
  Eigen::Vector2d a, b;
  double dx_dy = 0.0;  // 0 for a horizontal edge
};

}  // namespace

RasterRenderer::RasterRenderer(const CameraIntrinsics& intrinsics, double min_range_m, double max_range_m,
                               const WorldTriangles& triangles)
    : intrinsics_(intrinsics),
      min_range_m_(static_cast<float>(min_range_m)),
      max_range_m_(static_cast<float>(max_range_m)),
      triangles_(triangles) {
  // The corner ray is the longest within range: depth / z of its unit direction.
  const double x = std::max(intrinsics.cx_px, intrinsics.width_px - intrinsics.cx_px) / intrinsics.fx_px;
  const double y = std::max(intrinsics.cy_px, intrinsics.height_px - intrinsics.cy_px) / intrinsics.fy_px;
  max_ray_length_m_ = static_cast<float>(max_range_m * std::sqrt(1.0 + x * x + y * y) * 1.0001);
  spheres_W_.reserve(triangles.triangle_count);
  for (std::size_t t = 0; t < triangles.triangle_count; ++t) {
    const Eigen::Vector3i& i = triangles.triangles[t];
    const Eigen::Vector3f& a = triangles.vertices_W[i[0]];
    const Eigen::Vector3f& b = triangles.vertices_W[i[1]];
    const Eigen::Vector3f& c = triangles.vertices_W[i[2]];
    const Eigen::Vector3f centre = (a + b + c) / 3.0f;
    const float radius =
        std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()})) *
        1.0001f;
    spheres_W_.emplace_back(centre.x(), centre.y(), centre.z(), radius);
  }
}

void RasterRenderer::RenderRows(const Eigen::Isometry3d& X_SW, const Eigen::Vector3f& camera_W, int row_begin,
                                int row_end, float* depth_m) const {
  const int w = intrinsics_.width_px;
  const double fx = intrinsics_.fx_px, fy = intrinsics_.fy_px, cx = intrinsics_.cx_px, cy = intrinsics_.cy_px;
  const double far = max_range_m_;
  // The z-buffer holds inverse depth (0: nothing): it is affine over the image, so the inner loop
  // has no division.
  float* band = depth_m + static_cast<std::size_t>(row_begin) * w;
  std::fill(band, band + static_cast<std::size_t>(row_end - row_begin) * w, 0.0f);
  const float reach_sq = max_ray_length_m_ * max_ray_length_m_;
  for (std::size_t t = 0; t < triangles_.triangle_count; ++t) {
    const Eigen::Vector4f& sphere = spheres_W_[t];
    const float distance = (sphere.head<3>() - camera_W).norm() - sphere.w();
    if (distance > 0.0f && distance * distance > reach_sq) continue;
    const Eigen::Vector3i& index = triangles_.triangles[t];
    std::array<Eigen::Vector3d, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = X_SW * triangles_.vertices_W[index[k]].cast<double>();
    // Outside one plane of the view volume with all three vertices: not seen.
    const auto all = [&](auto outside) { return outside(v[0]) && outside(v[1]) && outside(v[2]); };
    if (all([&](const Eigen::Vector3d& p) { return p.z() < kNearM; }) ||
        all([&](const Eigen::Vector3d& p) { return p.z() > far; }) ||
        all([&](const Eigen::Vector3d& p) { return fx * p.x() + cx * p.z() < 0.0; }) ||
        all([&](const Eigen::Vector3d& p) { return fx * p.x() + (cx - w) * p.z() > 0.0; }) ||
        all([&](const Eigen::Vector3d& p) { return fy * p.y() + cy * p.z() < row_begin * p.z(); }) ||
        all([&](const Eigen::Vector3d& p) { return fy * p.y() + cy * p.z() > row_end * p.z(); }))
      continue;
    // The plane through the triangle, as inverse depth over the pixel coordinates:
    // 1 / depth = n . ((px - cx) / fx, (py - cy) / fy, 1) / (n . v0).
    const Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
    const double d0 = n.dot(v[0]);
    if (!(std::abs(d0) > 1e-12 * n.norm())) continue;  // seen edge-on (or degenerate)
    const double a = n.x() / (fx * d0), b = n.y() / (fy * d0);
    const double c = (n.z() - n.x() * cx / fx - n.y() * cy / fy) / d0;

    const Polygon polygon = ClipNear(v);
    std::array<Eigen::Vector2d, 4> p;
    double y_min = std::numeric_limits<double>::infinity(), y_max = -y_min;
    for (int k = 0; k < polygon.size; ++k) {
      const Eigen::Vector3d& q = polygon.v_S[k];
      p[k] = Eigen::Vector2d(fx * q.x() / q.z() + cx, fy * q.y() / q.z() + cy);
      y_min = std::min(y_min, p[k].y());
      y_max = std::max(y_max, p[k].y());
    }
    std::array<Edge, 4> edges;
    for (int k = 0; k < polygon.size; ++k) {
      Edge& e = edges[k];
      e.a = p[k];
      e.b = p[(k + 1) % polygon.size];
      if (e.b.y() < e.a.y() || (e.b.y() == e.a.y() && e.b.x() < e.a.x())) std::swap(e.a, e.b);
      if (e.b.y() > e.a.y()) e.dx_dy = (e.b.x() - e.a.x()) / (e.b.y() - e.a.y());
    }
    // Pixel rows whose centre v + 0.5 lies within [y_min, y_max].
    // (Clamped as doubles first: near the camera plane the coordinates exceed the int range.)
    const int v_first = std::max(row_begin, static_cast<int>(std::ceil(std::clamp(y_min - 0.5, -1.0, 1e9))));
    const int v_last = std::min(row_end - 1, static_cast<int>(std::floor(std::clamp(y_max - 0.5, -1.0, 1e9))));
    for (int row = v_first; row <= v_last; ++row) {
      const double py = row + 0.5;
      double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
      for (int k = 0; k < polygon.size; ++k) {
        const Edge& e = edges[k];
        if (py < e.a.y() || py > e.b.y()) continue;
        // A horizontal edge on the row spans its endpoints (a's x is the lower: canonical order).
        const bool slanted = e.b.y() > e.a.y();
        const double x = slanted ? e.a.x() + (py - e.a.y()) * e.dx_dy : e.a.x();
        x_lo = std::min(x_lo, x);
        x_hi = std::max(x_hi, slanted ? x : e.b.x());
      }
      if (!(x_lo <= x_hi)) continue;
      const int u_first = static_cast<int>(std::ceil(std::clamp(x_lo - 0.5, -1.0, 1e9)));
      const int u_last = std::min(w - 1, static_cast<int>(std::floor(std::clamp(x_hi - 0.5, -1.0, 1e9))));
      float* out = depth_m + static_cast<std::size_t>(row) * w;
      const double row_term = b * py + c;
      for (int u = std::max(0, u_first); u <= u_last; ++u) {
        const float inverse = static_cast<float>(a * (u + 0.5) + row_term);
        out[u] = std::max(out[u], inverse);
      }
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float* d = band; d != band + static_cast<std::size_t>(row_end - row_begin) * w; ++d) {
    const float depth = 1.0f / *d;
    *d = depth >= min_range_m_ && depth <= max_range_m_ ? depth : nan;
  }
}

void RasterRenderer::Render(const Eigen::Isometry3d& X_WS, int threads, float* depth_m) const {
  const int h = intrinsics_.height_px;
  const Eigen::Isometry3d X_SW = X_WS.inverse();
  const Eigen::Vector3f camera_W = X_WS.translation().cast<float>();
  ForBands(h, threads, [&](int begin, int end) { RenderRows(X_SW, camera_W, begin, end, depth_m); });
}

}  // namespace mavex::depth_camera
