// prediction::ToolPredictor on a robot whose execution the test writes down in closed form: the
// commands in flight (Smith-predictor style), a tilted plane ahead, the statuses that refuse.
#include "contourd/prediction/tool_predictor.hpp"

#include <gtest/gtest.h>

#include <vector>

#include <algorithm>
#include <cmath>

namespace contourd::prediction {
namespace {

const Mat3 down = rot_x(deg_to_rad(180.0));  // tool z = base -z, tool x = base x

PredictionParams enabled(double lag_s) {
  PredictionParams p;
  p.enabled = true;
  p.lag_source = LagSource::configured;
  p.lag_s = lag_s;
  // A tool whose end stops the readings below never come near (they are checked on their own).
  p.tool_stroke_mm = 50.0;
  p.tool_joint_range_deg = 60.0;
  return p;
}

ChainStep translation(double ddx, double ddz, double dz) {
  return ChainStep{ddx, 0.0, ddz, dz, 0.0, 0.0, true};
}

TEST(ToolPredictor, SaysWhyItCannotPredict) {
  ToolPredictor off(PredictionParams{});
  EXPECT_EQ(off.predict(Vec3::Zero()).status, PredictionStatus::off);

  ToolPredictor p(enabled(0.5));
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::no_robot_target);
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::history_short);
  p.observe(5.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::ok);
  p.reset();
  const ToolPrediction after_reset = p.predict(Vec3::Zero());
  EXPECT_EQ(after_reset.status, PredictionStatus::no_robot_target);
  EXPECT_STREQ(to_string(after_reset), "no_robot_target");
  // After a reset it starts again only from a status answering the newest command sent.
  p.command_sent(7, translation(0, 0, 1.0), 1.0);
  p.command_sent(8, translation(0, 0, 1.0), 1.1);
  p.robot_target(7, Vec3(0, 0, 5), down, 1.2);
  EXPECT_FALSE(p.chain().started());
  p.robot_target(8, Vec3(0, 0, 5), down, 1.3);
  EXPECT_TRUE(p.chain().started());
}

TEST(ToolPredictor, SubtractsTheCorrectionsStillInFlight) {
  // A floor at z = 0 and the tool 5 mm above it at mid stroke: the shaft reaches out 5 mm. A
  // correction of 3 mm down is sent and not yet executed (lag 0.5 s): the reading still says 5,
  // the prediction for the next command says 2.
  ToolPredictor p(enabled(0.5));
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  p.command_sent(1, translation(0, 3.0, 5.0), 0.1);
  p.robot_target(1, Vec3(0, 0, 5 - 5.0 - 3.0), down, 0.15);  // its TCP, 5 mm out, 3 mm down
  p.observe(5.0, 0.0, 0.0, 0.2);
  const ToolPrediction pr = p.predict(Vec3::Zero());
  ASSERT_TRUE(pr.ok()) << to_string(pr);
  EXPECT_NEAR(pr.dz_mm, 2.0, 1e-9);
  EXPECT_NEAR(pr.dz_end_mm, 2.0, 1e-9);
  EXPECT_NEAR(pr.theta_x_deg, 0.0, 1e-9);
  EXPECT_NEAR(pr.theta_y_deg, 0.0, 1e-9);
}

