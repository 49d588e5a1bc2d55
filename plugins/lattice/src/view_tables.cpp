#include "view_tables.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_map>

#include "grid_search.h"
#include "mavex/core/errors.h"
#include "mavex/core/params.h"
#include "mavex/core/sensor.h"
#include "state_lattice.h"
#include "view_tables_detail.h"

namespace mavex::lattice {
using namespace view_tables_detail;
namespace {

// How far back along a voxel's ray its parent may be (the extra occluders between: at most this - 1).
constexpr std::size_t kParentReach = 4;

Camera MakeCamera(const ViewSetup& s, double yaw_rad) {
  Camera c;
  c.X_LS = Pose(s.sub_voxel * s.resolution_m, yaw_rad).ToIsometry() * s.X_BS;
  c.X_SL = c.X_LS.inverse();
  c.k = &s.intrinsics;
  c.near_m = std::max(s.min_range_m, 1e-6);
  c.far_m = s.max_range_m;
  return c;
}

ViewTable BuildTable(const ViewSetup& s, double yaw_rad) {
  const double r = s.resolution_m;
  const Camera cam = MakeCamera(s, yaw_rad);
  const Eigen::Vector3d c = cam.centre();
  const Eigen::Vector3i camera_voxel = (c / r).array().floor().cast<int>();
  Eigen::Vector3i lo, hi;
  cam.Box(r, &lo, &hi);

  // The ray tree: a node's parent is the voxel its ray crosses just before entering it (an
  // occluder outside the frustum joins as an uncounted node).
  struct Node {
    Eigen::Vector3i v;
    int parent = -1;
    bool counted = false;
    double distance = 0.0;
    std::vector<Eigen::Vector3i> extras;  // the ray's voxels between the parent and this one
  };
  std::vector<Node> nodes;
  std::unordered_map<LatticeKey, int> ids;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (v == camera_voxel || !cam.Contains(Centre(v, r))) continue;
        ids.emplace(PackKey(v), static_cast<int>(nodes.size()));
        nodes.push_back({v, -1, true, (Centre(v, r) - c).norm(), {}});
      }
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {  // grows with the occluders outside the frustum
    const Eigen::Vector3i w = nodes[i].v;
    std::vector<Eigen::Vector3i> ray;
    Traverse(c, w, r, [&](const Eigen::Vector3i& v) {
      ray.push_back(v);
      return true;
    });
    if (ray.empty()) continue;  // next to the camera's voxel: a root
    // The parent: of the ray's last kParentReach voxels, the one whose centre lies nearest to the
    // ray, so that the parent's own ray nearly is this one and the chain of ancestors stays on it;
    // the voxels between them are this node's extra occluders.
    const Eigen::Vector3d dir = (Centre(w, r) - c).normalized();
    std::size_t pick = ray.size() - 1;
    double best = 1e300;
    for (std::size_t k = ray.size() - std::min<std::size_t>(ray.size(), kParentReach); k < ray.size(); ++k) {
      const Eigen::Vector3d q = Centre(ray[k], r) - c;
      const double off = (q - q.dot(dir) * dir).squaredNorm();
      if (off < best - 1e-15) {
        best = off;
        pick = k;
      }
    }
    nodes[i].extras.assign(ray.begin() + static_cast<std::ptrdiff_t>(pick) + 1, ray.end());
    const auto [it, inserted] = ids.emplace(PackKey(ray[pick]), static_cast<int>(nodes.size()));
    if (inserted) nodes.push_back({ray[pick], -1, false, (Centre(ray[pick], r) - c).norm(), {}});
    nodes[i].parent = it->second;
  }
  // Children nearest first (ties: by offset), then depth-first.
  const auto nearer = [&](int a, int b) {
    if (nodes[a].distance != nodes[b].distance) return nodes[a].distance < nodes[b].distance;
    return std::lexicographical_compare(nodes[a].v.data(), nodes[a].v.data() + 3, nodes[b].v.data(),
                                        nodes[b].v.data() + 3);
  };
  std::vector<std::vector<int>> children(nodes.size());
  std::vector<int> roots;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    (nodes[i].parent < 0 ? roots : children[nodes[i].parent]).push_back(static_cast<int>(i));
  std::sort(roots.begin(), roots.end(), nearer);
  for (auto& ch : children) std::sort(ch.begin(), ch.end(), nearer);

