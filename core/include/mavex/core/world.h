#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

/// A world's triangles in the world frame W, metres, for sensors that rasterise instead of casting
/// rays: three vertex indices a triangle. The arrays belong to the world and live as long as it.
struct WorldTriangles {
  const Eigen::Vector3f* vertices_W = nullptr;
  const Eigen::Vector3i* triangles = nullptr;
  std::size_t triangle_count = 0;
};

/// The ground-truth world a simulated sensor renders and the judge measures against.
/// Only sensors and the metrics use it; planners see the world only through their Map.
/// All queries are const and thread-safe (sensors may split a frame across threads).
class MAVEX_API World {
 public:
  virtual ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Name of the world ("apartment"), for logs and run outputs.
  virtual const std::string& name() const = 0;
  /// AABB of the world's geometry, m.
  virtual Aabb bounding_box_W() const = 0;

  /// Casts `count` rays from origins_W[i] along unit directions_W[i] (world frame) and writes to
  /// range_m[i] the distance to the first surface in [min_range_m, max_range_m], or +infinity
  /// when nothing is hit. Arrays hold `count` elements each.
  virtual void CastRays(const Eigen::Vector3f* origins_W, const Eigen::Vector3f* directions_W, std::size_t count,
                        float min_range_m, float max_range_m, float* range_m) const = 0;

  /// Every surface CastRays can hit, as triangles; none (the default) for a world that is not a
  /// triangle mesh, which sensors must then ray cast.
  virtual WorldTriangles Triangles() const { return {}; }

 protected:
  World() = default;
};

}  // namespace mavex