TEST(ToolPredictor, PredictsATiltedPlaneWhereTheCommandWillExecute) {
  // The plane z = x tan(5 deg); the tool, pointing down at z = 5, moves 10 mm along x every
  // 0.1 s; the robot executes the commanded path exactly 0.3 s late. Readings (conventions.hpp):
  // the pivot mid + R (0, 0, dz) on the plane, dz = 5 - x tan(a); the plate normal in the tool
  // frame R^T (-sin a, 0, cos a) = Ry(a) (0, 0, -1): theta_y = a.
  const double a = deg_to_rad(5.0), lag = 0.3, dt = 0.1;
  const auto commanded_x = [&](double t) { return std::clamp(t / dt, 0.0, 1e9) * 10.0; };
  ToolPredictor p(enabled(lag));
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  const int n = 12;
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    p.command_sent(static_cast<std::uint32_t>(k), translation(10.0, 0.0, 0.0), t);
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5), down, t);
    const double x_exec = commanded_x(t + 0.01 - lag);
    p.observe(5.0 - x_exec * std::tan(a), 0.0, rad_to_deg(a), t + 0.01);
  }
  const double x_end = 10.0 * n;
  const ToolPrediction at_end = p.predict(Vec3::Zero());
  ASSERT_TRUE(at_end.ok()) << to_string(at_end);
  EXPECT_NEAR(at_end.dz_mm, 5.0 - x_end * std::tan(a), 1e-6);
  EXPECT_NEAR(at_end.theta_y_deg, 5.0, 1e-6);
  EXPECT_NEAR(at_end.theta_x_deg, 0.0, 1e-6);
  // Ahead: from the newest contact (on the plane, made at x_e) along the plane to the end of the
  // path, (mid_end - q) . (cos a, 0, sin a).
  const double x_e = commanded_x(n * dt + 0.01 - lag);
  EXPECT_NEAR(at_end.ahead_mm,
              (x_end - x_e) * std::cos(a) + (5.0 - x_e * std::tan(a)) * std::sin(a), 1e-6);
  const ToolPrediction after_step = p.predict(Vec3(10.0, 0, 0));
  ASSERT_TRUE(after_step.ok());
  EXPECT_NEAR(after_step.dz_mm, 5.0 - (x_end + 10.0) * std::tan(a), 1e-6);
  EXPECT_NEAR(after_step.dz_end_mm, at_end.dz_mm, 1e-9);
}

TEST(ToolPredictor, RefusesHeightsNoSmoothSurfaceFits) {
  // A level floor under normals that say so, but heights that go up and down by 0.9 mm from one
  // contact to the next (less than a step, 1 mm): no smooth profile fits them, and the fit's
  // reason is the telemetry's.
  ToolPredictor p(enabled(0.3));
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  const double wave_mm[] = {0.0, 0.9, 1.8, 0.9};
  for (int k = 1; k <= 12; ++k) {
    const double t = 0.1 * k;
    p.command_sent(static_cast<std::uint32_t>(k), translation(10.0, 0.0, 0.0), t);
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5), down, t);
    p.observe(3.0 + wave_mm[k % 4], 0.0, 0.0, t + 0.01);
  }
  const ToolPrediction pr = p.predict(Vec3::Zero());
  EXPECT_EQ(pr.status, PredictionStatus::fit_refused);
  EXPECT_EQ(pr.fit, SurfaceFitStatus::poor_heights);
  EXPECT_STREQ(to_string(pr), "poor_heights");
  EXPECT_GT(pr.rms_residual_mm, 0.5);
}

TEST(ToolPredictor, StartsTheSurfaceOverAtAStep) {
  // The same floor with a 3 mm step down between two contacts whose normals both say level: a
  // height change no slope explains. The contacts before it are forgotten: the prediction after
  // it is the level floor 3 mm lower, exactly, from the contacts after it alone.
  ToolPredictor p(enabled(0.3));
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  for (int k = 1; k <= 12; ++k) {
    const double t = 0.1 * k;
    p.command_sent(static_cast<std::uint32_t>(k), translation(10.0, 0.0, 0.0), t);
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5), down, t);
    p.observe(k <= 6 ? 2.0 : 5.0, 0.0, 0.0, t + 0.01);
  }
  const ToolPrediction pr = p.predict(Vec3::Zero());
  ASSERT_TRUE(pr.ok()) << to_string(pr);
  EXPECT_NEAR(pr.dz_mm, 5.0, 1e-9);
  EXPECT_LT(pr.span_mm, 60.0);  // the contacts after the step only (6 of them, 50 mm)
}

