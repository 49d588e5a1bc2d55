#include "mavex/conformance/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavex/core/errors.h"

namespace mavex::conformance {
namespace {

Aabb Box(double x0, double y0, double z0, double x1, double y1, double z1) { return Aabb{{x0, y0, z0}, {x1, y1, z1}}; }

// Entry distance of a ray into a box (slabs), within [t0, t1]; +infinity when it misses. A ray
// that starts inside enters at t0.
double Enter(const Aabb& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1) {
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(d[axis]) < 1e-15) {
      if (o[axis] < box.min_W[axis] || o[axis] > box.max_W[axis]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (box.min_W[axis] - o[axis]) / d[axis], b = (box.max_W[axis] - o[axis]) / d[axis];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace

void PrintTo(const PluginUnderTest& plugin, std::ostream* out) {
  *out << plugin.type << " " << plugin.params;  // the scene left out: ctest pads every name to the longest
}

std::string FileSafe(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return text;
}

std::string PluginTestName(const ::testing::TestParamInfo<PluginUnderTest>& info) {
  return FileSafe(info.param.type) + "_" + std::to_string(info.index);
}

BoxWorld::BoxWorld(std::vector<Aabb> solids_W) : solids_(std::move(solids_W)) {}

BoxWorld BoxWorld::TwoRooms() {
  return BoxWorld({
      Box(-0.2, -0.2, -0.2, 8.2, 6.2, 0.0),  // floor
      Box(-0.2, -0.2, 3.0, 8.2, 6.2, 3.2),   // ceiling
      Box(-0.2, -0.2, 0.0, 0.0, 6.2, 3.0),   // west
      Box(8.0, -0.2, 0.0, 8.2, 6.2, 3.0),    // east
      Box(0.0, -0.2, 0.0, 8.0, 0.0, 3.0),    // south
      Box(0.0, 6.0, 0.0, 8.0, 6.2, 3.0),     // north
      Box(3.9, 0.0, 0.0, 4.1, 2.4, 3.0),     // divider, south of the door
      Box(3.9, 3.6, 0.0, 4.1, 6.0, 3.0),     // divider, north of the door
      Box(3.9, 2.4, 2.2, 4.1, 3.6, 3.0),     // above the door
  });
}

Aabb BoxWorld::bounding_box_W() const {
  Aabb box;
  box.min_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  box.max_W = -box.min_W;
  for (const Aabb& s : solids_) {
    box.min_W = box.min_W.cwiseMin(s.min_W);
    box.max_W = box.max_W.cwiseMax(s.max_W);
  }
  return box;
}

double BoxWorld::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double min_range_m,
                      double max_range_m) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Aabb& s : solids_) nearest = std::min(nearest, Enter(s, o, d, min_range_m, max_range_m));
  return nearest;
}

void BoxWorld::CastRays(const Eigen::Vector3f* origins_W, const Eigen::Vector3f* directions_W, std::size_t count,
                        float min_range_m, float max_range_m, float* range_m) const {
  for (std::size_t i = 0; i < count; ++i) {
    const double t = Cast(origins_W[i].cast<double>(), directions_W[i].cast<double>(), min_range_m, max_range_m);
    range_m[i] = std::isfinite(t) ? static_cast<float>(t) : std::numeric_limits<float>::infinity();
  }
}

bool BoxWorld::InSolid(const Eigen::Vector3d& p_W) const {
  return std::any_of(solids_.begin(), solids_.end(), [&](const Aabb& s) { return s.Contains(p_W); });
}

std::string DefaultSceneYaml() {
  return "map: {type: octree, resolution_m: 0.1}\n"
         "sensor: {type: depth_camera, width_px: 96, height_px: 72, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, "
         "rate_hz: 10.0}\n"
         "vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.3, "
         "body_radius_m: 0.2}\n"
         "utilities: {entropy: {type: sparse_entropy}}\n"
         "path_planner: {type: rrt_star}\n";
}

Scene::Scene(const std::string& overrides, std::uint64_t seed) : world_(BoxWorld::TwoRooms()), seed_(seed) {
  registry_.LoadFolders(Registry::SearchPath());
  blocks_ = YAML::Load(DefaultSceneYaml());
  const YAML::Node changes = YAML::Load(overrides);
  if (!changes.IsMap()) throw UsageError("conformance scene: the overrides are not a YAML map: " + overrides);
  for (const auto& item : changes) blocks_[item.first.as<std::string>()] = item.second;
  bounds_W_ = Box(0.0, 0.0, 0.0, 8.0, 6.0, 3.0);

  auto block = [&](const std::string& key) {
    const YAML::Node node = Lookup(blocks_, key);
    return PluginUnderTest{node["type"].as<std::string>(), YAML::Dump(node)};
  };
  map_ = Create<Map>(block("map"), "map");
  Context sensor_context = ContextFor("sensor");
  sensor_context.world_ptr = &world_;
  const PluginUnderTest sensor = block("sensor");
  sensor_ = registry_.Create<Sensor>(sensor.type, Block(sensor, "sensor"), sensor_context);
  vehicle_ = Create<Vehicle>(block("vehicle"), "vehicle");
  if (const YAML::Node utilities = Lookup(blocks_, "utilities"); utilities.IsMap()) {
    for (const auto& item : utilities) {
      const std::string name = item.first.as<std::string>();
      const PluginUnderTest utility{item.second["type"].as<std::string>(), YAML::Dump(item.second)};
      utility_handles_.push_back(Create<Utility>(utility, "utilities." + name));
      utilities_[name] = utility_handles_.back().get();
    }
  }
  if (const YAML::Node planner = Lookup(blocks_, "path_planner"); planner.IsMap())
    planner_ = Create<PathPlanner>(block("path_planner"), "path_planner");
}

ConfigBlock Scene::Block(const PluginUnderTest& plugin, const std::string& block) {
  YAML::Node node = YAML::Load(plugin.params);
  if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap())
    throw UsageError("conformance: the parameters of " + plugin.type + " are not a YAML map: " + plugin.params);
  node.remove("type");
  auto source = std::make_unique<ConfigSource>();
  source->file = "conformance:" + block;
  sources_.push_back(std::move(source));
  return ConfigBlock{node, block, sources_.back().get(), {"type"}};
}

Context Scene::ContextFor(const std::string& block) const {
  Context context;
  context.block = block;
  context.seed = seed_;
  context.logger = const_cast<StderrLogger*>(&logger_);
  context.map_ptr = map_.get();
  context.sensor_ptr = sensor_.get();
  context.vehicle_ptr = vehicle_.get();
  context.path_planner_ptr = planner_.get();
  context.utilities_ptr = &utilities_;
  context.exploration_bounds_W = bounds_W_;
  context.sampling_min_z_m = 0.8;
  context.sampling_max_z_m = 1.4;
  return context;
}

void Scene::LookAround(const Pose& from, int yaws, double free_radius_m) {
  if (free_radius_m > 0.0) map_->MarkFree(from.position_W, free_radius_m);
  for (int i = 0; i < yaws; ++i) {
    const Pose view(from.position_W, from.yaw_rad + 2.0 * M_PI * i / yaws);
    map_->Integrate(sensor_->Render(view, 0.1 * i));
  }
}

}  // namespace mavex::conformance
