// control::CommandChain: the RAPID module's target chain (rapid/ContourServer.mod HandleCommand)
// on hand-computed steps, its anchoring to status frames, and the commanded path in time.
#include "contourd/control/command_chain.hpp"

#include <gtest/gtest.h>

namespace contourd::control {
namespace {

ChainStep motion(double ddx, double ddy, double ddz, double dz, double rx = 0, double ry = 0) {
  return ChainStep{ddx, ddy, ddz, dz, rx, ry, true};
}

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

}  // namespace
}  // namespace contourd::control
