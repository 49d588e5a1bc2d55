#include "view_tables.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "grid_search.h"
#include "mavex/core/errors.h"
#include "mavex/core/params.h"
#include "mavex/core/sensor.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

constexpr char kMagic[8] = {'M', 'A', 'V', 'E', 'X', 'V', 'T', '1'};
constexpr std::uint32_t kFormat = 3;
// How far back along a voxel's ray its parent may be (the extra occluders between: at most this - 1).
constexpr std::size_t kParentReach = 4;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// FNV-1a over 8-byte words (then the tail bytes): a checksum of the cache files and the hash of
// their keys, fast enough to check 100 MB in a fraction of the 1 s load budget.
std::uint64_t Fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ULL) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = (h ^ w) * 1099511628211ULL;
  }
  for (; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ULL;
  return h;
}

// The camera of a heading in the frame of the lattice point's voxel (voxel 0 = [0, r)^3).
struct Camera {
  Eigen::Isometry3d X_LS, X_SL;
  const CameraIntrinsics* k;
  double near_m, far_m;
  Eigen::Vector3d centre() const { return X_LS.translation(); }
  bool Contains(const Eigen::Vector3d& q) const {
    const Eigen::Vector3d p = X_SL * q;
    if (!(p.z() >= near_m && p.z() <= far_m)) return false;
    const double u = k->fx_px * p.x() / p.z() + k->cx_px, v = k->fy_px * p.y() / p.z() + k->cy_px;
    return u >= 0.0 && u <= k->width_px && v >= 0.0 && v <= k->height_px;
  }
  // Image coordinates, false behind the camera.
  bool Project(const Eigen::Vector3d& q, Eigen::Vector2d* uv) const {
    const Eigen::Vector3d p = X_SL * q;
    if (p.z() <= 1e-9) return false;
    *uv = Eigen::Vector2d(k->fx_px * p.x() / p.z() + k->cx_px, k->fy_px * p.y() / p.z() + k->cy_px);
    return true;
  }
  // Voxel box holding the frustum.
  void Box(double r, Eigen::Vector3i* lo, Eigen::Vector3i* hi) const {
    Eigen::Vector3d mn = Eigen::Vector3d::Constant(1e300), mx = -mn;
    for (double z : {near_m, far_m}) {
      for (double u : {0.0, static_cast<double>(k->width_px)}) {
        for (double v : {0.0, static_cast<double>(k->height_px)}) {
          const Eigen::Vector3d q = X_LS * Eigen::Vector3d((u - k->cx_px) / k->fx_px * z, (v - k->cy_px) / k->fy_px * z, z);
          mn = mn.cwiseMin(q);
          mx = mx.cwiseMax(q);
        }
      }
    }
    *lo = (mn / r).array().floor().cast<int>();
    *hi = (mx / r).array().floor().cast<int>();
  }
};

Camera MakeCamera(const ViewSetup& s, double yaw_rad) {
  Camera c;
  c.X_LS = Pose(s.sub_voxel * s.resolution_m, yaw_rad).ToIsometry() * s.X_BS;
  c.X_SL = c.X_LS.inverse();
  c.k = &s.intrinsics;
  c.near_m = std::max(s.min_range_m, 1e-6);
  c.far_m = s.max_range_m;
  return c;
}

Eigen::Vector3d Centre(const Eigen::Vector3i& v, double r) { return (v.cast<double>().array() + 0.5).matrix() * r; }

