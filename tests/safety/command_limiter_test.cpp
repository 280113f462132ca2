// CommandLimiter: every limit on what the robot is told, checked on hand-computed steps.
#include "contourd/safety/command_limiter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace contourd::safety {
namespace {

control::ControlOutput step(double dx, double dy, double dz, double rx = 0, double ry = 0) {
  control::ControlOutput o;
  o.ddx_mm = dx;
  o.ddy_mm = dy;
  o.ddz_mm = dz;
  o.dtheta_x_deg = rx;
  o.dtheta_y_deg = ry;
  o.dz_mm = 1.5;
  return o;
}

CommandLimits wide_box() {
  CommandLimits l;
  l.max_step_mm = 20;
  l.max_rotation_step_deg = 3;
  return l;
}

TEST(CommandLimiter, PassesAStepInsideEveryLimitUnchanged) {
  CommandLimiter limiter(wide_box(), 0.15);
  const protocol::CommandFrame f = limiter.motion(step(3, -4, 1, 0.5, -0.25));
  EXPECT_EQ(f.flags, protocol::flag_motion);
  EXPECT_FLOAT_EQ(f.ddx_mm, 3);
  EXPECT_FLOAT_EQ(f.ddy_mm, -4);
  EXPECT_FLOAT_EQ(f.ddz_mm, 1);
  EXPECT_FLOAT_EQ(f.dtheta_x_deg, 0.5);
  EXPECT_FLOAT_EQ(f.dtheta_y_deg, -0.25);
  EXPECT_FLOAT_EQ(f.dz_mm, 1.5);
  EXPECT_FLOAT_EQ(f.move_time_s, 0.15f);
  EXPECT_FALSE(limiter.last_report().step_scaled);
  EXPECT_FALSE(limiter.last_report().rotation_clamped);
  EXPECT_FALSE(limiter.last_report().workspace_held);
}

TEST(CommandLimiter, ShortensALongStepKeepingItsDirection) {
  CommandLimiter limiter(wide_box(), 0.15);  // 20 mm < 250 mm/s * 0.15 s = 37.5 mm
  const protocol::CommandFrame f = limiter.motion(step(30, 40, 0));  // 50 mm -> 20 mm
  const double inside = 1.0 - CommandLimiter::float_margin;
  EXPECT_NEAR(f.ddx_mm, 12.0 * inside, 1e-5);
  EXPECT_NEAR(f.ddy_mm, 16.0 * inside, 1e-5);
  EXPECT_TRUE(limiter.last_report().step_scaled);
}

TEST(CommandLimiter, TheHardSpeedCapBindsAtShortCycles) {
  // At 4 ms, 250 mm/s is 1 mm per move, well inside the 20 mm step limit.
  CommandLimiter limiter(wide_box(), 0.004);
  const double inside = 1.0 - CommandLimiter::float_margin;
  // 250 mm/s over the move time as the frame carries it (a float).
  EXPECT_NEAR(limiter.max_translation_mm(), 250.0 * static_cast<double>(0.004f) * inside, 1e-12);
  const protocol::CommandFrame f = limiter.motion(step(0, 0.6, 0.8 * 3));  // |(0, 0.6, 2.4)|
  const double length = std::sqrt(0.6 * 0.6 + 2.4 * 2.4);
  EXPECT_NEAR(f.ddy_mm, 0.6 / length * inside, 1e-6);
  EXPECT_NEAR(f.ddz_mm, 2.4 / length * inside, 1e-6);
  const double speed = std::sqrt(f.ddy_mm * f.ddy_mm + f.ddz_mm * f.ddz_mm) / f.move_time_s;
  EXPECT_LE(speed, hard_speed_cap_mm_s * (1 + 1e-6));
}

TEST(CommandLimiter, AStepAtTheSpeedCapPassesTheRobotsOwnFloatCheck) {
  // rapid/ContourServer.mod: Sqrt(ddx^2 + ddy^2 + ddz^2) > MAX_SPEED_MM_S * move time rejects,
  // in RAPID's 32-bit num. A 250 mm/s step with a small ddz, at 20 ms, as the predictive law
  // sends at the cap: the robot once rejected it by a rounding.
  CommandLimits limits = wide_box();
  limits.max_step_mm = 5.0;
  CommandLimiter limiter(limits, 0.02);
  const protocol::CommandFrame f = limiter.motion(step(5.0, 0.0, 0.10864));
  const float length = std::sqrt(f.ddx_mm * f.ddx_mm + f.ddy_mm * f.ddy_mm + f.ddz_mm * f.ddz_mm);
  EXPECT_LE(length, 250.0f * f.move_time_s);
  EXPECT_LE(length, 5.0f);
  EXPECT_GT(length, 4.999f);  // and no more than a rounding shorter
  EXPECT_TRUE(limiter.last_report().step_scaled);
}

TEST(CommandLimiter, ClampsEachRotationOnItsOwn) {
  CommandLimiter limiter(wide_box(), 0.15);
  const protocol::CommandFrame f = limiter.motion(step(0, 0, 0, 7, -2));
  EXPECT_FLOAT_EQ(f.dtheta_x_deg, 3);
  EXPECT_FLOAT_EQ(f.dtheta_y_deg, -2);
  EXPECT_TRUE(limiter.last_report().rotation_clamped);
}

TEST(CommandLimiter, HoldsTranslationAtTheWorkspaceBoxUntilReconnection) {
  CommandLimits l = wide_box();
  l.workspace_x_mm = {-10, 10};
  CommandLimiter limiter(l, 0.15);
  EXPECT_FLOAT_EQ(limiter.motion(step(8, 0, 0)).ddx_mm, 8);
  const protocol::CommandFrame held = limiter.motion(step(8, 0, 0, 1, 0));  // x = 16: outside
  EXPECT_NEAR(held.ddx_mm, 2.0f, 1e-6f) << "shortened to the face at x = 10";
  EXPECT_FLOAT_EQ(held.dtheta_x_deg, 1) << "the rotation still goes through";
  EXPECT_TRUE(limiter.last_report().workspace_held);
  EXPECT_EQ(limiter.motion(step(8, 0, 0)).ddx_mm, 0.0f) << "held at the face";
  EXPECT_TRUE(limiter.last_report().workspace_held);
  limiter.robot_connected();  // the robot starts again from where it stands
  EXPECT_FLOAT_EQ(limiter.motion(step(8, 0, 0)).ddx_mm, 8);
  EXPECT_FALSE(limiter.last_report().workspace_held);
}

TEST(CommandLimiter, HoldAndStopFramesMoveNothing) {
  CommandLimiter limiter(wide_box(), 0.02);
  const protocol::CommandFrame hold = limiter.hold(-2.5);
  EXPECT_EQ(hold.flags, 0u);
  EXPECT_EQ(hold.ddx_mm, 0.0f);
  EXPECT_EQ(hold.dtheta_y_deg, 0.0f);
  EXPECT_FLOAT_EQ(hold.dz_mm, -2.5);
  EXPECT_FLOAT_EQ(hold.move_time_s, 0.02f);
  const protocol::CommandFrame stop = limiter.stop(1.0);
  EXPECT_EQ(stop.flags, protocol::flag_stop);
  EXPECT_EQ(stop.ddz_mm, 0.0f);
  EXPECT_FLOAT_EQ(stop.dz_mm, 1.0);
}

}  // namespace
}  // namespace contourd::safety
