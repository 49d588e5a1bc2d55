// Plugin glue: the `zbuffer_coverage` Utility, seed 000's Alg. 2 over the lattice library's view
// tables (the same tables and cache file as lattice_info_gain's). Marginal: with
// UtilityRequest::given_W, the faces the views of S claim are left out; consecutive requests
// whose S grows by the view evaluated last reuse its faces, so scoring s_1 .. s_N in turn
// (C(s_i | s_1 .. s_{i-1}), seed 000's linearisation) costs one Alg. 2 per view.
#include <cmath>

#include "coverage.h"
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

struct ZbufferCoverageConfig {
  ViewConfig view;
  std::string method = "tables";
  template <class V>
  void Visit(V& v) {
    view.Visit(v);
    v("method", method,
      "tables: Alg. 2; brute_force: the definition by a z-buffer with true depths (a reference, slow)")
        .OneOf({"tables", "brute_force"});
  }
};

std::int32_t MaxFaces(const ViewTables& tables) {
  std::size_t most = 0;
  for (int h = 0; h < 16; ++h) most = std::max(most, tables.table(h).faces.size());
  return static_cast<std::int32_t>(most);
}

class ZbufferCoverageUtility final : public Utility {
 public:
  ZbufferCoverageUtility(const ZbufferCoverageConfig& config, const Context& context)
      : ZbufferCoverageUtility(config, context, Tables(config, context)) {}

 private:
  static ViewTables Tables(const ZbufferCoverageConfig& config, const Context& context) {
    if (!context.map().specs().observed_faces) {
      throw ConfigError(context.block +
                        ": zbuffer_coverage needs a map that records observed faces (MapSpecs::observed_faces: "
                        "the octree and block backends); this map backend does not");
    }
    return ViewTables::LoadOrBuild(MakeViewSetup(config.view, context), CacheDir(config.view.cache_dir),
                                   [&](LogLevel level, const std::string& line) { context.log().Log(level, line); });
  }
  ZbufferCoverageUtility(const ZbufferCoverageConfig& config, const Context& context, ViewTables&& tables)
      : Utility(UtilitySpecs{"faces", false, true, static_cast<double>(MaxFaces(tables))}),
        map_(context.map()),
        brute_force_(config.method == "brute_force"),
        tables_(std::move(tables)) {}

  struct View {
    Eigen::Vector3i voxel;
    int heading;
    bool operator==(const View& o) const { return voxel == o.voxel && heading == o.heading; }
  };
  View ViewOf(const Pose& pose_W) const {
    return View{ViewVoxel(tables_.setup(), pose_W.position_W), NearestHeading(pose_W.yaw_rad)};
  }

  // What tells a changed map: every integrated frame marks faces or changes known space.
  std::pair<std::int64_t, double> Fingerprint() const { return {map_.ObservedFaceCount(), map_.KnownVolumeM3()}; }

  int Count(const View& v, const FaceSet* claimed, std::vector<VoxelFace>* counted) {
    const ViewSetup& s = tables_.setup();
    if (!brute_force_) {
      return Coverage(tables_.table(v.heading), map_, v.voxel, s.intrinsics.width_px, s.intrinsics.height_px, claimed,
                      scratch_, counted);
    }
    const Eigen::Vector3d p = (v.voxel.cast<double>() + s.sub_voxel) * s.resolution_m;
    const Eigen::Isometry3d X_WS = Pose(p, Headings()[v.heading].yaw_rad).ToIsometry() * s.X_BS;
    return BruteForceCoverage(map_, X_WS, s.intrinsics, s.min_range_m, s.max_range_m, s.max_incidence_rad,
                              s.min_face_pixels, claimed, counted);
  }

  // An empty S at the map as it is now; the last view's faces were counted given another S.
  void Restart() {
    claimed_.Clear();
    given_.clear();
    fingerprint_ = Fingerprint();
    last_.reset();
  }

  // The faces the views of S claim, kept while S only grows and the map does not change.
  const FaceSet& Claimed(const std::vector<Pose>& given_W) {
    std::vector<View> given;
    for (const Pose& p : given_W) given.push_back(ViewOf(p));
    const bool extends = Fingerprint() == fingerprint_ && given.size() >= given_.size() &&
                         std::equal(given_.begin(), given_.end(), given.begin());
    if (!extends) Restart();
    for (std::size_t i = given_.size(); i < given.size(); ++i) {
      if (last_ && *last_ == given[i] && last_given_ == i) {
        for (const VoxelFace& f : last_counted_) claimed_.Insert(f);  // C(s_i | S_<i)'s faces, just counted
      } else {
        std::vector<VoxelFace> counted;
        Count(given[i], &claimed_, &counted);
        for (const VoxelFace& f : counted) claimed_.Insert(f);
      }
      given_.push_back(given[i]);
    }
    return claimed_;
  }

  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    const View v = ViewOf(request.view_W);
    const FaceSet* claimed = request.given_W && !request.given_W->empty() ? &Claimed(*request.given_W) : nullptr;
    last_counted_.clear();
    const int value = Count(v, claimed, &last_counted_);
    if (!claimed) Restart();  // alone: its faces extend an S that is empty
    last_ = v;
    last_given_ = given_.size();
    return UtilityResult{static_cast<double>(value), Headings()[v.heading].yaw_rad, {}};
  }

  const Map& map_;
  bool brute_force_;
  ViewTables tables_;
  CoverageScratch scratch_;
  // The claimed faces of S (given_) at the map's fingerprint, and the view evaluated last with
  // the faces it counted given the first last_given_ views of S.
  FaceSet claimed_;
  std::vector<View> given_;
  std::pair<std::int64_t, double> fingerprint_{-1, -1.0};
  std::optional<View> last_;
  std::size_t last_given_ = 0;
  std::vector<VoxelFace> last_counted_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddUtility<ZbufferCoverageUtility, ZbufferCoverageConfig>(
      "zbuffer_coverage",
      "seed 000 Alg. 2: new voxel faces a lattice view observes, C(s | S), by a z-buffer of precomputed face "
      "projections");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
