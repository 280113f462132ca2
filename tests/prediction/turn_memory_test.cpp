// prediction::TurnMemory: the surface's turn rate from the contact normals, its change, and what
// is remembered of both; circles and straight lines computed by hand.
#include "contourd/prediction/turn_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace contourd::prediction {
namespace {

/// Contacts every `step_mm` along a profile whose normal angle (from +z, towards +x) at path
/// position s is angle_rad(s); the travel is the tangent there.
template <typename Angle>
void walk(TurnMemory& m, double from_mm, double to_mm, double step_mm, Angle angle_rad) {
  for (double s = from_mm; s <= to_mm + 1e-9; s += step_mm) {
    const double a = angle_rad(s);
    const Vec3 normal(-std::sin(a), 0.0, std::cos(a));
    const Vec3 travel(std::cos(a), 0.0, std::sin(a));
    m.add(s, normal, travel);
  }
}

TEST(TurnMemory, MeasuresACirclesTurnRateOverTwentyMillimetres) {
  // A convex arc of R = 500 mm: the normal turns 1/500 rad per mm, towards the travel.
  TurnMemory m;
  walk(m, 0.0, 100.0, 5.0, [](double s) { return s / 500.0; });
  EXPECT_NEAR(m.rate_per_mm(), 1.0 / 500.0, 1e-12);
  EXPECT_NEAR(m.sharpest_per_mm(), 1.0 / 500.0, 1e-12);
  EXPECT_NEAR(m.fastest_change_per_mm2(), 0.0, 1e-12);  // a circle's curvature does not change
  EXPECT_NEAR(m.held_mm(), 95.0, 1e-9);  // held since the first rate over the full 20 mm
}

TEST(TurnMemory, AFlatSurfaceHoldsForever) {
  TurnMemory m;
  walk(m, 0.0, 60.0, 5.0, [](double) { return 0.0; });
  EXPECT_DOUBLE_EQ(m.rate_per_mm(), 0.0);
  EXPECT_EQ(m.held_mm(), std::numeric_limits<double>::infinity());
}

TEST(TurnMemory, SeesACurvatureThatChangesAndRemembersItFading) {
  // Flat to 100 mm, then an arc of R = 200 mm: the rate jumps from 0 to 0.005 rad/mm. Over
  // 20 mm spans it rises from 100 to 120 mm, so the rates at 100 and 120 mm differ by 0.005: a
  // change of 0.005 / 20 per mm, remembered from 120 mm on and faded by exp(-40 / 300) at 160.
  // Where the arc ends the rate falls back to 0 over 160 to 180 mm, the same change again; on
  // the flat after it, to 360 mm, the sharpest rate (last seen at 160) fades by exp(-200 / 300),
  // the change (last seen at 180) by exp(-180 / 300).
  TurnMemory m;
  const auto profile = [](double s) { return s <= 100.0 ? 0.0 : (s - 100.0) / 200.0; };
  walk(m, 0.0, 160.0, 5.0, profile);
  EXPECT_NEAR(m.rate_per_mm(), 0.005, 1e-12);
  EXPECT_NEAR(m.sharpest_per_mm(), 0.005, 1e-12);
  const double fade_40 = std::exp(-40.0 / TurnMemory::memory_mm);
  EXPECT_NEAR(m.fastest_change_per_mm2(), 0.005 / 20.0 * fade_40, 1e-12);
  EXPECT_NEAR(m.held_mm(), 50.0, 1e-9);  // since the rate first reached half of 0.005 (at 110)
  const double end_angle = profile(160.0);
  walk(m, 165.0, 360.0, 5.0, [&](double) { return end_angle; });
  EXPECT_DOUBLE_EQ(m.rate_per_mm(), 0.0);
  EXPECT_NEAR(m.sharpest_per_mm(), 0.005 * std::exp(-200.0 / TurnMemory::memory_mm), 1e-12);
  EXPECT_NEAR(m.fastest_change_per_mm2(), 0.005 / 20.0 * std::exp(-180.0 / TurnMemory::memory_mm),
              1e-12);
}

TEST(TurnMemory, AReversalIsNoHeldCurvature) {
  // Concave then convex (an S): where the rate changes sign, it has held for nothing.
  TurnMemory m;
  walk(m, 0.0, 100.0, 5.0, [](double s) { return s <= 50.0 ? -s / 300.0 : (s - 100.0) / 300.0; });
  EXPECT_NEAR(m.rate_per_mm(), 1.0 / 300.0, 1e-12);
  EXPECT_LT(m.held_mm(), 35.0);
}

TEST(TurnMemory, ClearForgetsAndRestartKeepsTheMemory) {
  TurnMemory m;
  walk(m, 0.0, 60.0, 5.0, [](double s) { return s / 500.0; });
  m.restart();
  EXPECT_DOUBLE_EQ(m.rate_per_mm(), 0.0);
  EXPECT_NEAR(m.sharpest_per_mm(), 1.0 / 500.0, 1e-12);
  m.clear();
  EXPECT_DOUBLE_EQ(m.sharpest_per_mm(), 0.0);
  EXPECT_DOUBLE_EQ(m.fastest_change_per_mm2(), 0.0);
}

}  // namespace
}  // namespace contourd::prediction
