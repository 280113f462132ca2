// prediction::ToolPrediction: what of a prediction the law may take (readings()), and when.
#include "contourd/prediction/tool_prediction.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <type_traits>

namespace contourd::prediction {
namespace {

// A prediction does not pass for the law's readings by itself (ControlInput::prediction takes
// an optional of them): only through readings(), which leaves out one that is not ok.
static_assert(!std::is_convertible_v<ToolPrediction, std::optional<control::PredictedReadings>>);
static_assert(!std::is_convertible_v<ToolPrediction, control::PredictedReadings>);

ToolPrediction filled(PredictionStatus status) {
  ToolPrediction p;
  p.status = status;
  p.dz_mm = 1.0;
  p.theta_x_deg = 2.0;
  p.theta_y_deg = 3.0;
  p.dz_end_mm = 4.0;
  p.theta_x_end_deg = 5.0;
  p.theta_y_end_deg = 6.0;
  p.lag_s = 0.7;
  p.ahead_mm = 8.0;
  p.curvature_per_mm = 0.09;
  p.curvature_seen_per_mm = 0.01;
  return p;
}

TEST(ToolPrediction, AnOkPredictionGivesTheLawEveryPredictedValue) {
  const std::optional<control::PredictedReadings> r = filled(PredictionStatus::ok).readings();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->dz_mm, 1.0);
  EXPECT_EQ(r->theta_x_deg, 2.0);
  EXPECT_EQ(r->theta_y_deg, 3.0);
  EXPECT_EQ(r->dz_end_mm, 4.0);
  EXPECT_EQ(r->theta_x_end_deg, 5.0);
  EXPECT_EQ(r->theta_y_end_deg, 6.0);
  EXPECT_EQ(r->lag_s, 0.7);
  EXPECT_EQ(r->ahead_mm, 8.0);
  EXPECT_EQ(r->curvature_per_mm, 0.09);
  EXPECT_EQ(r->curvature_seen_per_mm, 0.01);
}

TEST(ToolPrediction, APredictionThatIsNotOkGivesTheLawNothingWhateverItsValues) {
  for (PredictionStatus s : {PredictionStatus::off, PredictionStatus::no_robot_target,
                             PredictionStatus::lag_unmeasured, PredictionStatus::history_short,
                             PredictionStatus::fit_refused, PredictionStatus::tool_off_normal}) {
    const ToolPrediction p = filled(s);
    EXPECT_FALSE(p.readings().has_value()) << to_string(p);
    EXPECT_EQ(p.dz_mm, 1.0) << "the values stay readable for telemetry";
  }
}

TEST(ToolPrediction, AFitRefusalIsNamedByTheFitsReason) {
  ToolPrediction p = filled(PredictionStatus::fit_refused);
  p.fit = SurfaceFitStatus::poor_heights;
  EXPECT_STREQ(to_string(p), "poor_heights");
  EXPECT_STREQ(to_string(filled(PredictionStatus::ok)), "ok");
  EXPECT_STREQ(to_string(ToolPrediction{}), "off");
}

}  // namespace
}  // namespace contourd::prediction
