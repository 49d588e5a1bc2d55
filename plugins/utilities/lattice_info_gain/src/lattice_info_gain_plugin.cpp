// Plugin glue: the `lattice_info_gain` Utility, seed 000's Alg. 1 over the lattice library's view
// tables built from the Context's map resolution, sensor (intrinsics, mount, range) and lattice
// height, cached on disk. A view is scored from the lattice-aligned position and the lattice
// heading nearest to it (at most half a voxel and half a heading step away).
#include <cmath>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/map.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "state_lattice.h"
#include "view_tables.h"

namespace mavex::lattice {
namespace {

struct LatticeInfoGainConfig {
  ViewConfig view;
  std::string method = "tables";
  bool learn_unobserved = true;
  template <class V>
  void Visit(V& v) {
    view.Visit(v);
    v("method", method, "tables: Alg. 1; brute_force: the definition by ray marching (a reference, slow)")
        .OneOf({"tables", "brute_force"});
    v("learn_unobserved", learn_unobserved,
      "voxels a lattice view counted that stayed unknown once the sensor observed from that view "
      "(behind surfaces the map does not hold as occupied) count no more in views of that heading (tables only; false: "
      "Alg. 1 as published)");
  }
};

class LatticeInfoGainUtility final : public Utility {
 public:
  LatticeInfoGainUtility(const LatticeInfoGainConfig& config, const Context& context)
      : LatticeInfoGainUtility(
            config, context,
            ViewTables::LoadOrBuild(MakeViewSetup(config.view, context), CacheDir(config.view.cache_dir),
                                    [&](LogLevel level, const std::string& line) { context.log().Log(level, line); })) {
  }

 private:
  LatticeInfoGainUtility(const LatticeInfoGainConfig& config, const Context& context, ViewTables&& tables)
      : Utility(UtilitySpecs{"voxels", true, false, static_cast<double>(tables.max_frustum_voxels())}),
        map_(context.map()),
        brute_force_(config.method == "brute_force"),
        learn_(config.learn_unobserved && !brute_force_),
        tables_(std::move(tables)) {
    // Voxels whose centres lie in the bounds.
    const double r = map_.specs().resolution_m;
    const Aabb& b = context.exploration_bounds_W;
    count_lo_ = (b.min_W.array() / r - 0.5).ceil().cast<int>();
    count_hi_ = (b.max_W.array() / r - 0.5).floor().cast<int>();
  }

  // Per heading: from elsewhere the voxel may be in sight (left out of every heading, whole rooms
  // behind a leaky wall were, and the office run stopped at 84.8 % explored).
  void DoObserved(const Pose& view_W) override {
    if (learn_) unobserved_.Learn(tables_, map_, view_W, count_lo_, count_hi_, scratch_);
  }

  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    const Eigen::Vector3i voxel = ViewVoxel(tables_.setup(), request.view_W.position_W);
    const double yaw = request.view_W.yaw_rad;
    if (!request.optimise_yaw) {
      const int h = NearestHeading(yaw);
      return UtilityResult{Gain(voxel, h), Headings()[h].yaw_rad, {}};
    }
    UtilityResult result{-1.0, yaw, {}};
    for (int h = 0; h < 16; ++h) {
      if (YawDistance(yaw, Headings()[h].yaw_rad) > request.max_turn_rad + 1e-12) continue;
      const double gain = Gain(voxel, h);
      result.yaw_values.push_back({Headings()[h].yaw_rad, gain});
      if (gain > result.value) {
        result.value = gain;
        result.yaw_rad = Headings()[h].yaw_rad;
      }
    }
    if (result.value < 0.0)
      result = UtilityResult{Gain(voxel, NearestHeading(yaw)), yaw, {}};  // no heading within the turn
    return result;
  }

  double Gain(const Eigen::Vector3i& voxel, int heading) {
    if (!brute_force_)
      return InformationGain(tables_.table(heading), map_, voxel, count_lo_, count_hi_, scratch_,
                             &unobserved_.at(heading));
    const ViewSetup& s = tables_.setup();
    const Eigen::Vector3d p = (voxel.cast<double>() + s.sub_voxel) * s.resolution_m;
    const Eigen::Isometry3d X_WS = Pose(p, Headings()[heading].yaw_rad).ToIsometry() * s.X_BS;
    return BruteForceInformationGain(map_, X_WS, s.intrinsics, s.min_range_m, s.max_range_m, count_lo_, count_hi_);
  }

  const Map& map_;
  bool brute_force_, learn_;
  ViewTables tables_;
  UnobservedVoxels unobserved_;
  Eigen::Vector3i count_lo_, count_hi_;
  std::vector<VoxelState> scratch_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddUtility<LatticeInfoGainUtility, LatticeInfoGainConfig>(
      "lattice_info_gain",
      "seed 000 Alg. 1: unknown, unoccluded voxels of a lattice state's frustum from precomputed tables (no "
      "raycasting)");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
