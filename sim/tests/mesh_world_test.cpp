#include "mavex/sim/mesh_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "wall_world.h"

namespace mavex::sim {
namespace {

using test_worlds::Wall;

TEST(MeshWorld, CastsRaysToTheExactDistance) {
  const MeshWorld world = Wall();
  std::vector<Eigen::Vector3f> origins(37, Eigen::Vector3f::Zero()), directions;
  for (int i = 0; i < 37; ++i) {  // fans across the wall, more than two packets
    const double angle = -0.6 + 1.2 * i / 36.0;
    directions.emplace_back(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)), 0.0f);
  }
  std::vector<float> range(37);
  world.CastRays(origins.data(), directions.data(), 37, 0.0f, 10.0f, range.data());
  for (int i = 0; i < 37; ++i) {
    const double angle = -0.6 + 1.2 * i / 36.0;
    EXPECT_NEAR(range[i], 2.0 / std::cos(angle), 1e-5) << i;
  }
  Eigen::Vector3f away(-1.0f, 0.0f, 0.0f);
  float miss = 0.0f;
  world.CastRays(origins.data(), &away, 1, 0.0f, 10.0f, &miss);
  EXPECT_TRUE(std::isinf(miss));
  Eigen::Vector3f ahead(1.0f, 0.0f, 0.0f);
  world.CastRays(origins.data(), &ahead, 1, 0.0f, 1.5f, &miss);  // beyond max range
  EXPECT_TRUE(std::isinf(miss));
}

TEST(MeshWorld, DistanceToSurfaceMatchesGeometry) {
  const MeshWorld world = Wall();
  EXPECT_NEAR(world.DistanceToSurface({1.0, 0.0, 0.0}, 10.0), 1.0, 1e-6);             // facing the front face
  EXPECT_NEAR(world.DistanceToSurface({1.0, 3.0, 0.0}, 10.0), std::sqrt(2.0), 1e-6);  // nearest is the edge
  EXPECT_NEAR(world.DistanceToSurface({2.1, 0.0, 0.0}, 10.0), 0.1, 1e-6);             // inside the slab
  EXPECT_TRUE(std::isinf(world.DistanceToSurface({-5.0, 0.0, 0.0}, 1.0)));            // none within 1 m
}

TEST(ClosestPointOnTriangle, CoversEveryRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(ClosestPointOnTriangle({0.2, 0.2, 1.0}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));  // face
  EXPECT_TRUE(ClosestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));                                 // vertex
  EXPECT_TRUE(ClosestPointOnTriangle({0.5, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));       // edge ab
  EXPECT_TRUE(ClosestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));        // edge bc
}

}  // namespace
}  // namespace mavex::sim
