// control::BlindHorizon: how far ahead the predictive law may aim, learned from the measured
// errors and the curvatures seen; hand-computed cycles.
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

HorizonInput input(double ratio, double ahead_mm, double turn = 0.0, double seen = 0.0,
                   double lag_s = 0.6) {
  HorizonInput in;
  in.error_ratio = ratio;
  in.ahead_mm = ahead_mm;
  in.turn_deg_per_mm = turn;
  in.seen_deg_per_mm = seen;
  in.lag_s = lag_s;
  return in;
}

TEST(BlindHorizon, GrowsWhileTheErrorsStayFreeOnASurfaceThatHasTurned) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);
  // 0.05 deg/mm seen (above the 0.03 that proves anything): + 20 mm/s * 0.5 s, within 8 / 0.05.
  EXPECT_DOUBLE_EQ(h.update(input(0.5, 40.0, 0.0, 0.05), 0.5), 60.0);
  for (int i = 0; i < 10; ++i) h.update(input(0.9, 40.0, 0.0, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 100.0);  // the most
}

TEST(BlindHorizon, AFlatLeadInIsNoLicence) {
  // Free errors on a surface that has not turned (below 0.03 deg/mm) say nothing about the bump
  // after it: the horizon stays where it started.
  BlindHorizon h(params());
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(h.update(input(0.1, 40.0, 0.0, 0.02), 1.0), 50.0);
  EXPECT_DOUBLE_EQ(h.update(input(0.1, 40.0, 0.0, 0.03), 1.0), 70.0);  // it has turned now
}

TEST(BlindHorizon, AnErrorBeyondItsFreeLevelShrinksItToTheDistanceAheadOverTheRatio) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.update(input(2.0, 60.0), 0.15), 30.0);
  EXPECT_DOUBLE_EQ(h.update(input(1.5, 60.0), 0.15), 30.0);  // never grows on an error
  h.reset();
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);
  EXPECT_DOUBLE_EQ(h.update(input(8.0, 40.0), 0.15), 10.0);  // 5 mm: held at the least
}

TEST(BlindHorizon, ErrorsWithinOneLagOfTheFirstAreMeasuredAgainstTheDistanceAheadThen) {
  BlindHorizon h(params());
  // Lag 0.45 s, cycles of 0.15 s: the first error at 90 mm ahead.
  EXPECT_DOUBLE_EQ(h.update(input(1.5, 90.0, 0.0, 0.0, 0.45), 0.15), 50.0);  // 60 > start 50
  // The speed has dropped, the distance ahead with it; the same cause, not a new one: 90 / 1.25.
  EXPECT_DOUBLE_EQ(h.update(input(1.25, 40.0, 0.0, 0.0, 0.45), 0.15), 50.0);
  EXPECT_DOUBLE_EQ(h.update(input(2.25, 30.0, 0.0, 0.0, 0.45), 0.15), 40.0);  // 90 / 2.25
  // One lag after the first: a new run, against the distance ahead now.
  EXPECT_DOUBLE_EQ(h.update(input(2.0, 30.0, 0.0, 0.0, 0.45), 0.15), 15.0);
}

TEST(BlindHorizon, NeverFurtherThanTheNormalTurnsMaxTurn) {
  BlindHorizon h(params());
  // 0.2 deg/mm: 8 deg within 40 mm.
  EXPECT_DOUBLE_EQ(h.update(input(0.0, 40.0, 0.2, 0.0), 0.0), 40.0);
  // A curvature the least horizon cannot respect: the least, the tool keeps creeping.
  EXPECT_DOUBLE_EQ(h.update(input(0.0, 40.0, 2.0, 0.0), 0.0), 10.0);
  EXPECT_DOUBLE_EQ(h.allowed_mm(), 50.0);  // the learned horizon is not the curvature's
}

TEST(BlindHorizon, TakesTheSharperOfTheRateNowAndTheSharpestSeen) {
  // The sharpest turn rate seen is the predictor's memory (TurnMemory): the horizon takes it as
  // given, and the rate at the newest contact where that is sharper.
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.update(input(0.0, 40.0, 0.1, 0.16), 0.0), 50.0);  // 8 / 0.16
  EXPECT_DOUBLE_EQ(h.turn_seen_deg_per_mm(), 0.16);
  EXPECT_DOUBLE_EQ(h.update(input(0.0, 40.0, 0.2, 0.16), 0.0), 40.0);  // sharper now: that one
  EXPECT_DOUBLE_EQ(h.update(input(0.0, 40.0, 0.0, 0.0), 0.0), 50.0);   // forgotten: none
}

TEST(BlindHorizon, AnUnusableErrorStopsIt) {
  BlindHorizon h(params());
  EXPECT_DOUBLE_EQ(h.update(input(std::numeric_limits<double>::quiet_NaN(), 40.0), 0.1), 10.0);
}

}  // namespace
}  // namespace contourd::control