  ViewTable t;
  std::vector<int> position(nodes.size(), -1);     // node -> DFS index
  std::vector<std::pair<int, std::size_t>> stack;  // (node, next child)
  const auto offset16 = [](const Eigen::Vector3i& v) {
    return std::array<std::int16_t, 3>{static_cast<std::int16_t>(v.x()), static_cast<std::int16_t>(v.y()),
                                       static_cast<std::int16_t>(v.z())};
  };
  const auto emit_extras = [&](int n) {
    t.extra_begin.push_back(static_cast<std::int32_t>(t.extras.size()));
    for (const Eigen::Vector3i& e : nodes[n].extras) t.extras.push_back(offset16(e));
  };
  for (int root : roots) {
    stack.emplace_back(root, 0);
    position[root] = static_cast<int>(t.offset.size());
    t.offset.push_back({static_cast<std::int16_t>(nodes[root].v.x()), static_cast<std::int16_t>(nodes[root].v.y()),
                        static_cast<std::int16_t>(nodes[root].v.z())});
    t.counted.push_back(nodes[root].counted);
    t.end.push_back(0);
    emit_extras(root);
    while (!stack.empty()) {
      auto& [n, next] = stack.back();
      if (next < children[n].size()) {
        const int ch = children[n][next++];
        position[ch] = static_cast<int>(t.offset.size());
        t.offset.push_back({static_cast<std::int16_t>(nodes[ch].v.x()), static_cast<std::int16_t>(nodes[ch].v.y()),
                            static_cast<std::int16_t>(nodes[ch].v.z())});
        t.counted.push_back(nodes[ch].counted);
        t.end.push_back(0);
        emit_extras(ch);
        stack.emplace_back(ch, 0);
      } else {
        t.end[position[n]] = static_cast<std::int32_t>(t.offset.size());
        stack.pop_back();
      }
    }
  }
  t.extra_begin.push_back(static_cast<std::int32_t>(t.extras.size()));
  t.lo = Eigen::Vector3i::Constant(1 << 30);
  t.hi = -t.lo;
  for (const Node& n : nodes) {  // extras lie on rays between nodes: inside the nodes' box
    t.lo = t.lo.cwiseMin(n.v);
    t.hi = t.hi.cwiseMax(n.v);
  }
  std::vector<int> counted_nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].counted) counted_nodes.push_back(static_cast<int>(i));
  }
  std::sort(counted_nodes.begin(), counted_nodes.end(), nearer);
  t.frustum_voxels = static_cast<std::int32_t>(counted_nodes.size());

  // Faces observed from the camera under the judge's rules (DESIGN §6).
  const double cos_max = std::cos(s.max_incidence_rad);
  for (int n : counted_nodes) {
    t.by_distance.push_back(position[n]);
    const Eigen::Vector3i& v = nodes[n].v;
    for (int f = 0; f < 6; ++f) {
      const int axis = f / 2;
      const double sign = (f % 2) ? 1.0 : -1.0;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = sign;
      const Eigen::Vector3d face_centre = Centre(v, r) + 0.5 * r * normal;
      const Eigen::Vector3d ray = face_centre - c;
      if (ray.dot(normal) >= 0.0) continue;  // seen from behind
      if (-ray.normalized().dot(normal) < cos_max - 1e-12 || !cam.Contains(face_centre)) continue;
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const double corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      FaceProjection face;
      face.node = position[n];
      face.face = static_cast<std::uint8_t>(f);
      Eigen::Vector2d uv[4];
      bool ok = true;
      for (int k = 0; k < 4 && ok; ++k) {
        Eigen::Vector3d q = v.cast<double>() * r;
        q[axis] += (f % 2) ? r : 0.0;
        q[a] += corners[k][0] * r;
        q[b] += corners[k][1] * r;
        ok = cam.Project(q, &uv[k]) && (uv[k].array().abs() < 4000.0).all();
      }
      if (!ok) continue;
      double area = 0.0;
      for (int k = 0; k < 4; ++k) area += uv[k].x() * uv[(k + 1) % 4].y() - uv[(k + 1) % 4].x() * uv[k].y();
      if (0.5 * std::abs(area) < s.min_face_pixels) continue;
      for (int k = 0; k < 4; ++k) {
        face.uv[2 * k] = static_cast<std::int16_t>(std::lround(uv[k].x() * 8.0));
        face.uv[2 * k + 1] = static_cast<std::int16_t>(std::lround(uv[k].y() * 8.0));
      }
      t.faces.push_back(face);
    }
  }
  return t;
}

}  // namespace

