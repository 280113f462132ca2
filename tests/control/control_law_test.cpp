#include "contourd/control/control_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace contourd::control {
namespace {

constexpr double period = 0.15;

AxisGains p_gains(double P) {
  AxisGains g;
  for (PidParams* k : {&g.dz, &g.theta_x, &g.theta_y}) {
    k->P = P;
    k->integral_limit = 10;
    k->output_limit = 50;
  }
  return g;
}

MotionParams motion(Mode mode) {
  MotionParams m;
  m.mode = mode;
  m.v_max_mm_s = 100;
  m.dz_max_mm = 10;
  m.theta_x_max_deg = 20;
  m.theta_y_max_deg = 20;
  m.joystick_deadzone = 0.0;
  return m;
}

ControlInput stick(double jx, double jy, bool button, double dz, double tx, double ty) {
  return ControlInput{jx, jy, button, dz, tx, ty, {}};
}

TEST(ControlLaw, SharedModeHandComputedFlatPlate) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  // ddz = 0.5*2 = 1; s = 1 - 2/10 = 0.8; v = (100,0,0); w = (0,0,1) + 0.15*0.8*v = (12, 0, 1)
  const ControlOutput c = sup.step(stick(1, 0, true, 2, 0, 0));
  EXPECT_NEAR(c.ddx_mm, 12.0, 1e-12);
  EXPECT_NEAR(c.ddy_mm, 0.0, 1e-12);
  EXPECT_NEAR(c.ddz_mm, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.dz_mm, 2.0);
  EXPECT_DOUBLE_EQ(c.dtheta_x_deg, 0.0);
  EXPECT_DOUBLE_EQ(c.s, 0.8);
  EXPECT_DOUBLE_EQ(c.speed_mm_s, 80.0);
  EXPECT_DOUBLE_EQ(c.move_time_s, period);
  EXPECT_EQ(c.mode, Mode::shared);
  EXPECT_EQ(c.authority, Authority::operator_);
}

TEST(ControlLaw, SharedModeHandComputedTiltedPlate) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  // theta_y = 10: dtheta_y = 5; s = 0.8 * (1 - 10/20) = 0.4; v = 100*(cos10, 0, -sin10)
  const ControlOutput c = sup.step(stick(1, 0, true, 2, 0, 10));
  const double c10 = std::cos(deg_to_rad(10)), s10 = std::sin(deg_to_rad(10));
  EXPECT_NEAR(c.ddx_mm, 6.0 * c10, 1e-12);
  EXPECT_NEAR(c.ddy_mm, 0.0, 1e-12);
  EXPECT_NEAR(c.ddz_mm, 1.0 - 6.0 * s10, 1e-12);
  EXPECT_DOUBLE_EQ(c.dtheta_y_deg, 5.0);
  EXPECT_DOUBLE_EQ(c.s, 0.4);
  EXPECT_TRUE(c.u_next.isApprox(tool_rotation(0, 5) * tool_axis(), 1e-12));
}

TEST(ControlLaw, ReleasedEnablingButtonStopsTangentialMotionButKeepsCompensating) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  const ControlOutput c = sup.step(stick(1, 1, false, 2, 4, 0));
  EXPECT_DOUBLE_EQ(c.ddx_mm, 0.0);
  EXPECT_DOUBLE_EQ(c.ddy_mm, 0.0);
  EXPECT_DOUBLE_EQ(c.ddz_mm, 1.0);
  EXPECT_DOUBLE_EQ(c.dtheta_x_deg, 2.0);
  EXPECT_DOUBLE_EQ(c.speed_mm_s, 0.0);
}

TEST(ControlLaw, CentredStickGivesZeroVelocity) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  const ControlOutput c = sup.step(stick(0, 0, true, 0, 0, 0));
  EXPECT_EQ(c.ddx_mm, 0.0);
  EXPECT_EQ(c.ddy_mm, 0.0);
  EXPECT_EQ(c.ddz_mm, 0.0);
  EXPECT_FALSE(std::isnan(c.speed_mm_s));
}

