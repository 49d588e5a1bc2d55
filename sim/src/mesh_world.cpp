#include "mavex/sim/mesh_world.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mavex/core/errors.h"
#include "mavex/core/params.h"

namespace mavex::sim {

struct MeshWorld::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

void ThrowOnError(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw RuntimeError(std::string("Embree: ") + what + " failed (error " + std::to_string(error) + ")");
}

struct PointQueryData {
  const TriangleMesh* mesh;
  Eigen::Vector3d p;
  double best;
};

bool ClosestTriangle(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const TriangleMesh& mesh = *data->mesh;
  const Eigen::Vector3d a = mesh.Vertex(args->primID, 0).cast<double>();
  const Eigen::Vector3d b = mesh.Vertex(args->primID, 1).cast<double>();
  const Eigen::Vector3d c = mesh.Vertex(args->primID, 2).cast<double>();
  const double d = (ClosestPointOnTriangle(data->p, a, b, c) - data->p).norm();
  if (d < data->best) {
    data->best = d;
    args->query->radius = static_cast<float>(d);
    return true;  // the radius shrank
  }
  return false;
}

}  // namespace

MeshWorld::MeshWorld(std::string name, const TriangleMesh& mesh, const Aabb& bounding_box_W)
    : name_(std::move(name)), mesh_(mesh), bounding_box_W_(bounding_box_W), embree_(std::make_unique<Embree>()) {
  embree_->device = rtcNewDevice(nullptr);
  if (!embree_->device) throw RuntimeError("Embree: cannot create a device");
  embree_->scene = rtcNewScene(embree_->device);
  rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(embree_->scene, RTC_SCENE_FLAG_ROBUST);  // no leaks through shared edges
  RTCGeometry geometry = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh_.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh_.triangles.size()));
  ThrowOnError(embree_->device, "allocating the geometry");
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh_.vertices[i][k];
  }
  for (std::size_t i = 0; i < mesh_.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh_.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(embree_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(embree_->scene);
  ThrowOnError(embree_->device, "building the scene");
}

MeshWorld::~MeshWorld() = default;

void MeshWorld::CastRays(const Eigen::Vector3f* origins_W, const Eigen::Vector3f* directions_W, std::size_t count,
                         float min_range_m, float max_range_m, float* range_m) const {
  constexpr int kPacket = 16;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // Embree reads the packet and its valid mask with aligned 64-byte loads.
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[kPacket];
  for (std::size_t begin = 0; begin < count; begin += kPacket) {
    const int n = static_cast<int>(std::min<std::size_t>(kPacket, count - begin));
    for (int i = 0; i < kPacket; ++i) {
      valid[i] = i < n ? -1 : 0;
      const std::size_t r = begin + std::min(i, n - 1);
      packet.ray.org_x[i] = origins_W[r].x();
      packet.ray.org_y[i] = origins_W[r].y();
      packet.ray.org_z[i] = origins_W[r].z();
      packet.ray.dir_x[i] = directions_W[r].x();
      packet.ray.dir_y[i] = directions_W[r].y();
      packet.ray.dir_z[i] = directions_W[r].z();
      packet.ray.tnear[i] = min_range_m;
      packet.ray.tfar[i] = max_range_m;
      packet.ray.time[i] = 0.0f;
      packet.ray.mask[i] = 0xffffffffu;
      packet.ray.id[i] = static_cast<unsigned>(i);
      packet.ray.flags[i] = 0;
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, embree_->scene, &context, &packet);
    for (int i = 0; i < n; ++i) {
      range_m[begin + i] =
          packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : packet.ray.tfar[i];
    }
  }
}

bool MeshWorld::IsInsideSolid(const Eigen::Vector3d& p_W) const {
  static const Eigen::Vector3f kDirections[6] = {
      Eigen::Vector3f(1.0f, 0.0123f, 0.0071f).normalized(),  Eigen::Vector3f(-1.0f, 0.0093f, -0.0131f).normalized(),
      Eigen::Vector3f(0.0113f, 1.0f, -0.0087f).normalized(), Eigen::Vector3f(-0.0071f, -1.0f, 0.0119f).normalized(),
      Eigen::Vector3f(0.0097f, -0.0117f, 1.0f).normalized(), Eigen::Vector3f(-0.0127f, 0.0079f, -1.0f).normalized()};
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  int back_faces = 0;
  for (const Eigen::Vector3f& d : kDirections) {
    RTCRayHit ray;
    ray.ray.org_x = static_cast<float>(p_W.x());
    ray.ray.org_y = static_cast<float>(p_W.y());
    ray.ray.org_z = static_cast<float>(p_W.z());
    ray.ray.dir_x = d.x();
    ray.ray.dir_y = d.y();
    ray.ray.dir_z = d.z();
    ray.ray.tnear = 0.0f;
    ray.ray.tfar = std::numeric_limits<float>::infinity();
    ray.ray.time = 0.0f;
    ray.ray.mask = 0xffffffffu;
    ray.ray.id = 0;
    ray.ray.flags = 0;
    ray.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    ray.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(embree_->scene, &context, &ray);
    if (ray.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
    const Eigen::Vector3f a = mesh_.Vertex(ray.hit.primID, 0), b = mesh_.Vertex(ray.hit.primID, 1),
                          c = mesh_.Vertex(ray.hit.primID, 2);
    back_faces += d.dot((b - a).cross(c - a)) > 0.0f;
  }
  return back_faces >= 4;
}

int MeshWorld::HorizontalHits(const Eigen::Vector3d& p_W) const {
  static_assert(kHorizontalRays == 16, "one packet of rtcOccluded16");
  // Evenly around, off the axes along which walls run; computed once (the enclosed flood fill
  // asks for every voxel it reaches).
  static const std::array<Eigen::Vector2f, 16> kDirections = [] {
    std::array<Eigen::Vector2f, 16> d;
    for (int i = 0; i < 16; ++i) {
      const double angle = 2.0 * M_PI * (i + 0.5) / 16 + 0.0123;
      d[i] = Eigen::Vector2f(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
    }
    return d;
  }();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) RTCRay16 packet;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    valid[i] = -1;
    packet.org_x[i] = static_cast<float>(p_W.x());
    packet.org_y[i] = static_cast<float>(p_W.y());
    packet.org_z[i] = static_cast<float>(p_W.z());
    packet.dir_x[i] = kDirections[i].x();
    packet.dir_y[i] = kDirections[i].y();
    packet.dir_z[i] = 0.0f;
    packet.tnear[i] = 0.0f;
    packet.tfar[i] = std::numeric_limits<float>::infinity();
    packet.time[i] = 0.0f;
    packet.mask[i] = 0xffffffffu;
    packet.id[i] = static_cast<unsigned>(i);
    packet.flags[i] = 0;
  }
  rtcOccluded16(valid, embree_->scene, &context, &packet);
  int hits = 0;
  for (int i = 0; i < 16; ++i) hits += packet.tfar[i] < 0.0f;  // Embree sets tfar to -inf on a hit
  return hits;
}

bool MeshWorld::RayEscapes(const Eigen::Vector3d& p_W, const Eigen::Vector3d& direction_W) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = static_cast<float>(p_W.x());
  ray.org_y = static_cast<float>(p_W.y());
  ray.org_z = static_cast<float>(p_W.z());
  ray.dir_x = static_cast<float>(direction_W.x());
  ray.dir_y = static_cast<float>(direction_W.y());
  ray.dir_z = static_cast<float>(direction_W.z());
  ray.tnear = 0.0f;
  ray.tfar = std::numeric_limits<float>::infinity();
  ray.time = 0.0f;
  ray.mask = 0xffffffffu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(embree_->scene, &context, &ray);
  return ray.tfar >= 0.0f;
}