TEST(ToolPredictor, AReadingNearAnEndStopIsNoSampleAndHandsTheLawBackForOneLag) {
  // A tool with a +-8 mm stroke and +-12 deg joints, margin 0.15: from 6.8 mm or 10.2 deg on, a
  // reading is at an end stop. It says nothing about the surface (the tool is not following it):
  // the law is the paper's until one lag (0.3 s) after the last such reading.
  PredictionParams params = enabled(0.3);
  params.tool_stroke_mm = 8.0;
  params.tool_joint_range_deg = 12.0;
  params.end_stop_margin = 0.15;
  ToolPredictor p(params);
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  double t = 0.0;
  const auto cycle = [&](int k, double dz, double theta_y) {
    t = 0.1 * k;
    p.command_sent(static_cast<std::uint32_t>(k), translation(10.0, 0.0, 0.0), t);
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5), down, t);
    p.observe(dz, 0.0, theta_y, t + 0.01);
  };
  for (int k = 1; k <= 6; ++k) cycle(k, 2.0, 0.0);
  ASSERT_TRUE(p.predict(Vec3::Zero()).ok());
  cycle(7, 6.9, 0.0);  // the shaft at its end stop
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::end_stop);
  EXPECT_STREQ(to_string(p.predict(Vec3::Zero())), "end_stop");
  for (int k = 8; k <= 10; ++k) {  // 0.1 to 0.3 s after it: still
    cycle(k, 2.0, 0.0);
    EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::end_stop) << k;
  }
  cycle(11, 2.0, 0.0);  // 0.4 s after it: the contacts since
  const ToolPrediction after = p.predict(Vec3::Zero());
  ASSERT_TRUE(after.ok()) << to_string(after);
  EXPECT_NEAR(after.dz_mm, 2.0, 1e-9);
  cycle(12, 2.0, -10.3);  // a joint at its end stop: the same
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::end_stop);
  cycle(13, 2.0, 10.1);  // short of it: a sample (the fit refuses what it cannot fit, or not)
  cycle(14, 2.0, 0.0);
  EXPECT_EQ(p.predict(Vec3::Zero()).status, PredictionStatus::end_stop);  // 12 was 0.2 s ago
}

TEST(ToolPredictor, MeasuresTheLagFromThePathFramesAndAddsTheServos) {
  // The tilted-plane run above with lag_source robot: the planner reports, with every status,
  // where the commanded path was 0.25 s before (its TCP with the newest tool, dz 2 mm); the
  // servos add 0.05 s. While the planner is still at the start, the lag is at least the time
  // since the path left it; once it is on the path, 0.25 + 0.05 s, and the prediction is the
  // configured-lag one's, exactly.
  PredictionParams params;
  params.enabled = true;
  params.lag_source = LagSource::robot;
  params.servo_lag_s = 0.05;
  const double a = deg_to_rad(5.0), planner_lag = 0.25, dt = 0.1;
  const auto commanded_x = [&](double t) { return std::clamp(t / dt, 0.0, 1e9) * 10.0; };
  ToolPredictor p(params);
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  EXPECT_LT(p.lag_s(), 0.0);
  std::vector<double> lags;
  const int n = 12;
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    p.command_sent(static_cast<std::uint32_t>(k), ChainStep{10.0, 0, 0, 2.0, 0, 0, true}, t);
    // The status: the target after command k, its TCP 2 mm beyond the mid point (tool down).
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5 - 2.0), down, t);
    p.robot_path(static_cast<std::uint32_t>(k), Vec3(commanded_x(t - planner_lag), 0, 5 - 2.0),
                 down, t);
    const double x_exec = commanded_x(t + 0.01 - 0.3);
    p.observe(5.0 - x_exec * std::tan(a), 0.0, rad_to_deg(a), t + 0.01);
    lags.push_back(p.lag_s());
  }
  // k = 1, 2: the planner at the start, which the path left at t = 0: at least 0.1 and 0.2 s.
  EXPECT_NEAR(lags[0], 0.1 + 0.05, 1e-12);
  EXPECT_NEAR(lags[1], 0.2 + 0.05, 1e-12);
  for (int k = 3; k <= n; ++k) EXPECT_NEAR(lags[k - 1], 0.3, 1e-9) << "k " << k;
  EXPECT_EQ(p.lag_estimate().count(), LagEstimate::window);
  EXPECT_NEAR(p.lag_s(), 0.3, 1e-12);
  const ToolPrediction at_end = p.predict(Vec3::Zero());
  ASSERT_TRUE(at_end.ok()) << to_string(at_end);
  EXPECT_NEAR(at_end.lag_s, 0.3, 1e-12);
  EXPECT_NEAR(at_end.dz_mm, 5.0 - 10.0 * n * std::tan(a), 1e-6);
  EXPECT_NEAR(at_end.theta_y_deg, 5.0, 1e-6);
  // A reset (a stop, a reconnect) empties the robot's look-ahead: the lag is measured again.
  p.reset();
  EXPECT_LT(p.lag_s(), 0.0);
}

