// The surface heights and normals against hand-computed values (the pose operations are in
// rapid_pose_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {
namespace {

constexpr double tol = 1e-9;
const double pi = std::numbers::pi;

TEST(Surface, SineStartsInATroughAndPeaksAtHalfAWavelength) {
  SurfaceSpec spec;
  spec.shape = SineSpec{500, 70, 10, 250};
  const Surface s(spec);
  EXPECT_NEAR(s.height_mm(0, 35), -10, tol);
  EXPECT_NEAR(s.height_mm(125, 10), 10, tol);
  EXPECT_NEAR(s.height_mm(62.5, 0), 0, tol);
  // Steepest at the inflection: slope A*2*pi/lambda = 0.2513, rising with x: normal leans to -x.
  const Vec3 n = s.normal(62.5, 35);
  EXPECT_NEAR(std::atan2(-n.x(), n.z()), std::atan(10 * 2 * pi / 250), 1e-12);
  EXPECT_NEAR(n.y(), 0, tol);
  EXPECT_EQ(s.x_max(), 500);
  EXPECT_EQ(s.y_max(), 70);
  const auto start = s.start_mm(40);
  EXPECT_EQ(start[0], 30);
  EXPECT_EQ(start[1], 35);
}

TEST(Surface, GridUsesMujocosTriangles) {
  // One cell, corner (row 1, col 0) = (x 0, y 10) raised to 4: it belongs only to the triangle
  // left of the (0,0)-(10,10) diagonal.
  SurfaceSpec spec;
  spec.shape = GridSpec{10, 10, {{0, 0}, {4, 0}}};
  const Surface s(spec);
  EXPECT_NEAR(s.height_mm(6, 4), 0, tol);  // fx >= fy: the other triangle
  EXPECT_NEAR(s.height_mm(4, 6), 4 * (0.6 - 0.4), tol);
  EXPECT_NEAR(s.height_mm(0, 10), 4, tol);
  const HeightGrid g = s.height_grid(1.0);
  EXPECT_EQ(g.nrow, 2);
  EXPECT_EQ(g.ncol, 2);
  EXPECT_EQ(g.z_mm[2], 4);  // row-major, rows along y
}

TEST(Surface, ProfileIsPiecewiseLinearAndSampledOnTwoRows) {
  SurfaceSpec spec;
  spec.shape = ProfileSpec{60, {{0, 0}, {100, 10}, {200, 0}}};
  const Surface s(spec);
  EXPECT_NEAR(s.height_mm(50, 7), 5, tol);
  EXPECT_NEAR(s.height_mm(150, 7), 5, tol);
  const HeightGrid g = s.height_grid(2.0);
  EXPECT_EQ(g.nrow, 2);
  EXPECT_EQ(g.ncol, 101);
  EXPECT_DOUBLE_EQ(g.dx_mm, 2.0);
  EXPECT_DOUBLE_EQ(g.dy_mm, 60.0);
  EXPECT_NEAR(g.z_mm[25], 5.0, tol);        // x = 50, first row
  EXPECT_NEAR(g.z_mm[101 + 25], 5.0, tol);  // second row, same x
}

}  // namespace
}  // namespace contourd::cell
