#include "workspace_box.hpp"

#include <gtest/gtest.h>

namespace contourd::safety {
namespace {

CommandLimits box_10mm() {
  CommandLimits s;
  s.workspace_x_mm = {-10, 10};
  s.workspace_y_mm = {-10, 10};
  s.workspace_z_mm = {-5, 5};
  return s;
}

protocol::CommandFrame frame_step(float dx, float dy, float dz, float rx = 0, float ry = 0) {
  protocol::CommandFrame f{};
  f.ddx_mm = dx;
  f.ddy_mm = dy;
  f.ddz_mm = dz;
  f.dtheta_x_deg = rx;
  f.dtheta_y_deg = ry;
  return f;
}

TEST(WorkspaceBox, StopsAtTheFaceAndLetsTheOperatorBackIn) {
  WorkspaceBox box(box_10mm());
  for (int i = 0; i < 3; ++i) {
    auto f = frame_step(3, 0, 0);
    EXPECT_TRUE(box.admit(f)) << i;  // 3, 6, 9 inside
  }
  auto to_face = frame_step(3, 0, 0);  // 12 would be outside: shortened to the face at 10
  EXPECT_FALSE(box.admit(to_face));
  EXPECT_NEAR(to_face.ddx_mm, 1.0f, 1e-6f) << "the step's translation shortened before encoding";
  EXPECT_NEAR(box.pose().translation().x(), 10.0, 1e-6);
  auto out = frame_step(3, 0, 0);
  EXPECT_FALSE(box.admit(out));
  EXPECT_EQ(out.ddx_mm, 0.0f) << "translation zeroed at the face";
  auto back = frame_step(-3, 0, 0);
  EXPECT_TRUE(box.admit(back));
  EXPECT_NEAR(box.pose().translation().x(), 7.0, 1e-6);
}

TEST(WorkspaceBox, ADiagonalStepStopsWhereItMeetsTheFirstFace) {
  WorkspaceBox box(box_10mm());
  // From (8, 0, 0) a step of (4, 4, 0) leaves through x = 10 halfway: (10, 2, 0), the rotation
  // whole.
  auto start = frame_step(8, 0, 0);
  ASSERT_TRUE(box.admit(start));
  auto f = frame_step(4, 4, 0, 2.0f, 0);
  EXPECT_FALSE(box.admit(f));
  EXPECT_NEAR(f.ddx_mm, 2.0f, 1e-6f);
  EXPECT_NEAR(f.ddy_mm, 2.0f, 1e-6f);
  EXPECT_EQ(f.dtheta_x_deg, 2.0f);
  EXPECT_NEAR(box.pose().translation().x(), 10.0, 1e-6);
  EXPECT_NEAR(box.pose().translation().y(), 2.0, 1e-6);
  EXPECT_LT(box.outside_by(box.pose().translation()), 1e-6);
}

TEST(WorkspaceBox, AccumulatesInTheRotatedToolFrame) {
  WorkspaceBox box(box_10mm());
  // Turn 90 deg about y: the tool's x axis now points along the start frame's -z.
  auto turn = frame_step(0, 0, 0, 0, 90);
  ASSERT_TRUE(box.admit(turn));
  auto f = frame_step(4, 0, 0);
  EXPECT_TRUE(box.admit(f));
  EXPECT_NEAR(box.pose().translation().z(), -4.0, 1e-9);
  auto g = frame_step(4, 0, 0);  // z = -8 is outside the +-5 mm z range
  EXPECT_FALSE(box.admit(g));
}

TEST(WorkspaceBox, ResetStartsFromTheNewPose) {
  WorkspaceBox box(box_10mm());
  auto f = frame_step(9, 0, 0);
  box.admit(f);
  box.reset();
  auto g = frame_step(9, 0, 0);
  EXPECT_TRUE(box.admit(g));
  EXPECT_DOUBLE_EQ(box.outside_by(Eigen::Vector3d(13, 0, 0)), 3.0);
}

}  // namespace
}  // namespace contourd::safety
