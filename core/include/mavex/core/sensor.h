#pragma once
#include <Eigen/Geometry>
#include <string>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

/// Fixed properties of a depth sensor, set at construction.
struct SensorSpecs {
  CameraIntrinsics intrinsics;
  double hfov_rad = 0.0;
  double vfov_rad = 0.0;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  double rate_hz = 0.0;                                    // frames per simulated second
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();  // camera mount on the body
  std::string renderer;  // how the sensor makes its images ("raster", "embree"), for logs and benchmarks
  // Render() depends on its arguments alone (no generator, nothing kept from call to call): the
  // mission may render the next frame ahead, on another thread beside its other work (never
  // beside another Render), and drop it when the vehicle ends up elsewhere.
  bool stateless = false;
};

/// A simulated depth sensor: renders the ground-truth World seen from a vehicle pose.
/// Not thread-safe (noise draws from the sensor's own seeded generator).
class MAVEX_API Sensor : public PluginObject {
 public:
  virtual ~Sensor();
  Sensor(const Sensor&) = delete;
  Sensor& operator=(const Sensor&) = delete;

  /// Renders one frame for the body pose X_WB at simulated time `time_s`. The returned frame's
  /// pose is X_WB * X_BS and its intrinsics and ranges are the specs'.
  /// Throws UsageError on a non-finite pose or time.
  DepthFrame Render(const Pose& X_WB, double time_s);

  const SensorSpecs& specs() const { return specs_; }

 protected:
  explicit Sensor(SensorSpecs specs) : specs_(specs) {}

 private:
  /// Fills frame.depth_m (already sized width * height, all NaN) for the pose in frame.X_WS.
  virtual void DoRender(DepthFrame& frame) = 0;

  SensorSpecs specs_;
};

}  // namespace mavex