// The voxels the ray from c to the centre of w crosses (Amanatides-Woo), in order, after c's own
// voxel and before w: `visit(voxel)` returns false to stop. The one traversal of the tables and
// of the brute-force reference.
template <class Visit>
void Traverse(const Eigen::Vector3d& c, const Eigen::Vector3i& w, double r, Visit&& visit) {
  const Eigen::Vector3d d = Centre(w, r) - c;
  Eigen::Vector3i v = (c / r).array().floor().cast<int>(), step;
  Eigen::Vector3d t_max, t_delta;
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
    t_max[i] = step[i] ? ((v[i] + (step[i] > 0 ? 1 : 0)) * r - c[i]) / d[i] : 1e300;
    t_delta[i] = step[i] ? r / std::abs(d[i]) : 1e300;
  }
  while (v != w) {
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (t_max[axis] >= 1.0) return;  // the centre comes first (only by rounding)
    v[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (v == w || !visit(v)) return;
  }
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
    return std::lexicographical_compare(nodes[a].v.data(), nodes[a].v.data() + 3, nodes[b].v.data(), nodes[b].v.data() + 3);
  };
  std::vector<std::vector<int>> children(nodes.size());
  std::vector<int> roots;
  for (std::size_t i = 0; i < nodes.size(); ++i) (nodes[i].parent < 0 ? roots : children[nodes[i].parent]).push_back(static_cast<int>(i));
  std::sort(roots.begin(), roots.end(), nearer);
  for (auto& ch : children) std::sort(ch.begin(), ch.end(), nearer);

  ViewTable t;
  std::vector<int> position(nodes.size(), -1);  // node -> DFS index
  std::vector<std::pair<int, std::size_t>> stack;  // (node, next child)
  const auto offset16 = [](const Eigen::Vector3i& v) {
    return std::array<std::int16_t, 3>{static_cast<std::int16_t>(v.x()), static_cast<std::int16_t>(v.y()), static_cast<std::int16_t>(v.z())};
  };
  const auto emit_extras = [&](int n) {
    t.extra_begin.push_back(static_cast<std::int32_t>(t.extras.size()));
    for (const Eigen::Vector3i& e : nodes[n].extras) t.extras.push_back(offset16(e));
  };
  for (int root : roots) {
    stack.emplace_back(root, 0);
    position[root] = static_cast<int>(t.offset.size());
    t.offset.push_back({static_cast<std::int16_t>(nodes[root].v.x()), static_cast<std::int16_t>(nodes[root].v.y()), static_cast<std::int16_t>(nodes[root].v.z())});
    t.counted.push_back(nodes[root].counted);
    t.end.push_back(0);
    emit_extras(root);
    while (!stack.empty()) {
      auto& [n, next] = stack.back();
      if (next < children[n].size()) {
        const int ch = children[n][next++];
        position[ch] = static_cast<int>(t.offset.size());
        t.offset.push_back({static_cast<std::int16_t>(nodes[ch].v.x()), static_cast<std::int16_t>(nodes[ch].v.y()), static_cast<std::int16_t>(nodes[ch].v.z())});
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

// Appends raw bytes; reads them back with bounds checks.
struct Writer {
  std::string bytes;
  template <class T>
  void Put(const T& v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    Put<std::uint64_t>(v.size());
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};
// A file mapped read-only: its pages are the page cache's, so loading touches no fresh memory
// for the file itself (fresh pages are what a load's time goes into on a new VM: ~3 ms per MB).
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        data_ = static_cast<const char*>(p);
        size_ = static_cast<std::size_t>(st.st_size);
      }
    } else if (st.st_size == 0) {
      opened_empty_ = true;
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  bool readable() const { return data_ != nullptr || opened_empty_; }
  std::string_view bytes() const { return data_ == nullptr ? std::string_view() : std::string_view(data_, size_); }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool opened_empty_ = false;
};

struct Reader {
  std::string_view bytes;
  std::size_t at = 0;
  bool ok = true;
  template <class T>
  T Get() {
    T v{};
    if (at + sizeof(T) > bytes.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T>
  void GetVector(std::vector<T>& v, std::uint64_t max_count) {
    const auto n = Get<std::uint64_t>();
    if (!ok || n > max_count || at + n * sizeof(T) > bytes.size()) {
      ok = false;
      return;
    }
    v.resize(n);
    std::memcpy(v.data(), bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

}  // namespace

ViewSetup MakeViewSetup(const ViewConfig& config, const Context& context) {
  const SensorSpecs& sensor = context.sensor().specs();
  ViewSetup s;
  s.resolution_m = context.map().specs().resolution_m;
  const Aabb& bounds = context.exploration_bounds_W;
  if (!bounds.IsValid()) throw UsageError(context.block + ": the view tables count voxels inside the exploration bounds, which the host did not give");
  const double z = config.fixed_height_m.value_or(std::max(context.sampling_min_z_m, bounds.min_W.z()));
  if (config.fixed_height_m && !(z >= bounds.min_W.z() && z <= bounds.max_W.z())) {
    throw ConfigError(context.block + ".fixed_height_m: " + FormatNumber(z) + " m is outside the exploration bounds (z from " +
                      FormatNumber(bounds.min_W.z()) + " to " + FormatNumber(bounds.max_W.z()) + " m)");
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
    << FormatNumber(intrinsics.fy_px) << ' ' << FormatNumber(intrinsics.cx_px) << ' ' << FormatNumber(intrinsics.cy_px) << "; X_BS";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) k << ' ' << FormatNumber(X_BS.matrix()(i, j));
  }
  k << "; range_m " << FormatNumber(min_range_m) << ' ' << FormatNumber(max_range_m) << "; max_incidence_rad "
    << FormatNumber(max_incidence_rad) << "; min_face_pixels " << FormatNumber(min_face_pixels) << "; headings 16; parent_reach " << kParentReach;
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
    n += t.offset.size() * (sizeof(t.offset[0]) + sizeof(t.end[0]) + sizeof(t.counted[0]) + sizeof(t.walk[0]) + sizeof(std::int32_t)) +
         t.extras.size() * (sizeof(t.extras[0]) + sizeof(std::int32_t)) +
         t.by_distance.size() * sizeof(std::int32_t) + t.faces.size() * sizeof(FaceProjection);
  }
  return n;
}

std::filesystem::path ViewTables::CacheFile(const ViewSetup& setup, const std::filesystem::path& dir) {
  const std::string key = setup.Key();
  char name[64];
  std::snprintf(name, sizeof(name), "view_tables-%016llx.bin", static_cast<unsigned long long>(Fnv1a(key.data(), key.size())));
  return dir / name;
}

void ViewTables::Save(const std::filesystem::path& file) const {
  Writer w;
  w.bytes.append(kMagic, sizeof(kMagic));
  w.Put(kFormat);
  const std::string key = setup_.Key();
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(key.size()));
  w.bytes += key;
  for (const ViewTable& t : tables_) {
    for (int i = 0; i < 3; ++i) w.Put<std::int32_t>(t.lo[i]);
    for (int i = 0; i < 3; ++i) w.Put<std::int32_t>(t.hi[i]);
    w.Put(t.frustum_voxels);
    w.PutVector(t.offset);
    w.PutVector(t.end);
    w.PutVector(t.counted);
    w.PutVector(t.extra_begin);
    w.PutVector(t.extras);
    w.PutVector(t.by_distance);
    w.PutVector(t.faces);
  }
  w.Put(Fnv1a(w.bytes.data(), w.bytes.size()));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(w.bytes.data(), static_cast<std::streamsize>(w.bytes.size()));
  out.close();
  if (!out) throw RuntimeError("cannot write the lattice view tables to " + file.string());
}

std::optional<ViewTables> ViewTables::Load(const std::filesystem::path& file, const ViewSetup& setup, std::string* why) {
  const auto start = std::chrono::steady_clock::now();
  const MappedFile mapped(file);
  if (!mapped.readable()) {
    *why = "cannot be read";
    return std::nullopt;
  }
  const std::string_view bytes = mapped.bytes();
  if (bytes.size() < sizeof(kMagic) + 16 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    *why = "is not a mavex view-table file";
    return std::nullopt;
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
  if (Fnv1a(bytes.data(), bytes.size() - sizeof(stored)) != stored) {
    *why = "is truncated or corrupt (checksum mismatch)";
    return std::nullopt;
  }
  Reader r{bytes, sizeof(kMagic)};
  if (r.Get<std::uint32_t>() != kFormat) {
    *why = "has another format version";
    return std::nullopt;
  }
  const auto key_size = r.Get<std::uint32_t>();
  if (!r.ok || r.at + key_size > bytes.size() || bytes.compare(r.at, key_size, setup.Key()) != 0) {
    *why = "was built from other parameters";
    return std::nullopt;
  }
  r.at += key_size;
  ViewTables out;
  out.setup_ = setup;
  const std::uint64_t max_count = bytes.size();
  for (ViewTable& t : out.tables_) {
    for (int i = 0; i < 3; ++i) t.lo[i] = r.Get<std::int32_t>();
    for (int i = 0; i < 3; ++i) t.hi[i] = r.Get<std::int32_t>();
    t.frustum_voxels = r.Get<std::int32_t>();
    r.GetVector(t.offset, max_count);
    r.GetVector(t.end, max_count);
    r.GetVector(t.counted, max_count);
    r.GetVector(t.extra_begin, max_count);
    r.GetVector(t.extras, max_count);
    r.GetVector(t.by_distance, max_count);
    r.GetVector(t.faces, max_count);
    const std::size_t n = t.offset.size();
    bool valid = r.ok && t.end.size() == n && t.counted.size() == n && t.extra_begin.size() == n + 1 && (t.lo.array() <= t.hi.array()).all() &&
                 t.extra_begin.front() == 0 && t.extra_begin.back() == static_cast<std::int32_t>(t.extras.size());
    for (std::size_t i = 0; valid && i < n; ++i) valid = t.extra_begin[i] <= t.extra_begin[i + 1];
    for (std::size_t i = 0; valid && i < t.extras.size(); ++i) {
      for (int a = 0; a < 3 && valid; ++a) valid = t.extras[i][a] >= t.lo[a] && t.extras[i][a] <= t.hi[a];
    }
    for (std::size_t i = 0; valid && i < n; ++i) {
      valid = t.end[i] > static_cast<std::int32_t>(i) && t.end[i] <= static_cast<std::int32_t>(n);
      for (int a = 0; a < 3 && valid; ++a) valid = t.offset[i][a] >= t.lo[a] && t.offset[i][a] <= t.hi[a];
    }
    for (std::size_t i = 0; valid && i < t.by_distance.size(); ++i) valid = t.by_distance[i] >= 0 && t.by_distance[i] < static_cast<std::int32_t>(n);
    for (std::size_t i = 0; valid && i < t.faces.size(); ++i) valid = t.faces[i].node >= 0 && t.faces[i].node < static_cast<std::int32_t>(n) && t.faces[i].face < 6;
    if (!valid) {
      *why = "holds inconsistent tables";
      return std::nullopt;
    }
  }
  if (r.at + sizeof(stored) != bytes.size()) {
    *why = "has trailing bytes";
    return std::nullopt;
  }
  out.Derive();
  out.load_ms = MsSince(start);
  return out;
}

ViewTables ViewTables::LoadOrBuild(const ViewSetup& setup, const std::filesystem::path& dir,
                                   const std::function<void(LogLevel, const std::string&)>& log) {
  if (dir.empty()) return Build(setup);
  const std::filesystem::path file = CacheFile(setup, dir);
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) {
    std::string why;
    if (std::optional<ViewTables> loaded = Load(file, setup, &why)) {
      log(LogLevel::kInfo, "lattice view tables: loaded " + file.string() + " in " + FormatNumber(std::round(loaded->load_ms) / 1000.0) + " s");
      return std::move(*loaded);
    }
    log(LogLevel::kWarning, "lattice view tables: " + file.string() + " " + why + "; rebuilding them");
  }
  ViewTables built = Build(setup);
  const std::string how = "lattice view tables: built in " + FormatNumber(std::round(built.build_ms) / 1000.0) + " s (" +
                          std::to_string(built.Bytes() >> 20) + " MiB)";
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  try {
    built.Save(tmp);
    std::filesystem::rename(tmp, file);
    log(LogLevel::kInfo, how + ", cached in " + file.string());
  } catch (const std::exception& e) {
    std::filesystem::remove(tmp, ec);
    log(LogLevel::kWarning, how + "; not cached (" + e.what() + ")");
  }
  return built;
}

namespace {

// The block of a voxel (8^3, as the maps' blocks; packed by PackKey) and the voxel's bit in it.
int BitInBlock(const Eigen::Vector3i& voxel) { return (voxel.z() & 7) << 6 | (voxel.y() & 7) << 3 | (voxel.x() & 7); }
Eigen::Vector3i BlockOf(const Eigen::Vector3i& voxel) { return Eigen::Vector3i(voxel.x() >> 3, voxel.y() >> 3, voxel.z() >> 3); }

}  // namespace

void VoxelSet::Insert(const Eigen::Vector3i& voxel) {
  std::array<std::uint64_t, 8>& bits = blocks_.try_emplace(PackKey(BlockOf(voxel))).first->second;
  const int b = BitInBlock(voxel);
  const std::uint64_t mask = std::uint64_t{1} << (b & 63);
  if ((bits[b >> 6] & mask) == 0) ++size_;
  bits[b >> 6] |= mask;
}

bool VoxelSet::Contains(const Eigen::Vector3i& voxel) const {
  const auto it = blocks_.find(PackKey(BlockOf(voxel)));
  const int b = BitInBlock(voxel);
  return it != blocks_.end() && (it->second[b >> 6] >> (b & 63) & 1) != 0;
}

void VoxelSet::ClearIn(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const {
  if (blocks_.empty()) return;
  const Eigen::Vector3i last = first + size - Eigen::Vector3i::Ones();
  const Eigen::Vector3i b0 = BlockOf(first), b1 = BlockOf(last);
  for (int bz = b0.z(); bz <= b1.z(); ++bz) {
    for (int by = b0.y(); by <= b1.y(); ++by) {
      for (int bx = b0.x(); bx <= b1.x(); ++bx) {
        const auto it = blocks_.find(PackKey(Eigen::Vector3i(bx, by, bz)));
        if (it == blocks_.end()) continue;
        const Eigen::Vector3i lo = first.cwiseMax(Eigen::Vector3i(bx, by, bz) * 8), hi = last.cwiseMin(Eigen::Vector3i(bx, by, bz) * 8 + Eigen::Vector3i::Constant(7));
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            for (int x = lo.x(); x <= hi.x(); ++x) {
              const int b = BitInBlock(Eigen::Vector3i(x, y, z));
              if ((it->second[b >> 6] >> (b & 63) & 1) == 0) continue;
              VoxelState& v = states[(static_cast<std::size_t>(z - first.z()) * size.y() + (y - first.y())) * size.x() + (x - first.x())];
              if (v == VoxelState::kUnknown) v = VoxelState::kFree;
            }
          }
        }
      }
    }
  }
}

Eigen::Vector3i ViewVoxel(const ViewSetup& setup, const Eigen::Vector3d& p_W) {
  return (p_W / setup.resolution_m - setup.sub_voxel).array().round().cast<int>();
}

int UnobservedVoxels::Learn(const ViewTables& tables, const Map& map, const Pose& view_W, const Eigen::Vector3i& count_lo,
                            const Eigen::Vector3i& count_hi, std::vector<VoxelState>& scratch) {
  const ViewSetup& s = tables.setup();
  const Eigen::Vector3i voxel = ViewVoxel(s, view_W.position_W);
  const int h = NearestHeading(view_W.yaw_rad);
  if (((voxel.cast<double>() + s.sub_voxel) * s.resolution_m - view_W.position_W).norm() > 1e-3 ||
      YawDistance(view_W.yaw_rad, Headings()[h].yaw_rad) > 1e-3) {
    return -1;
  }
  counted_.clear();
  InformationGain(tables.table(h), map, voxel, count_lo, count_hi, scratch, &by_heading_[h], &counted_);
  for (const Eigen::Vector3i& v : counted_) by_heading_[h].Insert(v);
  return static_cast<int>(counted_.size());
}

int InformationGain(const ViewTable& t, const Map& map, const Eigen::Vector3i& voxel, const Eigen::Vector3i& count_lo,
                    const Eigen::Vector3i& count_hi, std::vector<VoxelState>& states, const VoxelSet* ignored,
                    std::vector<Eigen::Vector3i>* counted) {
  const Eigen::Vector3i size = t.hi - t.lo + Eigen::Vector3i::Ones();
  states.resize(static_cast<std::size_t>(size.prod()));
  const Eigen::Vector3i first = voxel + t.lo;
  map.StatesInBox(first, size, states.data());
  if (ignored != nullptr) ignored->ClearIn(first, size, states.data());
  // Unknown voxels outside the bounds count for nothing and occlude nothing: as free ones.
  const Eigen::Vector3i lo = (count_lo - first).cwiseMax(0).cwiseMin(size), hi = (count_hi - first + Eigen::Vector3i::Ones()).cwiseMax(0).cwiseMin(size);
  const auto clear = [](VoxelState* a, VoxelState* b) {
    for (; a < b; ++a) *a = *a == VoxelState::kUnknown ? VoxelState::kFree : *a;
  };
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      VoxelState* row = &states[(static_cast<std::size_t>(z) * size.y() + y) * size.x()];
      if (z < lo.z() || z >= hi.z() || y < lo.y() || y >= hi.y()) {
        clear(row, row + size.x());
      } else {
        clear(row, row + lo.x());
        clear(row + hi.x(), row + size.x());
      }
    }
  }
  // One pass in depth-first order; an occupied voxel's subtree is occluded and skipped.
  const ViewTable::Walk* walk = t.walk.data();
  const std::int32_t* extra = t.extra_linear.data();
  const VoxelState* s = states.data();
  const std::int32_t n = static_cast<std::int32_t>(t.offset.size());
  int gain = 0;
  for (std::int32_t i = 0; i < n;) {
    const VoxelState v = s[walk[i].linear];
    bool occluded = v == VoxelState::kOccupied;
    for (std::int32_t e = walk[i].extra_begin; e < walk[i + 1].extra_begin; ++e) occluded |= s[extra[e]] == VoxelState::kOccupied;
    if (occluded) {
      i = walk[i].end_counted >> 1;
      continue;
    }
    const bool count = (v == VoxelState::kUnknown) & (walk[i].end_counted & 1);
    gain += count;
    if (counted != nullptr && count) counted->push_back(voxel + Eigen::Vector3i(t.offset[i][0], t.offset[i][1], t.offset[i][2]));
    ++i;
  }
  return gain;
}

