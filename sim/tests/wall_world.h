#pragma once
// The sim tests' smallest world: one wall.
#include "mavex/sim/mesh_world.h"

namespace mavex::sim::test_worlds {

/// A 4 x 4 x 0.2 m wall whose front face is the plane x = 2.
inline MeshWorld Wall() {
  TriangleMesh mesh;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(2.1, 0.0, 0.0);
  mesh.Append(BoxMesh(Eigen::Vector3d(0.2, 4.0, 4.0)), X, Eigen::Vector3d::Ones());
  return MeshWorld("wall", mesh, Aabb{{2.0, -2.0, -2.0}, {2.2, 2.0, 2.0}});
}

}  // namespace mavex::sim::test_worlds