TEST(ControlLaw, ProgrammedModeIgnoresTheStickAndButtonStops) {
  MotionParams m = motion(Mode::programmed);
  m.programmed_direction_deg = 90;  // along +y
  m.programmed_speed_mm_s = 75;
  ControlLaw sup(p_gains(0.5), m, period);
  const ControlOutput c = sup.step(stick(1, 0, false, 0, 0, 0));
  EXPECT_NEAR(c.ddx_mm, 0.0, 1e-12);
  EXPECT_NEAR(c.ddy_mm, 0.15 * 75, 1e-12);
  EXPECT_DOUBLE_EQ(c.speed_mm_s, 75);
  const ControlOutput stopped = sup.step(stick(0, 0, true, 0, 0, 0));
  EXPECT_DOUBLE_EQ(stopped.speed_mm_s, 0.0);
}

TEST(ControlLaw, ManualModeDoesNotCompensate) {
  ControlLaw sup(p_gains(0.5), motion(Mode::manual), period);
  const ControlOutput c = sup.step(stick(0.5, 0, true, 5, 10, -10));
  EXPECT_DOUBLE_EQ(c.dtheta_x_deg, 0.0);
  EXPECT_DOUBLE_EQ(c.dtheta_y_deg, 0.0);
  // Moves in the tool's own x-y plane at full priority: 0.15 * 0.5 * 100 = 7.5 mm along x.
  EXPECT_NEAR(c.ddx_mm, 7.5, 1e-12);
  EXPECT_NEAR(c.ddz_mm, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.s, 1.0);
}

TEST(ControlLaw, TradedModeHandsOverWithHysteresis) {
  MotionParams m = motion(Mode::traded);
  m.traded_take_over_below = 0.3;
  m.traded_hand_back_above = 0.7;
  ControlLaw sup(p_gains(0.5), m, period);
  ControlOutput c = sup.step(stick(1, 0, true, 0, 0, 0));  // s = 1
  EXPECT_EQ(c.authority, Authority::operator_);
  EXPECT_GT(c.speed_mm_s, 0.0);
  c = sup.step(stick(1, 0, true, 8, 0, 0));  // s = 0.2 < 0.3: computer takes over
  EXPECT_EQ(c.authority, Authority::computer);
  EXPECT_TRUE(c.authority_changed);
  EXPECT_DOUBLE_EQ(c.speed_mm_s, 0.0);
  EXPECT_DOUBLE_EQ(c.ddx_mm, 0.0);
  EXPECT_DOUBLE_EQ(c.ddz_mm, 4.0);           // still compensating
  c = sup.step(stick(1, 0, true, 5, 0, 0));  // s = 0.5: inside the hysteresis band, keeps it
  EXPECT_EQ(c.authority, Authority::computer);
  EXPECT_FALSE(c.authority_changed);
  c = sup.step(stick(1, 0, true, 2, 0, 0));  // s = 0.8 > 0.7: hands back
  EXPECT_EQ(c.authority, Authority::operator_);
  EXPECT_TRUE(c.authority_changed);
  EXPECT_NEAR(c.speed_mm_s, 80.0, 1e-12);
}

TEST(ControlLaw, SharedModeNeverTradesAuthority) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  const ControlOutput c = sup.step(stick(1, 0, true, 9.9, 0, 0));
  EXPECT_EQ(c.authority, Authority::operator_);
  EXPECT_NEAR(c.s, 0.01, 1e-12);
}

TEST(ControlLaw, FullDeflectionIsTheConfiguredMaximumSpeed) {
  MotionParams m = motion(Mode::shared);
  m.v_max_mm_s = 120;  // the safety room caps what reaches the robot, not the control law
  ControlLaw sup(p_gains(0.5), m, period);
  const ControlOutput c = sup.step(stick(1, 1, true, 0, 0, 0));
  EXPECT_NEAR(c.speed_mm_s, 120.0, 1e-9);
}

TEST(ControlLaw, NonFiniteReadingStopsTangentialMotion) {
  ControlLaw sup(p_gains(0.5), motion(Mode::shared), period);
  const ControlOutput c =
      sup.step(stick(1, 0, true, std::numeric_limits<double>::quiet_NaN(), 0, 0));
  EXPECT_EQ(c.s, 0.0);
  EXPECT_EQ(c.speed_mm_s, 0.0);
  EXPECT_EQ(c.ddz_mm, 0.0);
}