int BruteForceInformationGain(const Map& map, const Eigen::Isometry3d& X_WS, const CameraIntrinsics& k, double min_range_m,
                              double max_range_m, const Eigen::Vector3i& count_lo, const Eigen::Vector3i& count_hi) {
  const double r = map.specs().resolution_m;
  Camera cam;
  cam.X_LS = X_WS;
  cam.X_SL = X_WS.inverse();
  cam.k = &k;
  cam.near_m = std::max(min_range_m, 1e-6);
  cam.far_m = max_range_m;
  const Eigen::Vector3d c = X_WS.translation();
  const Eigen::Vector3i camera_voxel = (c / r).array().floor().cast<int>();
  Eigen::Vector3i lo, hi;
  cam.Box(r, &lo, &hi);
  lo = lo.cwiseMax(count_lo);
  hi = hi.cwiseMin(count_hi);
  int gain = 0;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i w(x, y, z);
        const Eigen::Vector3d t = Centre(w, r);
        if (w == camera_voxel || !cam.Contains(t) || map.State(t) != VoxelState::kUnknown) continue;
        bool occluded = false;
        Traverse(c, w, r, [&](const Eigen::Vector3i& v) { return !(occluded = map.State(Centre(v, r)) == VoxelState::kOccupied); });
        gain += !occluded;
      }
    }
  }
  return gain;
}

}  // namespace mavex::lattice
