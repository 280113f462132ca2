// The MuJoCo tool on surfaces with known answers: resting flat, on tilts across and along the
// tool (the signs of theta_x and theta_y per rapid/PROTOCOL.md), and at the surface's own height.
#include <gtest/gtest.h>

#include <cmath>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/tool_physics.hpp"

namespace contourd::cell {
namespace {

/// The flange for the pivot one plate thickness above (x, y) on `surface`, tool z down.
Pose flange_over(const Surface& surface, const ToolModel& model, double x, double y) {
  Pose tcp;
  tcp.trans = Vec3(x, y, surface.height_mm(x, y) + model.tool.plate_thickness_mm);
  tcp.rot = orient_zyx(0.0, 0.0, 180.0);
  return pose_mult(tcp, pose_inv(tool_frame(model.tool.l_mid_mm)));
}

struct Rest {
  JointPositions joints;
  PlateContact contact;
  Pose plate;
};

/// The plate after 0.5 s with the flange held still.
Rest rest_on(const SurfaceSpec& spec, double x, double y) {
  const ToolModel model = test::shipped_tool();
  const Surface surface(spec);
  const Pose flange = flange_over(surface, model, x, y);
  auto created = ToolPhysics::create(surface, model, flange);
  EXPECT_TRUE(created.ok()) << created.error();
  ToolPhysics& p = *created.value();
  for (int i = 0; i < 500; ++i) p.step(flange);
  return {p.joints(), p.contact(), p.plate_pose()};
}

SurfaceSpec plane(double slope_x, double slope_y, double z0 = 0.0) {
  GridSpec g;
  g.dx_mm = 200;
  g.dy_mm = 200;
  g.z_mm = {{z0, z0 + 200 * slope_x}, {z0 + 200 * slope_y, z0 + 200 * (slope_x + slope_y)}};
  SurfaceSpec s;
  s.shape = g;
  return s;
}

TEST(ToolPhysics, PlateRestsFlatInContactAtMidStroke) {
  const Rest r = rest_on(plane(0, 0), 93, 107);
  EXPECT_TRUE(r.contact.touching);
  // The pneumatic force plus the weight of the moving parts (0.28 kg) presses on the surface.
  EXPECT_NEAR(r.contact.normal_force_N, 20.0 + 0.28 * 9.81, 0.3);
  EXPECT_NEAR(r.joints.theta_x_deg, 0.0, 0.05);
  EXPECT_NEAR(r.joints.theta_y_deg, 0.0, 0.05);
  EXPECT_NEAR(r.joints.dz_mm, 0.0, 0.05);
}

TEST(ToolPhysics, HeightFieldSitsAtTheSurfacesHeight) {
  // The same rest on a plane 37 mm up (the flange placed from Surface::height_mm).
  const Rest r = rest_on(plane(0, 0, 37.0), 93, 107);
  EXPECT_TRUE(r.contact.touching);
  EXPECT_NEAR(r.joints.dz_mm, 0.0, 0.05);
  EXPECT_NEAR(r.plate.trans.z(), 37.0 + 5.0, 0.05);
}

TEST(ToolPhysics, TiltAcrossTheToolGivesPositiveThetaX) {
  // Rising towards base +y = tool -y (tool frame: 180 deg about base x). The plate normal, seen
  // from the tool, leans towards +y: theta_x = +atan(0.1) (a right-handed turn about tool x).
  const Rest r = rest_on(plane(0, 0.1), 93, 107);
  EXPECT_TRUE(r.contact.touching);
  EXPECT_NEAR(r.joints.theta_x_deg, rad_to_deg(std::atan(0.1)), 0.1);
  EXPECT_NEAR(r.joints.theta_y_deg, 0.0, 0.1);
  const Rest down = rest_on(plane(0, -0.1), 93, 107);
  EXPECT_NEAR(down.joints.theta_x_deg, -rad_to_deg(std::atan(0.1)), 0.1);
}

TEST(ToolPhysics, TiltAlongTheToolGivesPositiveThetaY) {
  // Rising towards base +x = tool +x: the plate turns about tool +y by +atan(0.1).
  const Rest r = rest_on(plane(0.1, 0), 93, 107);
  EXPECT_TRUE(r.contact.touching);
  EXPECT_NEAR(r.joints.theta_y_deg, rad_to_deg(std::atan(0.1)), 0.1);
  EXPECT_NEAR(r.joints.theta_x_deg, 0.0, 0.1);
  // The plate's axes in the tool frame: turned about tool x by theta_x, then about the new y by
  // theta_y (the gimbal carries the plate hinge).
  const Orient expected = orient_mult(orient_zyx(0.0, 0.0, 180.0),
                                      orient_mult(orient_about(Axis::x, r.joints.theta_x_deg),
                                                  orient_about(Axis::y, r.joints.theta_y_deg)));
  EXPECT_LT((rotation_matrix(r.plate.rot) - rotation_matrix(expected)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ToolPhysics, ASlopeBeyondTheAngleRangeStopsThePlateAtItsLimit) {
  // 20 deg slope, 12 deg range: the plate stops at its limit and rests on one edge.
  const Rest r = rest_on(plane(std::tan(deg_to_rad(20.0)), 0), 93, 107);
  EXPECT_NEAR(r.joints.theta_y_deg, 12.0, 0.3);
  EXPECT_TRUE(r.contact.touching);
}

}  // namespace
}  // namespace contourd::cell
