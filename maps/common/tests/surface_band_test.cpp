#include "surface_band.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace mavex::maps {
namespace {

constexpr double kSigma = 0.1, kNormalSigma = 0.05;

// A camera at the origin looking along z_S at the plane through (0, 0, 2) whose normal is tilted
// by `incidence_deg` about y_S: the central pixel sees it at that incidence.
DepthFrame TiltedPlane(double incidence_deg, int w = 65, int h = 49) {
  DepthFrame frame;
  frame.intrinsics = CameraIntrinsics::FromHorizontalFov(w, h, M_PI / 2.0);
  frame.max_range_m = 1e6;
  const double a = incidence_deg * M_PI / 180.0;
  const Eigen::Vector3d n(std::sin(a), 0.0, -std::cos(a)), q(0.0, 0.0, 2.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d m((u + 0.5 - frame.intrinsics.cx_px) / frame.intrinsics.fx_px,
                              (v + 0.5 - frame.intrinsics.cy_px) / frame.intrinsics.fy_px, 1.0);
      const double z = n.dot(q) / n.dot(m);  // the ray z * m meets the plane
      frame.depth_m.push_back(z > 0.0 ? static_cast<float>(z) : NAN);
    }
  }
  return frame;
}

std::vector<float> SurfaceBands(const DepthFrame& frame, double sigma_m, double normal_sigma_m) {
  std::vector<float> band;
  maps::SurfaceBands(frame, sigma_m, normal_sigma_m, band);
  return band;
}

float Centre(const std::vector<float>& band, const DepthFrame& frame) {
  return band[static_cast<std::size_t>(frame.intrinsics.height_px / 2) * frame.intrinsics.width_px +
              frame.intrinsics.width_px / 2];
}

// Half the depth step from the central pixel to its nearer neighbour along u (the plane is tilted
// about y_S, so the step along v is 0).
double HalfStep(const DepthFrame& frame) {
  const int u = frame.intrinsics.width_px / 2, v = frame.intrinsics.height_px / 2;
  const double d = frame.At(u, v);
  return 0.5 * std::min(std::abs(frame.At(u - 1, v) - d), std::abs(frame.At(u + 1, v) - d));
}

TEST(SurfaceBands, TheBandsDoNotDependOnTheThreads) {
  const DepthFrame frame = TiltedPlane(75.0, 160, 121);
  std::vector<float> one, three;
  maps::SurfaceBands(frame, kSigma, kNormalSigma, one, 1);
  maps::SurfaceBands(frame, kSigma, kNormalSigma, three, 3);
  EXPECT_EQ(one, three);
  EXPECT_GT(Centre(one, frame), static_cast<float>(kSigma));
}

TEST(SurfaceBands, ASurfaceFacingTheCameraKeepsSigma) {
  const DepthFrame frame = TiltedPlane(0.0);
  for (const float b : SurfaceBands(frame, kSigma, kSigma)) EXPECT_FLOAT_EQ(b, kSigma);
}

TEST(SurfaceBands, AnObliqueSurfaceGetsTheNormalSigmaOverTheCosinePlusHalfAPixelsDepthStep) {
  auto cosine = [](double deg) { return std::cos(deg * M_PI / 180.0); };
  for (const double deg : {30.0, 60.0, 75.0}) {
    const DepthFrame frame = TiltedPlane(deg);
    EXPECT_NEAR(Centre(SurfaceBands(frame, kSigma, kNormalSigma), frame),
                std::max(kSigma, kNormalSigma / cosine(deg) + HalfStep(frame)), 1e-4)
        << deg;
  }
  EXPECT_FLOAT_EQ(Centre(SurfaceBands(TiltedPlane(30.0), kSigma, 0.01), TiltedPlane(30.0)),
                  kSigma);  // sigma is the floor
  const DepthFrame grazing = TiltedPlane(86.0);
  EXPECT_NEAR(Centre(SurfaceBands(grazing, kSigma, kNormalSigma), grazing),
              kNormalSigma / cosine(kMaxBandIncidenceDeg) + HalfStep(grazing), 1e-4);
  for (const float b : SurfaceBands(grazing, kSigma, 0.0)) EXPECT_FLOAT_EQ(b, kSigma);  // the plain model
}

TEST(SurfaceBands, ADepthEdgeIsNotTakenForASlantedSurface) {
  DepthFrame frame = TiltedPlane(0.0);
  const int w = frame.intrinsics.width_px;
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    if (static_cast<int>(i % w) >= w / 2) frame.depth_m[i] = 4.0f;  // a wall twice as far on the right
  }
  frame.depth_m[0] = NAN;  // an invalid pixel and its neighbours: no estimate is needed there
  for (const float b : SurfaceBands(frame, kSigma, kSigma)) EXPECT_FLOAT_EQ(b, kSigma);
}

TEST(SurfaceBands, APixelWithoutValidNeighboursKeepsSigma) {
  DepthFrame frame = TiltedPlane(60.0, 3, 3);
  for (float& d : frame.depth_m) d = NAN;
  frame.depth_m[4] = 2.0f;
  EXPECT_FLOAT_EQ(SurfaceBands(frame, kSigma, kSigma)[4], kSigma);
}

}  // namespace
}  // namespace mavex::maps