namespace {

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
}

}  // namespace

std::string StartProblem(const MeshWorld& world, const Aabb& bounds_W, const Eigen::Vector3d& p_W,
                         double body_radius_m) {
  if (!p_W.allFinite()) return "the start " + Vec(p_W) + " is not finite";
  if (!bounds_W.Contains(p_W))
    return "the start " + Vec(p_W) + " is outside the exploration bounds " + Vec(bounds_W.min_W) + " - " +
           Vec(bounds_W.max_W);
  const double clearance = world.DistanceToSurface(p_W, 1e3);
  if (clearance < body_radius_m) {
    return "the start " + Vec(p_W) + " is " + FormatNumber(clearance) +
           " m from the world's surface, closer than vehicle.body_radius_m (" + FormatNumber(body_radius_m) + ")";
  }
  if (world.IsInsideSolid(p_W)) return "the start " + Vec(p_W) + " is inside a solid of the world";
  return {};
}

std::optional<Eigen::Vector3d> FindFreePoint(const MeshWorld& world, const Aabb& bounds_W, double clearance_m) {
  Eigen::Vector3d centre = 0.5 * (bounds_W.min_W + bounds_W.max_W);
  centre.z() = std::min(bounds_W.min_W.z() + 1.0, centre.z());
  const double step = 0.25;
  const int rings = static_cast<int>(std::ceil(0.5 * bounds_W.Size().head<2>().norm() / step));
  for (int ring = 0; ring <= rings; ++ring) {
    const int count = std::max(1, 8 * ring);
    for (int k = 0; k < count; ++k) {
      const double angle = 2.0 * M_PI * k / count;
      const Eigen::Vector3d p = centre + ring * step * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      if (!bounds_W.Contains(p)) continue;
      if (world.DistanceToSurface(p, clearance_m) > clearance_m && !world.IsInsideSolid(p)) return p;
    }
  }
  return std::nullopt;
}

double MeshWorld::DistanceToSurface(const Eigen::Vector3d& p_W, double max_distance_m) const {
  RTCPointQuery query;
  query.x = static_cast<float>(p_W.x());
  query.y = static_cast<float>(p_W.y());
  query.z = static_cast<float>(p_W.z());
  query.time = 0.0f;
  query.radius = static_cast<float>(max_distance_m);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  PointQueryData data{&mesh_, p_W, std::numeric_limits<double>::infinity()};
  rtcPointQuery(embree_->scene, &query, &context, ClosestTriangle, &data);
  return data.best <= max_distance_m ? data.best : std::numeric_limits<double>::infinity();
}

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denominator = va + vb + vc;
  if (denominator == 0.0) return a;  // degenerate triangle
  return a + ab * (vb / denominator) + ac * (vc / denominator);
}

}  // namespace mavex::sim