TEST(ControlLaw, ModeChangeResetsControllers) {
  AxisGains g = p_gains(0.0);
  g.dz.I = 1.0;
  ControlLaw sup(g, motion(Mode::shared), period);
  for (int i = 0; i < 5; ++i) sup.step(stick(0, 0, false, 1, 0, 0));
  sup.set_motion(motion(Mode::traded));
  // The integral started from zero again: one step of I*e*dt.
  const ControlOutput c = sup.step(stick(0, 0, false, 1, 0, 0));
  EXPECT_NEAR(c.ddz_mm, 1.0 * 1.0 * period, 1e-12);
}

TEST(ControlLaw, SetpointsMoveTheErrorWithoutKick) {
  AxisGains g = p_gains(0.5);
  g.dz.D = 1.0;
  ControlLaw sup(g, motion(Mode::shared), period);
  sup.step(stick(0, 0, false, 0, 0, 0));
  sup.set_setpoints(4.0, 0, 0);
  const ControlOutput c = sup.step(stick(0, 0, false, 0, 0, 0));
  EXPECT_DOUBLE_EQ(c.ddz_mm, -2.0);  // P * (0 - 4), no derivative kick
  EXPECT_DOUBLE_EQ(c.s, 0.6);        // |e| = 4 of 10
}

// ---- the predictive mode ----

PredictionParams predictive() {
  PredictionParams p;
  p.enabled = true;
  p.gain = 0.5;
  p.lag_s = 0.75;
  p.horizon_start_mm = 50.0;
  p.horizon_min_mm = 10.0;
  p.horizon_max_mm = 150.0;
  p.horizon_growth_mm_s = 10.0;
  p.measured_free_scale = 1.5;
  p.measured_stop_scale = 2.5;
  return p;
}

ControlInput predicted(ControlInput in, double dz, double tx, double ty, double dz_end,
                       double tx_end, double ty_end, double ahead_mm = 0.0) {
  PredictedReadings p;
  p.dz_mm = dz;
  p.theta_x_deg = tx;
  p.theta_y_deg = ty;
  p.dz_end_mm = dz_end;
  p.theta_x_end_deg = tx_end;
  p.theta_y_end_deg = ty_end;
  p.ahead_mm = ahead_mm;
  p.lag_s = 0.75;  // the lag the predictor used
  in.prediction = p;
  return in;
}

TEST(ControlLaw, WithoutAnOkPredictionThePredictiveModeIsThePapersLaw) {
  ControlLaw paper(p_gains(0.3), motion(Mode::shared), period);
  ControlLaw law(p_gains(0.3), motion(Mode::shared), period, predictive());
  ControlInput in = stick(0.5, 0.2, true, 1.0, 2.0, -3.0);
  in.prediction = std::nullopt;  // no ok prediction: the model gives the law no readings
  const ControlOutput a = paper.step(stick(0.5, 0.2, true, 1.0, 2.0, -3.0));
  const ControlOutput b = law.step(in);
  EXPECT_FALSE(b.predicted);
  EXPECT_DOUBLE_EQ(a.ddz_mm, b.ddz_mm);
  EXPECT_DOUBLE_EQ(a.dtheta_x_deg, b.dtheta_x_deg);
  EXPECT_DOUBLE_EQ(a.dtheta_y_deg, b.dtheta_y_deg);
  EXPECT_DOUBLE_EQ(a.s, b.s);
  EXPECT_DOUBLE_EQ(a.ddx_mm, b.ddx_mm);
}

TEST(ControlLaw, PredictiveCorrectionsAreTheStepsChangeAndTheGainOfWhatIsInFlight) {
  // Predicted after this step: dz 1.2, theta_x 0.4, theta_y -2.0; at the end of the path now:
  // 1.0, 0.5, -1.0. Correction = after - (1 - gain) * end: 0.7, 0.15, -1.5.
  ControlLaw law(p_gains(0.3), motion(Mode::shared), period, predictive());
  const ControlOutput o =
      law.step(predicted(stick(0, 0, true, 0.2, 0.1, -0.3), 1.2, 0.4, -2.0, 1.0, 0.5, -1.0));
  ASSERT_TRUE(o.predicted);
  EXPECT_NEAR(o.ddz_mm, 0.7, 1e-12);
  EXPECT_NEAR(o.dtheta_x_deg, 0.15, 1e-12);
  EXPECT_NEAR(o.dtheta_y_deg, -1.5, 1e-12);
  EXPECT_NEAR(o.s, 1.0, 1e-12);  // nothing clipped, measured errors small, standing still
  // The PIDs ran on the measured errors all the same (their terms stay current).
  EXPECT_NEAR(o.pid_dz.error, 0.2, 1e-12);
}

