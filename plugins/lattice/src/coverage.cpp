#include "coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_search.h"

namespace mavex::lattice {
namespace {

// Pixels whose centres lie inside the convex quad (x, y of 4 corners in 1/8 pixel, either
// orientation; on an edge counts), inside the image: f(pixel index) for each.
template <class F>
void ForEachPixel(const std::array<std::int64_t, 8>& q, int w, int h, F&& f) {
  std::int64_t x_lo = q[0], x_hi = q[0], y_lo = q[1], y_hi = q[1];
  for (int k = 1; k < 4; ++k) {
    x_lo = std::min(x_lo, q[2 * k]), x_hi = std::max(x_hi, q[2 * k]);
    y_lo = std::min(y_lo, q[2 * k + 1]), y_hi = std::max(y_hi, q[2 * k + 1]);
  }
  // Pixel x has its centre at 8 x + 4.
  const auto first = [](std::int64_t lo) { return lo <= 4 ? 0 : (lo - 4 + 7) / 8; };
  const int px0 = static_cast<int>(std::max<std::int64_t>(0, first(x_lo))),
            px1 = static_cast<int>(std::min<std::int64_t>(w - 1, (x_hi - 4) >> 3));
  const int py0 = static_cast<int>(std::max<std::int64_t>(0, first(y_lo))),
            py1 = static_cast<int>(std::min<std::int64_t>(h - 1, (y_hi - 4) >> 3));
  if (px0 > px1 || py0 > py1) return;
  std::int64_t twice_area = 0;
  for (int k = 0; k < 4; ++k) twice_area += q[2 * k] * q[2 * ((k + 1) % 4) + 1] - q[2 * ((k + 1) % 4)] * q[2 * k + 1];
  const std::int64_t orientation = twice_area >= 0 ? 1 : -1;
  std::int64_t ex[4], ey[4], e0[4];  // edge k: E = ex * px + ey * py + e0, >= 0 inside
  for (int k = 0; k < 4; ++k) {
    const std::int64_t x0 = q[2 * k], y0 = q[2 * k + 1], x1 = q[2 * ((k + 1) % 4)], y1 = q[2 * ((k + 1) % 4) + 1];
    ex[k] = -(y1 - y0) * orientation;
    ey[k] = (x1 - x0) * orientation;
    e0[k] = -(ex[k] * x0 + ey[k] * y0);
  }
  for (int py = py0; py <= py1; ++py) {
    const std::int64_t cy = 8 * static_cast<std::int64_t>(py) + 4;
    std::int64_t e[4];
    for (int k = 0; k < 4; ++k) e[k] = ex[k] * (8 * static_cast<std::int64_t>(px0) + 4) + ey[k] * cy + e0[k];
    for (int px = px0; px <= px1; ++px) {
      if ((e[0] | e[1] | e[2] | e[3]) >= 0) f(static_cast<std::size_t>(py) * w + px);
      for (int k = 0; k < 4; ++k) e[k] += 8 * ex[k];
    }
  }
}

constexpr int kAxisOfFace[6] = {0, 0, 1, 1, 2, 2};
constexpr int kSignOfFace[6] = {-1, 1, -1, 1, -1, 1};

}  // namespace

std::uint64_t FaceSet::Key(const VoxelFace& f) { return PackKey(f.voxel, f.face); }

int Coverage(const ViewTable& t, const Map& map, const Eigen::Vector3i& voxel, int width_px, int height_px,
             const FaceSet* claimed, CoverageScratch& scratch, std::vector<VoxelFace>* counted) {
  const Eigen::Vector3i size = t.hi - t.lo + Eigen::Vector3i::Ones();
  const std::size_t cells = static_cast<std::size_t>(size.prod());
  scratch.states.resize(cells);
  scratch.masks.resize(cells);
  const Eigen::Vector3i first = voxel + t.lo;
  map.StatesInBox(first, size, scratch.states.data());
  map.ObservedFacesInBox(first, size, scratch.masks.data());
  const std::size_t pixels = static_cast<std::size_t>(width_px) * height_px;
  if (scratch.written.size() != pixels) scratch.written.assign(pixels, 0);
  scratch.visible.resize(t.offset.size(), 0);
  if (++scratch.generation == 0) {  // wrapped: no stale stamp may equal a new generation
    std::fill(scratch.written.begin(), scratch.written.end(), 0);
    std::fill(scratch.visible.begin(), scratch.visible.end(), 0);
    scratch.generation = 1;
  }
  const std::uint32_t g = scratch.generation;

  // The occupied voxels nothing occupied hides, by Alg. 1's walk, except that occupied voxels
  // next to one (26-neighbours: its children and near extra occluders) are not hidden by it: at
  // oblique views the ray to a surface voxel's centre crosses its neighbour in the surface, whose
  // face does not cover this one's.
  const ViewTable::Walk* walk = t.walk.data();
  const std::int32_t* extra = t.extra_linear.data();
  const VoxelState* s = scratch.states.data();
  const std::int32_t n = static_cast<std::int32_t>(t.offset.size());
  const auto occupied = [&](std::int32_t node) { return s[walk[node].linear] == VoxelState::kOccupied; };
  const auto end = [&](std::int32_t node) { return walk[node].end_counted >> 1; };
  // Whether an occupied extra occluder blocks the node's ray (any), and whether one that is no
  // neighbour of the node does (far).
  const auto extras_of = [&](std::int32_t node, bool* any, bool* far) {
    *any = *far = false;
    for (std::int32_t e = walk[node].extra_begin; e < walk[node + 1].extra_begin; ++e) {
      if (s[extra[e]] != VoxelState::kOccupied) continue;
      *any = true;
      for (int a = 0; a < 3; ++a) *far |= std::abs(t.extras[e][a] - t.offset[node][a]) > 1;
    }
  };
  for (std::int32_t i = 0; i < n;) {
    bool any = false, far = false;
    extras_of(i, &any, &far);
    const bool occ = occupied(i);
    if (!occ && !any) {
      ++i;
      continue;
    }
    if (occ && !far) {
      scratch.visible[i] = g;
      for (std::int32_t c = i + 1; c < end(i); c = end(c)) {
        bool child_any = false, child_far = false;
        extras_of(c, &child_any, &child_far);
        if (occupied(c) && !child_far) scratch.visible[c] = g;
      }
    }
    i = end(i);
  }

  // The z-buffer: faces in order of their voxels' distance; the first to write a pixel owns it.
  int coverage = 0;
  std::array<std::int64_t, 8> quad;
  for (const FaceProjection& face : t.faces) {
    if (scratch.visible[face.node] != g) continue;
    const auto& o = t.offset[face.node];
    Eigen::Vector3i across(o[0], o[1], o[2]);
    across[kAxisOfFace[face.face]] += kSignOfFace[face.face];
    if ((across.array() >= t.lo.array()).all() && (across.array() <= t.hi.array()).all()) {
      const Eigen::Vector3i a = across - t.lo;
      if (s[(static_cast<std::size_t>(a.z()) * size.y() + a.y()) * size.x() + a.x()] == VoxelState::kOccupied)
        continue;  // inside a surface
    }
    for (int k = 0; k < 8; ++k) quad[k] = face.uv[k];
    bool wrote = false;
    ForEachPixel(quad, width_px, height_px, [&](std::size_t p) {
      if (scratch.written[p] == g) return;
      scratch.written[p] = g;
      wrote = true;
    });
    if (!wrote || (scratch.masks[walk[face.node].linear] >> face.face) & 1) continue;
    const VoxelFace vf{voxel + Eigen::Vector3i(o[0], o[1], o[2]), face.face};
    if (claimed != nullptr && claimed->Contains(vf)) continue;
    ++coverage;
    if (counted != nullptr) counted->push_back(vf);
  }
  return coverage;
}

int BruteForceCoverage(const Map& map, const Eigen::Isometry3d& X_WS, const CameraIntrinsics& k, double min_range_m,
                       double max_range_m, double max_incidence_rad, double min_face_pixels, const FaceSet* claimed,
                       std::vector<VoxelFace>* counted) {
  const double r = map.specs().resolution_m;
  const Eigen::Isometry3d X_SW = X_WS.inverse();
  const Eigen::Vector3d o = X_WS.translation();
  const int w = k.width_px, h = k.height_px;
  // The view box, one voxel wider for the neighbours across faces.
  Eigen::Vector3d mn = o, mx = o;
  const double z = max_range_m;
  for (double u : {0.0, static_cast<double>(w)}) {
    for (double v : {0.0, static_cast<double>(h)}) {
      const Eigen::Vector3d q = X_WS * Eigen::Vector3d((u - k.cx_px) / k.fx_px * z, (v - k.cy_px) / k.fy_px * z, z);
      mn = mn.cwiseMin(q), mx = mx.cwiseMax(q);
    }
  }
  const Eigen::Vector3i lo = (mn / r).array().floor().cast<int>().matrix() - Eigen::Vector3i::Ones();
  const Eigen::Vector3i hi = (mx / r).array().floor().cast<int>().matrix() + Eigen::Vector3i::Ones();
  const Eigen::Vector3i size = hi - lo + Eigen::Vector3i::Ones();
  std::vector<VoxelState> states(static_cast<std::size_t>(size.prod()));
  std::vector<std::uint8_t> masks(states.size());
  map.StatesInBox(lo, size, states.data());
  map.ObservedFacesInBox(lo, size, masks.data());
  const auto at = [&](const Eigen::Vector3i& v) {
    return (static_cast<std::size_t>(v.z() - lo.z()) * size.y() + (v.y() - lo.y())) * size.x() + (v.x() - lo.x());
  };
  const auto inside = [&](const Eigen::Vector3i& v) {
    return (v.array() >= lo.array()).all() && (v.array() <= hi.array()).all();
  };

  struct Face {
    VoxelFace id;
    bool counts;
  };
  std::vector<Face> faces;
  std::vector<double> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> owner(depth.size(), -1);
  const double cos_max = std::cos(max_incidence_rad);
  for (int z = lo.z() + 1; z < hi.z(); ++z) {
    for (int y = lo.y() + 1; y < hi.y(); ++y) {
      for (int x = lo.x() + 1; x < hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (states[at(v)] != VoxelState::kOccupied) continue;
        // V_psi: voxels whose centres lie in the frustum and the range (seed 000 §II-A.2).
        const Eigen::Vector3d v_S = X_SW * ((v.cast<double>().array() + 0.5).matrix() * r);
        if (v_S.z() < min_range_m || v_S.z() > max_range_m) continue;
        const double vu = k.fx_px * v_S.x() / v_S.z() + k.cx_px, vv = k.fy_px * v_S.y() / v_S.z() + k.cy_px;
        if (vu < -1e-6 || vu > w + 1e-6 || vv < -1e-6 || vv > h + 1e-6) continue;  // (as the tables, to rounding)
        for (int f = 0; f < 6; ++f) {
          const int axis = kAxisOfFace[f], sign = kSignOfFace[f];
          Eigen::Vector3i across = v;
          across[axis] += sign;
          if (inside(across) && states[at(across)] == VoxelState::kOccupied) continue;
          const double plane = (v[axis] + (sign > 0 ? 1.0 : 0.0)) * r;
          if ((plane - o[axis]) * sign >= 0.0) continue;  // seen from behind
          Eigen::Vector3d centre = (v.cast<double>().array() + 0.5).matrix() * r;
          centre[axis] = plane;
          // Projected corners; a face reaching behind the camera is left out.
          const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
          const double du[4] = {-0.5, 0.5, 0.5, -0.5}, dv[4] = {-0.5, -0.5, 0.5, 0.5};
          std::array<double, 8> uv;
          bool front = true;
          for (int c = 0; c < 4; ++c) {
            Eigen::Vector3d corner = centre;
            corner[a1] += du[c] * r;
            corner[a2] += dv[c] * r;
            const Eigen::Vector3d p = X_SW * corner;
            front = front && p.z() > 1e-9;
            uv[2 * c] = k.fx_px * p.x() / p.z() + k.cx_px;
            uv[2 * c + 1] = k.fy_px * p.y() / p.z() + k.cy_px;
          }
          if (!front) continue;
          double twice_area = 0.0;
          for (int c = 0; c < 4; ++c)
            twice_area += uv[2 * c] * uv[2 * ((c + 1) % 4) + 1] - uv[2 * ((c + 1) % 4)] * uv[2 * c + 1];
          const Eigen::Vector3d c_S = X_SW * centre;
          const double cu = k.fx_px * c_S.x() / c_S.z() + k.cx_px, cv = k.fy_px * c_S.y() / c_S.z() + k.cy_px;
          const Eigen::Vector3d ray = (centre - o).normalized();
          const VoxelFace id{v, f};
          const bool counts = cu >= -1e-6 && cu <= w + 1e-6 && cv >= -1e-6 && cv <= h + 1e-6 &&
                              -ray[axis] * sign >= cos_max - 1e-12 && 0.5 * std::abs(twice_area) >= min_face_pixels &&
                              !((masks[at(v)] >> f) & 1) && !(claimed != nullptr && claimed->Contains(id));
          const auto index = static_cast<std::int32_t>(faces.size());
          faces.push_back({id, counts});
          // Rasterise with each pixel's depth on the face's plane (in 1/8 pixel, as the tables).
          std::array<std::int64_t, 8> quad;
          for (int c = 0; c < 8; ++c) quad[c] = std::llround(uv[c] * 8.0);
          ForEachPixel(quad, w, h, [&](std::size_t p) {
            const double u = static_cast<double>(p % w) + 0.5, vv = static_cast<double>(p / w) + 0.5;
            const Eigen::Vector3d d =
                X_WS.linear() * Eigen::Vector3d((u - k.cx_px) / k.fx_px, (vv - k.cy_px) / k.fy_px, 1.0);
            if (std::abs(d[axis]) < 1e-12) return;
            const double t = (plane - o[axis]) / d[axis];
            if (t > 0.0 && t < depth[p]) depth[p] = t, owner[p] = index;
          });
        }
      }
    }
  }
  std::vector<std::uint8_t> owns(faces.size(), 0);
  for (const std::int32_t f : owner) {
    if (f >= 0) owns[f] = 1;
  }
  int coverage = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!owns[f] || !faces[f].counts) continue;
    ++coverage;
    if (counted != nullptr) counted->push_back(faces[f].id);
  }
  return coverage;
}

}  // namespace mavex::lattice