ViewSetup MakeViewSetup(const ViewConfig& config, const Context& context) {
  const SensorSpecs& sensor = context.sensor().specs();
  ViewSetup s;
  s.resolution_m = context.map().specs().resolution_m;
  const Aabb& bounds = context.exploration_bounds_W;
  if (!bounds.IsValid())
    throw UsageError(context.block +
                     ": the view tables count voxels inside the exploration bounds, which the host did not give");
  const double z = config.fixed_height_m.value_or(std::max(context.sampling_min_z_m, bounds.min_W.z()));
  if (config.fixed_height_m && !(z >= bounds.min_W.z() && z <= bounds.max_W.z())) {
    throw ConfigError(context.block + ".fixed_height_m: " + FormatNumber(z) +
                      " m is outside the exploration bounds (z from " + FormatNumber(bounds.min_W.z()) + " to " +
                      FormatNumber(bounds.max_W.z()) + " m)");
  }
  const double zr = z / s.resolution_m;
  s.sub_voxel = Eigen::Vector3d(0.5, 0.5, zr - std::floor(zr + 1e-9));  // as StateLattice places its points
  s.sub_voxel.z() = std::max(0.0, s.sub_voxel.z());
  s.intrinsics = sensor.intrinsics;
  s.X_BS = sensor.X_BS;
  s.min_range_m = sensor.min_range_m;
  s.max_range_m = sensor.max_range_m;
  s.max_incidence_rad = config.max_incidence_deg * M_PI / 180.0;
  s.min_face_pixels = config.min_face_pixels;
  return s;
}

std::filesystem::path CacheDir(const std::optional<std::string>& configured) {
  if (configured) return *configured;
  if (const char* d = std::getenv("MAVEX_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::filesystem::path(d) / "mavex";
  if (const char* d = std::getenv("HOME"); d && *d) return std::filesystem::path(d) / ".cache" / "mavex";
  return {};
}

std::string ViewSetup::Key() const {
  std::ostringstream k;
  k << "view_tables format " << kFormat << "; resolution_m " << FormatNumber(resolution_m) << "; sub_voxel";
  for (int i = 0; i < 3; ++i) k << ' ' << FormatNumber(sub_voxel[i]);
  k << "; camera " << intrinsics.width_px << 'x' << intrinsics.height_px << ' ' << FormatNumber(intrinsics.fx_px) << ' '
    << FormatNumber(intrinsics.fy_px) << ' ' << FormatNumber(intrinsics.cx_px) << ' ' << FormatNumber(intrinsics.cy_px)
    << "; X_BS";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) k << ' ' << FormatNumber(X_BS.matrix()(i, j));
  }
  k << "; range_m " << FormatNumber(min_range_m) << ' ' << FormatNumber(max_range_m) << "; max_incidence_rad "
    << FormatNumber(max_incidence_rad) << "; min_face_pixels " << FormatNumber(min_face_pixels)
    << "; headings 16; parent_reach " << kParentReach;
  return k.str();
}

ViewTables ViewTables::Build(const ViewSetup& setup) {
  const auto start = std::chrono::steady_clock::now();
  ViewTables out;
  out.setup_ = setup;
  for (int h = 0; h < 16; ++h) out.tables_[h] = BuildTable(setup, Headings()[h].yaw_rad);
  out.Derive();
  out.build_ms = MsSince(start);
  return out;
}

void ViewTables::Derive() {
  for (ViewTable& t : tables_) {
    const Eigen::Vector3i size = t.hi - t.lo + Eigen::Vector3i::Ones();
    const auto linear = [&](const std::array<std::int16_t, 3>& o) {
      return ((o[2] - t.lo.z()) * size.y() + (o[1] - t.lo.y())) * size.x() + (o[0] - t.lo.x());
    };
    t.walk.resize(t.offset.size() + 1);
    for (std::size_t i = 0; i < t.offset.size(); ++i) {
      t.walk[i].linear = linear(t.offset[i]);
      t.walk[i].end_counted = t.end[i] << 1 | (t.counted[i] ? 1 : 0);
      t.walk[i].extra_begin = t.extra_begin[i];
    }
    t.walk.back() = {0, 0, t.extra_begin.back()};  // the sentinel's extra_begin ends the last node's extras
    t.extra_linear.resize(t.extras.size());
    for (std::size_t e = 0; e < t.extras.size(); ++e) t.extra_linear[e] = linear(t.extras[e]);
  }
}

std::int32_t ViewTables::max_frustum_voxels() const {
  std::int32_t m = 0;
  for (const ViewTable& t : tables_) m = std::max(m, t.frustum_voxels);
  return m;
}

std::size_t ViewTables::Bytes() const {
  std::size_t n = 0;
  for (const ViewTable& t : tables_) {
    n += t.offset.size() * (sizeof(t.offset[0]) + sizeof(t.end[0]) + sizeof(t.counted[0]) + sizeof(t.walk[0]) +
                            sizeof(std::int32_t)) +
         t.extras.size() * (sizeof(t.extras[0]) + sizeof(std::int32_t)) + t.by_distance.size() * sizeof(std::int32_t) +
         t.faces.size() * sizeof(FaceProjection);
  }
  return n;
}

}  // namespace mavex::lattice
