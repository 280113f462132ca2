// prediction::CommandChain: the RAPID module's target chain (rapid/ContourServer.mod HandleCommand)
// on hand-computed steps, its anchoring to status frames, and the commanded path in time.
#include "contourd/prediction/command_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace contourd::prediction {
namespace {

ChainStep motion(double ddx, double ddy, double ddz, double dz, double rx = 0, double ry = 0) {
  return ChainStep{ddx, ddy, ddz, dz, rx, ry, true};
}

/// A pose at (x, y, z) with the base frame's orientation.
ChainPose at(double x, double y, double z) { return ChainPose{Vec3(x, y, z), Mat3::Identity()}; }

void expect_vec(const Vec3& got, const Vec3& want, double tol = 1e-9) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

TEST(CommandChain, ATranslationMovesTheMidPointInTheToolFrame) {
  // Tool pointing down (x along base x, y and z reversed): ddz +2 moves down 2 mm.
  const Mat3 down = rot_x(deg_to_rad(180.0));
  const ChainPose p = apply_step(ChainPose{Vec3(10, 20, 30), down}, motion(1, 2, 2, 4.0));
  expect_vec(p.mid_mm, Vec3(11, 18, 28));
  EXPECT_TRUE(p.rot.isApprox(down, 1e-12));
}

TEST(CommandChain, ARotationTurnsAboutTheTcpAtTheCommandedExtension) {
  // dz 10: the TCP is 10 mm beyond the mid point and stays where it is while the tool turns
  // 90 deg about x: mid' = TCP - Rx(90) (0, 0, 10) = (0, 0, 10) - (0, -10, 0).
  const ChainPose p = apply_step(ChainPose{}, motion(0, 0, 0, 10.0, 90.0, 0.0));
  expect_vec(p.mid_mm, Vec3(0, 10, 10));
  expect_vec(p.rot * Vec3(0, 0, 1), Vec3(0, -1, 0));
}

TEST(CommandChain, RedefiningTheTcpAloneMovesNothing) {
  const ChainPose from{Vec3(1, 2, 3), rot_y(0.3)};
  const ChainPose p = apply_step(from, motion(0, 0, 0, 6.5));
  expect_vec(p.mid_mm, from.mid_mm);
}

TEST(CommandChain, AStepWithoutMotionLeavesTheTarget) {
  const ChainPose from{Vec3(1, 2, 3), rot_y(0.3)};
  ChainStep hold = motion(5, 5, 5, 2, 1, 1);
  hold.motion = false;
  const ChainPose p = apply_step(from, hold);
  expect_vec(p.mid_mm, from.mid_mm);
}

TEST(CommandChain, AStatusTcpIsTheMidPointPlusTheExtension) {
  const Mat3 r = rot_x(deg_to_rad(180.0));
  const ChainPose p = pose_from_tcp(Vec3(0, 0, -7), r, 2.0);  // tool z = base -z
  expect_vec(p.mid_mm, Vec3(0, 0, -5));
}

TEST(CommandChain, TheCommandedPathIsInterpolatedBetweenCommands) {
  CommandChain chain;
  ChainPose out;
  EXPECT_FALSE(chain.at(0.0, out));  // not started
  chain.start(ChainPose{}, 1.0);
  chain.sent(1, motion(10, 0, 0, 0), 2.0);
  chain.sent(2, motion(10, 0, 0, 0), 3.0);
  ASSERT_TRUE(chain.at(0.5, out));  // before the start: the robot stood at the start pose
  expect_vec(out.mid_mm, Vec3(0, 0, 0));
  ASSERT_TRUE(chain.at(1.5, out));
  expect_vec(out.mid_mm, Vec3(5, 0, 0));
  ASSERT_TRUE(chain.at(2.75, out));
  expect_vec(out.mid_mm, Vec3(17.5, 0, 0));
  ASSERT_TRUE(chain.at(9.0, out));  // after the newest: the newest target
  expect_vec(out.mid_mm, Vec3(20, 0, 0));
  expect_vec(chain.end().mid_mm, Vec3(20, 0, 0));
}

TEST(CommandChain, AStatusReanchorsTheChainAndTimesTheCommandWhenTaken) {
  CommandChain chain;
  chain.start(ChainPose{}, 0.0);
  chain.sent(1, motion(10, 0, 0, 2.0), 1.0);
  chain.sent(2, motion(0, 10, 0, 2.0), 2.0);
  // The robot says where command 1 took it (its TCP, 2 mm out along z), and took it at 1.5 s.
  ASSERT_TRUE(chain.anchor(1, Vec3(10.5, 0, 2), Mat3::Identity(), 1.5));
  expect_vec(chain.end().mid_mm, Vec3(10.5, 10, 0));  // command 2 replayed on top of it
  ChainPose out;
  ASSERT_TRUE(chain.at(1.5, out));
  expect_vec(out.mid_mm, Vec3(10.5, 0, 0));
  ASSERT_TRUE(chain.at(0.75, out));  // half way from the start (0 s) to 1.5 s
  expect_vec(out.mid_mm, Vec3(5.25, 0, 0));
  EXPECT_FALSE(chain.anchor(7, Vec3::Zero(), Mat3::Identity(), 3.0));  // never sent
  // A status never moves a command before the previous one: taken "at 1.0 s", command 2 is
  // timed at 1.5 s with command 1, and the path jumps there.
  ASSERT_TRUE(chain.anchor(2, Vec3(10.5, 10, 2), Mat3::Identity(), 1.0));
  ASSERT_TRUE(chain.at(1.5, out));
  expect_vec(out.mid_mm, Vec3(10.5, 0, 0));
  ASSERT_TRUE(chain.at(1.5001, out));
  expect_vec(out.mid_mm, Vec3(10.5, 10, 0));
}

TEST(CommandChain, KeepsTheNewestCommandsWhenFull) {
  CommandChain chain;
  chain.start(ChainPose{}, 0.0);
  const auto n = static_cast<int>(CommandChain::capacity) + 10;
  for (int i = 1; i <= n; ++i) chain.sent(static_cast<std::uint32_t>(i), motion(1, 0, 0, 0), i);
  EXPECT_EQ(chain.size(), CommandChain::capacity);
  expect_vec(chain.end().mid_mm, Vec3(n, 0, 0));
  ChainPose out;
  ASSERT_TRUE(chain.at(1.0, out));  // before the oldest kept: where the path was then known
  expect_vec(out.mid_mm, Vec3(10, 0, 0));
  chain.clear();
  EXPECT_FALSE(chain.started());
  EXPECT_FALSE(chain.at(5.0, out));
}

// Identity orientation: tool frame = base frame. Start at the origin at t = 0; commands of +10 mm
// in x at t = 1, 2, 3 (sent; no status re-times them): the path reaches x = 10 at 1 s, 20 at 2 s,
// 30 at 3 s.
CommandChain straight_chain() {
  CommandChain c;
  c.start(ChainPose{}, 0.0);
  for (std::uint32_t k = 1; k <= 3; ++k) c.sent(k, motion(10, 0, 0, 2.0), static_cast<double>(k));
  return c;
}

TEST(CommandChain, LocatesAPlannedPoseAtTheTimeThePathPassedIt) {
  const CommandChain c = straight_chain();
  // x = 14 lies 0.4 along the piece from x = 10 (t = 1 s) to 20 (t = 2 s): t = 1.4 s, and the
  // 3 mm off the line is the miss.
  const PathFix f = c.locate(at(14, 3, 0), 5.0, 0.5, 5.0);
  ASSERT_TRUE(f.found);
  EXPECT_NEAR(f.t_s, 1.4, 1e-12);
  EXPECT_NEAR(f.miss_mm, 3.0, 1e-12);
  // A junction between two moving pieces is a time like any other.
  const PathFix j = c.locate(at(20, 0, 0), 5.0, 0.5, 5.0);
  ASSERT_TRUE(j.found);
  EXPECT_NEAR(j.t_s, 2.0, 1e-12);
}

TEST(CommandChain, DoesNotLocateWhereTheTimeIsAmbiguousOrThePoseIsNotOnThePath) {
  const CommandChain c = straight_chain();
  // At the start (the robot may not have left) and at the end (it may be waiting there).
  EXPECT_FALSE(c.locate(at(-1, 0, 0), 5.0, 0.5, 5.0).found);
  EXPECT_FALSE(c.locate(at(31, 0, 0), 5.0, 0.5, 5.0).found);
  // Farther than max_miss_mm from every piece.
  EXPECT_FALSE(c.locate(at(15, 6, 0), 5.0, 0.5, 5.0).found);
  // Not before t_max_s: x = 25 is passed at 2.5 s.
  EXPECT_FALSE(c.locate(at(25, 0, 0), 2.4, 0.5, 4.0).found);  // (x = 20 at 2 s misses by 5)
  EXPECT_TRUE(c.locate(at(25, 0, 0), 2.5, 0.5, 4.0).found);
  // Pieces shorter than min_step_mm do not count: none here is 10 mm or more.
  EXPECT_FALSE(c.locate(at(15, 0, 0), 5.0, 10.5, 5.0).found);
  CommandChain idle;
  EXPECT_FALSE(idle.locate(at(0, 0, 0), 5.0, 0.5, 5.0).found);  // not started
}

TEST(CommandChain, AStandStillBetweenMovesEndsThePieceBeforeIt) {
  // +10 mm at 1 s, nothing moves at 2 s (no MOTION), +10 mm at 3 s: x = 10 is where the robot
  // stood from 1 to 2 s, ambiguous; inside the moving pieces it is found.
  CommandChain c;
  c.start(ChainPose{}, 0.0);
  c.sent(1, motion(10, 0, 0, 0.0), 1.0);
  c.sent(2, ChainStep{}, 2.0);
  c.sent(3, motion(10, 0, 0, 0.0), 3.0);
  EXPECT_FALSE(c.locate(at(10, 0, 0), 5.0, 0.5, 5.0).found);
  const PathFix f = c.locate(at(15, 0, 0), 5.0, 0.5, 5.0);
  ASSERT_TRUE(f.found);
  EXPECT_NEAR(f.t_s, 2.5, 1e-12);
}

TEST(CommandChain, ReadsAPathThatPassesTwiceAtThePassThePlannerReachesFirst) {
  // Out along x to 20 mm (t = 1, 2 s) and back (t = 3, 4 s): x = 15 is passed at 1.5 and 2.5 s.
  CommandChain c;
  c.start(ChainPose{}, 0.0);
  c.sent(1, motion(10, 0, 0, 0.0), 1.0);
  c.sent(2, motion(10, 0, 0, 0.0), 2.0);
  c.sent(3, motion(-10, 0, 0, 0.0), 3.0);
  c.sent(4, motion(-10, 0, 0, 0.0), 4.0);
  // The planner reaches the first pass first ...
  const PathFix first = c.locate(at(15, 0, 0), 5.0, 0.5, 5.0);
  ASSERT_TRUE(first.found);
  EXPECT_NEAR(first.t_s, 1.5, 1e-12);
  // ... and once it was found beyond it, the second.
  const PathFix second = c.locate(at(15, 0, 0), 5.0, 0.5, 5.0, 1.8);
  ASSERT_TRUE(second.found);
  EXPECT_NEAR(second.t_s, 2.5, 1e-12);
  EXPECT_FALSE(c.locate(at(15, 0, 0), 5.0, 0.5, 4.0, 2.6).found);  // both passes behind it
  // 0.2 mm off the line both passes run on: equally near, the earlier one.
  EXPECT_NEAR(c.locate(at(14, 0.2, 0), 5.0, 0.5, 5.0).t_s, 1.4, 1e-12);
  // A pass nearer by more than the slack wins over an earlier one: out along y = 0, back along
  // y = 1 mm (at 2.5 s from x = 20, at 3.5 s at x = 10); (14, 0.9) is 0.9 mm off the way out
  // (at 1.4 s) and 0.1 mm off the way back (at 3.1 s).
  CommandChain offset;
  offset.start(ChainPose{}, 0.0);
  offset.sent(1, motion(10, 0, 0, 0.0), 1.0);
  offset.sent(2, motion(10, 0, 0, 0.0), 2.0);
  offset.sent(3, motion(0, 1, 0, 0.0), 2.5);
  offset.sent(4, motion(-10, 0, 0, 0.0), 3.5);
  offset.sent(5, motion(-10, 0, 0, 0.0), 4.5);
  EXPECT_NEAR(offset.locate(at(14, 0.9, 0), 5.0, 0.5, 5.0).t_s, 3.1, 1e-12);
  EXPECT_NEAR(offset.locate(at(14, 0.9, 0), 5.0, 0.5, 5.0, -1e9, 1.0).t_s, 1.4, 1e-12);
}

TEST(CommandChain, KnowsTheToolExtensionAfterEachCommand) {
  CommandChain c;
  c.start(ChainPose{}, 0.0);
  c.sent(1, motion(1, 0, 0, 2.5), 1.0);
  c.sent(2, ChainStep{}, 2.0);  // no MOTION: the tool stays as it was
  c.sent(3, motion(1, 0, 0, -1.0), 3.0);
  EXPECT_DOUBLE_EQ(c.tool_dz_after(1), 2.5);
  EXPECT_DOUBLE_EQ(c.tool_dz_after(2), 2.5);
  EXPECT_DOUBLE_EQ(c.tool_dz_after(3), -1.0);
  EXPECT_DOUBLE_EQ(c.tool_dz_after(0), 0.0);  // the start's
}

TEST(CommandChain, SaysWhenAPoseIsStillAtTheStartOfAPathThatLeftIt) {
  CommandChain c;
  double leaves = -1.0;
  EXPECT_FALSE(c.at_start(at(0, 0, 0), 0.5, 0.05, leaves));  // not started
  c.start(ChainPose{}, 0.0);
  c.sent(1, ChainStep{}, 1.0);                               // nothing moves at 1 s ...
  EXPECT_FALSE(c.at_start(at(0, 0, 0), 0.5, 0.05, leaves));  // ... nothing to leave for yet
  c.sent(2, motion(10, 0, 0, 0.0), 2.0);  // ... the path leaves at 1 s, towards x = 10 at 2 s
  ASSERT_TRUE(c.at_start(at(0.01, 0, 0), 0.5, 0.05, leaves));
  EXPECT_DOUBLE_EQ(leaves, 1.0);
  EXPECT_FALSE(c.at_start(at(0.1, 0, 0), 0.5, 0.05, leaves));  // it has left
}

TEST(CommandChain, LocatesATurnAboutTheMidPointByItsAngle) {
  // Turns of 2 deg about x at 1, 2 and 3 s, the mid point still: 3.5 deg is passed at 1.75 s. A
  // degree counts as 100 mm x pi / 180 = 1.745 mm.
  CommandChain c;
  c.start(ChainPose{}, 0.0);
  c.sent(1, motion(0, 0, 0, 0.0, 2.0, 0.0), 1.0);
  c.sent(2, motion(0, 0, 0, 0.0, 2.0, 0.0), 2.0);
  c.sent(3, motion(0, 0, 0, 0.0, 2.0, 0.0), 3.0);
  const PathFix f = c.locate(ChainPose{Vec3::Zero(), rot_x(deg_to_rad(3.5))}, 5.0, 0.5, 5.0);
  ASSERT_TRUE(f.found);
  EXPECT_NEAR(f.t_s, 1.75, 1e-9);
  EXPECT_NEAR(pose_offset_mm(ChainPose{}, ChainPose{Vec3(3, 0, 4), rot_y(deg_to_rad(1.0))}).norm(),
              std::hypot(5.0, 100.0 * deg_to_rad(1.0)), 1e-9);
}

}  // namespace
}  // namespace contourd::prediction