TEST(ControlLaw, PredictiveMotionPriorityCountsWhatTheOutputLimitKeepsBack) {
  AxisGains g = p_gains(0.3);
  g.dz.output_limit = 1.0;
  ControlLaw law(g, motion(Mode::shared), period, predictive());
  // dz wants 4 mm (all of it this step's: nothing left at the end of the path), gets 1: 3 mm
  // remain of dz_max 10 -> s = 0.7.
  const ControlOutput o =
      law.step(predicted(stick(0, 0, true, 0.0, 0.0, 0.0), 4.0, 0.0, 0.0, 0.0, 0.0, 0.0));
  EXPECT_NEAR(o.ddz_mm, 1.0, 1e-12);
  EXPECT_NEAR(o.s, 0.7, 1e-12);
}

TEST(ControlLaw, PredictiveMotionPrioritySlowsOnlyForLargeMeasuredErrors) {
  // Measured theta_y 20 deg with theta_y_max 20: free up to 1.5 x 20 = 30, so no slowing;
  // 40 deg: (2.5 x 20 - 40) / (1 x 20) = 0.5 (and the horizon shrinks; standing still here).
  ControlLaw law(p_gains(0.3), motion(Mode::shared), period, predictive());
  EXPECT_NEAR(law.step(predicted(stick(0, 0, true, 0, 0, 20.0), 0, 0, 0, 0, 0, 0)).s, 1.0, 1e-12);
  EXPECT_NEAR(law.step(predicted(stick(0, 0, true, 0, 0, 40.0), 0, 0, 0, 0, 0, 0)).s, 0.5, 1e-12);
}

TEST(ControlLaw, PredictiveSpeedKeepsTheCommandWithinTheBlindHorizon) {
  // Full stick, 100 mm/s: the command would execute 100 x (0.75 + 0.15) = 90 mm beyond the
  // newest contact; the horizon starts at 50 mm and, on a surface that has not turned, does not
  // grow (a flat lead-in is no licence): s = 50 / 90.
  ControlLaw law(p_gains(0.3), motion(Mode::shared), period, predictive());
  const ControlOutput o =
      law.step(predicted(stick(1, 0, true, 0, 0, 0), 0, 0, 0, 0, 0, 0, /*ahead_mm=*/80.0));
  EXPECT_NEAR(o.s, 50.0 / 90.0, 1e-9);
  EXPECT_NEAR(o.speed_mm_s, 100.0 * 50.0 / 90.0, 1e-9);
  // Seen turning at 0.05 deg/mm, it grows 10 mm/s x 0.15 s in this error-free cycle: 51.5 mm.
  ControlInput turned = predicted(stick(1, 0, true, 0, 0, 0), 0, 0, 0, 0, 0, 0, 80.0);
  turned.prediction->curvature_seen_per_mm = deg_to_rad(0.05);
  ControlLaw grown(p_gains(0.3), motion(Mode::shared), period, predictive());
  EXPECT_NEAR(grown.step(turned).s, 51.5 / 90.0, 1e-9);
}

TEST(ControlLaw, PredictiveSpeedKeepsACurvatureChangeWithinItsError) {
  // A turn rate changing at 0.004 deg/mm per mm (the fastest seen) leaves the normal
  // 0.002 d^2 deg off after d: within 6 deg for d = sqrt(2 x 6 / 0.004) = 54.8 mm. At 100 mm/s
  // the command executes 90 mm ahead; the horizon allows 50: s = 50 / 90 x 54.8 / 90.
  ControlInput in = predicted(stick(1, 0, true, 0, 0, 0), 0, 0, 0, 0, 0, 0, 80.0);
  in.prediction->curvature_change_per_mm2 = deg_to_rad(0.004);
  ControlLaw law(p_gains(0.3), motion(Mode::shared), period, predictive());
  EXPECT_NEAR(law.step(in).s, 50.0 / 90.0 * std::sqrt(2.0 * 6.0 / 0.004) / 90.0, 1e-9);
}

}  // namespace
}  // namespace contourd::control
