// The one place that sees both sides: the daemon's conventions
// (include/contourd/control/conventions.hpp) against the virtual cell's own RAPID poses
// (include/contourd/cell/geometry/pose.hpp, written from ABB's manual). The cell shares no geometry
// code with the daemon, so a convention bug in either one fails here instead of passing in both.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "contourd/cell/geometry/pose.hpp"
#include "contourd/control/conventions.hpp"

namespace contourd {
namespace {

constexpr double tol = 1e-9;

double max_abs_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

struct ToolTurn {
  const char* name;
  double dtheta_x_deg, dtheta_y_deg;
};

// Each single rotation, both signs, combined x then y, 90 and 180 deg, the per-cycle limit.
constexpr std::array<ToolTurn, 16> tool_turns{{
    {"none", 0, 0},
    {"x", 3, 0},
    {"y", 0, 3},
    {"x negative", -3, 0},
    {"y negative", 0, -3},
    {"x then y", 3, 2},
    {"x then y, mixed signs", -2.5, 1.5},
    {"x then y, both negative", -1.25, -2.75},
    {"x 90", 90, 0},
    {"y 90", 0, 90},
    {"x 90 then y 90", 90, 90},
    {"x 180", 180, 0},
    {"y 180", 0, 180},
    {"x -180 then y 45", -180, 45},
    {"plate limits", 12, -12},
    {"tiny", 1e-6, -1e-6},
}};

TEST(ConventionsCrosscheck, ToolRotationIsRelToolRxThenRy) {
  for (const ToolTurn& c : tool_turns) {
    SCOPED_TRACE(c.name);
    const cell::Pose turned =
        cell::rel_tool(cell::Pose{}, 0, 0, 0, {.rx_deg = c.dtheta_x_deg, .ry_deg = c.dtheta_y_deg});
    EXPECT_LT(max_abs_diff(cell::rotation_matrix(turned.rot),
                           control::tool_rotation(c.dtheta_x_deg, c.dtheta_y_deg)),
              tol);
    // The new tool direction u' = tool_rotation * u, u = tool_axis().
    const Eigen::Vector3d u_cell = cell::rotate(turned.rot, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d u_daemon =
        control::tool_rotation(c.dtheta_x_deg, c.dtheta_y_deg) * control::tool_axis();
    EXPECT_LT((u_cell - u_daemon).cwiseAbs().maxCoeff(), tol);
  }
}

TEST(ConventionsCrosscheck, PlateOrientationIsTheGimbalXThenThePlateY) {
  // The cell's plate hangs on a hinge about tool x (theta_x) carrying a hinge about the gimbal's
  // y (theta_y): the same x-then-new-y composition.
  for (const ToolTurn& c : tool_turns) {
    SCOPED_TRACE(c.name);
    const cell::Orient plate = cell::orient_mult(cell::orient_about(cell::Axis::x, c.dtheta_x_deg),
                                                 cell::orient_about(cell::Axis::y, c.dtheta_y_deg));
    EXPECT_LT(max_abs_diff(cell::rotation_matrix(plate),
                           control::plate_orientation(c.dtheta_x_deg, c.dtheta_y_deg)),
              tol);
  }
}

struct Euler {
  const char* name;
  double ez, ey, ex;
};

constexpr std::array<Euler, 20> eulers{{
    {"identity", 0, 0, 0},
    {"z", 30, 0, 0},
    {"y", 0, 30, 0},
    {"x", 0, 0, 30},
    {"z negative", -30, 0, 0},
    {"y negative", 0, -30, 0},
    {"x negative", 0, 0, -30},
    {"all three", 30, -20, 170},
    {"all three, negative", -135, -60, -45},
    {"tool down", 0, 0, 180},
    {"z 180", 180, 0, 0},
    {"z 180 and x 180", 180, 0, 180},
    {"tool down, tilted", 179.5, 0.3, -179.5},
    {"z -180", -180, 0, 90},
    {"near lock +", 45, 89.999, -60},
    {"near lock -", 45, -89.999, 60},
    {"very near lock +", -120, 89.99999999, 15},
    {"lock +", 10, 90, 5},
    {"lock -", 10, -90, 5},
    {"lock, tool down", 0, 90, 180},
}};

TEST(ConventionsCrosscheck, OrientZyxIsFromEulerZyx) {
  for (const Euler& c : eulers) {
    SCOPED_TRACE(c.name);
    EXPECT_LT(max_abs_diff(cell::rotation_matrix(cell::orient_zyx(c.ez, c.ey, c.ex)),
                           control::from_euler_zyx_deg(c.ez, c.ey, c.ex)),
              tol);
  }
}

TEST(ConventionsCrosscheck, TheStatusFramesEulerAnglesDecodeToTheCellsOrientation) {
  // The cell reports EulerZYX of its target; the daemon reads it with from_euler_zyx_deg.
  for (const Euler& c : eulers) {
    SCOPED_TRACE(c.name);
    const cell::Orient rot = cell::orient_zyx(c.ez, c.ey, c.ex);
    const cell::EulerZyxDeg e = cell::euler_zyx(rot);
    EXPECT_GE(e.ey, -90.0);
    EXPECT_LE(e.ey, 90.0);
    EXPECT_LT(max_abs_diff(control::from_euler_zyx_deg(e.ez, e.ey, e.ex),
                           control::from_euler_zyx_deg(c.ez, c.ey, c.ex)),
              tol);
  }
}

struct Correction {
  const char* name;
  double ez, ey, ex;  // the target's orientation
  double ddx, ddy, ddz, dtheta_x, dtheta_y;
};

constexpr std::array<Correction, 6> corrections{{
    {"tool down, translation only", 0, 0, 180, 1.5, -2, 3, 0, 0},
    {"tool down, full", 0, 0, 180, 1.5, -2, 3, 2, -1.5},
    {"tilted target", 30, -20, 170, 4, 0.5, -3, -1, 2.5},
    {"tilted target, negative", -75, 10, -165, -20, 20, -20, -3, -3},
    {"90 deg turns", 90, 0, 90, 10, 0, 0, 90, 90},
    {"near the lock", 45, 89.999, -60, 0, 5, 5, 3, 0},
}};

TEST(ConventionsCrosscheck, RelToolTranslatesInTheTargetFrameThenTurns) {
  // conventions.hpp: the translation in the tool frame of the current commanded target, the
  // rotation tool_rotation(dtheta_x, dtheta_y) after it, about the new TCP.
  const Eigen::Vector3d p(100, 50, 20);
  for (const Correction& c : corrections) {
    SCOPED_TRACE(c.name);
    const Eigen::Matrix3d r = control::from_euler_zyx_deg(c.ez, c.ey, c.ex);
    const Eigen::Vector3d d(c.ddx, c.ddy, c.ddz);
    const Eigen::Vector3d p_daemon = p + r * d;
    const Eigen::Matrix3d r_daemon = r * control::tool_rotation(c.dtheta_x, c.dtheta_y);

    const cell::Pose target{p, cell::orient_zyx(c.ez, c.ey, c.ex)};
    const cell::Pose moved =
        cell::rel_tool(target, c.ddx, c.ddy, c.ddz, {.rx_deg = c.dtheta_x, .ry_deg = c.dtheta_y});
    EXPECT_LT((moved.trans - p_daemon).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT(max_abs_diff(cell::rotation_matrix(moved.rot), r_daemon), tol);
    if (c.dtheta_x != 0 || c.dtheta_y != 0) {
      // The case tells the orders apart: translating along the turned axes lands elsewhere.
      const Eigen::Vector3d p_turned_first = p + r_daemon * d;
      EXPECT_GT((p_turned_first - p_daemon).norm(), 0.01);
    }
  }
}

}  // namespace
}  // namespace contourd
