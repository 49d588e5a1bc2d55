#include "mavex/conformance/utility_conformance.h"

#include <algorithm>
#include <cmath>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(UtilityConformance);

void UtilityConformance::SetUp() {
  scene_ = std::make_unique<Scene>(GetParam().scene);
  scene_->LookAround(Scene::Start());
  utility_ = Make();
}

std::vector<Pose> UtilityConformance::Views() {
  std::vector<Pose> views;
  for (const double x : {1.0, 2.5, 3.5, 5.0, 7.0}) {
    for (const double y : {1.0, 3.0, 5.0}) views.emplace_back(Eigen::Vector3d(x, y, 1.0), 0.7 * x - y);
  }
  return views;
}

TEST_P(UtilityConformance, ValuesAreBoundedAndRepeatable) {
  const Handle<Utility> twin = Make();
  double total = 0.0;
  for (const Pose& view : Views()) {
    UtilityRequest request;
    request.view_W = view;
    const UtilityResult a = utility_->Evaluate(request), again = utility_->Evaluate(request),
                        b = twin->Evaluate(request);
    EXPECT_LE(a.value, utility_->specs().max_value) << "above specs().max_value at " << view.position_W.transpose();
    EXPECT_EQ(a.value, again.value) << "a second evaluation differs at " << view.position_W.transpose();
    EXPECT_EQ(a.value, b.value) << "another instance of one seed differs at " << view.position_W.transpose();
    total += a.value;
  }
  EXPECT_GT(total, 0.0) << "no view of a half-known map is worth anything";
}

TEST_P(UtilityConformance, AnOptimisedYawStaysWithinItsTurnAndIsTheBestReported) {
  if (!utility_->specs().optimises_yaw) GTEST_SKIP() << "the utility does not optimise yaw";
  for (const Pose& view : Views()) {
    for (const double max_turn : {M_PI, 0.4}) {
      UtilityRequest request;
      request.view_W = view;
      request.optimise_yaw = true;
      request.max_turn_rad = max_turn;
      const UtilityResult result = utility_->Evaluate(request);
      EXPECT_LE(YawDistance(result.yaw_rad, view.yaw_rad), max_turn + 1e-9);
      for (const YawValue& yaw : result.yaw_values) {
        EXPECT_LE(YawDistance(yaw.yaw_rad, view.yaw_rad), max_turn + 1e-9) << "a reported yaw beyond max_turn_rad";
        EXPECT_LE(yaw.value, result.value * (1.0 + 1e-12) + 1e-12) << "a reported yaw is worth more than the best";
      }
    }
  }
}

TEST_P(UtilityConformance, AMarginalValueNeverExceedsTheValueAloneAndAGivenViewAddsNothing) {
  if (!utility_->specs().marginal) GTEST_SKIP() << "the utility is not marginal";
  const std::vector<Pose> views = Views();
  for (std::size_t i = 0; i < views.size(); ++i) {
    UtilityRequest alone;
    alone.view_W = views[i];
    const double value = utility_->Evaluate(alone).value;
    const std::vector<Pose> others{views[(i + 1) % views.size()], views[(i + 4) % views.size()]};
    UtilityRequest given = alone;
    given.given_W = &others;
    EXPECT_LE(utility_->Evaluate(given).value, value * (1.0 + 1e-12) + 1e-12)
        << "C(s | S) > C(s) at " << views[i].position_W.transpose();
    const std::vector<Pose> itself{views[i]};
    given.given_W = &itself;
    EXPECT_LE(utility_->Evaluate(given).value, 1e-9 * std::max(1.0, value))
        << "C(s | {s}) > 0 at " << views[i].position_W.transpose();
  }
}

TEST_P(UtilityConformance, AnObservedViewKeepsValuesBoundedAndRejectsNonFinitePoses) {
  utility_->Observed(Scene::Start());
  for (const Pose& view : Views()) {
    UtilityRequest request;
    request.view_W = view;
    EXPECT_LE(utility_->Evaluate(request).value, utility_->specs().max_value);
  }
  UtilityRequest bad;
  bad.view_W.position_W.x() = NAN;
  EXPECT_THROW(utility_->Evaluate(bad), UsageError);
  EXPECT_THROW(utility_->Observed(bad.view_W), UsageError);
}

}  // namespace mavex::conformance
