#pragma once
// The ground-truth World: one Embree scene over a world's triangles, built once.
#include <memory>
#include <optional>
#include <string>

#include "mavex/core/world.h"
#include "mavex/sim/world_file.h"

namespace mavex::sim {

class MeshWorld final : public World {
 public:
  /// Builds the Embree scene (BVH of every triangle, planes included). Throws RuntimeError if
  /// Embree fails.
  MeshWorld(std::string name, const TriangleMesh& mesh, const Aabb& bounding_box_W);
  ~MeshWorld() override;

  const std::string& name() const override { return name_; }
  Aabb bounding_box_W() const override { return bounding_box_W_; }
  /// Packets of 16 coherent rays (rtcIntersect16). Thread-safe.
  void CastRays(const Eigen::Vector3f* origins_W, const Eigen::Vector3f* directions_W, std::size_t count,
                float min_range_m, float max_range_m, float* range_m) const override;
  WorldTriangles Triangles() const override {
    return {mesh_.vertices.data(), mesh_.triangles.data(), mesh_.triangles.size()};
  }

  /// Distance from p to the nearest triangle, m, or +infinity when none is within max_distance_m
  /// (Embree point query, exact closest point on each candidate triangle). Thread-safe.
  double DistanceToSurface(const Eigen::Vector3d& p_W, double max_distance_m) const;

  /// True when p seems to lie inside a solid (a box's inside, say): most of six rays from p,
  /// slightly off the axes, first meet the back of a face (faces wind counter-clockwise seen from
  /// outside, as boxes do; meshes with mixed winding give mixed votes). A cave whose faces look
  /// into the tunnel is not a solid to this test.
  bool IsInsideSolid(const Eigen::Vector3d& p_W) const;

  /// Of kHorizontalRays horizontal rays from p, evenly around, how many meet a triangle at any
  /// distance: all of them inside a room of a walls-only or open-topped mesh and in a tunnel,
  /// few above the walls, outside an entrance or in the open. Thread-safe.
  static constexpr int kHorizontalRays = 16;
  int HorizontalHits(const Eigen::Vector3d& p_W) const;
  /// True when the ray from p along `direction_W` meets no triangle at any distance.
  bool RayEscapes(const Eigen::Vector3d& p_W, const Eigen::Vector3d& direction_W) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Embree;
  std::string name_;
  TriangleMesh mesh_;
  Aabb bounding_box_W_;
  std::unique_ptr<Embree> embree_;
};

/// Why a vehicle of radius `body_radius_m` cannot start at p (outside `bounds_W`, closer than its
/// body to a surface, inside a solid by MeshWorld::IsInsideSolid); empty when it can. The
/// mission refuses such a start, `mavex world` reports it.
std::string StartProblem(const MeshWorld& world, const Aabb& bounds_W, const Eigen::Vector3d& p_W,
                         double body_radius_m);

/// The first point of a spiral search from the bounds' centre, 1 m above their floor, that lies
/// in the bounds, `clearance_m` from any surface and not inside a solid; none if there is none.
std::optional<Eigen::Vector3d> FindFreePoint(const MeshWorld& world, const Aabb& bounds_W, double clearance_m);

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

}  // namespace mavex::sim