TEST(ToolPredictor, PlacesEachContactWhereThePathFramesSayTheToolStood) {
  // The robot's look-ahead fills: its planner lags the commanded path by 0.1 s + 0.2 t, so no
  // one lag places the contacts (the median of the lags measured runs behind a growing lag). The
  // tool stands where the planner stood servo_lag_s before the reading: from the path frames,
  // each contact is placed exactly, and the tilted plane is predicted exactly at the end of the
  // commanded path.
  PredictionParams params;
  params.enabled = true;
  params.lag_source = LagSource::robot;
  params.servo_lag_s = 0.05;
  const double a = deg_to_rad(5.0), dt = 0.1;
  const auto commanded_x = [&](double t) { return std::max(t, 0.0) / dt * 10.0; };
  const auto planner_x = [&](double t) { return commanded_x(t - (0.1 + 0.2 * t)); };
  ToolPredictor p(params);
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  const int n = 16;
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    p.command_sent(static_cast<std::uint32_t>(k), ChainStep{10.0, 0, 0, 2.0, 0, 0, true}, t);
    p.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5 - 2.0), down, t);
    p.robot_path(static_cast<std::uint32_t>(k), Vec3(planner_x(t), 0, 5 - 2.0), down, t);
    // From k = 3 on the planner has left the start (0.3 - 0.16 > 0) in both frames around the
    // reading's pose: the track between them is the planner's, exactly.
    if (k < 3) continue;
    const double x_exec = planner_x(t + 0.01 - params.servo_lag_s);
    p.observe(5.0 - x_exec * std::tan(a), 0.0, rad_to_deg(a), t + 0.01);
  }
  const ToolPrediction at_end = p.predict(Vec3::Zero());
  ASSERT_TRUE(at_end.ok()) << to_string(at_end);
  EXPECT_NEAR(at_end.dz_mm, 5.0 - 10.0 * n * std::tan(a), 1e-6);
  EXPECT_NEAR(at_end.theta_y_deg, 5.0, 1e-6);
  // The same run with the lag configured as the last one measured (a lag, not the track): the
  // contacts taken while the lag grew are misplaced, and so is the prediction.
  PredictionParams configured = params;
  configured.lag_source = LagSource::configured;
  configured.lag_s = p.lag_s();
  ToolPredictor q(configured);
  q.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    q.command_sent(static_cast<std::uint32_t>(k), ChainStep{10.0, 0, 0, 2.0, 0, 0, true}, t);
    q.robot_target(static_cast<std::uint32_t>(k), Vec3(10.0 * k, 0, 5 - 2.0), down, t);
    if (k < 3) continue;
    const double x_exec = planner_x(t + 0.01 - params.servo_lag_s);
    q.observe(5.0 - x_exec * std::tan(a), 0.0, rad_to_deg(a), t + 0.01);
  }
  const ToolPrediction by_lag = q.predict(Vec3::Zero());
  ASSERT_TRUE(by_lag.ok()) << to_string(by_lag);
  EXPECT_GT(std::abs(by_lag.dz_mm - (5.0 - 10.0 * n * std::tan(a))), 0.1);
}

TEST(ToolPredictor, SaysLagUnmeasuredWithoutPathFrames) {
  PredictionParams params;
  params.enabled = true;  // lag_source robot, the default
  ToolPredictor p(params);
  p.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  p.observe(5.0, 0.0, 0.0, 0.1);
  const ToolPrediction pr = p.predict(Vec3::Zero());
  EXPECT_EQ(pr.status, PredictionStatus::lag_unmeasured);
  EXPECT_STREQ(to_string(pr), "lag_unmeasured");
}

}  // namespace
}  // namespace contourd::prediction
