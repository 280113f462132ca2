// prediction::PlannerTrack: the robot's path planner between its path frames; hand-computed poses.
#include "contourd/prediction/planner_track.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace contourd::prediction {
namespace {

ChainPose pose(double x_mm, double turn_deg) {
  ChainPose p;
  p.mid_mm = Vec3(x_mm, 0.0, 0.0);
  p.rot = rot_y(deg_to_rad(turn_deg));
  return p;
}

double turn_deg_of(const ChainPose& p) { return rad_to_deg(Eigen::AngleAxisd(p.rot).angle()); }

TEST(PlannerTrack, InterpolatesBetweenTheFramesAroundATime) {
  PlannerTrack track;
  track.add(pose(0.0, 0.0), 1.0);
  track.add(pose(10.0, 4.0), 1.2);
  track.add(pose(30.0, 4.0), 1.4);
  ChainPose out;
  double turn_deg_s = -1.0;
  ASSERT_TRUE(track.at(1.05, 0.0, out, turn_deg_s));
  EXPECT_NEAR(out.mid_mm.x(), 2.5, 1e-12);
  EXPECT_NEAR(turn_deg_of(out), 1.0, 1e-9);  // slerp: a quarter of the 4 deg
  EXPECT_NEAR(turn_deg_s, 20.0, 1e-9);       // 4 deg in 0.2 s
  ASSERT_TRUE(track.at(1.3, 0.0, out, turn_deg_s));
  EXPECT_NEAR(out.mid_mm.x(), 20.0, 1e-12);
  EXPECT_NEAR(turn_deg_s, 0.0, 1e-9);
  ASSERT_TRUE(track.at(1.4, 0.0, out));  // the newest itself
  EXPECT_NEAR(out.mid_mm.x(), 30.0, 1e-12);
}

TEST(PlannerTrack, CarriesTheNewestPairOnForAtMostAheadS) {
  PlannerTrack track;
  track.add(pose(0.0, 0.0), 0.0);
  track.add(pose(10.0, 0.0), 0.1);
  ChainPose out;
  ASSERT_TRUE(track.at(0.13, 0.05, out));
  EXPECT_NEAR(out.mid_mm.x(), 13.0, 1e-9);
  EXPECT_FALSE(track.at(0.16, 0.05, out));   // too far beyond what the robot said
  EXPECT_FALSE(track.at(-0.01, 0.05, out));  // before the oldest frame kept
}

TEST(PlannerTrack, KeepsTheNewestFramesAndRefusesTimesThatDoNotAdvance) {
  PlannerTrack track;
  ChainPose out;
  EXPECT_FALSE(track.at(0.0, 1.0, out));  // nothing yet
  for (int k = 0; k < 6; ++k) track.add(pose(10.0 * k, 0.0), 0.1 * k);
  EXPECT_EQ(track.count(), PlannerTrack::capacity);
  EXPECT_FALSE(track.at(0.15, 0.0, out));  // older than the oldest kept (0.2 s)
  ASSERT_TRUE(track.at(0.25, 0.0, out));
  EXPECT_NEAR(out.mid_mm.x(), 25.0, 1e-9);
  track.add(pose(999.0, 0.0), 0.5);  // not later than the newest: ignored
  track.add(pose(999.0, 0.0), std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(track.at(0.5, 0.0, out));
  EXPECT_NEAR(out.mid_mm.x(), 50.0, 1e-9);
  track.clear();
  EXPECT_FALSE(track.at(0.5, 0.0, out));
}

TEST(PlannerTrack, OneFrameIsItsOwnPoseOnly) {
  PlannerTrack track;
  track.add(pose(7.0, 0.0), 2.0);
  ChainPose out;
  double turn_deg_s = -1.0;
  ASSERT_TRUE(track.at(2.0, 0.1, out, turn_deg_s));
  EXPECT_NEAR(out.mid_mm.x(), 7.0, 1e-12);
  EXPECT_EQ(turn_deg_s, 0.0);
  EXPECT_FALSE(track.at(2.05, 0.1, out));  // nothing to carry on
}

}  // namespace
}  // namespace contourd::prediction
