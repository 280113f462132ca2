// apply_step and euler_zyx_deg with hand-computed cases: the step the socket module makes on the
// robot, made on the PC for a fixed tool (tool_pose.hpp).
#include "contourd/control/tool_pose.hpp"

#include <gtest/gtest.h>

#include <random>

namespace contourd::control {
namespace {

constexpr double pose_tol = 1e-9;

void expect_vec(const Vec3& actual, const Vec3& expected) {
  EXPECT_NEAR(actual.x(), expected.x(), pose_tol);
  EXPECT_NEAR(actual.y(), expected.y(), pose_tol);
  EXPECT_NEAR(actual.z(), expected.z(), pose_tol);
}

void expect_rotation(const Eigen::Quaterniond& q, const Mat3& expected) {
  EXPECT_TRUE(q.toRotationMatrix().isApprox(expected, 1e-12)) << q.toRotationMatrix();
}

TEST(ToolPose, ATranslationIsInTheToolFrameAndTheExtensionCancels) {
  ToolPose down;  // tool z along base -z: 180 degrees about base y
  down.pos_mm = Vec3(800, 0, 1000);
  down.orient = Eigen::Quaterniond(0, 0, 1, 0);
  ToolStep s;
  s.dz_mm = 5;
  s.d_mm = Vec3(1, 2, 3);
  const ToolPose after = apply_step(down, s);
  // Tool x = base -x, tool y = base y, tool z = base -z.
  expect_vec(after.pos_mm, Vec3(799, 2, 997));
  expect_rotation(after.orient, rot_y(std::numbers::pi));
}

TEST(ToolPose, ATurnIsAboutThePlatePivotNotTheFixedTcp) {
  // Fixed TCP at the origin, pivot 10 mm further along tool z, turned 90 degrees about tool x:
  // the pivot (0, 0, 10) stays, the fixed TCP moves to pivot - Rx(90) (0, 0, 10) = (0, 10, 10).
  ToolStep s;
  s.dz_mm = 10;
  s.dtheta_x_deg = 90;
  const ToolPose after = apply_step(ToolPose{}, s);
  expect_vec(after.pos_mm, Vec3(0, 10, 10));
  expect_rotation(after.orient, rot_x(std::numbers::pi / 2));
}

TEST(ToolPose, RotationsAreRelToolsXThenTheNewY) {
  ToolStep s;
  s.dtheta_x_deg = 90;
  s.dtheta_y_deg = 90;
  const ToolPose after = apply_step(ToolPose{}, s);
  expect_vec(after.pos_mm, Vec3::Zero());  // dz 0: pivot = fixed TCP
  Mat3 expected;                           // Rx(90) Ry(90), multiplied out by hand
  expected << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  expect_rotation(after.orient, expected);
}

TEST(ToolPose, ThePivotStaysWhereverThePoseAndTheTurn) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    ToolPose f;
    f.pos_mm = Vec3(u(rng), u(rng), u(rng)) * 1000;
    f.orient = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    ToolStep s;
    s.dz_mm = 12 * u(rng);
    s.dtheta_x_deg = 3 * u(rng);
    s.dtheta_y_deg = 3 * u(rng);
    const ToolPose g = apply_step(f, s);
    const Vec3 pivot_before = f.pos_mm + f.orient * Vec3(0, 0, s.dz_mm);
    const Vec3 pivot_after = g.pos_mm + g.orient * Vec3(0, 0, s.dz_mm);
    EXPECT_LT((pivot_after - pivot_before).norm(), 1e-9) << i;
  }
}

TEST(ToolPose, TheQuaternionStaysUnitOverManySteps) {
  ToolPose f;
  ToolStep s;
  s.dz_mm = 3;
  s.d_mm = Vec3(0.3, -0.1, 0.05);
  s.dtheta_x_deg = 0.013;
  s.dtheta_y_deg = -0.007;
  for (int i = 0; i < 100000; ++i) f = apply_step(f, s);
  EXPECT_NEAR(f.orient.norm(), 1.0, 1e-14);
}

TEST(ToolPose, EulerZyxOfKnownRotations) {
  const auto q = [](double ez, double ey, double ex) {
    return Eigen::Quaterniond(from_euler_zyx_deg(ez, ey, ex));
  };
  expect_vec(euler_zyx_deg(Eigen::Quaterniond::Identity()), Vec3::Zero());
  expect_vec(euler_zyx_deg(q(30, 20, 10)), Vec3(30, 20, 10));
  expect_vec(euler_zyx_deg(q(-170, -45, 120)), Vec3(-170, -45, 120));
  // 180 degrees about y, the tool pointing down: EulerZYX gives (180, 0, 180) for it.
  expect_vec(euler_zyx_deg(Eigen::Quaterniond(0, 0, 1, 0)), Vec3(180, 0, 180));
  // Gimbal lock: the whole turn about z goes into ez.
  expect_vec(euler_zyx_deg(q(30, 90, 0)), Vec3(30, 90, 0));
  expect_vec(euler_zyx_deg(q(0, -90, 40)), Vec3(40, -90, 0));  // Ry(-90) Rx(a) = Rz(a) Ry(-90)
  expect_vec(euler_zyx_deg(q(0, 90, 40)), Vec3(-40, 90, 0));   // Ry(90) Rx(a) = Rz(-a) Ry(90)
}

}  // namespace
}  // namespace contourd::control
