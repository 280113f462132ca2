// The cell's RAPID pose functions (include/contourd/cell/geometry/pose.hpp) against values worked
// out by hand from ABB's RAPID reference manual: orient [q1, q2, q3, q4] with q1 the scalar part,
// PoseMult, PoseInv, PoseVect, RelTool (translation in the tool frame, then about x, the new y, the
// new z), OrientZYX (Rz Ry Rx) and EulerZYX (ey in [-90, 90]), and the slerp of a MoveL. c45 = cos
// 45 deg = sin 45 deg = sqrt(1/2) throughout.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "contourd/cell/geometry/pose.hpp"

namespace contourd::cell {
namespace {

constexpr double exact_tol = 1e-12;
const double c45 = std::sqrt(0.5);

/// q and -q are the same rotation: compare with the sign that makes them closest.
void expect_orient(const Orient& got, const Orient& want, double t = exact_tol) {
  const double dot = got.q1 * want.q1 + got.q2 * want.q2 + got.q3 * want.q3 + got.q4 * want.q4;
  const double s = dot < 0.0 ? -1.0 : 1.0;
  EXPECT_NEAR(got.q1, s * want.q1, t);
  EXPECT_NEAR(got.q2, s * want.q2, t);
  EXPECT_NEAR(got.q3, s * want.q3, t);
  EXPECT_NEAR(got.q4, s * want.q4, t);
}

void expect_vec(const Vec3& got, const Vec3& want, double t = exact_tol) {
  EXPECT_NEAR(got.x(), want.x(), t);
  EXPECT_NEAR(got.y(), want.y(), t);
  EXPECT_NEAR(got.z(), want.z(), t);
}

void expect_euler(const EulerZyxDeg& got, double ez, double ey, double ex, double t = 1e-9) {
  EXPECT_NEAR(got.ez, ez, t);
  EXPECT_NEAR(got.ey, ey, t);
  EXPECT_NEAR(got.ex, ex, t);
}

const Orient tool_down{0, 1, 0, 0};  // 180 deg about base x: tool z is base -z, tool y base -y

TEST(RapidOrient, UnitQuaternionWithTheScalarFirst) {
  const Orient none;
  EXPECT_EQ(none.q1, 1.0);
  expect_vec(rotate(none, Vec3(1, 2, 3)), Vec3(1, 2, 3));
  // [cos(a/2), sin(a/2) * axis], right-handed: 90 deg about x takes y to z, about y z to x,
  // about z x to y.
  expect_orient(orient_about(Axis::x, 90), {c45, c45, 0, 0});
  expect_orient(orient_about(Axis::y, 90), {c45, 0, c45, 0});
  expect_orient(orient_about(Axis::z, 90), {c45, 0, 0, c45});
  expect_vec(rotate(orient_about(Axis::x, 90), Vec3::UnitY()), Vec3::UnitZ());
  expect_vec(rotate(orient_about(Axis::y, 90), Vec3::UnitZ()), Vec3::UnitX());
  expect_vec(rotate(orient_about(Axis::z, 90), Vec3::UnitX()), Vec3::UnitY());
  expect_vec(rotate(orient_about(Axis::x, -90), Vec3::UnitY()), -Vec3::UnitZ());
}

TEST(RapidOrient, RotationMatrixColumnsAreTheTurnedAxes) {
  // [0.5, 0.5, 0.5, 0.5]: 120 deg about (1, 1, 1): x -> y -> z -> x.
  const Mat3 r = rotation_matrix({0.5, 0.5, 0.5, 0.5});
  Mat3 want;
  want << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_LT((r - want).cwiseAbs().maxCoeff(), exact_tol);
  Mat3 down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  EXPECT_LT((rotation_matrix(tool_down) - down).cwiseAbs().maxCoeff(), exact_tol);
}

TEST(RapidOrient, NOrientScalesToUnitLength) {
  expect_orient(n_orient({2, 0, 0, 0}), {1, 0, 0, 0});
  expect_orient(n_orient({1, 1, 1, 1}), {0.5, 0.5, 0.5, 0.5});
  expect_orient(n_orient({0, 3, 0, -4}), {0, 0.6, 0, -0.8});
}

TEST(RapidOrient, OrientZyxIsZThenNewYThenNewX) {
  // OrientZYX(30, 0, 0) = [cos 15, 0, 0, sin 15].
  const double d15 = deg_to_rad(15);
  expect_orient(orient_zyx(30, 0, 0), {std::cos(d15), 0, 0, std::sin(d15)});
  expect_orient(orient_zyx(0, 30, 0), {std::cos(d15), 0, std::sin(d15), 0});
  expect_orient(orient_zyx(0, 0, 30), {std::cos(d15), std::sin(d15), 0, 0});
  expect_orient(orient_zyx(0, 0, 180), tool_down);
  // Rz(90) Rx(90) is the 120 deg turn about (1, 1, 1): x -> y -> z -> x.
  expect_orient(orient_zyx(90, 0, 90), {0.5, 0.5, 0.5, 0.5});
  // Rz(90) Ry(90): about z, then about the new y (base -x): the tool x axis ends on base -z,
  // y on base -x, z on base y. [c, 0, 0, c] * [c, 0, c, 0] = [0.5, -0.5, 0.5, 0.5].
  const Orient zy = orient_zyx(90, 90, 0);
  expect_orient(zy, {0.5, -0.5, 0.5, 0.5});
  expect_vec(rotate(zy, Vec3::UnitX()), -Vec3::UnitZ());
  expect_vec(rotate(zy, Vec3::UnitY()), -Vec3::UnitX());
  expect_vec(rotate(zy, Vec3::UnitZ()), Vec3::UnitY());
}

TEST(RapidOrient, EulerZyxOfKnownQuaternions) {
  const double d15 = deg_to_rad(15);
  expect_euler(euler_zyx({std::cos(d15), 0, 0, std::sin(d15)}), 30, 0, 0);
  expect_euler(euler_zyx({0.5, 0.5, 0.5, 0.5}), 90, 0, 90);
  const EulerZyxDeg down = euler_zyx(tool_down);
  expect_euler({down.ez, down.ey, std::abs(down.ex)}, 0, 0, 180);
  EXPECT_NEAR(euler_zyx(Axis::z, {0.5, 0.5, 0.5, 0.5}), 90, 1e-9);
  EXPECT_NEAR(euler_zyx(Axis::y, {0.5, 0.5, 0.5, 0.5}), 0, 1e-9);
  EXPECT_NEAR(euler_zyx(Axis::x, {0.5, 0.5, 0.5, 0.5}), 90, 1e-9);
  // 30 deg about y then -40 deg about the new x: [cos 15, 0, sin 15, 0] [cos 20, -sin 20, 0, 0].
  const double d20 = deg_to_rad(20);
  const Orient yx{std::cos(d15) * std::cos(d20), -std::cos(d15) * std::sin(d20),
                  std::sin(d15) * std::cos(d20), std::sin(d15) * std::sin(d20)};
  expect_euler(euler_zyx(yx), 0, 30, -40);
}

TEST(RapidOrient, EulerZyxRanges) {
  // ez, ex in [-180, 180]: 190 deg about z reads -170; ey in [-90, 90]: 100 deg about y is
  // Rz(180) Ry(80) Rx(180).
  expect_euler(euler_zyx(orient_about(Axis::z, 190)), -170, 0, 0);
  expect_euler(euler_zyx(orient_about(Axis::x, -100)), 0, 0, -100);
  const EulerZyxDeg e = euler_zyx(orient_about(Axis::y, 100));
  expect_euler({std::abs(e.ez), e.ey, std::abs(e.ex)}, 180, 80, 180);
  // Round trips through OrientZYX inside the ranges.
  for (const auto& [ez, ey, ex] : {std::array{30.0, -20.0, 170.0}, std::array{-135.0, 60.0, -45.0},
                                   std::array{179.0, -89.0, 1.0}}) {
    expect_euler(euler_zyx(orient_zyx(ez, ey, ex)), ez, ey, ex);
  }
}

TEST(RapidOrient, EulerZyxAtTheGimbalLock) {
  // ey = 90: Rz(a) Ry(90) Rx(b) = Rz(a - b) Ry(90); ey = -90: Rz(a + b) Ry(-90). All in ez.
  expect_euler(euler_zyx({0.5, -0.5, 0.5, 0.5}), 90, 90, 0);  // OrientZYX(90, 90, 0) above
  expect_euler(euler_zyx(orient_zyx(40, 90, 30)), 10, 90, 0);
  expect_euler(euler_zyx(orient_zyx(40, -90, 30)), 70, -90, 0);
  expect_euler(euler_zyx({c45, 0, -c45, 0}), 0, -90, 0);
  // Just off the lock the three angles still come back.
  expect_euler(euler_zyx(orient_zyx(40, 89.9, 30)), 40, 89.9, 30);
  expect_euler(euler_zyx(orient_zyx(40, -89.9, 30)), 40, -89.9, 30);
}

TEST(RapidPose, PoseMultPoseInvPoseVect) {
  // Frame 1 at (10, 0, 0) turned 90 deg about z; frame 2 at (5, 0, 0) in frame 1, turned 90 deg
  // about frame 1's x: frame 2 is at (10, 5, 0), orientation [c, 0, 0, c] [c, c, 0, 0].
  const Pose p1{Vec3(10, 0, 0), orient_about(Axis::z, 90)};
  const Pose p2{Vec3(5, 0, 0), orient_about(Axis::x, 90)};
  const Pose p3 = pose_mult(p1, p2);
  expect_vec(p3.trans, Vec3(10, 5, 0));
  expect_orient(p3.rot, {0.5, 0.5, 0.5, 0.5});
  // Frame 0 in frame 1: base origin is 10 mm along frame 1's y (frame 1's y is base -x).
  const Pose inv = pose_inv(p1);
  expect_vec(inv.trans, Vec3(0, 10, 0));
  expect_orient(inv.rot, {c45, 0, 0, -c45});
  // (1, 0, 0) in frame 1 is base y: (10, 1, 0).
  expect_vec(pose_vect(p1, Vec3(1, 0, 0)), Vec3(10, 1, 0));
}

TEST(RapidPose, PoseInvTimesPoseIsTheIdentity) {
  const Pose p{Vec3(100, -20, 35), orient_zyx(30, -20, 170)};
  for (const Pose& q : {pose_mult(pose_inv(p), p), pose_mult(p, pose_inv(p))}) {
    expect_vec(q.trans, Vec3::Zero(), 1e-12);
    expect_orient(q.rot, {1, 0, 0, 0});
  }
}

TEST(RapidRelTool, IdentityByTenAlongXTurnedAboutX) {
  // RelTool(identity, 10, 0, 0 \Rx:=90): trans (10, 0, 0), orient [cos 45, sin 45, 0, 0].
  const Pose p = rel_tool(Pose{}, 10, 0, 0, {.rx_deg = 90});
  expect_vec(p.trans, Vec3(10, 0, 0));
  expect_orient(p.rot, {c45, c45, 0, 0});
}

TEST(RapidRelTool, RotationsAboutXThenTheNewYThenTheNewZ) {
  // \Rx:=90 \Ry:=90: [c, c, 0, 0] [c, 0, c, 0] = [0.5, 0.5, 0.5, 0.5]: tool x on base y, tool
  // y on base z, tool z on base x.
  const Pose xy = rel_tool(Pose{}, 0, 0, 0, {.rx_deg = 90, .ry_deg = 90});
  expect_orient(xy.rot, {0.5, 0.5, 0.5, 0.5});
  expect_vec(rotate(xy.rot, Vec3::UnitX()), Vec3::UnitY());
  expect_vec(rotate(xy.rot, Vec3::UnitY()), Vec3::UnitZ());
  expect_vec(rotate(xy.rot, Vec3::UnitZ()), Vec3::UnitX());
  // The other order (y first, then the new x) is another orientation: [0.5, 0.5, 0.5, -0.5].
  const Pose yx = rel_tool(rel_tool(Pose{}, 0, 0, 0, {.ry_deg = 90}), 0, 0, 0, {.rx_deg = 90});
  expect_orient(yx.rot, {0.5, 0.5, 0.5, -0.5});
  // \Rz:=90 last, about the new z (base x): tool x on base z, y on base -y, z on base x:
  // 180 deg about (1, 0, 1) / sqrt 2 = [0, c, 0, c].
  const Pose xyz = rel_tool(Pose{}, 0, 0, 0, {.rx_deg = 90, .ry_deg = 90, .rz_deg = 90});
  expect_orient(xyz.rot, {0, c45, 0, c45});
  expect_vec(rotate(xyz.rot, Vec3::UnitX()), Vec3::UnitZ());
  expect_vec(rotate(xyz.rot, Vec3::UnitY()), -Vec3::UnitY());
}

TEST(RapidRelTool, TranslatesInThePointsToolFrameBeforeTurning) {
  // Tool z down at (100, 50, 20): tool x is base x, tool y base -y, tool z base -z.
  const Pose point{Vec3(100, 50, 20), tool_down};
  expect_vec(rel_tool(point, 1, 2, 3).trans, Vec3(101, 48, 17));
  // 10 mm along the tool z the point had (base -z), then 90 deg about its x; not along the
  // turned z (that would be base +y: (100, 60, 20)). 180 + 90 deg about x = [-c, c, 0, 0].
  const Pose p = rel_tool(point, 0, 0, 10, {.rx_deg = 90});
  expect_vec(p.trans, Vec3(100, 50, 10));
  expect_orient(p.rot, {-c45, c45, 0, 0});
  // A rotation alone turns about the TCP: the TCP stays.
  expect_vec(rel_tool(point, 0, 0, 0, {.rx_deg = 10, .ry_deg = 20}).trans, point.trans);
}

TEST(RapidRelTool, TurningAboutTheTcpSwingsTheFlange) {
  // TCP 200 mm out along the flange's z; 90 deg about tool x: the tool z is now base -y, so the
  // flange (200 mm back along it) is at (0, 200, 0).
  const Pose turned = rel_tool(Pose{}, 0, 0, 0, {.rx_deg = 90});
  const Pose flange = pose_mult(turned, pose_inv(tool_frame(200)));
  expect_vec(flange.trans, Vec3(0, 200, 0));
  expect_vec(tool_frame(250).trans, Vec3(0, 0, 250));
  expect_orient(tool_frame(250).rot, {1, 0, 0, 0});
}

TEST(RapidMoveL, SlerpHalfWay) {
  // Identity to 90 deg about z: half way is 45 deg about z, a quarter 22.5 deg.
  const Orient b = orient_about(Axis::z, 90);
  const double d225 = deg_to_rad(22.5), d1125 = deg_to_rad(11.25);
  expect_orient(slerp(Orient{}, b, 0.5), {std::cos(d225), 0, 0, std::sin(d225)});
  expect_orient(slerp(Orient{}, b, 0.25), {std::cos(d1125), 0, 0, std::sin(d1125)});
  expect_orient(slerp(Orient{}, b, 0.0), Orient{});
  expect_orient(slerp(Orient{}, b, 1.0), b);
  // -b is the same rotation: still the short way, through 45 deg, not through -135 deg.
  const Orient minus_b{-b.q1, -b.q2, -b.q3, -b.q4};
  expect_orient(slerp(Orient{}, minus_b, 0.5), {std::cos(d225), 0, 0, std::sin(d225)});
  // Nearly equal orientations: the chord, still unit length.
  const Orient tiny = orient_about(Axis::x, 1e-7);
  expect_orient(slerp(Orient{}, tiny, 0.5), orient_about(Axis::x, 0.5e-7), 1e-15);
}

TEST(RapidMoveL, InterpolateIsLinearInTransAndSlerpInRot) {
  const Pose a;
  const Pose b{Vec3(10, 0, -4), orient_about(Axis::z, 40)};
  const Pose m = interpolate(a, b, 0.25);
  expect_vec(m.trans, Vec3(2.5, 0, -1));
  const double d5 = deg_to_rad(5);
  expect_orient(m.rot, {std::cos(d5), 0, 0, std::sin(d5)});
}

}  // namespace
}  // namespace contourd::cell
