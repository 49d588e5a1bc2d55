#pragma once
#include <limits>
#include <string>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

/// What a utility measures and what it can do, fixed at construction.
struct UtilitySpecs {
  std::string unit;            // "bits" (entropy), "faces" (coverage), "voxels" (information gain)
  bool optimises_yaw = false;  // Evaluate() can choose the best yaw for a position (seed 001 §IV-F)
  bool marginal = false;       // honours UtilityRequest::given_W: value of a view given others (seed 000 Alg. 2)
  /// An upper bound of value over every view (seed 000's max(I) = max |V_psi|), for selectors
  /// that stop evaluating once no view can win; infinity when none is known.
  double max_value = std::numeric_limits<double>::infinity();
};

struct UtilityRequest {
  Pose view_W;                // the vehicle pose the sensor would see from
  bool optimise_yaw = false;  // ignore view_W.yaw_rad and return the best yaw (needs specs().optimises_yaw)
  /// With optimise_yaw: only yaws at most this far from view_W.yaw_rad, rad (the turn a path
  /// segment allows at full speed); none within it keeps view_W's yaw. Default: any yaw.
  double max_turn_rad = 3.141592653589793;
  /// Views already taken or planned (the set S of C(s | S)); marginal utilities score only what
  /// they add. Not owned; may be null.
  const std::vector<Pose>* given_W = nullptr;
};

/// A yaw and the value of the view facing it.
struct YawValue {
  double yaw_rad = 0.0;
  double value = 0.0;
};

struct UtilityResult {
  double value = 0.0;    // in specs().unit, >= 0
  double yaw_rad = 0.0;  // the yaw the value is for (the best one when optimise_yaw)
  /// With optimise_yaw, from utilities that weigh discrete yaws: every yaw weighed within
  /// max_turn_rad and its value, so a caller can trade value against the time to turn. May be
  /// empty (then only the best is known).
  std::vector<YawValue> yaw_values;
};

/// Scores a view against the current map: information gain, entropy, coverage.
/// Evaluate() reads the map from the Context it was built with. Not thread-safe (utilities may
/// cache tables); one caller at a time.
class MAVEX_API Utility : public PluginObject {
 public:
  virtual ~Utility();
  Utility(const Utility&) = delete;
  Utility& operator=(const Utility&) = delete;

  /// Throws UsageError on a non-finite pose, or optimise_yaw / given_W on a utility whose specs
  /// do not support them.
  UtilityResult Evaluate(const UtilityRequest& request);
  /// The sensor has observed the map from `view_W` (its frame is integrated): a utility may learn
  /// what its value for that view counted and the sensor did not see (unknown voxels behind a
  /// surface the map does not hold as occupied), and leave it out from then on. Callers pass the
  /// pose of the latest integrated frame only. Default: nothing. UsageError on a non-finite pose.
  void Observed(const Pose& view_W);
  const UtilitySpecs& specs() const { return specs_; }

 protected:
  explicit Utility(UtilitySpecs specs) : specs_(std::move(specs)) {}

 private:
  virtual UtilityResult DoEvaluate(const UtilityRequest& request) = 0;
  virtual void DoObserved(const Pose& /*view_W*/) {}
  UtilitySpecs specs_;
};

}  // namespace mavex
