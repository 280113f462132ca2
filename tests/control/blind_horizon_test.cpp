// control::BlindHorizon: how far ahead the predictive law may aim, learned from the measured
// errors; hand-computed cycles.
#include "contourd/control/blind_horizon.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace contourd::control {
namespace {

PredictionParams params() {
  PredictionParams p;
  p.horizon_start_mm = 50.0;
  p.horizon_min_mm = 10.0;
  p.horizon_max_mm = 100.0;
  p.horizon_growth_mm_s = 20.0;
  p.max_turn_deg = 8.0;
  return p;
}

TEST(BlindHorizon, GrowsWhileTheErrorsStayFree) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);
  EXPECT_DOUBLE_EQ(h.update(0.5, 40.0, 0.0, 0.5), 60.0);  // + 20 mm/s * 0.5 s
  for (int i = 0; i < 10; ++i) h.update(0.9, 40.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 100.0);  // the most
}

TEST(BlindHorizon, AnErrorBeyondItsFreeLevelShrinksItToTheDistanceAheadOverTheRatio) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.update(2.0, 60.0, 0.0, 0.15), 30.0);
  EXPECT_DOUBLE_EQ(h.update(1.5, 60.0, 0.0, 0.15), 30.0);  // never grows on an error
  EXPECT_DOUBLE_EQ(h.update(4.0, 20.0, 0.0, 0.15), 10.0);  // 5 mm: held at the least
  h.reset();
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);
}

TEST(BlindHorizon, NeverFurtherThanTheFittedNormalTurnsMaxTurn) {
  BlindHorizon h(params());
  // 0.2 deg/mm: 8 deg within 40 mm.
  EXPECT_DOUBLE_EQ(h.update(0.0, 40.0, 0.2, 0.0), 40.0);
  // A curvature the least horizon cannot respect: the least, the tool keeps creeping.
  EXPECT_DOUBLE_EQ(h.update(0.0, 40.0, 2.0, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);  // the learned horizon is not the curvature's
}

TEST(BlindHorizon, AnUnusableErrorStopsIt) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.update(std::numeric_limits<double>::quiet_NaN(), 40.0, 0.0, 0.1), 10.0);
}

}  // namespace
}  // namespace contourd::control
