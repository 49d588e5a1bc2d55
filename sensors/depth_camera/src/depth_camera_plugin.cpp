// Plugin glue: the `depth_camera` Sensor — configuration, mounting, noise — over PinholeRenderer.
#include <cmath>
#include <optional>
#include <random>
#include <tuple>

#include "mavex/core/parallel.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "pinhole_renderer.h"
#include "raster_renderer.h"

namespace mavex::depth_camera {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

constexpr double kMaxPixels = 4096.0 * 4096.0;

// `renderer: auto` rasterises worlds of at most this many triangles and ray casts larger ones
// (README: the cross-over measured with `mavex bench sensor`).
constexpr std::size_t kAutoRasterMaxTriangles = 2000000;

struct DepthCameraConfig {
  int width_px = 640;
  int height_px = 480;
  double hfov_deg = 90.0;
  std::optional<double> vfov_deg;
  std::optional<double> fx_px;
  std::optional<double> fy_px;
  double min_range_m = 0.1;
  double range_m = 5.0;
  double rate_hz = 10.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  double pitch_deg = 0.0;
  double noise_stddev_per_m = 0.0;
  double dropout_probability = 0.0;
  int threads = 1;
  std::string renderer = "auto";

  template <class V>
  void Visit(V& v) {
    v("width_px", width_px, "image width, pixels").Within(1, 16384);
    v("height_px", height_px, "image height, pixels").Within(1, 16384);
    v("hfov_deg", hfov_deg, "horizontal field of view, deg (square pixels give the vertical one)").Within(1.0, 179.0);
    v("vfov_deg", vfov_deg, "vertical field of view, deg (null: from hfov_deg and square pixels)").Within(1.0, 179.0);
    v("fx_px", fx_px, "focal length along x, pixels, instead of the fields of view").Positive();
    v("fy_px", fy_px, "focal length along y, pixels (with fx_px)").Positive();
    v("min_range_m", min_range_m, "closest valid depth, m").NonNegative();
    v("range_m", range_m, "farthest valid depth (max range), m").Positive();
    v("rate_hz", rate_hz, "frames per simulated second").Within(0.1, 1000.0);
    v("offset_m", offset_m, "camera position on the body [x forward, y left, z up], m");
    v("pitch_deg", pitch_deg, "camera tilt about the body y axis, deg (positive looks down)").Within(-90.0, 90.0);
    v("noise_stddev_per_m", noise_stddev_per_m, "depth noise: Gaussian with stddev = this * depth").NonNegative();
    v("dropout_probability", dropout_probability, "probability that a pixel returns nothing").Within(0.0, 1.0);
    v("threads", threads, "render threads (0: all cores); the image does not depend on it").Within(0, 256);
    v("renderer", renderer,
      "raster: z-buffer the world's triangles; embree: cast a ray per pixel; auto: raster up to 2000000 triangles "
      "(kAutoRasterMaxTriangles)")
        .OneOf({"auto", "raster", "embree"});
  }
  void Validate(Rules& rules) const {
    rules.Check(min_range_m < range_m, "min_range_m", "must be below range_m (" + FormatNumber(range_m) + ")");
    rules.Check(fx_px.has_value() == fy_px.has_value(), fx_px ? "fy_px" : "fx_px", "give fx_px and fy_px together");
    rules.Check(!(fx_px && vfov_deg), "vfov_deg", "give either the focal lengths or vfov_deg, not both");
    // Every buffer of a frame holds a float or more a pixel (a 16384 x 16384 camera ended in a bare
    // std::bad_alloc).
    rules.Check(static_cast<double>(width_px) * height_px <= kMaxPixels, "width_px",
                "width_px x height_px is " + FormatNumber(static_cast<double>(width_px) * height_px / 1e6) +
                    " million pixels; at most " + FormatNumber(kMaxPixels / 1e6) + " million (4096 x 4096)");
    // Focal lengths must give the fields of view the FOV settings allow (fx_px 1e-300 gave 180 deg).
    for (const auto& [key, focal, pixels] :
         {std::tuple{"fx_px", fx_px, width_px}, std::tuple{"fy_px", fy_px, height_px}}) {
      if (!focal) continue;
      const double fov_deg = 2.0 * std::atan(0.5 * pixels / *focal) / kDegToRad;
      rules.Check(
          fov_deg >= 1.0 && fov_deg <= 179.0, key,
          "gives a field of view of " + FormatNumber(fov_deg) + " deg over the image; it must be within [1, 179]");
    }
  }
};

// The renderer `renderer` names for this world: the rasteriser needs the world's triangles.
std::string ChooseRenderer(const DepthCameraConfig& config, const Context& context) {
  const std::size_t triangles = context.world().Triangles().triangle_count;
  if (config.renderer == "raster" && triangles == 0)
    throw ConfigError(context.block + ".renderer: raster needs a world made of triangles; world '" +
                      context.world().name() + "' has none (use embree or auto)");
  if (config.renderer == "auto") return triangles > 0 && triangles <= kAutoRasterMaxTriangles ? "raster" : "embree";
  return config.renderer;
}

SensorSpecs MakeSpecs(const DepthCameraConfig& c, const Context& context) {
  SensorSpecs specs;
  specs.renderer = ChooseRenderer(c, context);
  specs.stateless = c.noise_stddev_per_m <= 0.0 && c.dropout_probability <= 0.0;  // noise draws from rng_
  CameraIntrinsics& k = specs.intrinsics;
  k = CameraIntrinsics::FromHorizontalFov(c.width_px, c.height_px, c.hfov_deg * kDegToRad);
  if (c.vfov_deg) k.fy_px = 0.5 * c.height_px / std::tan(0.5 * *c.vfov_deg * kDegToRad);
  if (c.fx_px) {
    k.fx_px = *c.fx_px;
    k.fy_px = *c.fy_px;
  }
  specs.hfov_rad = 2.0 * std::atan(0.5 * c.width_px / k.fx_px);
  specs.vfov_rad = 2.0 * std::atan(0.5 * c.height_px / k.fy_px);
  specs.min_range_m = c.min_range_m;
  specs.max_range_m = c.range_m;
  specs.rate_hz = c.rate_hz;
  // Optical frame in the body: z_S along x_B, x_S along -y_B, y_S along -z_B; then the pitch.
  Eigen::Matrix3d R_BS0;
  R_BS0 << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  specs.X_BS = Eigen::Isometry3d::Identity();
  specs.X_BS.linear() = Eigen::AngleAxisd(c.pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_BS0;
  specs.X_BS.translation() = c.offset_m;
  return specs;
}

class DepthCameraSensor final : public Sensor {
 public:
  DepthCameraSensor(const DepthCameraConfig& config, const Context& context)
      : Sensor(MakeSpecs(config, context)),
        world_(context.world()),
        threads_(ThreadsFor(config.threads)),
        noise_stddev_per_m_(config.noise_stddev_per_m),
        dropout_probability_(config.dropout_probability),
        rng_(context.PluginSeed()) {
    if (specs().renderer == "raster") {
      raster_.emplace(specs().intrinsics, config.min_range_m, config.range_m, world_.Triangles());
    } else {
      rays_.emplace(specs().intrinsics, config.min_range_m, config.range_m);
    }
  }

 private:
  void DoRender(DepthFrame& frame) override {
    if (raster_) {
      raster_->Render(frame.X_WS, threads_, frame.depth_m.data());
    } else {
      rays_->Render(world_, frame.X_WS, threads_, frame.depth_m.data());
    }
    if (noise_stddev_per_m_ <= 0.0 && dropout_probability_ <= 0.0) return;
    // Noise in pixel order from one generator: the same for any thread count.
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    const float k = static_cast<float>(noise_stddev_per_m_), p = static_cast<float>(dropout_probability_);
    const float lo = static_cast<float>(specs().min_range_m), hi = static_cast<float>(specs().max_range_m);
    for (float& depth : frame.depth_m) {
      if (std::isnan(depth)) continue;
      if (p > 0.0f && uniform(rng_) < p) {
        depth = std::numeric_limits<float>::quiet_NaN();
      } else if (k > 0.0f) {
        depth += k * depth * normal(rng_);
        if (depth < lo || depth > hi) depth = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }

  const World& world_;
  int threads_;
  double noise_stddev_per_m_;
  double dropout_probability_;
  std::mt19937_64 rng_;
  std::optional<RasterRenderer> raster_;  // one of the two, as specs().renderer says
  std::optional<PinholeRenderer> rays_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddSensor<DepthCameraSensor, DepthCameraConfig>(
      "depth_camera", "pinhole depth camera, the world rasterised or ray cast (Embree), with optional noise");
}

}  // namespace
}  // namespace mavex::depth_camera

MAVEX_PLUGIN_LIBRARY(mavex::depth_camera::RegisterPlugins)
